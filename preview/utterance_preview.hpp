// A preview video of a synthesized utterance, to watch without a game engine: the skeleton
// from the front (its hands picked out), the phrases, words, pitch peaks and gesture strokes of
// its timeline beneath with a cursor, the phrase being spoken written above, and the
// utterance's audio — an MP4 (H.264 and AAC) that browsers and players show.
//
//   write_utterance_preview(bvh, speech.samples, speech.sample_rate, timeline, "u.mp4", {});
#pragma once

#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "formats/bvh.hpp"

namespace swh::preview {

struct PreviewOptions {
  int width = 960, height = 540;  // even
  int fps = 30;
};

// `timeline` as synth::realize makes it (utterance.json). Throws swh::Error: invalid_argument
// for a motion without frames or a timeline without phrases or of other types, io_error and
// unsupported from the video writer; a file not finished is removed.
void write_utterance_preview(const formats::BvhMotion& motion, std::span<const float> speech,
                             int sample_rate, const nlohmann::json& timeline,
                             const std::string& path, const PreviewOptions& options);

}  // namespace swh::preview
