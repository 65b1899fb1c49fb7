#include "parse_number.h"

#include <algorithm>
#include <cmath>

namespace sinter::detail {

namespace {
// Whether the text of a number (its syntax checked by scan_double, without a sign) is below 1 in
// magnitude: the decimal exponent of its first nonzero digit, with the exponent part, is negative.
bool below_one(const char *first, const char *last) {
  const auto is_e = [](char c) { return c == 'e' || c == 'E'; };
  const char *const e = std::find_if(first, last, is_e);
  const char *const point = std::find(first, e, '.');
  const char *const lead = std::find_if(first, e, [](char c) { return c >= '1' && c <= '9'; });
  if (lead == e)
    return true; // zero
  long exponent = lead < point ? point - lead - 1 : point - lead;
  if (e != last) {
    const char *p = e + 1;
    const bool negative = *p == '-';
    p += *p == '-' || *p == '+';
    long written = 0;
    for (; p < last; ++p)
      written = std::min(written * 10 + (*p - '0'), 100000L); // far beyond the range of double
    exponent += negative ? -written : written;
  }
  return exponent < 0;
}
} // namespace

bool parse_double_fallback(const char *first, const char *last, bool negative, double &value) {
  // The syntax was checked by scan_double; the library rounds correctly. No sign here: from_chars
  // does not accept '+'.
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range && ptr == last && below_one(first, last))
    value = 0; // below the smallest subnormal double: rounds to zero, as strtod does
  else if (ec != std::errc() || ptr != last || !std::isfinite(value))
    return false;
  if (negative)
    value = -value;
  return true;
}

} // namespace sinter::detail
