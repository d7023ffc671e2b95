// Exact rational numbers for rates and times: 30000/1001 frames per second, 1001/30000 s.
// Media rates are ratios of small integers; doubles would drift over a day of frames.
#pragma once

#include <compare>
#include <cstdint>
#include <string>
#include <string_view>

namespace swh {

// Always normalised: den > 0 and gcd(|num|, den) == 1. Arithmetic that would overflow
// 64 bits throws swh::Error (invalid_argument) instead of wrapping.
struct Rational {
  std::int64_t num = 0;
  std::int64_t den = 1;

  // Throws swh::Error if den == 0.
  static Rational of(std::int64_t num, std::int64_t den = 1);
  // Parses "30000/1001", "48000", "-2", "29.97" (decimals exactly: 2997/100).
  static Rational parse(std::string_view text);

  double to_double() const { return static_cast<double>(num) / static_cast<double>(den); }
  std::string to_string() const;  // "30000/1001", or "25" when den == 1

  friend bool operator==(const Rational&, const Rational&) = default;
  friend std::strong_ordering operator<=>(const Rational& a, const Rational& b);
};

Rational operator+(const Rational& a, const Rational& b);
Rational operator-(const Rational& a, const Rational& b);
Rational operator*(const Rational& a, const Rational& b);
Rational operator/(const Rational& a, const Rational& b);  // throws on division by zero

// Largest integer <= r, smallest integer >= r, and the nearest integer (halves away from zero).
std::int64_t floor(const Rational& r);
std::int64_t ceil(const Rational& r);
std::int64_t round(const Rational& r);

// The exact value as a decimal when it terminates within max_digits after the point
// ("3599.9964"), else rounded to max_digits with trailing zeros removed.
std::string to_decimal_string(const Rational& r, int max_digits = 9);

}  // namespace swh
