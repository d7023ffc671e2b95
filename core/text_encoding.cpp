#include "core/text_encoding.hpp"

namespace swh {
namespace {

// The characters Windows-1252 puts at 0x80–0x9F; 0 where it has none.
constexpr char32_t kWindows1252High[32] = {
    0x20AC, 0,      0x201A, 0x0192, 0x201E, 0x2026, 0x2020, 0x2021, 0x02C6, 0x2030, 0x0160,
    0x2039, 0x0152, 0,      0x017D, 0,      0,      0x2018, 0x2019, 0x201C, 0x201D, 0x2022,
    0x2013, 0x2014, 0x02DC, 0x2122, 0x0161, 0x203A, 0x0153, 0,      0x017E, 0x0178};

// The length of the well-formed UTF-8 sequence at `bytes[i]`, or 0 when there is none there.
std::size_t sequence_length(std::string_view bytes, std::size_t i) {
  const auto at = [&](std::size_t k) { return static_cast<unsigned char>(bytes[i + k]); };
  const unsigned char lead = at(0);
  if (lead < 0x80) return 1;
  std::size_t length;
  unsigned char low = 0x80, high = 0xBF;  // the range of the second byte (RFC 3629, table 3-7)
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) low = 0xA0;   // overlong
    if (lead == 0xED) high = 0x9F;  // surrogates
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) low = 0x90;   // overlong
    if (lead == 0xF4) high = 0x8F;  // past U+10FFFF
  } else {
    return 0;
  }
  if (i + length > bytes.size()) return 0;
  if (at(1) < low || at(1) > high) return 0;
  for (std::size_t k = 2; k < length; ++k) {
    if (at(k) < 0x80 || at(k) > 0xBF) return 0;
  }
  return length;
}

}  // namespace

std::optional<std::size_t> first_non_utf8_byte(std::string_view bytes) {
  for (std::size_t i = 0; i < bytes.size();) {
    const std::size_t length = sequence_length(bytes, i);
    if (length == 0) return i;
    i += length;
  }
  return std::nullopt;
}

bool is_utf8(std::string_view bytes) {
  return !first_non_utf8_byte(bytes);
}

std::string windows1252_to_utf8(std::string_view bytes) {
  std::string out;
  out.reserve(bytes.size() + bytes.size() / 2);
  for (char byte : bytes) {
    const auto b = static_cast<unsigned char>(byte);
    if (b < 0x80) {
      out += byte;
    } else if (b < 0xA0) {
      const char32_t c = kWindows1252High[b - 0x80];
      append_utf8(out, c != 0 ? c : 0xFFFD);
    } else {
      append_utf8(out, b);  // Latin-1: the byte is the code point
    }
  }
  return out;
}

void append_utf8(std::string& out, char32_t c) {
  if ((c >= 0xD800 && c < 0xE000) || c > 0x10FFFF) c = 0xFFFD;
  if (c < 0x80) {
    out += static_cast<char>(c);
  } else if (c < 0x800) {
    out += static_cast<char>(0xC0 | (c >> 6));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else if (c < 0x10000) {
    out += static_cast<char>(0xE0 | (c >> 12));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (c >> 18));
    out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  }
}

std::string text_as_utf8(std::string_view bytes) {
  return is_utf8(bytes) ? std::string(bytes) : windows1252_to_utf8(bytes);
}

std::string mostly_utf8_to_utf8(std::string_view bytes) {
  std::string out;
  out.reserve(bytes.size() + bytes.size() / 8);
  for (std::size_t i = 0; i < bytes.size();) {
    const std::size_t length = sequence_length(bytes, i);
    if (length == 0) {
      out += windows1252_to_utf8(bytes.substr(i, 1));
      ++i;
    } else {
      out.append(bytes.substr(i, length));
      i += length;
    }
  }
  return out;
}

std::string markup_safe_text(std::string_view text) {
  const std::string utf8 = text_as_utf8(text);
  std::string out;
  out.reserve(utf8.size());
  for (std::size_t i = 0; i < utf8.size(); ++i) {
    const auto b = static_cast<unsigned char>(utf8[i]);
    const bool control = b < 0x20 && b != '\t' && b != '\n' && b != '\r';
    // U+FFFE and U+FFFF are EF BF BE and EF BF BF.
    const bool noncharacter = b == 0xEF && i + 2 < utf8.size() &&
                              static_cast<unsigned char>(utf8[i + 1]) == 0xBF &&
                              (static_cast<unsigned char>(utf8[i + 2]) & 0xFE) == 0xBE;
    if (control || noncharacter) {
      append_utf8(out, 0xFFFD);
      if (noncharacter) i += 2;
    } else {
      out += utf8[i];
    }
  }
  return out;
}

std::string FileTextDecoder::decode(std::string_view bytes, std::string_view field,
                                    std::uint64_t offset) {
  const std::optional<std::size_t> bad = first_non_utf8_byte(bytes);
  if (!bad) return std::string(bytes);
  std::string text = windows1252_to_utf8(bytes);
  fields_.push_back({std::string(field), offset + *bad, text});
  return text;
}

std::optional<std::string> FileTextDecoder::warning() const {
  if (fields_.empty()) return std::nullopt;
  constexpr std::size_t kNamed = 3;
  std::string out = std::to_string(fields_.size()) +
                    (fields_.size() == 1 ? " text field is" : " text fields are") +
                    " not UTF-8 and " + (fields_.size() == 1 ? "was" : "were") +
                    " read as Windows-1252: ";
  for (std::size_t i = 0; i < fields_.size() && i < kNamed; ++i) {
    if (i > 0) out += ", ";
    out += fields_[i].name + " at byte " + std::to_string(fields_[i].offset) + " (\"" +
           fields_[i].text + "\")";
  }
  if (fields_.size() > kNamed) out += ", …";
  return out + "; if the names look wrong, write the file again as UTF-8";
}

}  // namespace swh
