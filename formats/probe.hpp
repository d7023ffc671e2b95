// Every capture format recognised and described, video included (libav): see
// formats/header_probe.hpp for what a report holds.
#pragma once

#include <optional>
#include <string>

#include "formats/header_probe.hpp"

namespace swh::formats {

// The kind of capture media a file holds, from its bytes; nullopt when it is none swh reads.
// Throws swh::Error (not_found, io_error).
std::optional<StreamKind> recognise_stream(const std::string& path);

// Throws swh::Error: not_found, io_error, format_error (damaged), unsupported (not a format
// swh reads, with the list of those it does).
ProbeReport probe_file(const std::string& path);

}  // namespace swh::formats
