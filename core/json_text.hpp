// JSON as text that never fails to write. nlohmann::json::dump throws on a string that is not
// UTF-8; every text from a file is decoded on reading (text_encoding.hpp), and whatever might
// still slip through (a path's bytes, a library's message) is written with U+FFFD in place of
// its bad bytes instead of losing the whole output.
//
//   std::cout << json_text(report, 2) << "\n";
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace swh {

// `indent` < 0: on one line, as nlohmann::json::dump.
inline std::string json_text(const nlohmann::json& value, int indent = -1) {
  return value.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace swh
