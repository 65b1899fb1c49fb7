// Number formatting for the CSV and PVD output.
#pragma once

#include <string>

namespace sinter {

// Shortest text that reads back to the same double; empty for NaN or infinity (undefined values).
std::string format_number(double value);

} // namespace sinter
