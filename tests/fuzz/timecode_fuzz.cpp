// Fuzzes frame-rate and timecode parsing: any text must either parse to a label that
// round-trips exactly through its frame count and its text, or be refused with swh::Error.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/frame_rate.hpp"
#include "core/timecode.hpp"
#include "swh/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  // "RATE|TIMECODE" tries both parsers; plain text is a timecode at each standard rate.
  std::size_t bar = text.find('|');
  const swh::FrameRate standard[] = {
      swh::rates::fps23_976,    swh::rates::fps24, swh::rates::fps25, swh::rates::fps29_97_df,
      swh::rates::fps29_97_ndf, swh::rates::fps30, swh::rates::fps50, swh::rates::fps59_94_df,
      swh::rates::fps59_94_ndf, swh::rates::fps60};
  auto check = [](std::string_view label, const swh::FrameRate& rate) {
    try {
      swh::Timecode tc = swh::Timecode::parse(label, rate);
      std::int64_t n = tc.frame_count();
      if (n < 0 || n >= swh::frames_per_day(rate)) std::abort();
      if (!(swh::Timecode::from_frame_count(n, rate) == tc)) std::abort();
      if (!(swh::Timecode::parse(tc.to_string(), rate) == tc)) std::abort();
    } catch (const swh::Error&) {
    }
  };
  if (bar != std::string_view::npos) {
    try {
      swh::FrameRate rate = swh::FrameRate::parse(text.substr(0, bar));
      if (!(swh::FrameRate::parse(rate.name()) == rate)) std::abort();
      check(text.substr(bar + 1), rate);
    } catch (const swh::Error&) {
    }
    return 0;
  }
  for (const swh::FrameRate& rate : standard) check(text, rate);
  return 0;
}
