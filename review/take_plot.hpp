// The analyst's picture of a take (`swh plot --take T`): one PNG with, on a shared time axis,
// the waveform with its phrases shaded; f0 and intensity with every pitch-accent candidate
// (the best of each phrase large, the landmarks marked); the word and phrase tiers; each
// hand's effort with its stroke proposals, gesture phases in ELAN's vocabulary and transition
// points. A proposal's state shows in its mark: hollow while proposed, filled once confirmed,
// crossed when rejected.
//
//   write_take_plot(analyse_take(store, take), catalog.proposals().of_run(run), "take.png");
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "review/take_analysis.hpp"
#include "store/catalog.hpp"

namespace swh::review {

struct PlotOptions {
  int width = 1800;   // pixels
  double from_s = 0;  // the span shown; to_s 0: the whole take
  double to_s = 0;
  std::string title;  // above the plot; the take's name and line when empty
};

// PNG bytes. Throws swh::Error (invalid_argument) for a span outside the take or a width
// under 400 pixels.
std::vector<std::uint8_t> take_plot_png(const TakeAnalysis& analysis,
                                        const std::vector<store::ProposalRecord>& proposals,
                                        const PlotOptions& options = {});

// Writes the PNG. Throws as take_plot_png does, and swh::Error (io_error) naming the file.
void write_take_plot(const TakeAnalysis& analysis,
                     const std::vector<store::ProposalRecord>& proposals, const std::string& path,
                     const PlotOptions& options = {});

}  // namespace swh::review
