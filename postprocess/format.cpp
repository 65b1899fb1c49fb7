#include "format.h"

#include <charconv>
#include <cmath>

namespace sinter {

std::string format_number(double value) {
  if (!std::isfinite(value))
    return {};
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  return std::string(text, end);
}

double round_to_significant(double value, int digits) {
  if (!std::isfinite(value))
    return value;
  char text[64];
  const auto end =
      std::to_chars(text, text + sizeof text, value, std::chars_format::scientific, digits - 1).ptr;
  double rounded = value;
  std::from_chars(text, end, rounded);
  return rounded;
}

} // namespace sinter
