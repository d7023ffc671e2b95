// A take's alignment as a Praat TextGrid, for `swh align --textgrid`.
#pragma once

#include <vector>

#include "align/aligner.hpp"
#include "align/normalise.hpp"
#include "formats/textgrid.hpp"

namespace swh::align {

// Tiers "words" (the written words; one interval for a written word spoken as several, "21" →
// twenty one) and "phones".
formats::TextGrid alignment_textgrid(const Alignment& alignment,
                                     const std::vector<AlignedToken>& tokens);

}  // namespace swh::align
