// Number parsing for dump text: exact, locale-free, no allocation.
#pragma once

#include <charconv>
#include <cstdint>
#include <string_view>

namespace sinter {

namespace detail {
// std::from_chars for the numbers the fast path of parse_double does not take.
bool parse_double_fallback(const char *first, const char *last, bool negative, double &value);
inline constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
} // namespace detail

// Parses the whole of `text` as a decimal floating-point number ("-1.5", "2.5e-05", "+3", ".5").
// Returns false when the text is not such a number or is out of the range of double.
// Short numbers (at most 15 significant digits, |exponent| <= 22: everything LIGGGHTS writes with %g)
// take an exact fast path (one multiplication or division of exactly representable values rounds
// correctly, Clinger 1990); the rest go through std::from_chars. Inline: it runs once per number.
inline bool parse_double(std::string_view text, double &value) {
  const char *p = text.data();
  const char *const end = p + text.size();
  bool negative = false;
  if (p != end && (*p == '-' || *p == '+')) {
    negative = *p == '-';
    ++p;
  }
  const char *const mantissa_begin = p;
  std::uint64_t mantissa = 0;
  int digits = 0;   // digits in `mantissa` from the first nonzero one on
  int exponent = 0; // decimal exponent applied to `mantissa`
  bool any_digit = false;
  bool exact = true; // false once a nonzero digit could not be kept in `mantissa`
  for (; p != end && static_cast<unsigned>(*p - '0') < 10; ++p) {
    any_digit = true;
    if (digits < 19) {
      mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
      digits += mantissa != 0;
    } else {
      exact = exact && *p == '0';
      ++exponent;
    }
  }
  if (p != end && *p == '.')
    for (++p; p != end && static_cast<unsigned>(*p - '0') < 10; ++p) {
      any_digit = true;
      if (digits < 19) {
        mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
        digits += mantissa != 0;
        --exponent;
      } else {
        exact = exact && *p == '0';
      }
    }
  if (!any_digit)
    return false;
  if (p != end && (*p == 'e' || *p == 'E')) {
    ++p;
    bool exp_negative = false;
    if (p != end && (*p == '-' || *p == '+')) {
      exp_negative = *p == '-';
      ++p;
    }
    if (p == end)
      return false;
    int e = 0;
    for (; p != end && static_cast<unsigned>(*p - '0') < 10; ++p)
      if (e < 100000)
        e = e * 10 + (*p - '0');
    exponent += exp_negative ? -e : e;
  }
  if (p != end)
    return false;
  if (exact && digits <= 15 && exponent >= -22 && exponent <= 22) {
    const double m = static_cast<double>(mantissa);
    const double v = exponent < 0 ? m / detail::kPow10[-exponent] : m * detail::kPow10[exponent];
    value = negative ? -v : v;
    return true;
  }
  return detail::parse_double_fallback(mantissa_begin, end, negative, value);
}

// Parses the whole of `text` as a decimal integer (optional leading '-').
template <class Int> bool parse_integer(std::string_view text, Int &value) {
  const char *end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end && !text.empty();
}

} // namespace sinter
