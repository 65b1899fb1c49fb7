#include "analysis.h"

#include "cpu.h"
#include "format.h"
#include "parallel.h"
#include "volume.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <optional>
#include <type_traits>
#include <utility>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace sinter {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegree = 180 / 3.14159265358979323846;
// Displacements and distances to the centre below this fraction of the mean radius count as zero.
constexpr double kNegligible = 1e-6;
// Skin of the contact candidate list, in mean radii: larger means fewer searches, more pairs to test.
constexpr double kSkin = 0.5;

// The count, sum and sum of squares of values, for their mean and variance.
struct Moments {
  std::size_t count = 0;
  double sum = 0, squares = 0;
  void add(double u) {
    ++count;
    sum += u;
    squares += u * u;
  }
  Moments &operator+=(const Moments &other) {
    count += other.count;
    sum += other.sum;
    squares += other.squares;
    return *this;
  }
};

// Whether spheres of radii ri and rj at squared centre distance d2 overlap.
inline bool overlapping(double d2, double ri, double rj) { return d2 < (ri + rj) * (ri + rj); }

// The sums of the distances of pairs (Sect. 3.2) and of the overlapping pairs among them.
struct PairSums {
  Moments distances; // of d * scale - shift
  std::size_t contacts = 0;
  PairSums &operator+=(const PairSums &other) {
    distances += other.distances;
    contacts += other.contacts;
    return *this;
  }
};

#if defined(__x86_64__)
// PairSums of the neighbours of reference particles [begin, end) of a free compact, 4 neighbours at a time
// (gathered with AVX2): the positions and radii of reference particle r are at slot[r], or at r when
// `slot` is null; particles whose slot is `absent` are left out; the contacts are counted too when
// `radius` is not null. Each distance is computed as the one-by-one loop computes it; only the order of
// the additions differs.
[[gnu::target("avx2,popcnt")]] PairSums pair_sums_avx2(const NeighbourLists &lists, const std::uint32_t *slot,
                                                       std::uint32_t absent, const Points &points,
                                                       const double *radius, double scale, double shift,
                                                       std::size_t begin, std::size_t end) {
  const __m256d zero = _mm256_setzero_pd(), scales = _mm256_set1_pd(scale), shifts = _mm256_set1_pd(shift);
  const __m128i lanes = _mm_setr_epi32(0, 1, 2, 3), missing = _mm_set1_epi32(static_cast<int>(absent));
  __m256d sum = zero, squares = zero;
  std::size_t count = 0, contacts = 0;
  for (std::size_t r = begin; r < end; ++r) {
    const std::uint32_t i = slot != nullptr ? slot[r] : static_cast<std::uint32_t>(r);
    if (i == absent)
      continue;
    const __m256d xi = _mm256_set1_pd(points.x[i]), yi = _mm256_set1_pd(points.y[i]),
                  zi = _mm256_set1_pd(points.z[i]), ri = _mm256_set1_pd(radius != nullptr ? radius[i] : 0);
    const std::uint32_t last = lists.first[r + 1];
    for (std::uint32_t k = lists.first[r]; k < last; k += 4) {
      // The lanes of the row: the masked loads and gathers read nothing beyond it.
      const __m128i row = _mm_cmpgt_epi32(_mm_set1_epi32(static_cast<int>(last - k)), lanes);
      __m128i j = _mm_maskload_epi32(reinterpret_cast<const int *>(lists.neighbour.data() + k), row);
      if (slot != nullptr)
        j = _mm_mask_i32gather_epi32(missing, reinterpret_cast<const int *>(slot), j, row, 4);
      const __m128i present = _mm_andnot_si128(_mm_cmpeq_epi32(j, missing), row);
      const __m256d in_row = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(present));
      const __m256d dx = _mm256_sub_pd(_mm256_mask_i32gather_pd(zero, points.x, j, in_row, 8), xi),
                    dy = _mm256_sub_pd(_mm256_mask_i32gather_pd(zero, points.y, j, in_row, 8), yi),
                    dz = _mm256_sub_pd(_mm256_mask_i32gather_pd(zero, points.z, j, in_row, 8), zi);
      const __m256d d2 =
          _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz));
      const __m256d u =
          _mm256_and_pd(_mm256_sub_pd(_mm256_mul_pd(_mm256_sqrt_pd(d2), scales), shifts), in_row);
      sum = _mm256_add_pd(sum, u);
      squares = _mm256_add_pd(squares, _mm256_mul_pd(u, u));
      const unsigned lane_mask = static_cast<unsigned>(_mm256_movemask_pd(in_row));
      count += static_cast<std::size_t>(__builtin_popcount(lane_mask));
      if (radius != nullptr) {
        const __m256d touch = _mm256_add_pd(ri, _mm256_mask_i32gather_pd(zero, radius, j, in_row, 8));
        contacts += static_cast<std::size_t>(
            __builtin_popcount(static_cast<unsigned>(_mm256_movemask_pd(
                                   _mm256_cmp_pd(d2, _mm256_mul_pd(touch, touch), _CMP_LT_OQ))) &
                               lane_mask));
      }
    }
  }
  alignas(32) double s[4], q[4];
  _mm256_store_pd(s, sum);
  _mm256_store_pd(q, squares);
  PairSums sums;
  sums.distances.count = count;
  sums.distances.sum = (s[0] + s[1]) + (s[2] + s[3]);
  sums.distances.squares = (q[0] + q[1]) + (q[2] + q[3]);
  sums.contacts = contacts;
  return sums;
}
#endif

class Stopwatch {
public:
  explicit Stopwatch(double &total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~Stopwatch() { total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  Stopwatch(const Stopwatch &) = delete;
  Stopwatch &operator=(const Stopwatch &) = delete;

private:
  double &total_;
  std::chrono::steady_clock::time_point start_;
};

const Box *periodic_box(const std::optional<Box> &box) {
  return box && box->any_periodic() ? &*box : nullptr;
}
const Box *periodic_box(const Frame &frame) { return periodic_box(frame.box); }

// Along which axes a box is periodic (none without a box).
std::array<bool, 3> periodic_axes(const std::optional<Box> &box) {
  return box ? box->periodic : std::array<bool, 3>{};
}
// Those axes as text ("x, z"), or "no axis".
std::string axes_text(const std::array<bool, 3> &axes) {
  std::string text;
  for (int d = 0; d < 3; ++d)
    if (axes[d])
      text += std::string(text.empty() ? "" : ", ") + "xyz"[d];
  return text.empty() ? "no axis" : text;
}

// The line of row `row` of a text dump's frame; empty for frames without lines (VTK files).
std::string line_of(const Frame &frame, std::size_t row) {
  return frame.first_line > 0 ? std::to_string(frame.first_line + row) : "";
}

// step_at(frame), with the line of row `row` after the file name when the frame has lines.
std::string where(const Frame &frame, std::size_t row) {
  return step_at(frame, frame.first_line > 0 ? frame.first_line + row : 0);
}

// The error of an id at rows `earlier` and `row` of a frame, naming both lines when it has them.
InputError duplicate_id(const Frame &frame, std::size_t row, std::size_t earlier) {
  const std::string line = line_of(frame, earlier);
  return InputError(where(frame, row) + ": duplicate id " + std::to_string(frame.id[row]) +
                    (line.empty() ? "" : " (also on line " + line + ")"));
}

std::string list_ids(const std::vector<std::int64_t> &ids) {
  constexpr std::size_t kShown = 10;
  std::string text;
  for (std::size_t k = 0; k < std::min(ids.size(), kShown); ++k)
    text += (k ? " " : "") + std::to_string(ids[k]);
  if (ids.size() > kShown)
    text += " ...";
  return text;
}

// The rigid motion that best maps the reference positions onto the current ones: x ~ c + R (x0 - c0), with c,
// c0 the centroids of the analysed particles and R the proper rotation (det R = +1) that minimises
// sum |x - c - R (x0 - c0)|^2 (a uniform shrink leaves it the identity). undo() maps a current position back.
class RigidMotion {
public:
  RigidMotion(const Points &points, const Points &ref, const UninitialisedVector<std::uint32_t> &gathered) {
    const std::size_t n = gathered.size();
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t r = gathered[k];
      const double x[3] = {points.x[k], points.y[k], points.z[k]}, x0[3] = {ref.x[r], ref.y[r], ref.z[r]};
      for (int a = 0; a < 3; ++a) {
        centre_[a] += x[a] / static_cast<double>(n);
        centre0_[a] += x0[a] / static_cast<double>(n);
      }
    }
    // s[a][b] = sum (x0 - c0)_a (x - c)_b
    double s[3][3] = {};
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t r = gathered[k];
      const double x[3] = {points.x[k] - centre_[0], points.y[k] - centre_[1], points.z[k] - centre_[2]};
      const double x0[3] = {ref.x[r] - centre0_[0], ref.y[r] - centre0_[1], ref.z[r] - centre0_[2]};
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          s[a][b] += x0[a] * x[b];
    }
    best_rotation(s);
  }

  // out = c0 + R^T (x - c); out may be x.
  void undo(const double *x, double *out) const {
    const double d[3] = {x[0] - centre_[0], x[1] - centre_[1], x[2] - centre_[2]};
    for (int a = 0; a < 3; ++a)
      out[a] = centre0_[a] + rotation_[0][a] * d[0] + rotation_[1][a] * d[1] + rotation_[2][a] * d[2];
  }

private:
  // rotation_ = the proper rotation maximising tr(R s), by Horn's quaternion method (J. Opt. Soc. Am. A 4,
  // 629, 1987): the unit eigenvector of the largest eigenvalue of a symmetric 4x4 matrix made of s. Also
  // for a flat or straight compact (a rotation about its line moves none of its particles) and a mirror
  // image (whose best proper rotation is not the reflection); the identity when s = 0.
  void best_rotation(const double (&s)[3][3]) {
    double scale = 0;
    for (const auto &row : s)
      for (double v : row)
        scale = std::max(scale, std::fabs(v));
    if (!(scale > 0))
      return;
    const auto e = [&](int a, int b) { return s[a][b] / scale; };
    Eigen::Matrix4d horn;
    horn << e(0, 0) + e(1, 1) + e(2, 2), e(1, 2) - e(2, 1), e(2, 0) - e(0, 2), e(0, 1) - e(1, 0), //
        e(1, 2) - e(2, 1), e(0, 0) - e(1, 1) - e(2, 2), e(0, 1) + e(1, 0), e(2, 0) + e(0, 2),     //
        e(2, 0) - e(0, 2), e(0, 1) + e(1, 0), -e(0, 0) + e(1, 1) - e(2, 2), e(1, 2) + e(2, 1),    //
        e(0, 1) - e(1, 0), e(2, 0) + e(0, 2), e(1, 2) + e(2, 1), -e(0, 0) - e(1, 1) + e(2, 2);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(horn);
    if (solver.info() != Eigen::Success)
      return;
    const Eigen::Vector4d q = solver.eigenvectors().col(3); // eigenvalues in increasing order
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const double r[3][3] = {{w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)},
                            {2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)},
                            {2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z}};
    std::copy(&r[0][0], &r[0][0] + 9, &rotation_[0][0]);
  }

  double centre_[3] = {0, 0, 0}, centre0_[3] = {0, 0, 0};
  double rotation_[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
};

// The result of step(), with the frame named in its errors.
template <class Step> auto in_frame(const Frame &frame, const Step &step) {
  try {
    return step();
  } catch (const InputError &e) {
    throw InputError(step_at(frame) + ": " + e.what());
  }
}

// find() (a neighbour search) in `frame`, a cutoff too large for it told by `which`, after its message.
template <class Find>
NeighbourLists searched(const Frame &frame, const std::string &which, const Find &find) {
  return in_frame(frame, [&] {
    try {
      return find();
    } catch (const CutoffTooLarge &e) {
      throw InputError(e.what() + which);
    }
  });
}

double norm(const double v[3]) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

#if defined(SINTER_LIBMVEC)
// glibc's atan2 of 4 doubles for AVX2 (libmvec, the x86-64 vector function ABI; within 4 ulp of atan2).
extern "C" [[gnu::target("avx2")]] __m256d _ZGVdN4vv_atan2(__m256d y, __m256d x);

[[gnu::target("avx2")]] void atan2_in_place_avx2(double *y, const double *x, std::size_t n) {
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4)
    _mm256_storeu_pd(y + k, _ZGVdN4vv_atan2(_mm256_loadu_pd(y + k), _mm256_loadu_pd(x + k)));
  for (; k < n; ++k)
    y[k] = std::atan2(y[k], x[k]);
}
#endif

// y[k] = atan2(y[k], x[k]) for k < n: 4 at a time with libmvec when `vector` (8 times faster than atan2
// one by one on this machine).
void atan2_in_place(double *y, const double *x, std::size_t n, bool vector) {
#if defined(SINTER_LIBMVEC)
  if (vector)
    return atan2_in_place_avx2(y, x, n);
#else
  (void)vector;
#endif
  for (std::size_t k = 0; k < n; ++k)
    y[k] = std::atan2(y[k], x[k]);
}

// Separation r_j - r_i of points in arrays, minimum image in periodic boxes (`box` not null).
inline void separation(const Box *box, const double *x, const double *y, const double *z, std::uint32_t i,
                       std::uint32_t j, double d[3]) {
  d[0] = x[j] - x[i];
  d[1] = y[j] - y[i];
  d[2] = z[j] - z[i];
  if (box != nullptr)
    box->minimum_image(d[0], d[1], d[2]);
}

} // namespace

std::optional<std::size_t> IdIndex::assign(const std::int64_t *ids, const std::uint32_t *position,
                                           std::size_t n, unsigned threads) {
  table_.clear();
  map_.clear();
  const auto [lowest, highest] = std::minmax_element(ids, ids + n);
  const bool dense = n > 0 && static_cast<std::uint64_t>(*highest) - static_cast<std::uint64_t>(*lowest) <
                                  2 * static_cast<std::uint64_t>(n);
  if (dense) {
    lowest_ = *lowest;
    const auto size = static_cast<std::size_t>(*highest - *lowest) + 1;
    table_.resize(size);
    threads = useful_threads(n, threads);
    for_each_range(size, threads, [&](unsigned, std::size_t begin, std::size_t end) {
      std::fill(table_.begin() + static_cast<std::ptrdiff_t>(begin),
                table_.begin() + static_cast<std::ptrdiff_t>(end), kAbsent);
    });
    // The entries are written on the threads (relaxed atomic stores: plain stores, and no data race when
    // an id repeats). Distinct ids fill n entries; fewer mean a repeated id, which the pass in file
    // order below names, keeping first occurrences.
    for_each_range(n, threads, [&](unsigned, std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end; ++k)
        __atomic_store_n(&table_[static_cast<std::size_t>(ids[k] - lowest_)], position[k], __ATOMIC_RELAXED);
    });
    const std::size_t filled =
        chunked_sum<std::size_t>(size, threads, [&](std::size_t begin, std::size_t end) {
          return static_cast<std::size_t>(
              std::count_if(table_.begin() + static_cast<std::ptrdiff_t>(begin),
                            table_.begin() + static_cast<std::ptrdiff_t>(end),
                            [](std::uint32_t entry) { return entry != kAbsent; }));
        });
    if (filled == n)
      return std::nullopt;
    std::fill(table_.begin(), table_.end(), kAbsent);
  } else {
    map_.reserve(n);
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (dense) {
      std::uint32_t &entry = table_[static_cast<std::size_t>(ids[k] - lowest_)];
      if (entry != kAbsent)
        return k;
      entry = position[k];
    } else if (!map_.emplace(ids[k], position[k]).second) {
      return k;
    }
  }
  return std::nullopt;
}

void IdIndex::assign_consecutive(std::int64_t first, UninitialisedVector<std::uint32_t> position) {
  map_.clear();
  lowest_ = first;
  table_ = std::move(position);
}

namespace {

// Whether ids[k] = first + k for every k < n (wrapping arithmetic: no overflow for any first).
bool counts_up_from(const std::int64_t *ids, std::size_t n, std::int64_t first, unsigned threads) {
  const auto start = static_cast<std::uint64_t>(first);
  return chunked_sum<std::size_t>(n, useful_threads(n, threads), [&](std::size_t begin, std::size_t end) {
           std::size_t breaks = 0;
           for (std::size_t k = begin; k < end; ++k)
             breaks += static_cast<std::uint64_t>(ids[k]) - start != k;
           return breaks;
         }) == 0;
}

} // namespace

void FileIds::assign(const UninitialisedVector<std::int64_t> &ids, unsigned threads) {
  size_ = ids.size();
  first_ = ids.empty() ? 0 : ids.front();
  copy_.clear();
  if (counts_up_from(ids.data(), size_, first_, threads))
    return;
  copy_.resize(size_); // its pages touched by the threads that fill them
  for_each_range(size_, useful_threads(size_, threads), [&](unsigned, std::size_t begin, std::size_t end) {
    std::copy(ids.begin() + static_cast<std::ptrdiff_t>(begin),
              ids.begin() + static_cast<std::ptrdiff_t>(end),
              copy_.begin() + static_cast<std::ptrdiff_t>(begin));
  });
}

std::int64_t FileIds::operator[](std::size_t k) const {
  return consecutive() ? static_cast<std::int64_t>(static_cast<std::uint64_t>(first_) + k) : copy_[k];
}

bool FileIds::same(const UninitialisedVector<std::int64_t> &ids, unsigned threads) const {
  if (ids.size() != size_)
    return false;
  // Consecutive: the ends first, which tell most other orders at once.
  return consecutive() ? size_ == 0 || (ids.front() == first_ && ids.back() == (*this)[size_ - 1] &&
                                        counts_up_from(ids.data(), size_, first_, threads))
                       : std::equal(ids.begin(), ids.end(), copy_.begin());
}

std::uint32_t IdIndex::find(std::int64_t id) const {
  if (table_.empty()) {
    const auto found = map_.find(id);
    return found == map_.end() ? kAbsent : found->second;
  }
  // Unsigned: ids below lowest_ wrap around to large offsets.
  const std::uint64_t offset = static_cast<std::uint64_t>(id) - static_cast<std::uint64_t>(lowest_);
  return offset < table_.size() ? table_[offset] : kAbsent;
}

Analysis::Analysis(const Frame &first, const AnalysisOptions &options) : options_(options) {
  const std::size_t n = first.size();
  if (n == 0)
    throw InputError(step_at(first) + ": the first frame has no particles");
  if (options.remove_rotation && periodic_box(first) != nullptr)
    throw InputError(step_at(first) + ": --remove-rotation needs a free compact, but the box is periodic");
  mean_radius_ = std::accumulate(first.radius.begin(), first.radius.end(), 0.0) / static_cast<double>(n);
  cutoff_ = options.cutoff_factor * mean_radius_;
  distance_scale_ = options.raw_variance ? 1 : 1 / mean_radius_;
  // The reference holds the first frame's particles in an order in space (by the cells of the neighbour
  // search's grid), in which the neighbours of a particle lie near it in memory: the passes over the pairs
  // then read positions from the cache whatever the order of the dump (LIGGGHTS numbers particles as they
  // were inserted, at random places).
  const Points first_points{first.x.data(), first.y.data(), first.z.data(), n};
  Reference &ref = reference_;
  ref.box = first.box;
  // Left uninitialised by resize: the threads that fill them touch their pages first. The positions
  // have the padding that the search in their order reads.
  for (UninitialisedVector<double> *values : {&ref.x, &ref.y, &ref.z})
    resize_padded(*values, n);
  UninitialisedVector<std::uint32_t> reference_index(n); // of each particle of the first frame
  const CellOrder sorted{ref.x.data(), ref.y.data(), ref.z.data(), reference_index.data()};
  std::optional<Binning> cells =
      in_frame(first, [&] { return search_cells(first_points, cutoff_, options.threads, sorted); });
  // Points too sparse for the grid (outliers) may still fill cubes of r_c, which give an order in space.
  std::optional<Binning> cubes =
      cells ? std::nullopt
            : Binning::make(first_points, {cutoff_, cutoff_, cutoff_}, options.threads, sorted);
  if (std::optional<Binning> &binned = cells ? cells : cubes) {
    order_ = std::move(binned->point);
  } else {
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), 0u);
    std::iota(reference_index.begin(), reference_index.end(), 0u);
    std::copy(first.x.begin(), first.x.end(), ref.x.begin());
    std::copy(first.y.begin(), first.y.end(), ref.y.begin());
    std::copy(first.z.begin(), first.z.end(), ref.z.begin());
  }
  cubes.reset();
  identity_order_ = true;
  for (std::size_t r = 0; r < n && identity_order_; ++r)
    identity_order_ = order_[r] == r;
  file_ids_.assign(first.id, options.threads);
  ref.radius.resize(n);
  ref.type.resize(first.type.empty() ? 0 : n);
  // Equal spheres (the usual case) need no reads of their radii in the reference order.
  const double radius0 = first.radius[0];
  const bool equal_radii =
      std::all_of(first.radius.begin(), first.radius.end(), [&](double r) { return r == radius0; });
  if (equal_radii)
    equal_radius_ = radius0;
  else
    file_radius_.resize(n);
  for_each_range(n, useful_threads(n, options.threads), [&](unsigned, std::size_t begin, std::size_t end) {
    for (std::size_t r = begin; r < end; ++r) {
      const std::uint32_t k = order_[r];
      if (!equal_radii)
        file_radius_[r] = first.radius[r];
      ref.radius[r] = equal_radii ? radius0 : first.radius[k];
      if (!first.type.empty())
        ref.type[r] = first.type[k];
    }
  });
  // In the first frame's order: sequential when its ids are sorted, as LIGGGHTS writes them, and the
  // reference index of each particle itself when they count up by one.
  if (file_ids_.consecutive())
    index_of_id_.assign_consecutive(file_ids_.first(), std::move(reference_index));
  else if (const auto duplicate =
               index_of_id_.assign(first.id.data(), reference_index.data(), n, options.threads))
    throw duplicate_id(first, *duplicate, order_[index_of_id_.find(first.id[*duplicate])]);
  const Points points = ref.points();
  gyration0_ = gyration(points, options.threads);
  const Box *box = periodic_box(ref.box);
  // The reference is in the order of the search's cells: in a free compact they serve again. Too many
  // pairs or too narrow a box name the option that sets the cutoff.
  const auto reference_pairs = [&](const auto &find) {
    return searched(first,
                    ": --cutoff " + format_number(options.cutoff_factor) + " mean radii (" +
                        format_number(cutoff_) + ") is too large",
                    find);
  };
  if (cells && box == nullptr) {
    neighbours_ = reference_pairs(
        [&] { return find_sorted_neighbours(points, std::move(*cells), cutoff_, options.threads); });
  } else {
    cells.reset();
    neighbours_ = reference_pairs([&] { return find_neighbours(points, box, cutoff_, options.threads); });
  }
  volume0_ = volume(first, points, gyration0_);
  // The variance sums are taken about a value near the mean distance, which keeps them well conditioned:
  // the mean over the neighbours of up to kSample particles spread over the first frame.
  constexpr std::size_t kSample = 1024;
  Moments sample;
  for (std::size_t s = 0; s < std::min(n, kSample); ++s) {
    const std::size_t i = s * n / std::min(n, kSample);
    for (std::uint32_t k = neighbours_.first[i]; k < neighbours_.first[i + 1]; ++k) {
      double d[3];
      separation(box, ref.x.data(), ref.y.data(), ref.z.data(), static_cast<std::uint32_t>(i),
                 neighbours_.neighbour[k], d);
      sample.add(norm(d) * distance_scale_);
    }
  }
  distance_shift_ = sample.count > 0 ? sample.sum / static_cast<double>(sample.count) : 0;
}

double Analysis::volume(const Frame &frame, const Points &points, const Gyration &now) const {
  switch (options_.volume) {
  case VolumeMethod::Gyration:
    return std::sqrt(std::max(0.0, now.determinant));
  case VolumeMethod::Hull:
    return hull_volume(points);
  case VolumeMethod::Box:
    if (!frame.box)
      throw InputError(step_at(frame) + ": --volume box needs the box bounds, which this frame lacks");
    return frame.box->volume();
  }
  return kNaN;
}

void Analysis::gather(const Frame &frame) {
  const std::size_t nref = reference_.size();
  if (file_ids_.same(frame.id, options_.threads)) {
    // The first frame's ids in its order (LIGGGHTS writes them so with dump_modify sort id): the
    // positions are taken into the reference order by its permutation, without looking the ids up.
    use_reference_slots();
    if (identity_order_) {
      current_ = {frame.x.data(), frame.y.data(), frame.z.data(), nref};
      radius_ = frame.radius.data();
      return;
    }
    // Radii that did not change (the usual case) are the reference's: one random read less per particle.
    const bool same_radii = equal_radius_
                                ? std::all_of(frame.radius.begin(), frame.radius.end(),
                                              [&](double r) { return r == *equal_radius_; })
                                : std::equal(frame.radius.begin(), frame.radius.end(), file_radius_.begin());
    for (UninitialisedVector<double> *values : {&gx_, &gy_, &gz_})
      values->resize(nref);
    gr_.resize(same_radii ? 0 : nref);
    for_each_range(nref, useful_threads(nref, options_.threads),
                   [&](unsigned, std::size_t begin, std::size_t end) {
                     for (std::size_t r = begin; r < end; ++r) {
                       const std::uint32_t k = order_[r];
                       gx_[r] = frame.x[k];
                       gy_[r] = frame.y[k];
                       gz_[r] = frame.z[k];
                       if (!same_radii)
                         gr_[r] = frame.radius[k];
                     }
                   });
    current_ = {gx_.data(), gy_.data(), gz_.data(), nref};
    radius_ = same_radii ? reference_.radius.data() : gr_.data();
    return;
  }
  reference_order_ = false;
  gathered_.clear();
  slot_.assign(nref, kAbsent);
  std::vector<std::int64_t> unknown;
  std::size_t first_unknown = 0; // row of unknown[0]
  for (std::size_t k = 0; k < frame.size(); ++k) {
    const std::uint32_t r = index_of_id_.find(frame.id[k]);
    if (r == kAbsent) {
      if (unknown.empty())
        first_unknown = k;
      unknown.push_back(frame.id[k]);
      continue;
    }
    if (slot_[r] != kAbsent)
      throw duplicate_id(frame, k, slot_[r]);
    slot_[r] = static_cast<std::uint32_t>(k);
  }
  std::vector<std::uint32_t> missing; // first-frame indices
  gx_.clear();
  gy_.clear();
  gz_.clear();
  gr_.clear();
  for (std::size_t r = 0; r < nref; ++r) {
    const std::uint32_t k = slot_[r];
    if (k == kAbsent) {
      missing.push_back(order_[r]);
      continue;
    }
    slot_[r] = static_cast<std::uint32_t>(gathered_.size());
    gathered_.push_back(static_cast<std::uint32_t>(r));
    gx_.push_back(frame.x[k]);
    gy_.push_back(frame.y[k]);
    gz_.push_back(frame.z[k]);
    gr_.push_back(frame.radius[k]);
  }
  current_ = {gx_.data(), gy_.data(), gz_.data(), gathered_.size()};
  radius_ = gr_.data();
  if (options_.intersect)
    return;
  // Missing ids, then new ones (both for renumbered particles); the line named is that of the first new one.
  const auto count_of = [](std::size_t count) {
    return std::to_string(count) + (count == 1 ? " id " : " ids ");
  };
  std::string wrong;
  if (!missing.empty()) {
    std::sort(missing.begin(), missing.end()); // named in the first frame's order
    std::vector<std::int64_t> ids;
    for (const std::uint32_t k : missing)
      ids.push_back(file_ids_[k]);
    wrong = count_of(missing.size()) + "of the first frame " + (missing.size() == 1 ? "is" : "are") +
            " missing: " + list_ids(ids);
  }
  if (!unknown.empty())
    wrong += (wrong.empty() ? "" : ", and ") + count_of(unknown.size()) +
             (unknown.size() == 1 ? "is" : "are") + " not in the first frame: " + list_ids(unknown);
  if (!wrong.empty())
    throw InputError((unknown.empty() ? step_at(frame) : where(frame, first_unknown)) + ": " + wrong +
                     " (--intersect drops them)");
}

// A list of the pairs closer than `reach` at the positions `then` is a Verlet list: it holds every pair
// of the positions `now` (the same particles in the same order) closer than contact_range while they have
// not moved too far. Write every position as an isotropic scaling s about the centroid of `then` plus a
// residual w_i: r_i = c + s (r_i,then - c_then) + w_i. Then r_ij = s r_ij,then + (w_j - w_i), so a pair
// missing from the list (r_ij,then >= reach) has r_ij >= s * reach - 2 max|w| and is not closer than
// contact_range while that bound is at least contact_range. s is taken from the gyration tensors, which
// makes max|w| small for a uniformly shrinking compact; the bound holds for any s. Free compacts only:
// the minimum image of periodic boxes breaks the argument.
bool still_holds_contacts(const Points &then, const Gyration &gyration_then, double reach, const Points &now,
                          const Gyration &gyration_now, double contact_range, unsigned threads) {
  const double s = gyration_now.determinant > 0 && gyration_then.determinant > 0
                       ? std::pow(gyration_now.determinant / gyration_then.determinant, 1.0 / 6)
                       : 1.0;
  const double *c = gyration_now.centre, *c_then = gyration_then.centre;
  struct Largest { // chunked_sum's "sum" of chunks: their largest value
    double value = 0;
    Largest &operator+=(const Largest &other) {
      value = std::max(value, other.value);
      return *this;
    }
  };
  const Largest max_w2 = chunked_sum<Largest>(now.n, threads, [&](std::size_t begin, std::size_t end) {
    double largest = 0;
    for (std::size_t k = begin; k < end; ++k) {
      const double w[3] = {now.x[k] - c[0] - s * (then.x[k] - c_then[0]),
                           now.y[k] - c[1] - s * (then.y[k] - c_then[1]),
                           now.z[k] - c[2] - s * (then.z[k] - c_then[2])};
      largest = std::max(largest, w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    }
    return Largest{largest};
  });
  return s * reach - 2 * std::sqrt(max_w2.value) >= contact_range;
}

bool Analysis::reference_holds_contacts(const Points &points, const Box *box, const Gyration &now,
                                        double contact_range) const {
  const Reference &ref = reference_;
  if (gathered_.size() != ref.size()) // some reference particles are missing: the bound needs them all
    return false;
  const Points then = ref.points();
  if (box == nullptr)
    return still_holds_contacts(then, gyration0_, cutoff_, points, now, contact_range, options_.threads);
  // In a periodic box only at the reference positions themselves (the first frame).
  return cutoff_ >= contact_range && std::equal(points.x, points.x + points.n, ref.x.begin()) &&
         std::equal(points.y, points.y + points.n, ref.y.begin()) &&
         std::equal(points.z, points.z + points.n, ref.z.begin());
}

const NeighbourLists &Analysis::candidates(const Frame &frame, const Points &points, const Box *box,
                                           const Gyration &now, double contact_range) {
  ContactCandidates &c = candidates_;
  if (c.built && box == nullptr && c.members == gathered_ &&
      still_holds_contacts({c.x.data(), c.y.data(), c.z.data(), c.x.size()}, c.gyration, c.reach, points, now,
                           contact_range, options_.threads))
    return c.lists;
  // Periodic boxes search every frame, for the contact range itself.
  c.reach = box != nullptr ? contact_range : contact_range + kSkin * mean_radius_;
  c.lists =
      searched(frame,
               " (the search for contacts: twice the largest radius of this frame" +
                   (box != nullptr ? "" : " and a skin of " + format_number(kSkin) + " mean radii") + ")",
               [&] { return find_neighbours(points, box, c.reach, options_.threads); });
  ++neighbour_searches_;
  c.members = gathered_;
  c.x.assign(points.x, points.x + points.n);
  c.y.assign(points.y, points.y + points.n);
  c.z.assign(points.z, points.z + points.n);
  c.gyration = now;
  c.built = true;
  return c.lists;
}

void Analysis::use_reference_slots() {
  if (reference_order_)
    return;
  const std::size_t n = reference_.size();
  slot_.resize(n);
  gathered_.resize(n);
  for_each_range(n, useful_threads(n, options_.threads), [&](unsigned, std::size_t begin, std::size_t end) {
    std::iota(slot_.begin() + static_cast<std::ptrdiff_t>(begin),
              slot_.begin() + static_cast<std::ptrdiff_t>(end), static_cast<std::uint32_t>(begin));
    std::copy(slot_.begin() + static_cast<std::ptrdiff_t>(begin),
              slot_.begin() + static_cast<std::ptrdiff_t>(end),
              gathered_.begin() + static_cast<std::ptrdiff_t>(begin));
  });
  reference_order_ = true;
}

FrameMetrics Analysis::analyse(const Frame &frame, ParticleFields *fields, StepTimes &times) {
  return analyse_frame(frame, false, fields, times);
}

FrameMetrics Analysis::analyse_first(const Frame &first, ParticleFields *fields, StepTimes &times) {
  return analyse_frame(first, true, fields, times);
}

FrameMetrics Analysis::analyse_frame(const Frame &frame, bool first, ParticleFields *fields,
                                     StepTimes &times) {
  {
    Stopwatch watch(times.ids);
    if (first) {
      use_reference_slots();
      current_ = reference_.points();
      radius_ = reference_.radius.data();
    } else {
      // Wrapped positions are unwrapped, and distances taken, along the first frame's periodic axes.
      if (periodic_axes(frame.box) != periodic_axes(reference_.box))
        throw InputError(step_at(frame, frame.step_line) + ": the box is periodic along " +
                         axes_text(periodic_axes(frame.box)) + ", in the first frame along " +
                         axes_text(periodic_axes(reference_.box)) + ": the boundary flags must not change");
      gather(frame);
    }
  }
  const std::size_t n = gathered_.size();
  FrameMetrics m;
  m.step = frame.step;
  m.n = n;
  const Points &points = current_;
  const Box *box = periodic_box(frame);
  const Reference &ref = reference_;
  if (fields != nullptr) {
    fields->distance_change.assign(n, 0);
    fields->coordination.assign(n, 0);
  }

  Gyration now; // of this frame, where the volume or the test of the contact candidates needs it
  {
    Stopwatch watch(times.volume);
    if (first)
      now = gyration0_;
    else if (options_.volume == VolumeMethod::Gyration || box == nullptr)
      now = gyration(points, options_.threads);
    const double v = first ? volume0_ : volume(frame, points, now);
    m.densification = v > 0 && volume0_ > 0 ? volume0_ / v - 1 : kNaN;
  }

  // Overlapping neighbours r_ij < R_i + R_j: while the reference neighbours hold every overlap, counted
  // over them, in the variance pass when no per-particle fields are written; else over contact candidates.
  const NeighbourLists *contact_lists = nullptr; // gathered indices
  bool contacts_with_variance = false;
  {
    Stopwatch watch(times.coordination);
    const double contact_range = n > 0 ? 2 * *std::max_element(radius_, radius_ + n) : 0;
    // In the first frame, nothing has moved: the bound holds when it does for no displacement at all.
    if (first ? cutoff_ >= contact_range : reference_holds_contacts(points, box, now, contact_range)) {
      contact_lists = &neighbours_; // every reference particle is present: gathered = reference indices
      contacts_with_variance = fields == nullptr;
    } else {
      contact_lists = &candidates(frame, points, box, now, contact_range);
    }
  }
  std::size_t contacts = 0;

  {
    // Sect. 3.2: population variance of the distances of the pairs fixed in the first frame.
    Stopwatch watch(times.variance);
    const NeighbourLists &lists = neighbours_;
    // Over the neighbour lists of reference particles, with the gathered index of a reference index from
    // `slot` (no lookup when the frame is in the reference order). `periodic` and `count` (the contacts
    // too) are constants, so that the loop of a free compact calls no function (Box::minimum_image) and
    // its sums stay in registers.
    const auto pair_sums = [&](const auto &slot, auto periodic, auto count) {
      const Box *pair_box = periodic ? box : nullptr;
#if defined(__x86_64__)
      // (The gathers take signed 32-bit indices.)
      if (!periodic && avx2_enabled() &&
          std::max(n, lists.particles()) <= static_cast<std::size_t>(INT32_MAX))
        return chunked_sum<PairSums>(
            lists.particles(), options_.threads, [&](std::size_t begin, std::size_t end) {
              return pair_sums_avx2(lists, reference_order_ ? nullptr : slot_.data(), kAbsent, points,
                                    count ? radius_ : nullptr, distance_scale_, distance_shift_, begin, end);
            });
#endif
      return chunked_sum<PairSums>(lists.particles(), options_.threads,
                                   [&](std::size_t begin, std::size_t end) {
                                     Moments sums;
                                     std::size_t touching = 0;
                                     for (std::size_t r = begin; r < end; ++r) {
                                       const std::uint32_t i = slot(static_cast<std::uint32_t>(r));
                                       if (i == kAbsent)
                                         continue;
                                       for (std::uint32_t k = lists.first[r]; k < lists.first[r + 1]; ++k) {
                                         const std::uint32_t j = slot(lists.neighbour[k]);
                                         if (j == kAbsent)
                                           continue;
                                         double d[3];
                                         separation(pair_box, points.x, points.y, points.z, i, j, d);
                                         const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                                         sums.add(std::sqrt(d2) * distance_scale_ - distance_shift_);
                                         if (count)
                                           touching += overlapping(d2, radius_[i], radius_[j]);
                                       }
                                     }
                                     return PairSums{sums, touching};
                                   });
    };
    // The mean change of the distances to the initial neighbours of each particle, in a pass of its own.
    const auto distance_changes = [&](const auto &slot) {
      const Box *ref_box = periodic_box(ref.box);
      std::vector<int> pair_count(n, 0);
      for (std::uint32_t r = 0; r < lists.particles(); ++r)
        for (std::uint32_t k = lists.first[r]; k < lists.first[r + 1]; ++k) {
          const std::uint32_t i = slot(r), j = slot(lists.neighbour[k]);
          if (i == kAbsent || j == kAbsent)
            continue;
          double d[3], d0[3];
          separation(box, points.x, points.y, points.z, i, j, d);
          separation(ref_box, ref.x.data(), ref.y.data(), ref.z.data(), r, lists.neighbour[k], d0);
          const double change = norm(d) - norm(d0);
          fields->distance_change[i] += change;
          fields->distance_change[j] += change;
          ++pair_count[i];
          ++pair_count[j];
        }
      for (std::size_t k = 0; k < n; ++k)
        fields->distance_change[k] = pair_count[k] > 0 ? fields->distance_change[k] / pair_count[k] : kNaN;
    };
    const auto measure = [&](const auto &slot) {
      const auto with_contacts = [&](auto periodic) {
        return contacts_with_variance ? pair_sums(slot, periodic, std::true_type{})
                                      : pair_sums(slot, periodic, std::false_type{});
      };
      const PairSums sums =
          box != nullptr ? with_contacts(std::true_type{}) : with_contacts(std::false_type{});
      const Moments &d = sums.distances;
      const double c = static_cast<double>(d.count);
      m.variance = d.count > 0 ? std::max(0.0, (d.squares - d.sum * d.sum / c) / c) : kNaN;
      contacts = sums.contacts;
      if (fields != nullptr)
        distance_changes(slot);
    };
    if (reference_order_)
      measure([](std::uint32_t r) { return r; });
    else
      measure([&](std::uint32_t r) { return slot_[r]; });
  }

  {
    // Sect. 3.1: angle between the displacement and the vector from the initial position to the centre.
    Stopwatch watch(times.theta);
    const Box *wrapped = frame.unwrapped ? nullptr : box;
    const double negligible = kNegligible * mean_radius_;
    if (fields != nullptr) {
      fields->displacement.resize(3 * n);
      fields->theta_deg.assign(n, kNaN);
    }
    const std::optional<RigidMotion> rigid =
        options_.remove_rotation ? std::optional<RigidMotion>(RigidMotion(points, ref.points(), gathered_))
                                 : std::nullopt;
    const bool vector_atan2 = avx2_enabled();
    const double *centre = gyration0_.centre;
    // In the first frame no particle has moved, and none counts (only the fields need the pass).
    const std::size_t moved = first && fields == nullptr ? 0 : n;
    const Moments angles =
        chunked_sum<Moments>(moved, options_.threads, [&](std::size_t begin, std::size_t end) {
          // theta = atan2(|d x v|, d . v), the arguments of a batch of counted particles gathered first, so
          // that atan2 runs on the whole batch (4 at a time, where it can).
          constexpr std::size_t kBatch = 256;
          double sine[kBatch], cosine[kBatch];
          std::uint32_t counted[kBatch];
          Moments part;
          for (std::size_t batch = begin; batch < end; batch += kBatch) {
            std::size_t count = 0;
            for (std::size_t k = batch; k < std::min(end, batch + kBatch); ++k) {
              const std::uint32_t r = gathered_[k];
              double x[3] = {points.x[k], points.y[k], points.z[k]};
              if (rigid)
                rigid->undo(x, x);
              double d[3] = {x[0] - ref.x[r], x[1] - ref.y[r], x[2] - ref.z[r]};
              if (wrapped != nullptr)
                wrapped->minimum_image(d[0], d[1], d[2]);
              const double v[3] = {centre[0] - ref.x[r], centre[1] - ref.y[r], centre[2] - ref.z[r]};
              if (fields != nullptr)
                std::copy(d, d + 3, &fields->displacement[3 * k]);
              if (!(norm(d) > negligible && norm(v) > negligible))
                continue;
              const double cross[3] = {d[1] * v[2] - d[2] * v[1], d[2] * v[0] - d[0] * v[2],
                                       d[0] * v[1] - d[1] * v[0]};
              sine[count] = norm(cross);
              cosine[count] = d[0] * v[0] + d[1] * v[1] + d[2] * v[2];
              counted[count++] = static_cast<std::uint32_t>(k);
            }
            atan2_in_place(sine, cosine, count, vector_atan2);
            for (std::size_t c = 0; c < count; ++c) {
              const double theta = sine[c] * kDegree;
              part.add(theta);
              if (fields != nullptr)
                fields->theta_deg[counted[c]] = theta;
            }
          }
          return part;
        });
    m.theta_mean_deg = angles.count > 0 ? angles.sum / static_cast<double>(angles.count) : kNaN;
  }

  if (!contacts_with_variance) {
    Stopwatch watch(times.coordination);
    const NeighbourLists &lists = *contact_lists;
    // The contacts of the candidates of particles [begin, end), each also counted for both particles in
    // `per_particle` when it is not null.
    const auto count_contacts = [&](std::size_t begin, std::size_t end, int *per_particle) {
      std::size_t part = 0;
      for (std::size_t i = begin; i < end; ++i)
        for (std::uint32_t k = lists.first[i]; k < lists.first[i + 1]; ++k) {
          const std::uint32_t j = lists.neighbour[k];
          double d[3];
          separation(box, points.x, points.y, points.z, static_cast<std::uint32_t>(i), j, d);
          // Counted without a branch: about half of the candidates touch, in no predictable pattern.
          const int contact = overlapping(d[0] * d[0] + d[1] * d[1] + d[2] * d[2], radius_[i], radius_[j]);
          part += static_cast<std::size_t>(contact);
          if (per_particle != nullptr) {
            per_particle[i] += contact;
            per_particle[j] += contact;
          }
        }
      return part;
    };
    if (fields == nullptr) {
      contacts = chunked_sum<std::size_t>(
          lists.particles(), options_.threads,
          [&](std::size_t begin, std::size_t end) { return count_contacts(begin, end, nullptr); });
    } else {
      // A contact adds to two particles, whose rows may be another thread's: each thread counts into
      // its own array (the first into the field, the others into storage kept from frame to frame),
      // added afterwards; integers, so the same on any number of threads.
      const unsigned threads = useful_threads(lists.particles(), options_.threads);
      std::vector<std::vector<int>> &counts = field_scratch_.contacts;
      counts.resize(std::max<std::size_t>(counts.size(), threads));
      std::vector<std::size_t> found(threads, 0);
      for_each_range(lists.particles(), threads, [&](unsigned t, std::size_t begin, std::size_t end) {
        if (t > 0)
          counts[t].assign(n, 0);
        found[t] = count_contacts(begin, end, t > 0 ? counts[t].data() : fields->coordination.data());
      });
      for_each_range(n, useful_threads(n, threads), [&](unsigned, std::size_t begin, std::size_t end) {
        for (unsigned t = 1; t < threads; ++t)
          for (std::size_t k = begin; k < end; ++k)
            fields->coordination[k] += counts[t][k];
      });
      contacts = std::accumulate(found.begin(), found.end(), std::size_t{0});
    }
  }
  m.coordination_mean = n > 0 ? 2.0 * static_cast<double>(contacts) / static_cast<double>(n) : kNaN;

  if (fields != nullptr) {
    Stopwatch watch(times.fields);
    in_first_frame_order(points, *fields);
  }
  return m;
}

const UninitialisedVector<std::uint32_t> &Analysis::gathered_in_first_order() {
  if (reference_order_ && first_order_of_reference_)
    return first_order_;
  const std::size_t nref = reference_.size();
  first_order_of_reference_ = reference_order_;
  if (reference_order_) { // every particle, gathered index = reference index: the inverse of order_
    first_order_.resize(nref);
    for_each_range(nref, useful_threads(nref, options_.threads),
                   [&](unsigned, std::size_t begin, std::size_t end) {
                     for (std::size_t r = begin; r < end; ++r)
                       first_order_[order_[r]] = static_cast<std::uint32_t>(r);
                   });
    return first_order_;
  }
  std::vector<std::uint32_t> at(nref, kAbsent);
  for (std::size_t k = 0; k < gathered_.size(); ++k)
    at[order_[gathered_[k]]] = static_cast<std::uint32_t>(k);
  first_order_.clear();
  for (const std::uint32_t k : at)
    if (k != kAbsent)
      first_order_.push_back(k);
  return first_order_;
}

void Analysis::in_first_frame_order(const Points &points, ParticleFields &fields) {
  const std::size_t n = gathered_.size();
  const std::uint32_t *const gathered_index = identity_order_ ? nullptr : gathered_in_first_order().data();
  const unsigned threads = useful_threads(n, options_.threads);
  // values[components m + c] = value(k, c) of the gathered particle k of the m-th in the first frame's order.
  const auto fill = [&](auto &values, auto components, const auto &value) {
    values.resize(components * n);
    for_each_range(n, threads, [&](unsigned, std::size_t begin, std::size_t end) {
      for (std::size_t m = begin; m < end; ++m)
        for (std::size_t c = 0; c < components; ++c)
          values[components * m + c] = value(gathered_index != nullptr ? gathered_index[m] : m, c);
    });
  };
  const std::integral_constant<std::size_t, 1> scalar;
  fill(fields.id, scalar, [&](std::size_t k, std::size_t) { return file_ids_[order_[gathered_[k]]]; });
  if (reference_.type.empty())
    fields.type.clear();
  else
    fill(fields.type, scalar, [&](std::size_t k, std::size_t) { return reference_.type[gathered_[k]]; });
  fill(fields.x, scalar, [&](std::size_t k, std::size_t) { return points.x[k]; });
  fill(fields.y, scalar, [&](std::size_t k, std::size_t) { return points.y[k]; });
  fill(fields.z, scalar, [&](std::size_t k, std::size_t) { return points.z[k]; });
  fill(fields.radius, scalar, [&](std::size_t k, std::size_t) { return radius_[k]; });
  if (gathered_index == nullptr)
    return;
  // The computed fields: each gathered into the scratch vector, which then takes the field's old storage
  // (after the first frame no field needs fresh memory).
  const auto reorder = [&](auto &values, auto &scratch, auto components) {
    if (values.empty())
      return;
    fill(scratch, components, [&](std::size_t k, std::size_t c) { return values[components * k + c]; });
    values.swap(scratch);
  };
  FieldScratch &s = field_scratch_;
  reorder(fields.coordination, s.integer, scalar);
  reorder(fields.theta_deg, s.real, scalar);
  reorder(fields.distance_change, s.real, scalar);
  reorder(fields.displacement, s.vector, std::integral_constant<std::size_t, 3>{});
}

} // namespace sinter
