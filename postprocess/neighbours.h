// Neighbour search (uniform grid, or nanoflann kd-tree for sparse sets) with periodic images.
#pragma once

#include "frame.h"

#include <cstdint>
#include <vector>

namespace sinter {

// Particle centres as three arrays of equal length.
struct Points {
  const double *x = nullptr;
  const double *y = nullptr;
  const double *z = nullptr;
  std::size_t n = 0;
};

struct Pair {
  std::uint32_t i, j; // i < j
};

// All unordered pairs of points closer than `cutoff` (each once, i < j), sorted by i and then j. Along
// the periodic directions of `box` (may be null) distances follow the minimum-image convention; the box
// must then be wider than 2 * cutoff there (InputError otherwise). Points that fill their bounding box
// are binned into a uniform grid (exact for the fixed cutoff); sparse sets with far outliers go to a
// kd-tree; both give the same pairs. Queries run on `threads` threads.
std::vector<Pair> find_pairs(const Points &points, const Box *box, double cutoff, unsigned threads);

} // namespace sinter
