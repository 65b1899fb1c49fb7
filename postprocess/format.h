// Number formatting for the CSV and PVD output.
#pragma once

#include <string>

namespace sinter {

// Shortest text that reads back to the same double; empty for NaN or infinity (undefined values).
std::string format_number(double value);

// The double nearest to `value` rounded to `digits` significant decimal digits (a product such as
// 1000 * 1e-7 = 9.999999999999999e-05 becomes 1e-4 with 15).
double round_to_significant(double value, int digits);

} // namespace sinter
