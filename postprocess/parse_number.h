// Number parsing for dump text: exact, locale-free, no allocation.
#pragma once

#include <charconv>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>

namespace sinter {

namespace detail {
// std::from_chars for the numbers the fast path of scan_double does not take; `below_one`: the number's
// magnitude is below 1 (an out-of-range one then rounds to zero, as strtod does).
bool parse_double_fallback(const char *first, const char *last, bool negative, bool below_one, double &value);
inline constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
inline bool is_digit(char c) { return static_cast<unsigned char>(c - '0') < 10; }
inline int decimal_digits(std::uint64_t n) {
  int digits = 1;
  for (; n >= 10; n /= 10)
    ++digits;
  return digits;
}

// The value of the 8 characters at `p` when all are digits (the first one most significant).
inline bool eight_digits(const char *p, std::uint64_t &value) {
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the first character is the lowest byte");
  constexpr std::uint64_t kBytes = 0x0101010101010101;
  std::uint64_t w = 0;
  std::memcpy(&w, p, 8);
  // Every byte in 0x30-0x3f, and then (no carries) every byte + 6 too: all are '0'-'9'.
  if ((w & 0xf0 * kBytes) != 0x30 * kBytes || ((w + 6 * kBytes) & 0xf0 * kBytes) != 0x30 * kBytes)
    return false;
  w -= 0x30 * kBytes;
  // Adjacent digits into 16-bit lanes, those into 32-bit lanes, then the two halves.
  w = (w & 0x00ff00ff00ff00ff) * 10 + ((w >> 8) & 0x00ff00ff00ff00ff);
  w = (w & 0x0000ffff0000ffff) * 100 + ((w >> 16) & 0x0000ffff0000ffff);
  value = (w & 0xffffffff) * 10000 + (w >> 32);
  return true;
}

// Appends the digits at `p` to `mantissa` while it keeps them exactly (19 significant digits); counts
// the digits kept and dropped and clears `exact` when a dropped one is not 0. 8 digits at a time while
// the text is readable that far (up to `limit`). Returns the end of the digits.
inline const char *scan_digits(const char *p, const char *limit, std::uint64_t &mantissa, int &kept,
                               int &dropped, bool &exact) {
  constexpr std::uint64_t kKeep = 1000000000000000000; // 10^18: one more digit still fits
  constexpr std::uint64_t kKeepEight = 10000000000;    // 10^10: eight more digits stay below 10^18
  std::uint64_t eight = 0;
  for (; limit - p >= 8 && mantissa < kKeepEight && eight_digits(p, eight); p += 8, kept += 8)
    mantissa = mantissa * 100000000 + eight;
  for (; is_digit(*p); ++p) {
    if (mantissa < kKeep) {
      mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
      ++kept;
    } else {
      exact = exact && *p == '0';
      ++dropped;
    }
  }
  return p;
}
} // namespace detail

// Reads the decimal floating-point number ("-1.5", "2.5e-05", "+3", ".5") that starts at `p` and
// returns the end of it, or nullptr when `p` does not start one or it is out of the range of double.
// The text must go on after the number with a character that cannot continue it (a blank, '\n', '\0'),
// which makes bounds checks unnecessary; bytes up to `limit` may be read in words. The caller checks
// that the number ends where its field does.
// Mantissas up to 2^53 with |decimal exponent| <= 22 (everything LIGGGHTS writes with %g) take an exact
// fast path: one multiplication or division of two exactly representable doubles rounds correctly
// (Clinger 1990). The rest go through std::from_chars. Inline: it runs once per number.
[[gnu::always_inline]] inline const char *scan_double(const char *p, const char *limit, double &value) {
  using detail::is_digit;
  // Without a branch: the signs of the coordinates of a dump in random order follow no pattern.
  const bool negative = *p == '-';
  p += negative | (*p == '+');
  const char *const mantissa_begin = p;
  std::uint64_t mantissa = 0;
  bool exact = true; // false once a nonzero digit could not be kept in `mantissa`
  int kept = 0, dropped = 0;
  p = detail::scan_digits(p, limit, mantissa, kept, dropped, exact);
  int exponent = dropped; // decimal exponent applied to `mantissa`
  bool any_digit = kept + dropped > 0;
  if (*p == '.') {
    int fraction_kept = 0, fraction_dropped = 0;
    p = detail::scan_digits(p + 1, limit, mantissa, fraction_kept, fraction_dropped, exact);
    exponent -= fraction_kept;
    any_digit = any_digit || fraction_kept + fraction_dropped > 0;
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
  // mantissa * 10^exponent, with mantissa of d digits, is below 1 when d + exponent <= 0.
  const bool below_one = mantissa == 0 || detail::decimal_digits(mantissa) + exponent <= 0;
  return detail::parse_double_fallback(mantissa_begin, p, negative, below_one, value) ? p : nullptr;
}

// Reads the decimal integer (an optional '-', digits) that starts at `p`, like std::from_chars: returns
// the end of it, or nullptr when `p` does not start one or it is out of the range of Int. The text must
// go on as for scan_double.
template <class Int> const char *scan_integer(const char *p, Int &value) {
  static_assert(std::is_signed_v<Int> && sizeof(Int) <= sizeof(std::uint64_t));
  const bool negative = *p == '-';
  p += negative;
  const char *const digits = p;
  while (*p == '0')
    ++p;
  const char *const significant = p;
  std::uint64_t magnitude = 0; // of up to 19 significant digits, below 2^64
  for (; detail::is_digit(*p); ++p) {
    if (p - significant == 19)
      return nullptr;
    magnitude = magnitude * 10 + static_cast<unsigned>(*p - '0');
  }
  if (p == digits || magnitude > static_cast<std::uint64_t>(std::numeric_limits<Int>::max()) + negative)
    return nullptr;
  using Unsigned = std::make_unsigned_t<Int>;
  value = static_cast<Int>(negative ? Unsigned{0} - static_cast<Unsigned>(magnitude) : magnitude);
  return p;
}

namespace detail {
// Runs scan(first, limit) over a copy of `text` followed by '\n' (which ends any number); true when the
// number is all of the text.
template <class Scan> bool scan_whole(std::string_view text, const Scan &scan) {
  const std::string terminated = std::string(text) + '\n';
  return scan(terminated.data(), terminated.data() + terminated.size()) == terminated.data() + text.size();
}
} // namespace detail

// Parses the whole of `text` as a decimal floating-point number (see scan_double). Returns false when
// the text is not such a number or is out of the range of double.
inline bool parse_double(std::string_view text, double &value) {
  return detail::scan_whole(
      text, [&](const char *first, const char *limit) { return scan_double(first, limit, value); });
}

// Parses the whole of `text` as a decimal integer (see scan_integer).
template <class Int> bool parse_integer(std::string_view text, Int &value) {
  return detail::scan_whole(text,
                            [&](const char *first, const char *) { return scan_integer(first, value); });
}

} // namespace sinter
