#include "neighbours.h"

#include "format.h"

#include <nanoflann.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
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

} // namespace

std::vector<Pair> find_pairs(const Points &points, const Box *box, double cutoff, unsigned threads) {
  if (points.n == 0)
    return {};
  if (points.n >= UINT32_MAX)
    throw InputError("too many particles for the neighbour search: " + std::to_string(points.n));
  const Cloud cloud = make_cloud(points, box, cutoff);
  const Tree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(32));
  const double radius2 = cutoff * cutoff;
  threads = std::max(1u, std::min<unsigned>(threads, static_cast<unsigned>(points.n / 4096 + 1)));
  std::vector<std::vector<Pair>> parts(threads);
  const auto work = [&](unsigned t) {
    const std::size_t begin = points.n * t / threads, end = points.n * (t + 1) / threads;
    const nanoflann::SearchParams params(32, 0, false);
    for (std::size_t i = begin; i < end; ++i) {
      PairCollector collector(cloud, radius2, static_cast<std::uint32_t>(i), parts[t]);
      tree.findNeighbors(collector, &cloud.xyz[3 * i], params);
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

} // namespace sinter
