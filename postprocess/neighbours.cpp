#include "neighbours.h"

#include "format.h"

#include <nanoflann.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <optional>
#include <thread>

namespace sinter {

namespace {

// The points of the search: the particles first, then the periodic images near the faces of the box.
struct Cloud {
  std::vector<double> xyz;          // 3 per point
  std::vector<std::uint32_t> owner; // particle of each point
  std::size_t kdtree_get_point_count() const { return owner.size(); }
  double kdtree_get_pt(std::size_t k, std::size_t d) const { return xyz[3 * k + d]; }
  template <class BBox> bool kdtree_get_bbox(BBox &) const { return false; }
  void add(std::uint32_t particle, double x, double y, double z) {
    owner.push_back(particle);
    xyz.insert(xyz.end(), {x, y, z});
  }
};

using Tree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 3, std::uint32_t>;

// Collects the neighbours of one query particle with a larger particle index.
class PairCollector {
public:
  using DistanceType = double;
  using IndexType = std::uint32_t;

  PairCollector(const Cloud &cloud, double radius2, std::uint32_t query, std::vector<Pair> &out)
      : cloud_(cloud), radius2_(radius2), query_(query), out_(out) {}
  std::size_t size() const { return 0; }
  bool full() const { return true; }
  double worstDist() const { return radius2_; }
  bool addPoint(double distance2, std::uint32_t index) {
    const std::uint32_t j = cloud_.owner[index];
    if (distance2 < radius2_ && j > query_)
      out_.push_back({query_, j});
    return true;
  }

private:
  const Cloud &cloud_;
  double radius2_;
  std::uint32_t query_;
  std::vector<Pair> &out_;
};

// Wraps the particles into the box along periodic directions and adds the images lying within `cutoff`
// of a periodic face.
Cloud make_cloud(const Points &p, const Box *box, double cutoff) {
  Cloud cloud;
  cloud.owner.reserve(p.n);
  cloud.xyz.reserve(3 * p.n);
  if (box == nullptr || !box->any_periodic()) {
    for (std::size_t i = 0; i < p.n; ++i)
      cloud.add(static_cast<std::uint32_t>(i), p.x[i], p.y[i], p.z[i]);
    return cloud;
  }
  const Box &b = *box;
  double margin[3];
  for (int d = 0; d < 3; ++d) {
    if (b.periodic[d] && !(b.width(d) > 2 * cutoff))
      throw InputError("periodic box width " + format_number(b.width(d)) + " along " + "xyz"[d] +
                       " is not larger than twice the search cutoff " + format_number(cutoff));
    margin[d] = cutoff / b.width(d);
  }
  const double lx = b.length(0), ly = b.length(1), lz = b.length(2);
  const auto to_cartesian = [&](const double s[3], double out[3]) {
    out[0] = b.lo[0] + lx * s[0] + b.xy * s[1] + b.xz * s[2];
    out[1] = b.lo[1] + ly * s[1] + b.yz * s[2];
    out[2] = b.lo[2] + lz * s[2];
  };
  std::vector<double> fractional(3 * p.n);
  for (std::size_t i = 0; i < p.n; ++i) {
    double *s = &fractional[3 * i];
    s[2] = (p.z[i] - b.lo[2]) / lz;
    s[1] = (p.y[i] - b.lo[1] - b.yz * s[2]) / ly;
    s[0] = (p.x[i] - b.lo[0] - b.xy * s[1] - b.xz * s[2]) / lx;
    for (int d = 0; d < 3; ++d)
      if (b.periodic[d])
        s[d] -= std::floor(s[d]);
    double r[3];
    to_cartesian(s, r);
    cloud.add(static_cast<std::uint32_t>(i), r[0], r[1], r[2]);
  }
  for (std::size_t i = 0; i < p.n; ++i) {
    const double *s = &fractional[3 * i];
    for (int shift = 1; shift < 27; ++shift) {
      int k = shift;
      double image[3];
      bool keep = true;
      for (int d = 0; d < 3; ++d, k /= 3) {
        const int o = k % 3 == 2 ? -1 : k % 3; // digits 0, 1, 2 of `shift` mean 0, +1, -1
        image[d] = s[d] + o;
        keep = keep && (o == 0 || (b.periodic[d] && image[d] >= -margin[d] && image[d] < 1 + margin[d]));
      }
      if (keep) {
        double r[3];
        to_cartesian(image, r);
        cloud.add(static_cast<std::uint32_t>(i), r[0], r[1], r[2]);
      }
    }
  }
  return cloud;
}

// Runs query(i, found) for every particle i on `threads` threads; a call leaves the pairs (i, j > i) of
// particle i at the front of `found` (a buffer of each thread) and returns their number. Returns all
// pairs, sorted by i and then j.
template <class Query> std::vector<Pair> collect_pairs(std::size_t n, unsigned threads, const Query &query) {
  threads = std::max(1u, std::min<unsigned>(threads, static_cast<unsigned>(n / 4096 + 1)));
  std::vector<std::vector<Pair>> parts(threads);
  const auto work = [&](unsigned t) {
    std::vector<Pair> found;
    const std::size_t begin = n * t / threads, end = n * (t + 1) / threads,
                      probe = begin + (end - begin) / 64;
    for (std::size_t i = begin; i < end; ++i) {
      // Room for all pairs of this thread, from those of its first queries and then some (the pages
      // that stay unused are never touched): saves the copies of a vector that grows by doubling.
      if (i == probe && probe > begin)
        parts[t].reserve(parts[t].size() * (end - begin) / (probe - begin) * 3 / 2);
      const std::size_t count = query(static_cast<std::uint32_t>(i), found); // may resize `found`
      const auto end = found.begin() + static_cast<std::ptrdiff_t>(count);
      std::sort(found.begin(), end, [](const Pair &a, const Pair &b) { return a.j < b.j; });
      parts[t].insert(parts[t].end(), found.begin(), end);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t)
    pool.emplace_back(work, t);
  work(0);
  for (auto &thread : pool)
    thread.join();
  std::vector<Pair> pairs = std::move(parts[0]);
  for (unsigned t = 1; t < threads; ++t)
    pairs.insert(pairs.end(), parts[t].begin(), parts[t].end());
  return pairs;
}

// The points of a cloud sorted into a uniform grid of cubic cells of edge cutoff / kSplit (a little
// more): a point within the cutoff of another lies at most kSplit cells away along each axis, also after
// the rounding of the cell coordinates, which stays far below the margin for grids of at most 2^21
// cells along an axis.
class Grid {
public:
  static constexpr int kSplit = 2;

  // Empty when the points fill their bounding box too sparsely for a grid (far outliers): then the
  // kd-tree is the better search.
  static std::optional<Grid> make(const Cloud &cloud, double cutoff) {
    constexpr double kMargin = 1e-6;
    constexpr double kMaxCellsPerAxis = 1 << 21;
    Grid g;
    const std::size_t count = cloud.owner.size();
    double hi[3];
    for (int d = 0; d < 3; ++d) {
      g.lo_[d] = hi[d] = cloud.xyz[static_cast<std::size_t>(d)];
      for (std::size_t k = 0; k < count; ++k) {
        g.lo_[d] = std::min(g.lo_[d], cloud.xyz[3 * k + d]);
        hi[d] = std::max(hi[d], cloud.xyz[3 * k + d]);
      }
    }
    g.inverse_ = kSplit / (cutoff * (1 + kMargin));
    double cells = 1;
    for (int d = 0; d < 3; ++d) {
      const double extent = (hi[d] - g.lo_[d]) * g.inverse_;
      if (!(extent < kMaxCellsPerAxis))
        return std::nullopt;
      g.dims_[d] = static_cast<std::ptrdiff_t>(extent) + 1;
      cells *= static_cast<double>(g.dims_[d]);
    }
    if (cells > 8.0 * static_cast<double>(count) + 4096 || cells >= UINT32_MAX)
      return std::nullopt;
    // Counting sort of the points by cell.
    std::vector<std::uint32_t> cell(count);
    g.start_.assign(static_cast<std::size_t>(cells) + 1, 0);
    for (std::size_t k = 0; k < count; ++k) {
      cell[k] = static_cast<std::uint32_t>(g.cell_of(&cloud.xyz[3 * k]));
      ++g.start_[cell[k] + 1];
    }
    std::partial_sum(g.start_.begin(), g.start_.end(), g.start_.begin());
    std::vector<std::uint32_t> next(g.start_.begin(), g.start_.end() - 1);
    g.x_.resize(count);
    g.y_.resize(count);
    g.z_.resize(count);
    g.owner_.resize(count);
    for (std::size_t k = 0; k < count; ++k) {
      const std::uint32_t slot = next[cell[k]]++;
      g.x_[slot] = cloud.xyz[3 * k];
      g.y_[slot] = cloud.xyz[3 * k + 1];
      g.z_[slot] = cloud.xyz[3 * k + 2];
      g.owner_[slot] = cloud.owner[k];
    }
    return g;
  }

  // Puts (query, j) for every point within sqrt(radius2) of `q` whose particle j is above `query` at
  // the front of `found`; returns their number. The squared distance is computed as nanoflann's
  // L2_Simple_Adaptor does, so both find the same pairs.
  std::size_t find(const double *q, std::uint32_t query, double radius2, std::vector<Pair> &found) const {
    constexpr int kRows = (2 * kSplit + 1) * (2 * kSplit + 1);
    std::ptrdiff_t first[3], last[3];
    for (int d = 0; d < 3; ++d) {
      const std::ptrdiff_t c = coordinate(q, d);
      first[d] = std::max<std::ptrdiff_t>(0, c - kSplit);
      last[d] = std::min(dims_[d] - 1, c + kSplit);
    }
    // The cells of a row along x are consecutive in the sorted points.
    std::uint32_t begin[kRows], end[kRows];
    int rows = 0;
    std::size_t candidates = 0;
    for (std::ptrdiff_t z = first[2]; z <= last[2]; ++z)
      for (std::ptrdiff_t y = first[1]; y <= last[1]; ++y, ++rows) {
        const std::ptrdiff_t row = (z * dims_[1] + y) * dims_[0];
        begin[rows] = start_[static_cast<std::size_t>(row + first[0])];
        end[rows] = start_[static_cast<std::size_t>(row + last[0] + 1)];
        candidates += end[rows] - begin[rows];
      }
    if (found.size() < candidates)
      found.resize(2 * candidates);
    // Every candidate is written, the hits are kept: no unpredictable branch.
    std::size_t hits = 0;
    for (int r = 0; r < rows; ++r)
      for (std::uint32_t k = begin[r]; k < end[r]; ++k) {
        const double dx = q[0] - x_[k], dy = q[1] - y_[k], dz = q[2] - z_[k];
        found[hits] = {query, owner_[k]};
        hits += (dx * dx + dy * dy + dz * dz < radius2) & (owner_[k] > query);
      }
    return hits;
  }

private:
  std::ptrdiff_t coordinate(const double *p, int d) const {
    return std::min(dims_[d] - 1, static_cast<std::ptrdiff_t>((p[d] - lo_[d]) * inverse_));
  }
  std::ptrdiff_t cell_of(const double *p) const {
    return (coordinate(p, 2) * dims_[1] + coordinate(p, 1)) * dims_[0] + coordinate(p, 0);
  }

  double lo_[3] = {0, 0, 0};
  double inverse_ = 0; // cells per length
  std::ptrdiff_t dims_[3] = {1, 1, 1};
  std::vector<std::uint32_t> start_; // first sorted point of each cell, then the point count
  std::vector<double> x_, y_, z_;    // the points in cell order
  std::vector<std::uint32_t> owner_; // their particles
};

} // namespace

std::vector<Pair> find_pairs(const Points &points, const Box *box, double cutoff, unsigned threads) {
  if (points.n == 0)
    return {};
  if (points.n >= UINT32_MAX)
    throw InputError("too many particles for the neighbour search: " + std::to_string(points.n));
  const Cloud cloud = make_cloud(points, box, cutoff);
  const double radius2 = cutoff * cutoff;
  if (const std::optional<Grid> grid = Grid::make(cloud, cutoff))
    return collect_pairs(points.n, threads, [&](std::uint32_t i, std::vector<Pair> &found) {
      return grid->find(&cloud.xyz[3 * i], i, radius2, found);
    });
  const Tree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(32));
  const nanoflann::SearchParams params(32, 0, false);
  return collect_pairs(points.n, threads, [&](std::uint32_t i, std::vector<Pair> &found) {
    found.clear();
    PairCollector collector(cloud, radius2, i, found);
    tree.findNeighbors(collector, &cloud.xyz[3 * i], params);
    return found.size();
  });
}

} // namespace sinter
