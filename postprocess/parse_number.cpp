#include "parse_number.h"

#include <cmath>

namespace sinter {

namespace {

constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

bool is_digit(char c) { return c >= '0' && c <= '9'; }

} // namespace

bool parse_double(std::string_view text, double &value) {
  const char *p = text.data();
  const char *const end = p + text.size();
  bool negative = false;
  if (p != end && (*p == '-' || *p == '+')) {
    negative = *p == '-';
    ++p;
  }
  const char *const mantissa_begin = p;
  std::uint64_t mantissa = 0;
  int significant = 0; // digits accumulated in `mantissa`, leading zeros excluded
  int exponent = 0;    // decimal exponent applied to `mantissa`
  bool any_digit = false;
  bool exact = true; // false once a nonzero digit could not be kept in `mantissa`
  const auto digit = [&](char c, bool fraction) {
    any_digit = true;
    if (significant < 19) {
      mantissa = mantissa * 10 + static_cast<unsigned>(c - '0');
      if (mantissa != 0)
        ++significant;
      if (fraction)
        --exponent;
    } else {
      exact = exact && c == '0';
      if (!fraction)
        ++exponent;
    }
  };
  for (; p != end && is_digit(*p); ++p)
    digit(*p, false);
  if (p != end && *p == '.')
    for (++p; p != end && is_digit(*p); ++p)
      digit(*p, true);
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
    for (; p != end && is_digit(*p); ++p)
      if (e < 100000)
        e = e * 10 + (*p - '0');
    exponent += exp_negative ? -e : e;
  }
  if (p != end)
    return false;
  if (exact && significant <= 15 && exponent >= -22 && exponent <= 22) {
    const double m = static_cast<double>(mantissa);
    const double v = exponent < 0 ? m / kPow10[-exponent] : m * kPow10[exponent];
    value = negative ? -v : v;
    return true;
  }
  // Valid syntax but not exactly representable by the fast path: let the library round it.
  const auto [ptr, ec] = std::from_chars(mantissa_begin, end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value))
    return false;
  if (negative)
    value = -value;
  return true;
}

} // namespace sinter
