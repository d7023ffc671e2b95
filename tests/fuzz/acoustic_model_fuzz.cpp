// Fuzzes the reader of the acoustic model's files (align/acoustic_model.hpp): the first byte
// picks which of the model's files the rest replaces (mdef, means, variances, sendump,
// transition_matrices, feat.params); the others are the installed model's own. Any bytes must
// read or be refused with swh::Error, never crash. Needs pocketsphinx-en-us (does nothing
// without it).
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "align/acoustic_model.hpp"
#include "swh/error.hpp"

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kFiles[] = {
      "mdef", "means", "variances", "sendump", "transition_matrices", "feat.params"};
  static const std::string folder =
      (fs::temp_directory_path() / ("swh_acoustic_model_fuzz_" + std::to_string(::getpid())))
          .string();
  static const bool installed = fs::exists(std::string(swh::align::kPocketsphinxEnUs) + "/mdef");
  if (!installed || size == 0) return 0;
  fs::create_directories(folder);
  const std::size_t chosen = data[0] % std::size(kFiles);
  for (std::size_t f = 0; f < std::size(kFiles); ++f) {
    const fs::path path = fs::path(folder) / kFiles[f];
    fs::remove(path);
    if (f == chosen) {
      std::ofstream out(path, std::ios::binary);
      out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
    } else {
      fs::create_symlink(fs::path(swh::align::kPocketsphinxEnUs) / kFiles[f], path);
    }
  }
  try {
    const swh::align::AcousticModel m = swh::align::read_acoustic_model(folder);
    // What the aligner relies on: every phone's senones and matrix exist.
    for (const swh::align::PhoneHmm& p : m.phones) {
      for (const int s : p.senones)
        if (s < 0 || static_cast<std::size_t>(s) >= m.senones) std::abort();
      if (p.tmat < 0 || static_cast<std::size_t>(p.tmat) * 12 >= m.transitions.size()) std::abort();
    }
  } catch (const swh::Error&) {
  }
  return 0;
}
