// Running another program without a shell: its arguments are passed as they are, so that no
// path (a quote, a semicolon in a folder name) can break or extend the command.
//
//   int status = run_program_with_input({"dot", "-Tsvg", "-o", svg}, dot_text);
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace swh {

// Runs argv[0], found on PATH, with `input` on its standard input and the caller's output and
// error streams; returns its exit status (128 + the signal when a signal ended it). Throws
// swh::Error (not_found) when the program cannot be started.
int run_program_with_input(const std::vector<std::string>& argv, std::string_view input);

}  // namespace swh
