#include "parse_number.h"

#include <cmath>

namespace sinter::detail {

bool parse_double_fallback(const char *first, const char *last, bool negative, bool below_one,
                           double &value) {
  // The syntax was checked by scan_double; the library rounds correctly. No sign here: from_chars
  // does not accept '+'.
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range && ptr == last && below_one)
    value = 0; // below the smallest subnormal double: rounds to zero, as strtod does
  else if (ec != std::errc() || ptr != last || !std::isfinite(value))
    return false;
  if (negative)
    value = -value;
  return true;
}

} // namespace sinter::detail
