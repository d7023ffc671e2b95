// The real speech the speech tests run on: the shared fixtures' TIMIT and PTDB-TUG sentences
// (16 and 48 kHz, female) and pocketsphinx-testdata's LibriVox readings (16 kHz, male), those
// that are present.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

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

}  // namespace swh::testing
