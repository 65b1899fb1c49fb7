// Number parsing for dump text: exact, locale-free, no allocation.
#pragma once

#include <charconv>
#include <cstdint>
#include <string_view>

namespace sinter {

// Parses the whole of `text` as a decimal floating-point number ("-1.5", "2.5e-05", "+3", ".5").
// Returns false when the text is not such a number or is out of the range of double.
// Short numbers (at most 15 significant digits, |exponent| <= 22: everything LIGGGHTS writes with %g)
// take an exact fast path (one multiplication or division of exactly representable values rounds
// correctly); the rest go through std::from_chars.
bool parse_double(std::string_view text, double &value);

// Parses the whole of `text` as a decimal integer (optional leading '-').
template <class Int> bool parse_integer(std::string_view text, Int &value) {
  const char *end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end && !text.empty();
}

} // namespace sinter
