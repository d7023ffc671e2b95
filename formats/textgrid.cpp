// Praat TextGrid reading and writing.
#include "formats/textgrid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "core/file.hpp"
#include "core/text_encoding.hpp"
#include "swh/error.hpp"

namespace swh::formats {
namespace {

// The text as UTF-8: a UTF-16 file (by its byte-order mark, or by the zero bytes of ASCII
// characters when it has none) is converted; a UTF-8 mark is dropped; other text that is not
// UTF-8 is read as Windows-1252, as older Praat and other programs on Windows wrote it.
std::string as_utf8(std::string_view bytes, std::vector<std::string>& warnings) {
  auto byte = [&](std::size_t i) { return static_cast<unsigned char>(bytes[i]); };
  bool big = false, utf16 = false;
  std::size_t start = 0;
  if (bytes.size() >= 2 && byte(0) == 0xFE && byte(1) == 0xFF) {
    utf16 = big = true;
    start = 2;
  } else if (bytes.size() >= 2 && byte(0) == 0xFF && byte(1) == 0xFE) {
    utf16 = true;
    start = 2;
  } else if (bytes.size() >= 2 && byte(0) == 0 && byte(1) != 0) {
    utf16 = big = true;
  } else if (bytes.size() >= 2 && byte(0) != 0 && byte(1) == 0) {
    utf16 = true;
  }
  if (!utf16) {
    if (bytes.size() >= 3 && byte(0) == 0xEF && byte(1) == 0xBB && byte(2) == 0xBF)
      bytes.remove_prefix(3);
    if (const std::optional<std::size_t> bad = first_non_utf8_byte(bytes)) {
      warnings.push_back("the file is not UTF-8 (byte " + std::to_string(*bad) +
                         " is not) nor UTF-16: it was read as Windows-1252");
    }
    return text_as_utf8(bytes);
  }
  std::string out;
  for (std::size_t i = start; i + 1 < bytes.size(); i += 2) {
    char32_t unit = big ? (byte(i) << 8 | byte(i + 1)) : (byte(i + 1) << 8 | byte(i));
    if (unit >= 0xD800 && unit < 0xDC00 && i + 3 < bytes.size()) {
      char32_t low = big ? (byte(i + 2) << 8 | byte(i + 3)) : (byte(i + 3) << 8 | byte(i + 2));
      if (low >= 0xDC00 && low < 0xE000) {
        unit = 0x10000 + ((unit - 0xD800) << 10) + (low - 0xDC00);
        i += 2;
      }
    }
    append_utf8(out, unit);
  }
  return out;
}

// Praat's text files are a sequence of numbers, strings and <flags>; labels ("xmin ="),
// bracketed indexes ("intervals [3]:") and "!" comments between them are for people.
class Values {
 public:
  Values(std::string text, std::string source)
      : text_(std::move(text)), source_(std::move(source)) {}

  std::string string(const char* what) {
    Token t = next(what);
    if (t.kind != Kind::string) fail(std::string("expected ") + what + " (a quoted text)");
    return t.text;
  }
  double number(const char* what) {
    Token t = next(what);
    if (t.kind != Kind::number) fail(std::string("expected ") + what + " (a number)");
    if (!std::isfinite(t.value)) fail(std::string(what) + " is not a finite number");
    return t.value;
  }
  // A <flag>, if one comes next.
  bool flag() {
    std::size_t saved = pos_;
    int saved_line = line_;
    Token t = next("");
    if (t.kind == Kind::flag) return true;
    pos_ = saved;
    line_ = saved_line;
    return false;
  }
  [[noreturn]] void fail(const std::string& what) const {
    ErrorPosition where;
    where.source = source_;
    where.line = line_;
    throw Error(Errc::parse_error, what + " in a TextGrid", where,
                "save it again from Praat as a text file");
  }

 private:
  enum class Kind { number, string, flag, end };
  struct Token {
    Kind kind = Kind::end;
    double value = 0;
    std::string text;
  };

  Token next(const char* what) {
    while (pos_ < text_.size()) {
      char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (c == '"') {
        Token t{Kind::string, 0, ""};
        ++pos_;
        for (;;) {
          if (pos_ >= text_.size()) fail("a text that is never closed");
          if (text_[pos_] == '"') {
            if (pos_ + 1 < text_.size() && text_[pos_ + 1] == '"') {
              t.text += '"';
              pos_ += 2;
              continue;
            }
            ++pos_;
            break;
          }
          if (text_[pos_] == '\n') ++line_;
          t.text += text_[pos_++];
        }
        return t;
      } else if (c == '[') {
        while (pos_ < text_.size() && text_[pos_] != ']' && text_[pos_] != '\n') ++pos_;
        ++pos_;
      } else if (c == '!') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else if (c == '<') {
        std::size_t close = text_.find('>', pos_);
        if (close == std::string::npos) fail("a <flag> that is never closed");
        pos_ = close + 1;
        return {Kind::flag, 0, ""};
      } else if ((c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.') {
        const char* begin = text_.c_str() + pos_;
        char* end = nullptr;
        double v = std::strtod(begin, &end);
        if (end == begin) {
          ++pos_;
          continue;
        }
        pos_ += static_cast<std::size_t>(end - begin);
        return {Kind::number, v, ""};
      } else {
        ++pos_;  // a label, '=', ':' or space
      }
    }
    if (*what) fail(std::string("the file ends where ") + what + " should be");
    return {};
  }

  std::string text_, source_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

std::string praat_quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : markup_safe_text(text)) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string number_text(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

}  // namespace

const TextGridTier* TextGrid::tier(std::string_view name) const {
  for (const TextGridTier& t : tiers)
    if (t.name == name) return &t;
  return nullptr;
}

std::string textgrid_text(const TextGrid& grid) {
  std::string out = "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n";
  out += "xmin = " + number_text(grid.start_s) + "\nxmax = " + number_text(grid.end_s) +
         "\ntiers? <exists>\n";
  out += "size = " + std::to_string(grid.tiers.size()) + "\nitem []:\n";
  for (std::size_t t = 0; t < grid.tiers.size(); ++t) {
    const TextGridTier& tier = grid.tiers[t];
    out += "    item [" + std::to_string(t + 1) + "]:\n";
    out +=
        std::string("        class = \"") + (tier.is_points ? "TextTier" : "IntervalTier") + "\"\n";
    out += "        name = " + praat_quoted(tier.name) + "\n";
    out += "        xmin = " + number_text(grid.start_s) +
           "\n        xmax = " + number_text(grid.end_s) + "\n";
    if (tier.is_points) {
      out += "        points: size = " + std::to_string(tier.points.size()) + "\n";
      for (std::size_t i = 0; i < tier.points.size(); ++i) {
        out += "        points [" + std::to_string(i + 1) + "]:\n";
        out += "            number = " + number_text(tier.points[i].time_s) + "\n";
        out += "            mark = " + praat_quoted(tier.points[i].mark) + "\n";
      }
      continue;
    }
    std::vector<TextGridInterval> filled;
    double at = grid.start_s;
    for (const TextGridInterval& i : tier.intervals) {
      if (i.start_s > at) filled.push_back({at, i.start_s, ""});
      // Intervals that overlap by a rounding error are made to meet.
      const double start = std::max(i.start_s, at);
      filled.push_back({start, std::max(i.end_s, start), i.text});
      at = filled.back().end_s;
    }
    if (at < grid.end_s || filled.empty()) filled.push_back({at, grid.end_s, ""});
    out += "        intervals: size = " + std::to_string(filled.size()) + "\n";
    for (std::size_t i = 0; i < filled.size(); ++i) {
      out += "        intervals [" + std::to_string(i + 1) + "]:\n";
      out += "            xmin = " + number_text(filled[i].start_s) + "\n";
      out += "            xmax = " + number_text(filled[i].end_s) + "\n";
      out += "            text = " + praat_quoted(filled[i].text) + "\n";
    }
  }
  return out;
}

TextGrid parse_textgrid(std::string_view bytes, const std::string& source) {
  std::vector<std::string> warnings;
  Values v(as_utf8(bytes, warnings), source);
  if (v.string("the file type") != "ooTextFile") v.fail("the file type is not \"ooTextFile\"");
  if (v.string("the object class") != "TextGrid") v.fail("the object is not a TextGrid");
  TextGrid grid;
  grid.warnings = std::move(warnings);
  grid.start_s = v.number("xmin");
  grid.end_s = v.number("xmax");
  if (grid.end_s < grid.start_s) v.fail("a TextGrid that ends before it starts");
  // Praat keeps every interval and point within the grid's time range, intervals in order (a
  // microsecond of slack for rounding in files other programs wrote).
  constexpr double slack = 1e-6;
  auto within = [&](double t) { return t >= grid.start_s - slack && t <= grid.end_s + slack; };
  if (!v.flag()) return grid;  // <absent>: no tiers
  const double tiers = v.number("the number of tiers");
  if (tiers < 0 || tiers > 100000) v.fail("an impossible number of tiers");
  for (int t = 0; t < static_cast<int>(tiers); ++t) {
    TextGridTier tier;
    std::string kind = v.string("the tier class");
    if (kind != "IntervalTier" && kind != "TextTier")
      v.fail("the tier class \"" + kind + "\" is neither IntervalTier nor TextTier");
    tier.is_points = kind == "TextTier";
    tier.name = v.string("the tier name");
    v.number("the tier's xmin");
    v.number("the tier's xmax");
    const double count = v.number("the number of intervals or points");
    if (count < 0 || count > 1e8) v.fail("an impossible number of intervals");
    for (int i = 0; i < static_cast<int>(count); ++i) {
      if (tier.is_points) {
        double time = v.number("a point's time");
        if (!within(time)) v.fail("a point outside the TextGrid's time range");
        tier.points.push_back({time, v.string("a point's mark")});
      } else {
        double start = v.number("an interval's xmin");
        double end = v.number("an interval's xmax");
        if (end < start) v.fail("an interval that ends before it starts");
        if (!within(start) || !within(end)) v.fail("an interval outside the TextGrid's time range");
        if (!tier.intervals.empty() && start < tier.intervals.back().end_s - slack)
          v.fail("an interval that begins before the one before it ends");
        tier.intervals.push_back({start, end, v.string("an interval's text")});
      }
    }
    grid.tiers.push_back(std::move(tier));
  }
  return grid;
}

TextGrid read_textgrid(const std::string& path) {
  return parse_textgrid(read_file(path), path);
}

}  // namespace swh::formats
