// Synthetic particle series with known answers, written as LIGGGHTS dump text (test helper).
#pragma once

#include "frame.h"

#include <cstdint>
#include <string>
#include <vector>

namespace sinter::test {

// n particles on a jittered simple-cubic lattice of spacing `spacing` around the origin, radius r.
Frame lattice_frame(std::size_t n, double spacing, double radius, std::uint64_t seed);

// The frame shrunk affinely about the point c by the factor s (positions only).
Frame shrunk(const Frame &f, double s, const double c[3], std::int64_t step);

// Writes frames in `dump custom` format with the given columns (any of: id type x y z xu yu zu ix iy iz
// radius diameter; other names get stand-in numbers). Numbers are exact (shortest round-trip text) or,
// with `six_digits`, rounded like LIGGGHTS' "%g".
std::string dump_text(const std::vector<Frame> &frames, const std::vector<std::string> &columns,
                      bool six_digits = false);

} // namespace sinter::test
