// Fuzzes the audio metadata reader (RIFF and RF64 chunks: bext, iXML, cue, adtl) and
// libsndfile behind it: any bytes must read or be refused with swh::Error, never crash.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "formats/audio.hpp"
#include "swh/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The reader takes a path, as files come to it; each run writes its own file.
  static const std::string path = "/tmp/swh_audio_fuzz_" + std::to_string(::getpid()) + ".wav";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    swh::formats::AudioInfo info = swh::formats::read_audio_info(path);
    (void)info.start_timecode();
    (void)info.timecode_problem();
    if (info.frames < 0 || info.channels < 0) std::abort();
  } catch (const swh::Error&) {
  }
  return 0;
}
