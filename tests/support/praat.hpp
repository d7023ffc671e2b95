// Praat (Debian's `praat`, which scripts/bootstrap installs) run headless as the reference of
// the speech tests: a script written to a folder, run with its arguments, its output read back.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "support/run_program.hpp"

namespace swh::testing {

// Runs Praat script `text` (saved as `folder/name`) with `args`; a failure is the test's.
inline void run_praat(const std::filesystem::path& folder, const std::string& name,
                      const std::string& text, const std::vector<std::string>& args) {
  const std::filesystem::path script = folder / name;
  std::ofstream(script) << text;
  std::vector<std::string> argv = {"/usr/bin/praat", "--run", script.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  const ProgramResult run = run_program(argv);
  EXPECT_EQ(run.exit_code, 0) << "praat " << name
                              << " (scripts/bootstrap installs it): " << run.err;
}

// Runs Praat script `text` (its form: `sentence in`, `sentence out`) on `wav` and reads what it
// wrote to out: a count, then as many numbers.
inline std::vector<double> praat_values(const std::filesystem::path& folder,
                                        const std::string& name, const std::string& text,
                                        const std::string& wav) {
  const std::filesystem::path out = folder / (name + ".txt");
  run_praat(folder, name + ".praat", text, {wav, out.string()});
  std::ifstream in(out);
  std::size_t n = 0;
  in >> n;
  std::vector<double> values(n);
  for (double& v : values) in >> v;
  return values;
}

// Praat's To Pitch (ac) with its defaults, frame by frame: time and f0 (0 when unvoiced).
inline std::vector<std::pair<double, double>> praat_pitch(const std::string& wav,
                                                          const std::filesystem::path& folder) {
  const std::filesystem::path out = folder / "pitch.txt";
  run_praat(folder, "pitch.praat",
            "form Pitch\n  sentence in\n  sentence out\nendform\n"
            "Read from file: in$\n"
            "To Pitch (ac): 0, 75, 15, \"no\", 0.03, 0.45, 0.01, 0.35, 0.14, 600\n"
            "n = Get number of frames\n"
            "writeFileLine: out$, n\n"
            "for i to n\n"
            "  t = Get time from frame number: i\n"
            "  f = Get value in frame: i, \"Hertz\"\n"
            "  appendFileLine: out$, fixed$(t, 6), \" \", f\n"
            "endfor\n",
            {wav, out.string()});
  std::ifstream in(out);
  std::size_t n = 0;
  in >> n;
  std::vector<std::pair<double, double>> frames;
  for (std::string t, f; frames.size() < n && in >> t >> f;)
    frames.push_back({std::stod(t), f.find("undefined") != std::string::npos ? 0 : std::stod(f)});
  return frames;
}

}  // namespace swh::testing
