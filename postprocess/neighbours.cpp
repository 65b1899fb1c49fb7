#include "neighbours.h"

#include "cpu.h"
#include "format.h"
#include "parallel.h"

#include <nanoflann.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace sinter {

namespace {

// The points of the search: the particles first (their own arrays when no direction is periodic, else
// wrapped into the box), then the periodic images near the faces of the box.
struct Cloud {
  Points points;                          // all of them
  std::size_t particles = 0;              // the first ones, point k is particle k
  std::vector<double> x, y, z;            // storage of the points in periodic boxes
  std::vector<std::uint32_t> image_owner; // particle of each image

  Cloud() = default;
  Cloud(const Cloud &) = delete;
  Cloud &operator=(const Cloud &) = delete;
  Cloud(Cloud &&) = default;
  Cloud &operator=(Cloud &&) = default;

  std::uint32_t owner(std::size_t k) const {
    return k < particles ? static_cast<std::uint32_t>(k) : image_owner[k - particles];
  }
  std::array<double, 3> point(std::size_t k) const { return {points.x[k], points.y[k], points.z[k]}; }
  std::size_t kdtree_get_point_count() const { return points.n; }
  double kdtree_get_pt(std::size_t k, std::size_t d) const {
    return d == 0 ? points.x[k] : d == 1 ? points.y[k] : points.z[k];
  }
  template <class BBox> bool kdtree_get_bbox(BBox &) const { return false; }
  void add(std::uint32_t particle, const double r[3]) {
    if (x.size() >= particles)
      image_owner.push_back(particle);
    x.push_back(r[0]);
    y.push_back(r[1]);
    z.push_back(r[2]);
  }
};

using Tree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 3, std::uint32_t>;

// Collects the neighbours of one query particle with a larger particle index.
class PairCollector {
public:
  using DistanceType = double;
  using IndexType = std::uint32_t;

  PairCollector(const Cloud &cloud, double radius2, std::uint32_t query, std::vector<std::uint32_t> &out)
      : cloud_(cloud), radius2_(radius2), query_(query), out_(out) {}
  std::size_t size() const { return 0; }
  bool full() const { return true; }
  double worstDist() const { return radius2_; }
  bool addPoint(double distance2, std::uint32_t index) {
    const std::uint32_t j = cloud_.owner(index);
    if (distance2 < radius2_ && j > query_)
      out_.push_back(j);
    return true;
  }

private:
  const Cloud &cloud_;
  double radius2_;
  std::uint32_t query_;
  std::vector<std::uint32_t> &out_;
};

// Wraps the particles into the box along periodic directions and adds the images lying within `cutoff`
// of a periodic face.
Cloud make_cloud(const Points &p, const Box *box, double cutoff) {
  Cloud cloud;
  cloud.particles = p.n;
  if (box == nullptr || !box->any_periodic()) {
    cloud.points = p;
    return cloud;
  }
  const Box &b = *box;
  double margin[3];
  for (int d = 0; d < 3; ++d) {
    if (b.periodic[d] && !(b.width(d) > 2 * cutoff))
      throw CutoffTooLarge("periodic box width " + format_number(b.width(d)) + " along " + "xyz"[d] +
                           " is not larger than twice the search cutoff " + format_number(cutoff));
    margin[d] = cutoff / b.width(d);
  }
  const double lx = b.length(0), ly = b.length(1), lz = b.length(2);
  const auto to_cartesian = [&](const double s[3], double out[3]) {
    out[0] = b.lo[0] + lx * s[0] + b.xy * s[1] + b.xz * s[2];
    out[1] = b.lo[1] + ly * s[1] + b.yz * s[2];
    out[2] = b.lo[2] + lz * s[2];
  };
  cloud.x.reserve(p.n);
  cloud.y.reserve(p.n);
  cloud.z.reserve(p.n);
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
    cloud.add(static_cast<std::uint32_t>(i), r);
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
        cloud.add(static_cast<std::uint32_t>(i), r);
      }
    }
  }
  cloud.points = {cloud.x.data(), cloud.y.data(), cloud.z.data(), cloud.x.size()};
  return cloud;
}

// The lists index particles and pairs with 32 bits: InputError beyond.
void check_particle_count(std::size_t particles) {
  if (particles >= UINT32_MAX)
    throw InputError("too many particles for the neighbour search: " + std::to_string(particles));
}
CutoffTooLarge too_many_pairs(const std::string &pairs) {
  return CutoffTooLarge(pairs + " neighbour pairs within the cutoff: more than the " +
                        std::to_string(UINT32_MAX) + " the lists hold");
}
void check_pair_count(std::size_t pairs) {
  if (pairs >= UINT32_MAX)
    throw too_many_pairs("over " + std::to_string(UINT32_MAX));
}

// Runs query(i, found, room) for every particle i on `threads` threads; a call writes the particles
// j > i paired with particle i to room(c), where it may write c entries (c its choice; `found` is a
// buffer of each thread it may use), and returns their number. Returns them as neighbour lists, whose
// entries take over `storage` (its capacity).
template <class Query>
NeighbourLists collect_neighbours(std::size_t n, unsigned threads, const Query &query,
                                  UninitialisedVector<std::uint32_t> storage = {}) {
  // Neighbours are written through a pointer into room made ahead, kRoom at a time: push_back would store
  // the vector's end after every one.
  constexpr std::size_t kRoom = 1 << 15;
  threads = std::max(1u, std::min<unsigned>(threads, static_cast<unsigned>(n / 4096 + 1)));
  NeighbourLists lists;
  lists.first.resize(n + 1);
  std::vector<UninitialisedVector<std::uint32_t>> parts(threads); // the neighbours found by each thread
  storage.clear();
  parts[0] = std::move(storage);
  // The pairs of every kSampleStride-th particle, counted first on the threads (an integer sum: the same
  // for any number of them), estimate those of all. More than the lists hold stop the search before it
  // takes the memory and time they need (the estimate is within a few per cent but for contrived
  // orders; near the limit the lists would take 16 GB anyway); else the estimate sizes the part of each
  // thread (of thread 0 for all: its part becomes the whole list) with room to spare, whose untouched
  // pages cost nothing, and saves the copies of a vector that grows by doubling.
  constexpr std::size_t kSampleStride = 64;
  const std::size_t samples = (n + kSampleStride - 1) / kSampleStride;
  std::vector<std::size_t> sampled_pairs(threads, 0);
  for_each_range(samples, threads, [&](unsigned t, std::size_t begin, std::size_t end) {
    std::vector<std::uint32_t> found, entries;
    const auto room = [&](std::size_t count) {
      entries.resize(count);
      return entries.data();
    };
    for (std::size_t s = begin; s < end; ++s)
      sampled_pairs[t] += query(static_cast<std::uint32_t>(s * kSampleStride), found, room);
  });
  const double estimate =
      static_cast<double>(std::accumulate(sampled_pairs.begin(), sampled_pairs.end(), std::size_t{0})) *
      static_cast<double>(n) / static_cast<double>(std::max<std::size_t>(samples, 1));
  if (estimate >= UINT32_MAX)
    throw too_many_pairs("about " + format_number(round_to_significant(estimate, 2)));
  std::atomic<std::size_t> found_by_all{0}; // those of all threads, as far as each has added its own
  std::atomic<bool> failed{false};          // a thread has thrown: the others stop too
  for_each_range(n, threads, [&](unsigned t, std::size_t begin, std::size_t end) {
    std::vector<std::uint32_t> found;
    UninitialisedVector<std::uint32_t> &part = parts[t];
    part.reserve(static_cast<std::size_t>(
        std::min(estimate * static_cast<double>(t == 0 ? n : end - begin) / static_cast<double>(n) * 1.5,
                 double{UINT32_MAX})));
    std::size_t used = 0, added = 0;
    const auto room = [&](std::size_t entries) {
      if (used + entries > part.size()) {
        // Before a part grows, all the pairs found so far must fit in the lists: a cutoff far too large
        // that the estimate missed stops here, not once the memory is gone.
        check_pair_count((found_by_all += used - added) + entries);
        added = used;
        part.resize(used + entries + kRoom);
      }
      return part.data() + used;
    };
    try {
      for (std::size_t i = begin; i < end && !failed.load(std::memory_order_relaxed); ++i) {
        lists.first[i] = static_cast<std::uint32_t>(used); // within the part, shifted below
        used += query(static_cast<std::uint32_t>(i), found, room);
      }
    } catch (...) {
      failed = true;
      throw;
    }
    part.resize(used);
  });
  // The parts after the first appended to it: the threads copy equal shares of them (the fresh pages
  // of the list are touched by all), each shifts the offsets of its own particles.
  std::vector<std::size_t> base(threads + 1, 0);
  for (unsigned t = 0; t < threads; ++t)
    base[t + 1] = base[t] + parts[t].size();
  check_pair_count(base[threads]);
  lists.neighbour = std::move(parts[0]);
  lists.neighbour.resize(base[threads]);
  const std::size_t appended = base[threads] - base[1];
  for_each_range(n, threads, [&](unsigned t, std::size_t begin, std::size_t end) {
    const std::size_t share_begin = base[1] + appended * t / threads,
                      share_end = base[1] + appended * (t + 1) / threads;
    for (unsigned part = 1; part < threads; ++part) {
      const std::size_t from = std::max(share_begin, base[part]), to = std::min(share_end, base[part + 1]);
      if (from < to)
        std::copy(parts[part].begin() + static_cast<std::ptrdiff_t>(from - base[part]),
                  parts[part].begin() + static_cast<std::ptrdiff_t>(to - base[part]),
                  lists.neighbour.begin() + static_cast<std::ptrdiff_t>(from));
    }
    for (std::size_t i = begin; i < end && t > 0; ++i)
      lists.first[i] += static_cast<std::uint32_t>(base[t]);
  });
  lists.first[n] = static_cast<std::uint32_t>(base[threads]);
  return lists;
}

// The particles owner[k], k in [begin[r], end[r]) of the `rows` ranges, above `query` whose points lie
// within sqrt(radius2) of q: written to the front of `out` (room for all candidates + 3), returns their
// number. With kSorted, candidate k is particle k itself (owner is not read) and every candidate lies above
// the query. Points may be read up to 3 beyond each range. The squared distance is computed as nanoflann's
// L2_Simple_Adaptor does, (0 + dx^2 + dy^2) + dz^2 without fused multiply-adds, so both find the same pairs.
struct Candidates {
  const double *x = nullptr, *y = nullptr, *z = nullptr;
  const std::uint32_t *owner = nullptr;
};
template <bool kSorted>
std::size_t near_scalar(const Candidates &c, const double *q, std::uint32_t query, double radius2,
                        const std::uint32_t *begin, const std::uint32_t *end, int rows, std::uint32_t *out) {
  std::size_t hits = 0;
  for (int r = 0; r < rows; ++r)
    for (std::uint32_t k = begin[r]; k < end[r]; ++k) {
      // Every candidate is written, the hits are kept: no unpredictable branch.
      const double dx = q[0] - c.x[k], dy = q[1] - c.y[k], dz = q[2] - c.z[k];
      const std::uint32_t j = kSorted ? k : c.owner[k];
      out[hits] = j;
      hits += (dx * dx + dy * dy + dz * dz < radius2) & (kSorted || j > query);
    }
  return hits;
}

#if defined(__x86_64__)
// near_scalar 4 candidates at a time: the mask of the hits selects a shuffle that packs their particles
// to the front of 4 lanes, all 4 are stored and the hits counted.
template <bool kSorted>
[[gnu::target("avx2,popcnt")]] std::size_t
near_avx2(const Candidates &c, const double *q, std::uint32_t query, double radius2,
          const std::uint32_t *begin, const std::uint32_t *end, int rows, std::uint32_t *out) {
  static constexpr auto kPack = [] {
    std::array<std::array<std::uint8_t, 16>, 16> pack{};
    for (unsigned mask = 0; mask < 16; ++mask) {
      unsigned lane = 0;
      for (unsigned k = 0; k < 4; ++k)
        if (mask >> k & 1) {
          for (unsigned byte = 0; byte < 4; ++byte)
            pack[mask][4 * lane + byte] = static_cast<std::uint8_t>(4 * k + byte);
          ++lane;
        }
    }
    return pack;
  }();
  const __m256d qx = _mm256_set1_pd(q[0]), qy = _mm256_set1_pd(q[1]), qz = _mm256_set1_pd(q[2]),
                r2 = _mm256_set1_pd(radius2);
  // Unsigned comparison j > query as a signed one, both shifted by 2^31.
  const __m128i sign = _mm_set1_epi32(INT_MIN),
                above = _mm_xor_si128(_mm_set1_epi32(static_cast<int>(query)), sign),
                lanes = _mm_setr_epi32(0, 1, 2, 3);
  std::size_t hits = 0;
  for (int r = 0; r < rows; ++r)
    for (std::uint32_t k = begin[r]; k < end[r]; k += 4) {
      const __m256d dx = _mm256_sub_pd(qx, _mm256_loadu_pd(c.x + k)),
                    dy = _mm256_sub_pd(qy, _mm256_loadu_pd(c.y + k)),
                    dz = _mm256_sub_pd(qz, _mm256_loadu_pd(c.z + k));
      const __m256d d2 =
          _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz));
      const __m128i j = kSorted ? _mm_add_epi32(_mm_set1_epi32(static_cast<int>(k)), lanes)
                                : _mm_loadu_si128(reinterpret_cast<const __m128i *>(c.owner + k));
      const unsigned in_range = 15u >> (4 - std::min(4u, end[r] - k));
      const unsigned above_query =
          kSorted ? 15u
                  : static_cast<unsigned>(
                        _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(_mm_xor_si128(j, sign), above))));
      const unsigned mask = static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(d2, r2, _CMP_LT_OQ))) &
                            above_query & in_range;
      const __m128i packed =
          _mm_shuffle_epi8(j, _mm_loadu_si128(reinterpret_cast<const __m128i *>(kPack[mask].data())));
      _mm_storeu_si128(reinterpret_cast<__m128i *>(out + hits), packed);
      hits += static_cast<std::size_t>(__builtin_popcount(mask));
    }
  return hits;
}
#endif

using NearKernel = std::size_t (*)(const Candidates &, const double *, std::uint32_t, double,
                                   const std::uint32_t *, const std::uint32_t *, int, std::uint32_t *);

// near_avx2 where avx2_enabled() (the tests run both).
template <bool kSorted> NearKernel near_kernel() {
#if defined(__x86_64__)
  if (avx2_enabled())
    return near_avx2<kSorted>;
#endif
  return near_scalar<kSorted>;
}

// The points of a cloud sorted into a uniform grid of cells of edge cutoff / kSplit[d] along axis d (a
// little more): a point within the cutoff of another lies at most kSplit[d] cells away along axis d, also
// after the rounding of the cell coordinates, which stays far below the margin for grids of at most 2^21
// cells along an axis. The cells of a row along x are consecutive in the sorted points, so a query reads
// (2 kSplit[1] + 1) (2 kSplit[2] + 1) ranges: cells of the full cutoff across x make that 9 ranges of
// ~8 points each for a dense packing (fewer, longer ranges cost less than the 25 short ones of cells of
// cutoff / 2), and quarter cells along x keep each range within a quarter cutoff of the sphere.
class Grid {
public:
  static constexpr int kSplit[3] = {4, 1, 1};

  Grid() = default;
  Grid(const Grid &) = delete; // points_ may point into its own storage
  Grid &operator=(const Grid &) = delete;
  Grid(Grid &&) = default;
  Grid &operator=(Grid &&) = default;

  // The points binned into the grid's cells, edges cutoff / kSplit[d] (see search_cells).
  static std::optional<Binning> bin(const Points &points, double cutoff, unsigned threads,
                                    const CellOrder &out) {
    const double edges[3] = {cutoff / kSplit[0], cutoff / kSplit[1], cutoff / kSplit[2]};
    return Binning::make(points, edges, threads, out);
  }

  // Empty when the points fill their bounding box too sparsely for a grid (far outliers): then the
  // kd-tree is the better search.
  static std::optional<Grid> make(const Cloud &cloud, double cutoff, unsigned threads) {
    Grid g;
    const std::size_t count = cloud.points.n;
    // Left uninitialised (their pages are first touched by the threads that fill them), but for the
    // kSortedPadding more read by near_avx2 beyond the last range.
    for (UninitialisedVector<double> *coordinate : {&g.x_, &g.y_, &g.z_})
      resize_padded(*coordinate, count);
    std::optional<Binning> bins = bin(cloud.points, cutoff, threads, {g.x_.data(), g.y_.data(), g.z_.data()});
    if (!bins)
      return std::nullopt;
    g.bins_ = std::move(*bins);
    resize_padded(g.owner_, count);
    threads = useful_threads(count, threads);
    for_each_range(count, threads, [&](unsigned, std::size_t begin, std::size_t end) {
      for (std::size_t slot = begin; slot < end; ++slot)
        g.owner_[slot] = cloud.owner(g.bins_.point[slot]);
    });
    g.bins_.point = {}; // the order is in the point arrays now
    g.points_ = {g.x_.data(), g.y_.data(), g.z_.data(), g.owner_.data()};
    g.find_window_highest(threads);
    return g;
  }

  // The storage the binning used, for the neighbour lists.
  UninitialisedVector<std::uint32_t> take_scratch() { return std::move(bins_.scratch); }

  // The grid of points that are in the order of `cells` already (see find_sorted_neighbours): their own
  // arrays, each point its own particle; it is searched with find<true>.
  static Grid sorted(const Points &p, Binning cells) {
    Grid g;
    g.bins_ = std::move(cells);
    g.points_ = {p.x, p.y, p.z, nullptr};
    return g;
  }

  // Writes every particle j above `query` whose point lies within sqrt(radius2) of `q` to room(c), which
  // takes c entries (the candidates and 3); returns their number. kSorted: for a grid made by sorted(),
  // `query` being the particle at q.
  template <bool kSorted, class Room>
  std::size_t find(const double *q, std::uint32_t query, double radius2, NearKernel near,
                   const Room &room) const {
    constexpr int kRows = (2 * kSplit[1] + 1) * (2 * kSplit[2] + 1);
    std::ptrdiff_t cell[3], first[3], last[3];
    for (int d = 0; d < 3; ++d) {
      cell[d] = bins_.coordinate(q, d);
      first[d] = std::max<std::ptrdiff_t>(0, cell[d] - kSplit[d]);
      last[d] = std::min(bins_.dims[d] - 1, cell[d] + kSplit[d]);
    }
    // The cells of a row along x are consecutive in the sorted points. Rows of particles below `query`
    // only are skipped: in a dump ordered in space (a lattice, LIGGGHTS' sorted atoms), about half. In a
    // sorted grid these are the rows before the query's (in z, then y), and in its own row the particles
    // up to the query.
    std::uint32_t begin[kRows], end[kRows];
    int rows = 0;
    std::size_t candidates = 0;
    for (std::ptrdiff_t z = kSorted ? cell[2] : first[2]; z <= last[2]; ++z)
      for (std::ptrdiff_t y = kSorted && z == cell[2] ? cell[1] : first[1]; y <= last[1]; ++y) {
        const std::ptrdiff_t row = (z * bins_.dims[1] + y) * bins_.dims[0];
        std::uint32_t row_begin = bins_.start[static_cast<std::size_t>(row + first[0])];
        const std::uint32_t row_end = bins_.start[static_cast<std::size_t>(row + last[0] + 1)];
        if constexpr (kSorted) {
          if (z == cell[2] && y == cell[1])
            row_begin = std::max(row_begin, query + 1);
        } else if (window_highest_[static_cast<std::size_t>(row + first[0])] <= query) {
          continue;
        }
        if (row_begin >= row_end)
          continue;
        begin[rows] = row_begin;
        end[rows] = row_end;
        candidates += row_end - row_begin;
        ++rows;
      }
    return near(points_, q, query, radius2, begin, end, rows, room(candidates + 3));
  }

private:
  // window_highest_[c]: the highest particle in cells c to c + 2 kSplit[0] (fewer at the end), at least
  // that of any row of a query starting at cell c (which may end earlier, at the end of the grid's row).
  void find_window_highest(unsigned threads) {
    static_assert(kSplit[0] == 4, "the passes below make windows of 9 cells");
    const UninitialisedVector<std::uint32_t> &start = bins_.start;
    const std::size_t cells = start.size() - 1;
    window_highest_.assign(cells + 2 * kSplit[0], 0); // zeros after the last cell
    for_each_range(cells, threads, [&](unsigned, std::size_t begin, std::size_t end) {
      for (std::size_t c = begin; c < end; ++c)
        for (std::uint32_t k = start[c]; k < start[c + 1]; ++k)
          window_highest_[c] = std::max(window_highest_[c], points_.owner[k]);
    });
    // Windows of 2, 4, 8 and 9 cells, each pass in place (it reads ahead of what it writes).
    for (const std::size_t step : {1, 2, 4, 1})
      for (std::size_t c = 0; c < cells; ++c)
        window_highest_[c] = std::max(window_highest_[c], window_highest_[c + step]);
  }

  Binning bins_;
  Candidates points_;                        // the points in cell order and their particles
  UninitialisedVector<double> x_, y_, z_;    // storage of the points, unless they are in that order
  UninitialisedVector<std::uint32_t> owner_; // storage of their particles
  std::vector<std::uint32_t> window_highest_;
};

} // namespace

std::optional<Binning> Binning::make(const Points &p, const double (&edge)[3], unsigned threads,
                                     const CellOrder &out) {
  constexpr double kMargin = 1e-6;
  constexpr double kMaxCellsPerAxis = 1 << 21;
  Binning b;
  const std::size_t count = p.n;
  if (count == 0)
    return std::nullopt;
  threads = useful_threads(count, threads);
  // The bounding box: of each thread's run of points, then of all.
  std::vector<std::array<double, 6>> runs(threads); // lo and hi of each run
  for_each_range(count, threads, [&](unsigned t, std::size_t begin, std::size_t end) {
    std::array<double, 6> &box = runs[t];
    box = {p.x[begin], p.y[begin], p.z[begin], p.x[begin], p.y[begin], p.z[begin]};
    for (std::size_t k = begin; k < end; ++k) {
      const double r[3] = {p.x[k], p.y[k], p.z[k]};
      for (int d = 0; d < 3; ++d) {
        box[d] = r[d] < box[d] ? r[d] : box[d];
        box[3 + d] = r[d] > box[3 + d] ? r[d] : box[3 + d];
      }
    }
  });
  double hi[3];
  for (int d = 0; d < 3; ++d) {
    b.lo[d] = runs[0][d];
    hi[d] = runs[0][3 + d];
    for (const std::array<double, 6> &box : runs) {
      b.lo[d] = std::min(b.lo[d], box[d]);
      hi[d] = std::max(hi[d], box[3 + d]);
    }
  }
  double cells = 1;
  for (int d = 0; d < 3; ++d) {
    b.inverse[d] = 1 / (edge[d] * (1 + kMargin));
    const double extent = (hi[d] - b.lo[d]) * b.inverse[d];
    if (!(extent < kMaxCellsPerAxis))
      return std::nullopt;
    b.dims[d] = static_cast<std::ptrdiff_t>(extent) + 1;
    cells *= static_cast<double>(b.dims[d]);
  }
  if (cells > 8.0 * static_cast<double>(count) + 4096 || cells >= UINT32_MAX)
    return std::nullopt;
  const auto ncells = static_cast<std::size_t>(cells);
  // A stable counting sort in two passes, both of which read and write memory in order but for the ends
  // of the buckets, few enough to stay in the cache (sorting straight into the cells reads the points at
  // random, memory latency for every one in a dump in random order). First the points go to buckets of
  // 2^shift consecutive cells, as records with their coordinates, each thread's run of points after those
  // of the threads before it; then the threads sort runs of buckets, each small enough for the cache,
  // by cell into the output arrays.
  constexpr std::size_t kBuckets = 512;
  struct Record {
    double x, y, z;
    std::uint32_t point, cell;
  };
  static_assert(sizeof(Record) % sizeof(std::uint32_t) == 0);
  int shift = 0;
  while ((ncells - 1) >> shift >= kBuckets)
    ++shift;
  const std::size_t buckets = ((ncells - 1) >> shift) + 1;
  std::vector<std::vector<std::uint32_t>> next(threads); // of each thread: its next record in every bucket
  for_each_range(count, threads, [&](unsigned t, std::size_t begin, std::size_t end) {
    next[t].assign(buckets, 0);
    for (std::size_t k = begin; k < end; ++k) {
      const double r[3] = {p.x[k], p.y[k], p.z[k]};
      ++next[t][static_cast<std::size_t>(b.cell_of(r)) >> shift];
    }
  });
  std::vector<std::uint32_t> bucket_start(buckets + 1);
  std::uint32_t placed = 0;
  for (std::size_t bucket = 0; bucket < buckets; ++bucket) {
    bucket_start[bucket] = placed;
    for (std::vector<std::uint32_t> &records : next)
      placed += std::exchange(records[bucket], placed);
  }
  bucket_start[buckets] = placed;
  // The records, copied in and out as bytes, in storage that the neighbour lists take over: room for the
  // ~9 pairs per particle of a dense packing at the default cutoff, reserved 1.5 times.
  constexpr std::size_t kRecordEntries = sizeof(Record) / sizeof(std::uint32_t), kListEntries = 16;
  b.scratch.reserve(count * std::max(kRecordEntries, kListEntries));
  b.scratch.resize(count * kRecordEntries);
  auto *const records = reinterpret_cast<unsigned char *>(b.scratch.data());
  for_each_range(count, threads, [&](unsigned t, std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const double r[3] = {p.x[k], p.y[k], p.z[k]};
      const auto cell = static_cast<std::uint32_t>(b.cell_of(r));
      const Record record{r[0], r[1], r[2], static_cast<std::uint32_t>(k), cell};
      std::memcpy(records + sizeof(Record) * next[t][cell >> shift]++, &record, sizeof record);
    }
  });
  b.start.resize(ncells + 1);
  b.point.resize(count);
  // Runs of buckets with about equal numbers of points.
  std::vector<std::size_t> first_bucket(threads + 1, buckets);
  for (unsigned t = 0; t < threads; ++t)
    first_bucket[t] = static_cast<std::size_t>(
        std::lower_bound(bucket_start.begin(), bucket_start.end(), count * t / threads) -
        bucket_start.begin());
  const std::size_t bucket_cells = std::min(ncells, std::size_t{1} << shift);
  const auto read = [](const unsigned char *at) {
    Record record;
    std::memcpy(&record, at, sizeof record);
    return record;
  };
  run_on_threads(threads, [&](unsigned t) {
    std::vector<std::uint32_t> slot(bucket_cells); // the next slot of each cell of the bucket
    for (std::size_t bucket = first_bucket[t]; bucket < first_bucket[t + 1]; ++bucket) {
      const std::size_t first_cell = bucket << shift,
                        cells_in_bucket = std::min(ncells - first_cell, bucket_cells);
      const unsigned char *const from = records + sizeof(Record) * bucket_start[bucket],
                                 *const to = records + sizeof(Record) * bucket_start[bucket + 1];
      std::fill_n(slot.begin(), cells_in_bucket, 0);
      for (const unsigned char *at = from; at < to; at += sizeof(Record))
        ++slot[read(at).cell - first_cell];
      std::uint32_t next_slot = bucket_start[bucket];
      for (std::size_t c = 0; c < cells_in_bucket; ++c) {
        b.start[first_cell + c] = next_slot;
        next_slot += std::exchange(slot[c], next_slot);
      }
      for (const unsigned char *at = from; at < to; at += sizeof(Record)) {
        const Record record = read(at);
        const std::uint32_t s = slot[record.cell - first_cell]++;
        out.x[s] = record.x;
        out.y[s] = record.y;
        out.z[s] = record.z;
        b.point[s] = record.point;
        if (out.slot != nullptr)
          out.slot[record.point] = s;
      }
    }
  });
  b.start[ncells] = static_cast<std::uint32_t>(count);
  return b;
}

std::optional<Binning> search_cells(const Points &points, double cutoff, unsigned threads,
                                    const CellOrder &out) {
  check_particle_count(points.n);
  return Grid::bin(points, cutoff, threads, out);
}

NeighbourLists find_sorted_neighbours(const Points &points, Binning cells, double cutoff, unsigned threads) {
  if (cells.start.empty() || cells.start.back() != points.n)
    throw std::logic_error("find_sorted_neighbours: the cells hold " +
                           std::to_string(cells.start.empty() ? 0 : cells.start.back()) + " points, not " +
                           std::to_string(points.n));
  UninitialisedVector<std::uint32_t> storage = std::move(cells.scratch);
  const Grid grid = Grid::sorted(points, std::move(cells));
  const double radius2 = cutoff * cutoff;
  return collect_neighbours(
      points.n, threads,
      [&, near = near_kernel<true>()](std::uint32_t i, auto &, auto &room) {
        const double q[3] = {points.x[i], points.y[i], points.z[i]};
        return grid.find<true>(q, i, radius2, near, room);
      },
      std::move(storage));
}

NeighbourLists find_neighbours(const Points &points, const Box *box, double cutoff, unsigned threads) {
  if (points.n == 0)
    return {};
  check_particle_count(points.n);
  const Cloud cloud = make_cloud(points, box, cutoff);
  const double radius2 = cutoff * cutoff;
  if (std::optional<Grid> grid = Grid::make(cloud, cutoff, threads))
    return collect_neighbours(
        points.n, threads,
        [&, near = near_kernel<false>()](std::uint32_t i, auto &, auto &room) {
          return grid->find<false>(cloud.point(i).data(), i, radius2, near, room);
        },
        grid->take_scratch());
  const Tree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(32));
  const nanoflann::SearchParams params(32, 0, false);
  return collect_neighbours(points.n, threads,
                            [&](std::uint32_t i, std::vector<std::uint32_t> &found, auto &room) {
                              found.clear();
                              PairCollector collector(cloud, radius2, i, found);
                              tree.findNeighbors(collector, cloud.point(i).data(), params);
                              std::copy(found.begin(), found.end(), room(found.size()));
                              return found.size();
                            });
}

} // namespace sinter
