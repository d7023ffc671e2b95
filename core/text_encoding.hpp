// Text from files of other labs, as UTF-8. Capture software writes labels, names and notes in
// whatever the operator's machine used: valid UTF-8 passes as it is; anything else is read as
// Windows-1252 (which is ISO-8859-1 with printable characters where Latin-1 has C1 controls),
// the encoding of the Vicon, Motion Analysis and Windows recorders of this field. Nothing is
// dropped: a lab's "M\xfcller" becomes "Müller", and the file says where it was not UTF-8.
//
//   FileTextDecoder text;
//   marker.label = text.decode(bytes, "POINT:LABELS[3]", 1234);
//   if (auto w = text.warning()) warnings.push_back(*w);   // fields, byte offsets, as read
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swh {

// Whether `bytes` is well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, nothing past
// U+10FFFF).
bool is_utf8(std::string_view bytes);
// The offset of the first byte that is not part of well-formed UTF-8; nullopt when all are.
std::optional<std::size_t> first_non_utf8_byte(std::string_view bytes);
// Every byte read as Windows-1252; its five unassigned bytes (0x81, 0x8D, 0x8F, 0x90, 0x9D)
// become U+FFFD, so that no C1 control reaches a terminal.
std::string windows1252_to_utf8(std::string_view bytes);
// `bytes` as it is when it is UTF-8, else read as Windows-1252.
std::string text_as_utf8(std::string_view bytes);
// A document that is UTF-8 but for a few bytes (a Latin-1 name typed into an editor that kept
// the file's UTF-8 declaration): every well-formed UTF-8 sequence kept, every other byte read as
// Windows-1252.
std::string mostly_utf8_to_utf8(std::string_view bytes);
// `text` as UTF-8 (text_as_utf8) with every character XML 1.0 forbids — the C0 controls other
// than tab, line feed and carriage return, U+FFFE and U+FFFF — as U+FFFD: what markup (EAF,
// iXML, DOT) and Praat's text files may hold.
std::string markup_safe_text(std::string_view text);
// Appends the code point's UTF-8; a surrogate or anything past U+10FFFF, which UTF-8 cannot
// hold, as U+FFFD.
void append_utf8(std::string& out, char32_t code_point);

// Decodes the text fields of one file and remembers those that were not UTF-8, for one warning.
class FileTextDecoder {
 public:
  // `field` names the text for the warning ("POINT:LABELS[3]", "bext Description"); `offset`
  // is where its bytes start in the file.
  std::string decode(std::string_view bytes, std::string_view field, std::uint64_t offset);

  std::size_t non_utf8_fields() const { return fields_.size(); }
  // The file's warning: "2 text fields are not UTF-8 and were read as Windows-1252:
  // POINT:LABELS[3] at byte 1234 ("Müller"), ..."; nullopt when every field was UTF-8.
  std::optional<std::string> warning() const;

 private:
  struct Field {
    std::string name;
    std::uint64_t offset;
    std::string text;
  };
  std::vector<Field> fields_;
};

}  // namespace swh
