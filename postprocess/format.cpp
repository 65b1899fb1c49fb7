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

} // namespace sinter
