// Neighbour search (uniform grid, or nanoflann kd-tree for sparse sets) with periodic images.
#pragma once

#include "frame.h"
#include "uninitialised.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace sinter {

// A cutoff too large for the search: more pairs within it than the lists hold (they index them with 32
// bits), or a periodic box not wider than twice the cutoff.
struct CutoffTooLarge : InputError {
  using InputError::InputError;
};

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
  UninitialisedVector<std::uint32_t> first;     // n + 1 offsets (none for no particles), all set
  UninitialisedVector<std::uint32_t> neighbour; // one entry per pair

  std::size_t particles() const { return first.empty() ? 0 : first.size() - 1; }
  std::size_t pairs() const { return neighbour.size(); }
};

// Where Binning::make writes the points in the order of its cells: their coordinates (n entries each)
// and, unless null, the slot of each point (slot[k] = s for point[s] = k).
struct CellOrder {
  double *x = nullptr;
  double *y = nullptr;
  double *z = nullptr;
  std::uint32_t *slot = nullptr;
};

// Points binned into a uniform grid of cells of edges edge[d] (a little more) over their bounding box:
// the cells in row-major order (x fastest), the points of each cell in increasing order. The same for
// any number of threads.
struct Binning {
  double lo[3] = {0, 0, 0};
  double inverse[3] = {0, 0, 0}; // cells per length
  std::ptrdiff_t dims[3] = {1, 1, 1};
  UninitialisedVector<std::uint32_t> start; // first slot of each cell, then the point count
  UninitialisedVector<std::uint32_t> point; // the point in each slot
  // Storage the sort used, its pages touched, with room for the neighbour lists of a dense packing,
  // which find_sorted_neighbours takes over (fresh pages cost more than the sort).
  UninitialisedVector<std::uint32_t> scratch;

  // The points binned, their coordinates written to `out` in the order of the cells. Empty when the
  // points fill their bounding box too sparsely (more than 8 cells per point, e.g. with far outliers).
  static std::optional<Binning> make(const Points &p, const double (&edge)[3], unsigned threads,
                                     const CellOrder &out);

  std::ptrdiff_t coordinate(const double *p, int d) const {
    return std::min(dims[d] - 1, static_cast<std::ptrdiff_t>((p[d] - lo[d]) * inverse[d]));
  }
  std::ptrdiff_t cell_of(const double *p) const {
    return (coordinate(p, 2) * dims[1] + coordinate(p, 1)) * dims[0] + coordinate(p, 0);
  }
};

// The points binned into the cells of the grid in which find_neighbours looks for pairs closer than
// `cutoff` (edges cutoff / 4 along x and cutoff across), written to `out` in that order; point[k] is then
// an order in which near points are near. Empty when the points are too sparse for the grid
// (find_neighbours then takes a kd-tree, but for the particles of a periodic box with their images).
std::optional<Binning> search_cells(const Points &points, double cutoff, unsigned threads,
                                    const CellOrder &out);

// How many entries beyond the last point find_sorted_neighbours reads (and ignores) in each point array.
inline constexpr std::size_t kSortedPadding = 3;

// Makes `values` n entries long and kSortedPadding more, those set to zero; the n are left as resize
// leaves them (uninitialised in an UninitialisedVector, for the threads that fill them).
template <class Vector> void resize_padded(Vector &values, std::size_t n) {
  values.resize(n + kSortedPadding);
  std::fill_n(values.begin() + static_cast<std::ptrdiff_t>(n), kSortedPadding, typename Vector::value_type{});
}

// find_neighbours(points, nullptr, cutoff, threads), the same lists, for points in the order of
// `cells` = search_cells(original, cutoff, ...) (point k is the original point cells.point[k], which is
// not read and may be gone; `points` as it wrote them), without binning or copying them again. Each point
// array must be readable kSortedPadding entries beyond points.n. The lists take over cells.scratch.
NeighbourLists find_sorted_neighbours(const Points &points, Binning cells, double cutoff, unsigned threads);

// All unordered pairs of points closer than `cutoff`, each once as a neighbour j > i of particle i. Along
// the periodic directions of `box` (may be null) distances follow the minimum-image convention; the box
// must then be wider than 2 * cutoff there (CutoffTooLarge otherwise). Points that fill their bounding box
// are binned into a uniform grid (exact for the fixed cutoff); sparse sets with far outliers go to a
// kd-tree; both give the same pairs. Queries run on `threads` threads.
NeighbourLists find_neighbours(const Points &points, const Box *box, double cutoff, unsigned threads);

} // namespace sinter
