// Neighbour search (uniform grid, or nanoflann kd-tree for sparse sets) with periodic images.
#pragma once

#include "frame.h"
#include "uninitialised.h"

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

// The neighbours j > i of each particle i in one array (compressed rows): those of particle i are
// neighbour[first[i]] to neighbour[first[i + 1] - 1], in the order the search met them (which depends on
// the points only, not on the number of threads).
struct NeighbourLists {
  std::vector<std::uint32_t> first;             // n + 1 offsets (none for no particles)
  UninitialisedVector<std::uint32_t> neighbour; // one entry per pair

  std::size_t particles() const { return first.empty() ? 0 : first.size() - 1; }
  std::size_t pairs() const { return neighbour.size(); }
};

// An order of the points in which near ones are near: order[k] is the k-th point, by cells of edge `cell`
// in row-major order and by index within a cell (by index alone when the points fill their bounding box
// too sparsely for cells, e.g. with far outliers).
UninitialisedVector<std::uint32_t> spatial_order(const Points &points, double cell, unsigned threads);

// All unordered pairs of points closer than `cutoff`, each once as a neighbour j > i of particle i. Along
// the periodic directions of `box` (may be null) distances follow the minimum-image convention; the box
// must then be wider than 2 * cutoff there (InputError otherwise). Points that fill their bounding box
// are binned into a uniform grid (exact for the fixed cutoff); sparse sets with far outliers go to a
// kd-tree; both give the same pairs. Queries run on `threads` threads.
NeighbourLists find_neighbours(const Points &points, const Box *box, double cutoff, unsigned threads);

} // namespace sinter
