// Number parsing for dump text: exact, locale-free, no allocation.
#pragma once

#include <charconv>
#include <cstdint>
#include <string_view>

namespace sinter {

namespace detail {
// std::from_chars for the numbers the fast path of scan_double does not take.
bool parse_double_fallback(const char *first, const char *last, bool negative, double &value);
inline constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
inline bool is_digit(char c) { return static_cast<unsigned char>(c - '0') < 10; }
} // namespace detail

// Reads the decimal floating-point number ("-1.5", "2.5e-05", "+3", ".5") that starts at `p` and
// returns the end of it, or nullptr when `p` does not start one or it is out of the range of double.
// The text must go on after the number with a character that cannot continue it (a blank, '\n', '\0'),
// which makes bounds checks unnecessary; the caller checks that the number ends where its field does.
// Mantissas up to 2^53 with |decimal exponent| <= 22 (everything LIGGGHTS writes with %g) take an exact
// fast path: one multiplication or division of two exactly representable doubles rounds correctly
// (Clinger 1990). The rest go through std::from_chars. Inline: it runs once per number.
inline const char *scan_double(const char *p, double &value) {
  using detail::is_digit;
  bool negative = false;
  if (*p == '-' || *p == '+') {
    negative = *p == '-';
    ++p;
  }
  const char *const mantissa_begin = p;
  constexpr std::uint64_t kKeep = 1000000000000000000; // 10^18: up to 19 digits are kept exactly
  std::uint64_t mantissa = 0;
  int exponent = 0;  // decimal exponent applied to `mantissa`
  bool exact = true; // false once a nonzero digit could not be kept in `mantissa`
  const char *const integer_begin = p;
  for (; is_digit(*p); ++p) {
    if (mantissa < kKeep) {
      mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
    } else {
      exact = exact && *p == '0';
      ++exponent;
    }
  }
  bool any_digit = p != integer_begin;
  if (*p == '.') {
    const char *const fraction_begin = ++p;
    for (; is_digit(*p); ++p) {
      if (mantissa < kKeep) {
        mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
        --exponent;
      } else {
        exact = exact && *p == '0';
      }
    }
    any_digit = any_digit || p != fraction_begin;
  }
  if (!any_digit)
    return nullptr;
  if (*p == 'e' || *p == 'E') {
    ++p;
    bool exp_negative = false;
    if (*p == '-' || *p == '+') {
      exp_negative = *p == '-';
      ++p;
    }
    if (!is_digit(*p))
      return nullptr;
    int e = 0;
    for (; is_digit(*p); ++p)
      if (e < 100000)
        e = e * 10 + (*p - '0');
    exponent += exp_negative ? -e : e;
  }
  if (exact && mantissa <= std::uint64_t{1} << 53 && exponent >= -22 && exponent <= 22) {
    const double m = static_cast<double>(mantissa);
    const double v = exponent < 0 ? m / detail::kPow10[-exponent] : m * detail::kPow10[exponent];
    value = negative ? -v : v;
    return p;
  }
  return detail::parse_double_fallback(mantissa_begin, p, negative, value) ? p : nullptr;
}

// Parses the whole of `text` as a decimal floating-point number (see scan_double). Returns false when
// the text is not such a number or is out of the range of double.
bool parse_double(std::string_view text, double &value);

// Parses the whole of `text` as a decimal integer (optional leading '-').
template <class Int> bool parse_integer(std::string_view text, Int &value) {
  const char *end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end && !text.empty();
}

} // namespace sinter
