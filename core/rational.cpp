// Exact rational arithmetic with 128-bit intermediates and overflow checks.
#include "core/rational.hpp"

#include <charconv>
#include <limits>
#include <numeric>

#include "swh/error.hpp"

namespace swh {
namespace {

// 128-bit intermediates hold any product of two 64-bit terms exactly.
__extension__ typedef __int128 Wide;

Wide wide_gcd(Wide a, Wide b) {
  if (a < 0) a = -a;
  if (b < 0) b = -b;
  while (b != 0) {
    Wide t = a % b;
    a = b;
    b = t;
  }
  return a;
}

std::int64_t narrow(Wide value, const char* operation) {
  if (value > std::numeric_limits<std::int64_t>::max() ||
      value < std::numeric_limits<std::int64_t>::min()) {
    throw Error(Errc::invalid_argument, std::string("rational ") + operation + " overflows 64 bits",
                {}, "the values involved are too large for exact media time");
  }
  return static_cast<std::int64_t>(value);
}

Rational normalised(Wide num, Wide den, const char* operation) {
  if (den == 0) throw Error(Errc::invalid_argument, "rational with denominator 0");
  if (den < 0) {
    num = -num;
    den = -den;
  }
  Wide g = wide_gcd(num, den);
  if (g > 1) {
    num /= g;
    den /= g;
  }
  return Rational{narrow(num, operation), narrow(den, operation)};
}

Error not_a_number(std::string_view text) {
  return Error(Errc::parse_error, "'" + std::string(text) + "' is not a number", {},
               "write an integer (48000), a decimal (29.97) or a ratio (30000/1001)");
}

std::int64_t parse_integer(std::string_view digits, std::string_view whole) {
  std::int64_t value = 0;
  auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty()) {
    throw not_a_number(whole);
  }
  return value;
}

}  // namespace

Rational Rational::of(std::int64_t num, std::int64_t den) {
  return normalised(num, den, "of");
}

Rational Rational::parse(std::string_view text) {
  if (auto slash = text.find('/'); slash != std::string_view::npos) {
    std::int64_t num = parse_integer(text.substr(0, slash), text);
    std::int64_t den = parse_integer(text.substr(slash + 1), text);
    if (den == 0) {
      throw Error(Errc::parse_error, "'" + std::string(text) + "' divides by zero");
    }
    return of(num, den);
  }
  if (auto point = text.find('.'); point != std::string_view::npos) {
    std::string_view whole_part = text.substr(0, point);
    std::string_view fraction = text.substr(point + 1);
    bool negative = !whole_part.empty() && whole_part.front() == '-';
    if (negative) whole_part.remove_prefix(1);
    if (fraction.size() > 18 || (whole_part.empty() && fraction.empty())) throw not_a_number(text);
    if (fraction.find_first_not_of("0123456789") != std::string_view::npos) {
      throw not_a_number(text);
    }
    std::int64_t whole = whole_part.empty() ? 0 : parse_integer(whole_part, text);
    if (whole < 0) throw not_a_number(text);
    std::int64_t frac = fraction.empty() ? 0 : parse_integer(fraction, text);
    Wide scale = 1;
    for (std::size_t i = 0; i < fraction.size(); ++i) scale *= 10;
    Wide num = static_cast<Wide>(whole) * scale + frac;
    return normalised(negative ? -num : num, scale, "parse");
  }
  return of(parse_integer(text, text));
}

std::string Rational::to_string() const {
  if (den == 1) return std::to_string(num);
  return std::to_string(num) + "/" + std::to_string(den);
}

std::strong_ordering operator<=>(const Rational& a, const Rational& b) {
  return static_cast<Wide>(a.num) * b.den <=> static_cast<Wide>(b.num) * a.den;
}

Rational operator+(const Rational& a, const Rational& b) {
  return normalised(static_cast<Wide>(a.num) * b.den + static_cast<Wide>(b.num) * a.den,
                    static_cast<Wide>(a.den) * b.den, "sum");
}

Rational operator-(const Rational& a, const Rational& b) {
  return normalised(static_cast<Wide>(a.num) * b.den - static_cast<Wide>(b.num) * a.den,
                    static_cast<Wide>(a.den) * b.den, "difference");
}

Rational operator*(const Rational& a, const Rational& b) {
  return normalised(static_cast<Wide>(a.num) * b.num, static_cast<Wide>(a.den) * b.den, "product");
}

Rational operator/(const Rational& a, const Rational& b) {
  if (b.num == 0) throw Error(Errc::invalid_argument, "rational division by zero");
  return normalised(static_cast<Wide>(a.num) * b.den, static_cast<Wide>(a.den) * b.num, "quotient");
}

std::int64_t floor(const Rational& r) {
  std::int64_t q = r.num / r.den;
  return (r.num % r.den != 0 && r.num < 0) ? q - 1 : q;
}

std::int64_t ceil(const Rational& r) {
  std::int64_t q = r.num / r.den;
  return (r.num % r.den != 0 && r.num > 0) ? q + 1 : q;
}

std::int64_t round(const Rational& r) {
  Wide twice = static_cast<Wide>(r.num) * 2;
  Wide q = (twice + (r.num >= 0 ? r.den : -r.den)) / (static_cast<Wide>(r.den) * 2);
  return narrow(q, "round");
}

std::string to_decimal_string(const Rational& r, int max_digits) {
  Wide num = r.num;
  bool negative = num < 0;
  if (negative) num = -num;
  Wide scale = 1;
  for (int i = 0; i < max_digits; ++i) scale *= 10;
  Wide scaled = (num * scale * 2 + r.den) / (static_cast<Wide>(r.den) * 2);  // rounded
  Wide whole = scaled / scale;
  Wide fraction = scaled % scale;
  std::string digits = std::to_string(static_cast<std::int64_t>(whole));
  if (fraction != 0) {
    std::string frac = std::to_string(static_cast<std::int64_t>(fraction));
    frac.insert(0, static_cast<std::size_t>(max_digits) - frac.size(), '0');
    while (!frac.empty() && frac.back() == '0') frac.pop_back();
    digits += "." + frac;
  }
  return (negative && scaled != 0 ? "-" : "") + digits;
}

}  // namespace swh
