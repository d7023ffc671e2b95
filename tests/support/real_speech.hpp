// The real speech the speech tests run on: the shared fixtures' TIMIT and PTDB-TUG sentences
// (16 and 48 kHz, female) and pocketsphinx-testdata's LibriVox readings (16 kHz, male), those
// that are present.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "formats/audio.hpp"

namespace swh::testing {

inline std::vector<std::string> real_speech_recordings() {
  const std::string shared = SWH_SHARED_FIXTURES;
  const std::string librivox = "/usr/share/pocketsphinx/test/data/librivox";
  std::vector<std::string> files;
  if (std::filesystem::exists(shared)) {
    files.push_back(shared + "/pitch/mic_F01_sa1.wav");
    files.push_back(shared + "/speech/timit-fvmh0/sa1.wav");
  }
  if (std::filesystem::exists(librivox))
    for (const auto& entry : std::filesystem::directory_iterator(librivox))
      if (entry.path().extension() == ".wav") files.push_back(entry.path().string());
  return files;
}

// A recording's first channel as the 16-bit values sphinxbase reads.
inline std::vector<std::int16_t> pcm16_of(const std::string& path) {
  std::vector<std::int16_t> out;
  for (const float s : formats::read_audio_channel(path, 0))
    out.push_back(static_cast<std::int16_t>(std::lround(s * 32768.0f)));
  return out;
}

}  // namespace swh::testing
