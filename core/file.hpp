// Whole-file reads with errors that name the file and say what to check.
#pragma once

#include <string>

namespace swh {

// The file's bytes; swh::Error (not_found or io_error) naming the path if it cannot be read.
std::string read_file(const std::string& path);

}  // namespace swh
