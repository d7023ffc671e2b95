// Whole-file reads with errors that name the file and say what to check.
#pragma once

#include <fstream>
#include <string>
#include <string_view>

namespace swh {

// The file's bytes; swh::Error (not_found or io_error) naming the path if it cannot be read.
std::string read_file(const std::string& path);

// Writes the whole file; swh::Error (io_error) naming the path if it cannot.
void write_file(const std::string& path, std::string_view bytes);
// Closes a stream written by the caller and throws swh::Error (io_error) if any write failed.
void finish_writing(std::ofstream& out, const std::string& path);

}  // namespace swh
