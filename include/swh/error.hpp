// The one channel for recoverable errors in swh: a code, where it happened, what is wrong and
// what to do. Libraries throw swh::Error; only the command line decides how to show it.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace swh {

enum class Errc {
  invalid_argument,  // a value given by the caller is out of range or malformed
  parse_error,       // text input (timecode, grammar, JSON, TextGrid) is not well-formed
  format_error,      // binary input does not follow its file format
  io_error,          // a file or device could not be read or written
  not_found,         // a named thing (file, session, take, feature) does not exist
  conflict,          // the change clashes with what is already stored
  unsupported,       // valid input that swh does not handle
};

// The name of an error code as it appears in messages and JSON ("parse_error").
const char* errc_name(Errc code);

// Where in its input an error was found. Every field is optional; describe() joins the
// ones present, e.g. "take3.c3d: byte 512, frame 17".
struct ErrorPosition {
  std::string source;  // file path or other name of the input; empty for in-memory text
  std::optional<std::uint64_t> byte_offset;
  std::optional<int> line;    // 1-based
  std::optional<int> column;  // 1-based, in characters (UTF-8 code points)
  std::optional<std::int64_t> frame;
  std::optional<double> time_s;

  // A position that names only its input.
  static ErrorPosition of(std::string input) {
    ErrorPosition p;
    p.source = std::move(input);
    return p;
  }
  std::string describe() const;
};

class Error : public std::runtime_error {
 public:
  // message says what is wrong with the values and limits involved; hint says what to do.
  Error(Errc code, std::string message, ErrorPosition where = {}, std::string hint = {});

  Errc code() const { return code_; }
  const ErrorPosition& where() const { return where_; }
  const std::string& message() const { return message_; }
  const std::string& hint() const { return hint_; }

 private:
  Errc code_;
  ErrorPosition where_;
  std::string message_;
  std::string hint_;
};

}  // namespace swh
