// Formatting of swh::Error positions and messages.
#include "swh/error.hpp"

#include <cstdio>

#include "core/text_encoding.hpp"

namespace swh {

const char* errc_name(Errc code) {
  switch (code) {
    case Errc::invalid_argument:
      return "invalid_argument";
    case Errc::parse_error:
      return "parse_error";
    case Errc::format_error:
      return "format_error";
    case Errc::io_error:
      return "io_error";
    case Errc::not_found:
      return "not_found";
    case Errc::conflict:
      return "conflict";
    case Errc::unsupported:
      return "unsupported";
  }
  return "unknown";
}

std::string ErrorPosition::describe() const {
  std::string parts;
  auto add = [&parts](const std::string& part) {
    if (!parts.empty()) parts += ", ";
    parts += part;
  };
  if (line)
    add("line " + std::to_string(*line) + (column ? ":" + std::to_string(*column) : ""));
  else if (column)
    add("column " + std::to_string(*column));
  if (byte_offset) add("byte " + std::to_string(*byte_offset));
  if (frame) add("frame " + std::to_string(*frame));
  if (time_s) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3f s", *time_s);
    add(buffer);
  }
  if (source.empty()) return parts;
  return parts.empty() ? source : source + ": " + parts;
}

namespace {
std::string full_text(const ErrorPosition& where, const std::string& message,
                      const std::string& hint) {
  std::string where_text = where.describe();
  std::string text = where_text.empty() ? message : where_text + ": " + message;
  if (!hint.empty()) text += " (" + hint + ")";
  return text;
}

// A message quotes what it found, and a file's bytes need not be UTF-8: the error's texts are
// made so (text_encoding.hpp), so that writing one as JSON or to a terminal never fails.
ErrorPosition readable(ErrorPosition where) {
  where.source = text_as_utf8(where.source);
  return where;
}
}  // namespace

Error::Error(Errc code, std::string message, ErrorPosition where, std::string hint)
    : std::runtime_error(full_text(readable(where), text_as_utf8(message), text_as_utf8(hint))),
      code_(code),
      where_(readable(std::move(where))),
      message_(text_as_utf8(message)),
      hint_(text_as_utf8(hint)) {}

}  // namespace swh
