#include "sintering_parameters.h"

#include <cmath>
#include <sstream>

namespace sintering {

namespace {
std::string bound(double value) {
  if (std::isinf(value))
    return value > 0 ? "inf" : "-inf";
  std::ostringstream out;
  out << value;
  return out.str();
}
} // namespace

std::string describeRange(const ParameterSpec &spec) {
  std::ostringstream out;
  out << (spec.lowerIncluded ? '[' : '(') << bound(spec.lower) << ", " << bound(spec.upper)
      << (spec.upperIncluded ? ']' : ')') << ' ' << spec.unit;
  return out.str();
}

std::string checkValue(const ParameterSpec &spec, double value) {
  const bool above_lower = spec.lowerIncluded ? value >= spec.lower : value > spec.lower;
  const bool below_upper = spec.upperIncluded ? value <= spec.upper : value < spec.upper;
  if (std::isfinite(value) && above_lower && below_upper)
    return {};
  std::ostringstream out;
  out << spec.name << " = " << value
      << (std::isfinite(value) ? " is outside" : " is not finite; it must lie in") << " the accepted range "
      << describeRange(spec) << " (" << spec.meaning << ")";
  return out.str();
}

} // namespace sintering
