// Known answers of the agglomeration measures (paper Sect. 3.1, 3.2; densification in Sect. 3).
#include "analysis.h"
#include "cpu.h"
#include "neighbours.h"
#include "synthetic.h"
#include "test_util.h"
#include "volume.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <numeric>
#include <optional>
#include <random>
#include <regex>
#include <tuple>

namespace sinter::test {
namespace {

// Brute-force coordination: contacts r_ij < R_i + R_j (minimum image along periodic directions).
// The overlapping neighbours of each particle, over all pairs.
std::vector<int> brute_force_contacts(const Frame &f) {
  std::vector<int> contacts(f.size(), 0);
  for (std::size_t i = 0; i < f.size(); ++i)
    for (std::size_t j = i + 1; j < f.size(); ++j) {
      double d[3] = {f.x[j] - f.x[i], f.y[j] - f.y[i], f.z[j] - f.z[i]};
      if (f.box && f.box->any_periodic())
        f.box->minimum_image(d[0], d[1], d[2]);
      const double reach = f.radius[i] + f.radius[j];
      const bool contact = d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < reach * reach;
      contacts[i] += contact;
      contacts[j] += contact;
    }
  return contacts;
}

double brute_force_coordination(const Frame &f) {
  const std::vector<int> contacts = brute_force_contacts(f);
  return std::accumulate(contacts.begin(), contacts.end(), 0.0) / static_cast<double>(f.size());
}

FrameMetrics analyse(Analysis &a, const Frame &f) {
  StepTimes times;
  return a.analyse(f, nullptr, times);
}

std::array<double, 3> centroid(const Frame &f) {
  std::array<double, 3> c{};
  for (std::size_t i = 0; i < f.size(); ++i) {
    c[0] += f.x[i] / static_cast<double>(f.size());
    c[1] += f.y[i] / static_cast<double>(f.size());
    c[2] += f.z[i] / static_cast<double>(f.size());
  }
  return c;
}

} // namespace
} // namespace sinter::test

namespace sinter {
void PrintTo(VolumeMethod method, std::ostream *out) {
  *out << (method == VolumeMethod::Gyration ? "gyration" : method == VolumeMethod::Hull ? "hull" : "box");
}
} // namespace sinter

namespace sinter::test {
namespace {

class AffineShrink : public ::testing::TestWithParam<VolumeMethod> {};

// Shrinking every position by s about the initial centroid: theta = 0, the normalised variance scales
// by s^2 (the first frame's mean radius normalises every frame), and V scales by s^3 so that
// (D - D0)/D0 = s^-3 - 1.
TEST_P(AffineShrink, GivesZeroAngleScaledVarianceAndKnownDensification) {
  const double s = 0.9;
  Frame first = lattice_frame(343, 1.9, 1, 11); // overlapping neighbours: coordination > 0
  const auto c = centroid(first);
  if (GetParam() == VolumeMethod::Box)
    first.box->periodic = {true, true, true};
  Frame later = shrunk(first, s, c.data(), 1000);
  if (GetParam() == VolumeMethod::Box)
    for (int d = 0; d < 3; ++d) {
      later.box->lo[d] = c[d] + s * (first.box->lo[d] - c[d]);
      later.box->hi[d] = c[d] + s * (first.box->hi[d] - c[d]);
    }
  AnalysisOptions options;
  options.volume = GetParam();
  Analysis a(first, options);
  const FrameMetrics m0 = analyse(a, first), m1 = analyse(a, later);
  EXPECT_EQ(m0.n, 343u);
  EXPECT_EQ(m0.densification, 0);
  EXPECT_TRUE(std::isnan(m0.theta_mean_deg)); // nobody moved
  EXPECT_NEAR(m1.densification, std::pow(s, -3) - 1, 1e-12);
  EXPECT_NEAR(m1.theta_mean_deg, 0, 1e-6);
  EXPECT_GT(m0.variance, 0);
  EXPECT_NEAR(m1.variance / m0.variance, s * s, 1e-12);
  EXPECT_NEAR(m0.coordination_mean, brute_force_coordination(first), 0);
  EXPECT_NEAR(m1.coordination_mean, brute_force_coordination(later), 0);
  EXPECT_GT(m1.coordination_mean, m0.coordination_mean);
}

// The frame turned rigidly by `angle` about the axis through c + shift along the unit vector `axis`, and
// shifted (Rodrigues: p cos + (a x p) sin + a (a.p)(1 - cos), p = r - c).
Frame turned(Frame f, const double c[3], const double axis[3], double angle, const double shift[3]) {
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double p[3] = {f.x[i] - c[0], f.y[i] - c[1], f.z[i] - c[2]};
    const double ap = axis[0] * p[0] + axis[1] * p[1] + axis[2] * p[2];
    const double axp[3] = {axis[1] * p[2] - axis[2] * p[1], axis[2] * p[0] - axis[0] * p[2],
                           axis[0] * p[1] - axis[1] * p[0]};
    double q[3];
    for (int d = 0; d < 3; ++d)
      q[d] = p[d] * std::cos(angle) + axp[d] * std::sin(angle) + axis[d] * ap * (1 - std::cos(angle)) + c[d] +
             shift[d];
    f.x[i] = q[0];
    f.y[i] = q[1];
    f.z[i] = q[2];
  }
  return f;
}

constexpr double kTwentyDegrees = 20 * 3.14159265358979323846 / 180;
const double kTiltedAxis[3] = {1 / std::sqrt(3.0), 1 / std::sqrt(3.0), 1 / std::sqrt(3.0)};
const double kShift[3] = {0.3, -0.2, 0.1};

// A compact that shrinks by s and turns rigidly by 20 degrees about a tilted axis through a shifted centre:
// theta measures the turn (large), --remove-rotation removes it and gives the shrink's theta = 0; the
// variance and densification do not depend on the option. A periodic box refuses the option.
TEST(RemoveRotation, RigidTurnOfAShrinkingCompactGivesZeroAngle) {
  const double s = 0.95;
  Frame first = lattice_frame(343, 1.9, 1, 11);
  const auto c = centroid(first);
  const Frame later = turned(shrunk(first, s, c.data(), 1000), c.data(), kTiltedAxis, kTwentyDegrees, kShift);
  AnalysisOptions plain, derotated;
  derotated.remove_rotation = true;
  Analysis a(first, plain), b(first, derotated);
  analyse(a, first);
  analyse(b, first);
  const FrameMetrics ma = analyse(a, later), mb = analyse(b, later);
  EXPECT_GT(ma.theta_mean_deg, 30);
  EXPECT_NEAR(mb.theta_mean_deg, 0, 1e-6);
  EXPECT_EQ(ma.variance, mb.variance);
  EXPECT_EQ(ma.densification, mb.densification);
  EXPECT_NEAR(mb.densification, std::pow(s, -3) - 1, 1e-12);
  // Without a turn the option changes nothing measurable.
  const Frame still_shrinking = shrunk(first, s, c.data(), 1000);
  Analysis p(first, plain), q(first, derotated);
  EXPECT_NEAR(analyse(p, still_shrinking).theta_mean_deg, analyse(q, still_shrinking).theta_mean_deg, 1e-6);
  first.box->periodic = {true, true, true};
  EXPECT_THROW(Analysis(first, derotated), InputError);
}

// The turn is found also when the centres lie in a plane (a monolayer, of 49 particles), on a line (a
// chain of 7) or are two: their sums are singular, where the polar factor used before gave the identity
// and theta stayed that of the turn (77 degrees for a flat compact).
TEST(RemoveRotation, FlatStraightAndTwoParticleCompactsTurnedGiveZeroAngle) {
  const Frame layer = lattice_frame(343, 1.9, 1, 11);
  Frame flat, straight, pair;
  for (Frame *f : {&flat, &straight, &pair})
    f->step = 0;
  for (std::size_t i = 0; i < layer.size(); ++i) {
    const bool in_plane = std::fabs(layer.z[i] - layer.z[0]) < 0.5,
               on_line = in_plane && std::fabs(layer.y[i] - layer.y[0]) < 0.5;
    for (auto [f, take] :
         {std::pair{&flat, in_plane}, {&straight, on_line}, {&pair, on_line && pair.size() < 2}})
      if (take) {
        f->id.push_back(layer.id[i]);
        f->x.push_back(layer.x[i]);
        f->y.push_back(f == &flat ? layer.y[i] : layer.y[0]);
        f->z.push_back(layer.z[0]);
        f->radius.push_back(layer.radius[i]);
      }
  }
  ASSERT_EQ(flat.size(), 49u);
  ASSERT_EQ(straight.size(), 7u);
  ASSERT_EQ(pair.size(), 2u);
  AnalysisOptions plain, derotated;
  derotated.remove_rotation = true;
  for (const Frame *first : {&flat, &straight, &pair}) {
    const auto c = centroid(*first);
    const Frame later =
        turned(shrunk(*first, 0.95, c.data(), 1000), c.data(), kTiltedAxis, kTwentyDegrees, kShift);
    Analysis a(*first, plain), b(*first, derotated);
    analyse(a, *first);
    analyse(b, *first);
    EXPECT_GT(analyse(a, later).theta_mean_deg, 30) << first->size() << " particles";
    EXPECT_NEAR(analyse(b, later).theta_mean_deg, 0, 1e-6) << first->size() << " particles";
  }
}

// A mirror image has no rotation onto the first frame; the option takes the best proper one. An exact 5 x 4 x
// 3 lattice (about its centroid: G = diag(8, 5, 8/3) per particle, spacing 2) mirrored in x and shrunk by s
// has S = s diag(-8, 5, 8/3), whose best rotation is the half turn about y, diag(-1, 1, -1) (tr R S = s (8 +
// 5 - 8/3), the largest of the four sign choices): u_i = s diag(1, 1, -1) p_i - p_i, p_i = r_i,0 - c0. The
// identity, which the polar-factor iteration took for a reflection, gives u_i = s diag(-1, 1, 1) p_i - p_i
// instead.
TEST(RemoveRotation, MirrorImageTakesTheBestProperRotation) {
  const double s = 0.9;
  Frame first;
  first.resize(60);
  std::size_t k = 0;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 4; ++j)
      for (int l = 0; l < 3; ++l, ++k) {
        first.id[k] = static_cast<std::int64_t>(k + 1);
        first.x[k] = 2.0 * i - 4;
        first.y[k] = 2.0 * j - 3;
        first.z[k] = 2.0 * l - 2;
        first.radius[k] = 1;
      }
  Frame mirrored = first;
  mirrored.step = 10;
  for (std::size_t i = 0; i < first.size(); ++i) {
    mirrored.x[i] = -s * first.x[i];
    mirrored.y[i] = s * first.y[i];
    mirrored.z[i] = s * first.z[i];
  }
  // The mean theta of u_i = diag(a, b, c) p_i - p_i, in degrees.
  const auto mean_theta = [&](double a, double b, double c) {
    double sum = 0;
    for (std::size_t i = 0; i < first.size(); ++i) {
      const double p[3] = {first.x[i], first.y[i], first.z[i]};
      const double u[3] = {(a - 1) * p[0], (b - 1) * p[1], (c - 1) * p[2]};
      const double cross[3] = {u[1] * p[2] - u[2] * p[1], u[2] * p[0] - u[0] * p[2],
                               u[0] * p[1] - u[1] * p[0]};
      sum += std::atan2(std::hypot(cross[0], cross[1], cross[2]), -(u[0] * p[0] + u[1] * p[1] + u[2] * p[2]));
    }
    return sum / static_cast<double>(first.size()) * 180 / 3.14159265358979323846;
  };
  AnalysisOptions plain, derotated;
  derotated.remove_rotation = true;
  Analysis a(first, plain), b(first, derotated);
  analyse(a, first);
  analyse(b, first);
  const double expected = mean_theta(s, s, -s), unturned = mean_theta(-s, s, s);
  EXPECT_NEAR(analyse(b, mirrored).theta_mean_deg, expected, 1e-9);
  EXPECT_NEAR(analyse(a, mirrored).theta_mean_deg, unturned, 1e-9);
  EXPECT_GT(std::fabs(expected - unturned), 1);
}

INSTANTIATE_TEST_SUITE_P(EveryVolume, AffineShrink,
                         ::testing::Values(VolumeMethod::Gyration, VolumeMethod::Hull, VolumeMethod::Box));

// Four spheres of radius 2 on the x axis at 0, 4, 8, 20; the centroid (8,0,0) is particle C.
// Pairs within r_c = 3 * 2 = 6: A-B and B-C (distance 4 = R_A + R_B: touching, not overlapping).
// B moves by (2, 2, 0): A-B = sqrt(40), B-C = sqrt(8); in mean radii sqrt(10) and sqrt(2), whose
// population variance is ((sqrt(10) - sqrt(2)) / 2)^2 = 3 - sqrt(5). B's angle to the centre
// direction (1,0,0) is 45 degrees; A, C, D did not move (C sits at the centre anyway). Contacts after
// the move: B-C only, so the mean coordination is 2/4.
Frame four_spheres() {
  Frame f;
  f.resize(4);
  f.id = {1, 2, 3, 4};
  f.x = {0, 4, 8, 20};
  f.y = {0, 0, 0, 0};
  f.z = {0, 0, 0, 0};
  f.radius = {2, 2, 2, 2};
  return f;
}

TEST(SingleMovedParticle, HandComputedVarianceAngleAndCoordination) {
  const Frame first = four_spheres();
  Frame moved = first;
  moved.step = 1;
  moved.x[1] += 2;
  moved.y[1] += 2;
  Analysis a(first, AnalysisOptions{});
  ASSERT_EQ(a.neighbours().pairs(), 2u);
  EXPECT_EQ(a.mean_radius(), 2);
  const FrameMetrics m0 = analyse(a, first), m1 = analyse(a, moved);
  EXPECT_EQ(m0.variance, 0);
  EXPECT_EQ(m0.coordination_mean, 0); // touching is not overlapping
  EXPECT_NEAR(m1.variance, 3 - std::sqrt(5.0), 1e-14);
  EXPECT_NEAR(m1.theta_mean_deg, 45, 1e-12);
  EXPECT_EQ(m1.coordination_mean, 0.5);
  EXPECT_TRUE(std::isnan(m1.densification)); // collinear centres: det G = 0, V undefined

  AnalysisOptions raw;
  raw.raw_variance = true;
  Analysis b(first, raw);
  analyse(b, first);
  EXPECT_NEAR(analyse(b, moved).variance, 4 * (3 - std::sqrt(5.0)), 1e-13);
}

TEST(SingleMovedParticle, PerParticleFields) {
  const Frame first = four_spheres();
  Frame moved = first;
  moved.x[1] += 2;
  moved.y[1] += 2;
  AnalysisOptions options;
  options.particle_fields = true;
  Analysis a(first, options);
  ParticleFields f;
  StepTimes times;
  a.analyse(moved, &f, times);
  EXPECT_EQ(plain(f.id), (std::vector<std::int64_t>{1, 2, 3, 4}));
  EXPECT_EQ(f.coordination, (std::vector<int>{0, 1, 1, 0}));
  EXPECT_EQ(f.displacement, (std::vector<double>{0, 0, 0, 2, 2, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_TRUE(std::isnan(f.theta_deg[0]));
  EXPECT_NEAR(f.theta_deg[1], 45, 1e-12);
  EXPECT_TRUE(std::isnan(f.theta_deg[2]));
  EXPECT_NEAR(f.distance_change[0], std::sqrt(40.0) - 4, 1e-14);
  EXPECT_NEAR(f.distance_change[1], (std::sqrt(40.0) - 4 + std::sqrt(8.0) - 4) / 2, 1e-14);
  EXPECT_NEAR(f.distance_change[2], std::sqrt(8.0) - 4, 1e-14);
  EXPECT_TRUE(std::isnan(f.distance_change[3])); // no initial neighbours
}

TEST(ContactCandidates, AreReusedWhileProvablyCompleteAndSearchedAgainOtherwise) {
  Frame first = lattice_frame(512, 1.95, 1, 17);
  const auto c = centroid(first);
  std::mt19937_64 rng(9);
  AnalysisOptions options;
  Analysis a(first, options);
  // A slowly shrinking compact with small non-affine noise: the reference neighbours hold the contacts of
  // every frame, no search.
  for (int k = 0; k < 6; ++k) {
    Frame f = shrunk(first, std::pow(0.995, k), c.data(), k);
    std::normal_distribution<double> noise(0, 0.01);
    for (std::size_t i = 0; i < f.size(); ++i)
      f.x[i] += noise(rng), f.y[i] += noise(rng), f.z[i] += noise(rng);
    EXPECT_EQ(analyse(a, f).coordination_mean, brute_force_coordination(f)) << "frame " << k;
  }
  EXPECT_EQ(a.neighbour_searches(), 0u);
  // Large non-affine moves (half a radius): the bound fails, the candidates are searched again.
  Frame shaken = first;
  std::normal_distribution<double> big(0, 0.5);
  for (std::size_t i = 0; i < shaken.size(); ++i)
    shaken.x[i] += big(rng), shaken.y[i] += big(rng), shaken.z[i] += big(rng);
  EXPECT_EQ(analyse(a, shaken).coordination_mean, brute_force_coordination(shaken));
  EXPECT_EQ(a.neighbour_searches(), 1u);
  // Strong shrinking alone also exhausts the skin.
  const Frame squeezed = shrunk(shaken, 0.7, c.data(), 99);
  EXPECT_EQ(analyse(a, squeezed).coordination_mean, brute_force_coordination(squeezed));
  EXPECT_EQ(a.neighbour_searches(), 2u);
  // The reference neighbours hold the contacts of the first frame; periodic boxes search every later frame.
  first.box->periodic = {true, true, true};
  Analysis p(first, options);
  EXPECT_EQ(analyse(p, first).coordination_mean, brute_force_coordination(first));
  EXPECT_EQ(p.neighbour_searches(), 0u);
  const Frame moved = shrunk(first, 0.999, c.data(), 1);
  EXPECT_EQ(analyse(p, moved).coordination_mean, brute_force_coordination(moved));
  EXPECT_EQ(analyse(p, moved).coordination_mean, brute_force_coordination(moved));
  EXPECT_EQ(p.neighbour_searches(), 2u);
}

TEST(ContactCandidates, PerParticleCoordinationFromTheReferenceNeighboursAndFromSearches) {
  const Frame first = lattice_frame(512, 1.95, 1, 17);
  const auto c = centroid(first);
  AnalysisOptions options;
  options.particle_fields = true;
  Analysis a(first, options);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 0.5);
  Frame shaken = shrunk(first, 0.98, c.data(), 1);
  for (std::size_t i = 0; i < shaken.size(); ++i)
    shaken.x[i] += noise(rng), shaken.y[i] += noise(rng), shaken.z[i] += noise(rng);
  const std::size_t searches[] = {0, 0, 1};
  int k = 0;
  for (const Frame &f : {first, shrunk(first, 0.98, c.data(), 1), shaken}) {
    ParticleFields fields;
    StepTimes times;
    const FrameMetrics m = a.analyse(f, &fields, times);
    EXPECT_EQ(fields.coordination, brute_force_contacts(f)) << "frame " << k;
    EXPECT_EQ(m.coordination_mean, brute_force_coordination(f)) << "frame " << k;
    EXPECT_GT(m.coordination_mean, 0) << "frame " << k;
    EXPECT_EQ(a.neighbour_searches(), searches[k]) << "frame " << k;
    ++k;
  }
}

// n random particles of radius 0.6 in a 10-wide cell with the given tilt, periodic along x and y, all
// shifted by 30 along x (outside the cell, which the search must wrap).
Frame random_in_tilted_box(std::size_t n, double tilt, std::mt19937_64 &rng) {
  std::uniform_real_distribution<double> u(0, 1);
  Frame f;
  f.resize(n);
  Box box;
  box.lo = {-5, -5, -5};
  box.hi = {5, 5, 5};
  box.xy = tilt;
  box.xz = -tilt;
  box.yz = tilt / 2;
  box.periodic = {true, true, false};
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double s[3] = {u(rng), u(rng), u(rng)};
    f.x[i] = box.lo[0] + 10 * s[0] + box.xy * s[1] + box.xz * s[2] + 30;
    f.y[i] = box.lo[1] + 10 * s[1] + box.yz * s[2];
    f.z[i] = box.lo[2] + 10 * s[2];
    f.id[i] = static_cast<std::int64_t>(i);
    f.radius[i] = 0.6;
  }
  f.box = box;
  return f;
}

// The pairs of find_neighbours, sorted by i and then j.
std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_of(const Frame &f, const Box *box, double cutoff,
                                                              unsigned threads) {
  const NeighbourLists lists =
      find_neighbours({f.x.data(), f.y.data(), f.z.data(), f.size()}, box, cutoff, threads);
  EXPECT_EQ(lists.particles(), f.size());
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t i = 0; i < lists.particles(); ++i) {
    EXPECT_LE(lists.first[i], lists.first[i + 1]);
    for (std::uint32_t k = lists.first[i]; k < lists.first[i + 1]; ++k)
      pairs.emplace_back(i, lists.neighbour[k]);
  }
  EXPECT_EQ(pairs.size(), lists.pairs());
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

TEST(Neighbours, PairsAcrossPeriodicFacesAndTriclinicCellsMatchBruteForce) {
  std::mt19937_64 rng(3);
  for (const double tilt : {0.0, 2.5}) {
    Frame f = random_in_tilted_box(400, tilt, rng);
    Box box = *f.box;
    const double cutoff = 1.5;
    const auto pairs = pairs_of(f, &box, cutoff, 2);
    std::size_t expected = 0;
    for (std::size_t i = 0; i < f.size(); ++i)
      for (std::size_t j = i + 1; j < f.size(); ++j) {
        double d[3] = {f.x[j] - f.x[i], f.y[j] - f.y[i], f.z[j] - f.z[i]};
        box.minimum_image(d[0], d[1], d[2]);
        expected += std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) < cutoff;
      }
    EXPECT_EQ(pairs.size(), expected) << "tilt " << tilt;
    EXPECT_GT(expected, 100u);
    for (const auto &[i, j] : pairs)
      EXPECT_LT(i, j);
  }
}

// All pairs closer than the cutoff, as find_neighbours computes the squared distance, sorted by i and j.
std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const Frame &f, double cutoff) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t i = 0; i < f.size(); ++i)
    for (std::uint32_t j = i + 1; j < f.size(); ++j) {
      const double dx = f.x[i] - f.x[j], dy = f.y[i] - f.y[j], dz = f.z[i] - f.z[j];
      if (dx * dx + dy * dy + dz * dz < cutoff * cutoff)
        pairs.emplace_back(i, j);
    }
  return pairs;
}

TEST(Neighbours, GridAndKdTreeFindExactlyTheBruteForcePairs) {
  // Uniform, clustered (many pairs at distances near the cutoff: a lattice of the cutoff's spacing) and
  // flat sets; each again with a far outlier appended, which makes the grid too sparse and find_neighbours
  // takes the kd-tree.
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int shape = 0; shape < 3; ++shape)
    for (const double cutoff : {0.05, 0.2, 0.7}) {
      Frame f;
      f.resize(3000);
      for (std::size_t i = 0; i < f.size(); ++i) {
        const double lattice[3] = {cutoff * static_cast<double>(i % 15),
                                   cutoff * static_cast<double>(i / 15 % 15),
                                   cutoff * static_cast<double>(i / 225)};
        f.x[i] = shape == 1 ? lattice[0] : u(rng);
        f.y[i] = shape == 1 ? lattice[1] : u(rng);
        f.z[i] = shape == 1 ? lattice[2] : shape == 2 ? 0.25 : u(rng);
        f.id[i] = static_cast<std::int64_t>(i);
        f.radius[i] = 1;
      }
      const auto expected = brute_force_pairs(f, cutoff);
      EXPECT_GT(expected.size(), 100u);
      for (unsigned threads : {1u, 2u})
        EXPECT_EQ(pairs_of(f, nullptr, cutoff, threads), expected)
            << shape << " " << cutoff << " " << threads;
      Frame outlier = f;
      outlier.resize(f.size() + 1);
      outlier.x.back() = outlier.y.back() = outlier.z.back() = 1e9;
      EXPECT_EQ(pairs_of(outlier, nullptr, cutoff, 2), expected) << shape << " " << cutoff << " kd-tree";
    }
}

TEST(Neighbours, GridAndKdTreeAgreeInPeriodicAndTriclinicBoxes) {
  // The same pairs with and without a far outlier along the non-periodic axis (kd-tree and grid).
  std::mt19937_64 rng(19);
  for (const double tilt : {0.0, 2.5}) {
    const Frame f = random_in_tilted_box(2000, tilt, rng);
    const Box &box = *f.box;
    for (const double cutoff : {0.4, 1.5}) {
      const auto grid = pairs_of(f, &box, cutoff, 2);
      EXPECT_GT(grid.size(), 300u);
      Frame outlier = f;
      outlier.resize(f.size() + 1);
      outlier.x.back() = outlier.y.back() = 0;
      outlier.z.back() = 1e9;
      EXPECT_EQ(pairs_of(outlier, &box, cutoff, 1), grid) << "tilt " << tilt << " cutoff " << cutoff;
    }
  }
}

TEST(Neighbours, RejectsPeriodicBoxesNarrowerThanTwoCutoffs) {
  Frame f = four_spheres();
  Box box;
  box.lo = {-1, -1, -1};
  box.hi = {30, 2, 30};
  box.periodic = {true, true, true};
  EXPECT_EQ(error_of([&] {
              find_neighbours({f.x.data(), f.y.data(), f.z.data(), f.size()}, &box, 2, 1);
            }),
            "periodic box width 3 along y is not larger than twice the search cutoff 2");
}

TEST(Periodic, ABoxTooNarrowForTheSearchNamesTheCutoffOrTheContactSearch) {
  // Two spheres of radius 1 in a periodic cube: 7 wide in the first frame (more than twice r_c = 3 R),
  // shrunk to 3.9 in the next (less than twice the contact range 2 R); 5 wide from the start is too
  // narrow for r_c itself.
  const auto frame = [](double width, std::int64_t step) {
    Frame f;
    f.resize(2);
    f.source = "p.dump";
    f.step = step;
    f.id = {1, 2};
    f.x = {0.1 * width, 0.6 * width};
    f.y = {0.5, 0.5};
    f.z = {0.5, 0.5};
    f.radius = {1, 1};
    Box box;
    box.hi = {width, width, width};
    box.periodic = {true, true, true};
    f.box = box;
    return f;
  };
  EXPECT_EQ(
      error_of([&] { Analysis a(frame(5, 0), AnalysisOptions{}); }),
      "p.dump: step 0: periodic box width 5 along x is not larger than twice the search cutoff 3: --cutoff 3 "
      "mean radii (3) is too large");
  Analysis a(frame(7, 0), AnalysisOptions{});
  EXPECT_EQ(analyse(a, frame(7, 0)).coordination_mean, 0);
  EXPECT_EQ(error_of([&] { analyse(a, frame(3.9, 10)); }),
            "p.dump: step 10: periodic box width 3.9 along x is not larger than twice the search cutoff 2 "
            "(the search "
            "for contacts: twice the largest radius of this frame)");
}

// A later frame whose box is periodic along other axes than the first frame's (other boundary flags, no
// flags read as non-periodic, or no box) is an error naming both: its wrapped positions would be read as
// they stand, and the variance jumped from 0.18 to 12.
TEST(Periodic, BoundaryFlagsThatChangeAreAnError) {
  Frame first = lattice_frame(27, 1.9, 1, 5);
  first.source = "p.dump";
  first.box->periodic = {true, true, true};
  Analysis a(first, AnalysisOptions{});
  analyse(a, first);
  Frame later = first;
  later.step = 10;
  later.step_line = 12;
  later.box->periodic = {true, false, true};
  EXPECT_EQ(
      error_of([&] { analyse(a, later); }),
      "p.dump:12: step 10: the box is periodic along x, z, in the first frame along x, y, z: the boundary "
      "flags must not change");
  later.box.reset();
  EXPECT_EQ(error_of([&] { analyse(a, later); }),
            "p.dump:12: step 10: the box is periodic along no axis, in the first frame along x, y, z: the "
            "boundary flags must not change");
  later.box = first.box;
  EXPECT_EQ(analyse(a, later).variance, analyse(a, first).variance);
}

TEST(Periodic, PairAcrossTheBoundaryAndWrappedDisplacement) {
  // Two spheres of radius 1 at x = 0.5 and 9.5 in a 10-periodic box: 1 apart through the boundary.
  Frame f;
  f.resize(2);
  f.id = {1, 2};
  f.x = {0.5, 9.5};
  f.y = {5, 5};
  f.z = {5, 5};
  f.radius = {1, 1};
  Box box;
  box.hi = {10, 10, 10};
  box.periodic = {true, true, true};
  f.box = box;
  Frame g = f;
  g.x = {9.75, 8.75}; // both moved by -0.75; the first one wrapped (no image flags, no xu)
  g.unwrapped = false;
  AnalysisOptions options;
  options.volume = VolumeMethod::Box;
  Analysis a(f, options);
  ASSERT_EQ(a.neighbours().pairs(), 1u);
  const FrameMetrics m0 = analyse(a, f), m1 = analyse(a, g);
  EXPECT_EQ(m0.coordination_mean, 1);
  EXPECT_EQ(m1.coordination_mean, 1); // still 1 apart through the boundary
  EXPECT_NEAR(m1.variance, 0, 1e-15);
  // Centre (5,5,5): the first sphere moved away from it (180 deg), the second towards it (0 deg).
  // Taken literally, the wrapped jump 0.5 -> 9.75 would give 0 deg for both.
  EXPECT_NEAR(m1.theta_mean_deg, 90, 1e-12);
  EXPECT_EQ(m1.densification, 0); // box volume
}

TEST(Volumes, GyrationAndHullOfAKnownCube) {
  // The 8 corners of a cube of edge 2: G = diag(1,1,1), hull volume 8.
  Frame f;
  for (int k = 0; k < 8; ++k) {
    f.x.push_back(k & 1 ? 1 : -1);
    f.y.push_back(k & 2 ? 1 : -1);
    f.z.push_back(k & 4 ? 1 : -1);
  }
  const Points p{f.x.data(), f.y.data(), f.z.data(), 8};
  EXPECT_DOUBLE_EQ(gyration(p).determinant, 1);
  EXPECT_EQ(gyration(p).centre[2], 0);
  EXPECT_NEAR(hull_volume(p), 8, 1e-12);
  const Points flat{f.x.data(), f.y.data(), f.z.data(), 4}; // the z = -1 face
  EXPECT_EQ(hull_volume(flat), 0);
  EXPECT_EQ(gyration(flat).determinant, 0);
  EXPECT_EQ(gyration(flat).centre[2], -1);
  // A layer off z = 0 leaves rounding noise in det G; it is no volume either, nor are two or three
  // centres. (Found by adversarial testing: a layer at z = 0.3 shrinking had densifications 0.04, 0.08.)
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0, 10);
  for (const double z : {0.1, 0.3, 0.7, 1e6}) {
    std::vector<double> x, y, layer;
    for (int k = 0; k < 36; ++k)
      x.push_back(u(rng)), y.push_back(u(rng)), layer.push_back(z);
    for (const std::size_t n : {std::size_t{2}, std::size_t{3}, x.size()})
      EXPECT_EQ(gyration({x.data(), y.data(), layer.data(), n}).determinant, 0) << z << " " << n;
    layer[5] += 1e-3; // a layer 1e-3 thick, 10 wide: a (tiny) volume
    EXPECT_GT(gyration({x.data(), y.data(), layer.data(), x.size()}).determinant, 0) << z;
  }
}

TEST(Ids, MissingNewAndDuplicateIdsAreErrorsOrDroppedWithIntersect) {
  const Frame first = lattice_frame(30, 2, 1, 2);
  Frame fewer = first;
  fewer.source = "b.dump";
  fewer.step = 7;
  for (int k = 0; k < 12; ++k) { // drop ids 1..12
    fewer.id.erase(fewer.id.begin());
    fewer.x.erase(fewer.x.begin());
    fewer.y.erase(fewer.y.begin());
    fewer.z.erase(fewer.z.begin());
    fewer.radius.erase(fewer.radius.begin());
  }
  Analysis strict(first, AnalysisOptions{});
  EXPECT_EQ(
      error_of([&] { analyse(strict, fewer); }),
      "b.dump: step 7: 12 ids of the first frame are missing: 1 2 3 4 5 6 7 8 9 10 ... (--intersect drops "
      "them)");
  Frame renamed = first;
  renamed.source = "c.dump";
  renamed.id[4] = 99;
  EXPECT_EQ(error_of([&] { analyse(strict, renamed); }),
            "c.dump: step 0: 1 id of the first frame is missing: 5, and 1 id is not in the first frame: 99 "
            "(--intersect drops them)");
  // In a text dump the message names the line of the first new id, also when ids are missing too.
  renamed.first_line = 100;
  EXPECT_EQ(
      error_of([&] { analyse(strict, renamed); }),
      "c.dump:104: step 0: 1 id of the first frame is missing: 5, and 1 id is not in the first frame: 99 "
      "(--intersect drops them)");
  Frame duplicate = first;
  duplicate.id[4] = 1;
  EXPECT_EQ(error_of([&] { analyse(strict, duplicate); }), ": step 0: duplicate id 1");
  EXPECT_EQ(error_of([&] { Analysis bad(duplicate, AnalysisOptions{}); }), ": step 0: duplicate id 1");
  Frame extra = first;
  extra.id.push_back(77);
  extra.x.push_back(0);
  extra.y.push_back(0);
  extra.z.push_back(0);
  extra.radius.push_back(1);
  EXPECT_EQ(error_of([&] { analyse(strict, extra); }),
            ": step 0: 1 id is not in the first frame: 77 (--intersect drops them)");

  AnalysisOptions options;
  options.intersect = true;
  Analysis lenient(first, options);
  EXPECT_EQ(analyse(lenient, fewer).n, 18u);
  EXPECT_EQ(analyse(lenient, renamed).n, 29u);
  EXPECT_EQ(analyse(lenient, extra).n, 30u);
  // Shuffled order, same particles: exactly the same metrics as in dump order.
  Frame shuffled = first;
  std::reverse(shuffled.id.begin(), shuffled.id.end());
  std::reverse(shuffled.x.begin(), shuffled.x.end());
  std::reverse(shuffled.y.begin(), shuffled.y.end());
  std::reverse(shuffled.z.begin(), shuffled.z.end());
  const FrameMetrics a = analyse(strict, first), b = analyse(strict, shuffled);
  EXPECT_EQ(a.variance, b.variance);
  EXPECT_EQ(a.coordination_mean, b.coordination_mean);
}

TEST(Ids, SparseAndNegativeIdsAreMappedLikeDenseOnes) {
  // Ids 1..30 are looked up in a table, ids spread over a wide range (and below zero) in a hash map.
  const Frame dense = lattice_frame(30, 2, 1, 2);
  Frame sparse = dense;
  for (auto &id : sparse.id)
    id = id * 1000003 - 20000000;
  Frame dense_moved = shrunk(dense, 0.99, dense.box->lo.data(), 1), sparse_moved = dense_moved;
  sparse_moved.id = sparse.id;
  std::reverse(sparse_moved.id.begin(), sparse_moved.id.end());
  std::reverse(sparse_moved.x.begin(), sparse_moved.x.end());
  std::reverse(sparse_moved.y.begin(), sparse_moved.y.end());
  std::reverse(sparse_moved.z.begin(), sparse_moved.z.end());
  Analysis a(dense, AnalysisOptions{}), b(sparse, AnalysisOptions{});
  const FrameMetrics ma = analyse(a, dense_moved), mb = analyse(b, sparse_moved);
  EXPECT_EQ(ma.variance, mb.variance);
  EXPECT_EQ(ma.theta_mean_deg, mb.theta_mean_deg);
  EXPECT_EQ(ma.coordination_mean, mb.coordination_mean);
  Frame unknown = sparse_moved;
  unknown.id[0] = -20000000 + 5; // inside the range of the ids, not one of them
  EXPECT_EQ(error_of([&] { analyse(b, unknown); }),
            ": step 1: 1 id of the first frame is missing: 10000090, and 1 id is not in the first frame: "
            "-19999995 (--intersect drops them)");
}

TEST(Analysis, RejectsAnEmptyFirstFrameAndBoxVolumeWithoutBox) {
  Frame empty;
  empty.source = "e.dump";
  EXPECT_EQ(error_of([&] { Analysis a(empty, AnalysisOptions{}); }),
            "e.dump: step 0: the first frame has no particles");
  Frame f = four_spheres();
  f.source = "f.vtp";
  AnalysisOptions options;
  options.volume = VolumeMethod::Box;
  EXPECT_EQ(error_of([&] { Analysis a(f, options); }),
            "f.vtp: step 0: --volume box needs the box bounds, which this frame lacks");
}

TEST(Analysis, RemovingTheRotationNeedsAFreeCompact) {
  Frame f = lattice_frame(27, 2, 1, 3);
  f.source = "p.dump";
  f.box->periodic = {true, false, false};
  AnalysisOptions options;
  options.remove_rotation = true;
  EXPECT_EQ(error_of([&] { Analysis a(f, options); }),
            "p.dump: step 0: --remove-rotation needs a free compact, but the box is periodic");
  f.box->periodic = {false, false, false};
  EXPECT_EQ(Analysis(f, options).neighbours().particles(), f.size());
}

TEST(Analysis, StopsEarlyWhenTheCutoffGivesMorePairsThanTheListsHold) {
  // 100 000 particles of radius 1 within a cube of edge 100, a cutoff of 1000 radii: all ~5e9 pairs, more
  // than the 2^32 - 1 that 32-bit lists hold, projected from the first queries on every thread count.
  Frame f = lattice_frame(100000, 2, 1, 5);
  f.source = "big.dump";
  AnalysisOptions options;
  options.cutoff_factor = 1000;
  for (unsigned threads : {1u, 2u}) {
    options.threads = threads;
    const std::string error = error_of([&] { Analysis a(f, options); });
    EXPECT_TRUE(
        std::regex_match(error, std::regex("big\\.dump: step 0: about [0-9.e+]+ neighbour pairs within the "
                                           "cutoff: more than the 4294967295 the lists hold: --cutoff 1000 "
                                           "mean radii \\(1000\\) is too large")))
        << error;
  }
}

TEST(Analysis, MeasuresDoNotDependOnTheNumberOfThreads) {
  // 80000 particles (many chunks of the threaded sums, several threads for every step) that shrink and
  // move at random: the same numbers, bit for bit, on 1, 2 and 3 threads, and the mean angle of a plain
  // loop over acos.
  Frame first = lattice_frame(80000, 1.9, 1, 21);
  const auto c = centroid(first);
  Frame later = shrunk(first, 0.95, c.data(), 10);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  for (std::size_t i = 0; i < later.size(); ++i) {
    later.x[i] += jitter(rng);
    later.y[i] += jitter(rng);
    later.z[i] += jitter(rng);
  }
  std::vector<FrameMetrics> metrics;
  for (unsigned threads : {1u, 2u, 3u}) {
    AnalysisOptions options;
    options.threads = threads;
    Analysis a(first, options);
    analyse(a, first);
    metrics.push_back(analyse(a, later));
  }
  for (const FrameMetrics &m : metrics) {
    EXPECT_EQ(m.variance, metrics[0].variance);
    EXPECT_EQ(m.theta_mean_deg, metrics[0].theta_mean_deg);
    EXPECT_EQ(m.coordination_mean, metrics[0].coordination_mean);
  }
  double sum = 0;
  for (std::size_t i = 0; i < later.size(); ++i) {
    const double d[3] = {later.x[i] - first.x[i], later.y[i] - first.y[i], later.z[i] - first.z[i]};
    const double v[3] = {c[0] - first.x[i], c[1] - first.y[i], c[2] - first.z[i]};
    const double cosine =
        (d[0] * v[0] + d[1] * v[1] + d[2] * v[2]) /
        std::sqrt((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
    sum += std::acos(std::clamp(cosine, -1.0, 1.0)) * 180 / std::acos(-1.0);
  }
  EXPECT_NEAR(metrics[0].theta_mean_deg, sum / static_cast<double>(later.size()), 1e-9);
}

TEST(Analysis, MeasuresAreTheSameAtEveryLengthScaleTheReadersAccept) {
  // A shrinking, shaken packing and the same scaled by 1e50 / 1.9 (its extent ~1e50) and by 1e-50 (radius
  // 1e-50, the smallest accepted): the same measures to 1e-12, with the gyration volume (the sixth
  // power of the size in its determinant) and with the hull.
  const Frame first = lattice_frame(2000, 1.9, 1, 5);
  const auto c = centroid(first);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0, 0.05);
  Frame later = shrunk(first, 0.9, c.data(), 10);
  for (std::size_t i = 0; i < later.size(); ++i)
    later.x[i] += noise(rng), later.y[i] += noise(rng), later.z[i] += noise(rng);
  const auto scaled = [](Frame f, double s) {
    for (UninitialisedVector<double> *values : {&f.x, &f.y, &f.z, &f.radius})
      for (double &v : *values)
        v *= s;
    f.box.reset();
    return f;
  };
  for (const VolumeMethod volume : {VolumeMethod::Gyration, VolumeMethod::Hull}) {
    AnalysisOptions options;
    options.volume = volume;
    Analysis reference(first, options);
    const FrameMetrics expected = analyse(reference, later);
    ASSERT_GT(expected.densification, 0.3);
    for (const double s : {1e50 / 1.9 / 20, 1e-50}) {
      Analysis a(scaled(first, s), options);
      const FrameMetrics m = analyse(a, scaled(later, s));
      EXPECT_NEAR(m.densification, expected.densification, 1e-12) << s;
      EXPECT_NEAR(m.variance, expected.variance, 1e-12) << s;
      EXPECT_NEAR(m.theta_mean_deg, expected.theta_mean_deg, 1e-9) << s;
      EXPECT_EQ(m.coordination_mean, expected.coordination_mean) << s;
    }
  }
}

// `f` shrunk by `factor` about its centroid at step 10, each coordinate then moved by a normal deviate of
// `sigma` (seeded by `seed`).
Frame shrunk_and_shaken(const Frame &f, double factor, double sigma, unsigned seed) {
  const auto c = centroid(f);
  Frame g = shrunk(f, factor, c.data(), 10);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0, sigma);
  for (std::size_t i = 0; i < g.size(); ++i)
    g.x[i] += noise(rng), g.y[i] += noise(rng), g.z[i] += noise(rng);
  return g;
}

TEST(IdIndex, NamesTheFirstRepeatAndKeepsFirstOccurrencesOnAnyNumberOfThreads) {
  // 200000 shuffled dense ids (the table, filled on up to 3 threads): one of them written again in the
  // second half and another twice in the first, or only the last one repeating an earlier one; and the
  // same ids spread out (the hash map).
  const std::size_t n = 200000;
  std::vector<std::int64_t> ids(n);
  std::iota(ids.begin(), ids.end(), std::int64_t{1});
  std::shuffle(ids.begin(), ids.end(), std::mt19937_64(8));
  std::vector<std::uint32_t> position(n);
  for (std::size_t k = 0; k < n; ++k)
    position[k] = static_cast<std::uint32_t>(n - k);
  for (const std::int64_t scale : {1, 1000}) {
    std::vector<std::int64_t> scaled(ids);
    for (std::int64_t &id : scaled)
      id *= scale;
    for (unsigned threads : {1u, 2u, 3u}) {
      IdIndex index;
      EXPECT_FALSE(index.assign(scaled.data(), position.data(), n, threads).has_value());
      for (const std::size_t k : {std::size_t{0}, n / 2, n - 1})
        EXPECT_EQ(index.find(scaled[k]), position[k]);
      EXPECT_EQ(index.find(0), IdIndex::kAbsent);
      EXPECT_EQ(index.find(scale * (static_cast<std::int64_t>(n) + 1)), IdIndex::kAbsent);
      std::vector<std::int64_t> repeated(scaled);
      repeated[150000] = repeated[7];
      repeated[90000] = repeated[10];
      repeated[120000] = repeated[10];
      const std::optional<std::size_t> repeat = index.assign(repeated.data(), position.data(), n, threads);
      ASSERT_TRUE(repeat.has_value()) << threads << " threads";
      EXPECT_EQ(*repeat, 90000u) << threads << " threads";
      EXPECT_EQ(index.find(repeated[10]), position[10]) << threads << " threads";
      std::vector<std::int64_t> once(scaled); // one entry short of n
      once[n - 1] = once[7];
      EXPECT_EQ(index.assign(once.data(), position.data(), n, threads), std::optional<std::size_t>(n - 1))
          << threads << " threads";
      EXPECT_EQ(index.find(once[7]), position[7]) << threads << " threads";
    }
  }
}

TEST(FileIds, KeepsOnlyTheFirstOfIdsThatCountUpByOne) {
  // 200000 ids counting up from 1, from -5 and from the largest ids there are (no overflow), on 1 to 3
  // threads: only the first is kept, and same() holds for those ids alone; one id out of step anywhere
  // (first, middle, last) makes a copy, which gives back every id.
  const std::size_t n = 200000;
  for (const std::int64_t first :
       {std::int64_t{1}, std::int64_t{-5}, INT64_MAX - static_cast<std::int64_t>(n - 1)})
    for (unsigned threads : {1u, 2u, 3u}) {
      UninitialisedVector<std::int64_t> ids(n); // first + k (std::iota would overflow one past INT64_MAX)
      for (std::size_t k = 0; k < n; ++k)
        ids[k] = first + static_cast<std::int64_t>(k);
      FileIds file_ids;
      file_ids.assign(ids, threads);
      EXPECT_TRUE(file_ids.consecutive()) << first << ", " << threads << " threads";
      EXPECT_EQ(file_ids.first(), first);
      EXPECT_EQ(file_ids[n - 1], ids[n - 1]);
      EXPECT_TRUE(file_ids.same(ids, threads));
      UninitialisedVector<std::int64_t> other(ids);
      std::swap(other[n / 2], other[n / 2 + 1]);
      EXPECT_FALSE(file_ids.same(other, threads));
      EXPECT_FALSE(file_ids.same(UninitialisedVector<std::int64_t>(ids.begin(), ids.end() - 1), threads));
      for (const std::size_t k : {std::size_t{0}, n / 2, n - 1}) {
        UninitialisedVector<std::int64_t> broken(ids);
        broken[k] = 0;
        FileIds copied;
        copied.assign(broken, threads);
        EXPECT_FALSE(copied.consecutive()) << first << ", row " << k << ", " << threads << " threads";
        EXPECT_TRUE(copied.same(broken, threads));
        EXPECT_FALSE(copied.same(ids, threads));
        for (const std::size_t m : {std::size_t{0}, k, n - 1})
          EXPECT_EQ(copied[m], broken[m]);
      }
    }
}

TEST(IdIndex, ConsecutiveIdsIndexTheirPositionsInOrder) {
  UninitialisedVector<std::uint32_t> position(5);
  const std::uint32_t values[] = {4, 0, 3, 1, 2};
  std::copy(std::begin(values), std::end(values), position.begin());
  IdIndex index;
  index.assign_consecutive(-2, std::move(position));
  for (std::int64_t id = -2; id <= 2; ++id)
    EXPECT_EQ(index.find(id), values[id + 2]) << "id " << id;
  for (const std::int64_t id : {std::int64_t{-3}, std::int64_t{3}, INT64_MIN, INT64_MAX})
    EXPECT_EQ(index.find(id), IdIndex::kAbsent) << "id " << id;
}

TEST(Analysis, PerParticleFieldsDoNotDependOnTheNumberOfThreads) {
  // 80000 particles, enough for two threads in every pass of the fields: the first frame, a shrink (its
  // contacts counted over the reference neighbours) and a shake that needs a search for contacts. The
  // fields are the same, bit for bit, on 1, 2 and 3 threads; the coordination of a sample of particles is
  // counted again by brute force from the fields' own positions and radii.
  const Frame first = lattice_frame(80000, 1.9, 1, 23);
  const Frame frames[] = {first, shrunk_and_shaken(first, 0.97, 0.01, 3),
                          shrunk_and_shaken(first, 0.98, 0.5, 4)};
  const auto same_bits = [](const auto &a, const auto &b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
  };
  std::vector<std::vector<ParticleFields>> by_threads;
  for (unsigned threads : {1u, 2u, 3u}) {
    AnalysisOptions options;
    options.threads = threads;
    options.particle_fields = true;
    Analysis a(first, options);
    std::vector<ParticleFields> fields(std::size(frames));
    StepTimes times;
    for (std::size_t k = 0; k < std::size(frames); ++k) {
      const FrameMetrics m =
          k == 0 ? a.analyse_first(frames[k], &fields[k], times) : a.analyse(frames[k], &fields[k], times);
      const std::vector<int> &c = fields[k].coordination;
      EXPECT_EQ(std::accumulate(c.begin(), c.end(), 0.0) / static_cast<double>(c.size()), m.coordination_mean)
          << "frame " << k;
    }
    EXPECT_EQ(a.neighbour_searches(), 1u);
    by_threads.push_back(std::move(fields));
  }
  for (std::size_t k = 0; k < std::size(frames); ++k) {
    const ParticleFields &f = by_threads[0][k];
    for (const std::vector<ParticleFields> &other : by_threads) {
      const ParticleFields &g = other[k];
      EXPECT_TRUE(same_bits(f.id, g.id) && same_bits(f.coordination, g.coordination) && same_bits(f.x, g.x) &&
                  same_bits(f.displacement, g.displacement) && same_bits(f.theta_deg, g.theta_deg) &&
                  same_bits(f.distance_change, g.distance_change))
          << "frame " << k;
    }
    int touching = 0;
    for (std::size_t i = 0; i < f.x.size(); i += 397) {
      int contacts = 0;
      for (std::size_t j = 0; j < f.x.size(); ++j) {
        const double d[3] = {f.x[j] - f.x[i], f.y[j] - f.y[i], f.z[j] - f.z[i]};
        const double reach = f.radius[i] + f.radius[j];
        contacts += j != i && d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < reach * reach;
      }
      EXPECT_EQ(f.coordination[i], contacts) << "frame " << k << ", particle " << i;
      touching += contacts;
    }
    EXPECT_GT(touching, 0) << "frame " << k;
  }
}

// `f` without its last `count` particles.
Frame without_last(Frame f, std::size_t count) {
  const std::size_t kept = f.size() - count;
  for (auto *column : {&f.x, &f.y, &f.z, &f.radius})
    column->resize(kept);
  f.id.resize(kept);
  f.type.resize(std::min(f.type.size(), kept));
  return f;
}

TEST(Analysis, MeasuresAndFieldsDoNotDependOnTheOrderOfTheParticles) {
  // A lattice compact, shrunk and shaken, in lattice order; then the same frames with the particles in a
  // random order (as LIGGGHTS numbers inserted particles), and with a later frame in yet another order.
  const Frame first = lattice_frame(3000, 1.9, 1, 23);
  const Frame later = shrunk_and_shaken(first, 0.96, 0.1, 6);
  std::mt19937_64 rng(6);
  std::vector<std::size_t> shuffle(first.size()), other(first.size());
  std::iota(shuffle.begin(), shuffle.end(), 0);
  std::iota(other.begin(), other.end(), 0);
  std::shuffle(shuffle.begin(), shuffle.end(), rng);
  std::shuffle(other.begin(), other.end(), rng);
  AnalysisOptions options;
  options.particle_fields = true;
  const auto run = [&](const Frame &f0, const Frame &f1, ParticleFields &fields) {
    Analysis a(f0, options);
    StepTimes times;
    a.analyse(f0, &fields, times);
    return a.analyse(f1, &fields, times);
  };
  ParticleFields in_order, shuffled, mixed;
  const FrameMetrics m = run(first, later, in_order);
  const FrameMetrics s = run(reordered(first, shuffle), reordered(later, shuffle), shuffled);
  const FrameMetrics x = run(reordered(first, shuffle), reordered(later, other), mixed);
  EXPECT_GT(m.variance, 0);
  EXPECT_GT(m.coordination_mean, 0);
  for (const FrameMetrics &r : {s, x}) {
    EXPECT_NEAR(r.variance, m.variance, 1e-13 * m.variance);
    EXPECT_NEAR(r.theta_mean_deg, m.theta_mean_deg, 1e-11);
    EXPECT_EQ(r.coordination_mean, m.coordination_mean);
    EXPECT_NEAR(r.densification, m.densification, 1e-12);
  }
  // An outlier far along x makes the points too sparse for the search's grid, not for cubes of r_c, which
  // then give the reference's order (the kd-tree finds the pairs).
  const auto with_outlier = [](const Frame &f) {
    Frame g = f;
    g.resize(f.size() + 1);
    g.id.back() = -1;
    g.x.back() = 500;
    g.y.back() = g.z.back() = 0;
    g.radius.back() = 1;
    return g;
  };
  ParticleFields outlier_in_order, outlier_shuffled;
  const FrameMetrics o = run(with_outlier(first), with_outlier(later), outlier_in_order);
  const FrameMetrics os =
      run(with_outlier(reordered(first, shuffle)), with_outlier(reordered(later, shuffle)), outlier_shuffled);
  EXPECT_EQ(o.n, first.size() + 1);
  EXPECT_NEAR(o.variance, m.variance, 1e-13 * m.variance);
  EXPECT_NEAR(os.variance, o.variance, 1e-13 * o.variance);
  EXPECT_NEAR(os.theta_mean_deg, o.theta_mean_deg, 1e-11);
  EXPECT_EQ(os.coordination_mean, o.coordination_mean);
  // Radii that change (here grow, so that more spheres touch) are read from the frame.
  Frame grown = later;
  for (double &r : grown.radius)
    r *= 1.05;
  ParticleFields grown_in_order, grown_shuffled;
  const FrameMetrics g = run(first, grown, grown_in_order);
  const FrameMetrics gs = run(reordered(first, shuffle), reordered(grown, shuffle), grown_shuffled);
  EXPECT_GT(g.coordination_mean, m.coordination_mean);
  EXPECT_EQ(g.coordination_mean, brute_force_coordination(grown));
  EXPECT_EQ(gs.coordination_mean, g.coordination_mean);
  for (std::size_t k = 0; k < first.size(); ++k) {
    ASSERT_EQ(grown_shuffled.radius[k], grown.radius[shuffle[k]]);
    EXPECT_EQ(grown_shuffled.coordination[k], grown_in_order.coordination[shuffle[k]]);
  }
  // Unequal radii, kept in the later frame (the reference's are used) or with one of them changed (the
  // frame's are), the frames in the same random order.
  Frame sizes = first, sizes_later = later;
  for (std::size_t k = 0; k < first.size(); ++k)
    sizes.radius[k] = sizes_later.radius[k] = 0.9 + 0.1 * static_cast<double>(k % 3);
  Frame one_grown = sizes_later;
  one_grown.radius[7] = 1.6;
  ASSERT_GT(brute_force_coordination(one_grown), brute_force_coordination(sizes_later));
  for (const Frame *f : {&sizes_later, &one_grown}) {
    ParticleFields fields;
    EXPECT_EQ(run(reordered(sizes, shuffle), reordered(*f, shuffle), fields).coordination_mean,
              brute_force_coordination(*f));
  }
  // With --intersect, particles missing from the later frame (in another order) are left out of the fields,
  // the others stay in the first frame's order.
  options.intersect = true;
  const std::size_t kept = first.size() - 100;
  const Frame fewer = without_last(reordered(later, other), 100);
  ParticleFields partial;
  run(reordered(first, shuffle), fewer, partial);
  std::vector<bool> present(first.size(), false);
  for (std::size_t k = 0; k < kept; ++k)
    present[other[k]] = true;
  std::vector<std::int64_t> expected_ids;
  for (std::size_t k = 0; k < first.size(); ++k)
    if (present[shuffle[k]])
      expected_ids.push_back(first.id[shuffle[k]]);
  EXPECT_EQ(partial.id, expected_ids);
  EXPECT_EQ(partial.x.size(), kept);
  options.intersect = false;
  // Fields come in the first frame's order, whatever the order of the later frame.
  for (const ParticleFields *f : {&shuffled, &mixed})
    for (std::size_t k = 0; k < first.size(); ++k) {
      const std::size_t i = shuffle[k];
      ASSERT_EQ(f->id[k], first.id[i]);
      EXPECT_EQ(f->x[k], later.x[i]);
      EXPECT_EQ(f->coordination[k], in_order.coordination[i]);
      EXPECT_NEAR(f->distance_change[k], in_order.distance_change[i], 1e-12);
      EXPECT_NEAR(f->theta_deg[k], in_order.theta_deg[i], 1e-9);
      EXPECT_EQ(f->displacement[3 * k + 1], in_order.displacement[3 * i + 1]);
    }
}

TEST(Analysis, VectorAndOneByOnePairSumsAgree) {
  // The pass over the pairs 4 at a time (AVX2) against the portable loop (SINTER_POST_SCALAR): a frame in
  // the first frame's order, and one shuffled with particles missing (--intersect), so that the positions
  // are looked up through the slots and absent ones left out. Distances are the same, only their sums are
  // added in another order.
  if (!avx2_enabled())
    GTEST_SKIP() << "no AVX2 here";
  const Frame first = lattice_frame(4000, 1.95, 1, 31);
  const Frame later = shrunk_and_shaken(first, 0.97, 0.05, 9);
  std::mt19937_64 rng(9);
  std::vector<std::size_t> shuffle(first.size());
  std::iota(shuffle.begin(), shuffle.end(), 0);
  std::shuffle(shuffle.begin(), shuffle.end(), rng);
  const std::size_t kept = first.size() - 400;
  const Frame fewer = without_last(reordered(later, shuffle), 400);
  AnalysisOptions options;
  options.intersect = true;
  const auto run = [&] {
    Analysis a(first, options);
    StepTimes times;
    return std::array<FrameMetrics, 3>{a.analyse_first(first, nullptr, times),
                                       a.analyse(later, nullptr, times), a.analyse(fewer, nullptr, times)};
  };
  const auto vector = run();
  ::setenv("SINTER_POST_SCALAR", "1", 1);
  const auto scalar = run();
  ::unsetenv("SINTER_POST_SCALAR");
  for (std::size_t f = 0; f < vector.size(); ++f) {
    EXPECT_GT(vector[f].variance, 0) << f;
    EXPECT_NEAR(vector[f].variance, scalar[f].variance, 1e-13 * scalar[f].variance) << f;
    EXPECT_EQ(vector[f].coordination_mean, scalar[f].coordination_mean) << f;
    EXPECT_EQ(vector[f].n, scalar[f].n) << f;
  }
  EXPECT_EQ(vector[2].n, kept);
  EXPECT_NE(vector[1].variance, vector[2].variance);
}

// Equal, or both NaN.
bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }
bool same(const std::vector<double> &a, const std::vector<double> &b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](double u, double v) { return same(u, v); });
}

TEST(Analysis, AnalyseFirstGivesWhatAnalyseGivesForTheFirstFrame) {
  // The shortcut of the first frame against the full analysis of it, bit for bit, in a free compact in
  // random order (with and without fields, --remove-rotation, hull volume, raw variance), a periodic
  // triclinic box, and unequal spheres whose contact range exceeds r_c (the contacts are searched); then
  // a later frame gives the same on both.
  std::mt19937_64 rng(14);
  Frame lattice = lattice_frame(3000, 1.9, 1, 29);
  std::vector<std::size_t> shuffle(lattice.size());
  std::iota(shuffle.begin(), shuffle.end(), 0);
  std::shuffle(shuffle.begin(), shuffle.end(), rng);
  const Frame shuffled = reordered(lattice, shuffle);
  Frame unequal_radii = shuffled;
  std::uniform_real_distribution<double> radius(0.6, 2.4); // 2 R_max > r_c = 3 R_mean
  for (double &r : unequal_radii.radius)
    r = radius(rng);
  const Frame periodic = random_in_tilted_box(2000, 2.5, rng), &unequal = unequal_radii;
  struct Case {
    const Frame *frame;
    AnalysisOptions options;
  };
  std::vector<Case> cases;
  for (const Frame *f : {&shuffled, &unequal, &periodic}) {
    for (const bool with_fields : {false, true}) {
      AnalysisOptions o;
      o.particle_fields = with_fields;
      cases.push_back({f, o});
    }
  }
  AnalysisOptions other;
  other.remove_rotation = true;
  other.volume = VolumeMethod::Hull;
  other.raw_variance = true;
  other.particle_fields = true;
  cases.push_back({&shuffled, other});
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const Frame &f = *cases[c].frame;
    Frame moved = f;
    moved.step = 5;
    std::normal_distribution<double> noise(0, 0.05);
    for (std::size_t i = 0; i < moved.size(); ++i)
      moved.x[i] += noise(rng), moved.y[i] += noise(rng), moved.z[i] += noise(rng);
    const Frame &later = moved;
    Analysis shortcut(f, cases[c].options), full(f, cases[c].options);
    for (const Frame *g : {&f, &later}) {
      ParticleFields fa, fb;
      StepTimes times;
      ParticleFields *pa = cases[c].options.particle_fields ? &fa : nullptr;
      ParticleFields *pb = cases[c].options.particle_fields ? &fb : nullptr;
      const FrameMetrics a = g == &f ? shortcut.analyse_first(f, pa, times) : shortcut.analyse(*g, pa, times);
      const FrameMetrics b = full.analyse(*g, pb, times);
      EXPECT_EQ(a.step, b.step) << c;
      EXPECT_EQ(a.n, b.n) << c;
      EXPECT_TRUE(same(a.densification, b.densification))
          << c << ": " << a.densification << " " << b.densification;
      EXPECT_TRUE(same(a.variance, b.variance)) << c << ": " << a.variance << " " << b.variance;
      EXPECT_TRUE(same(a.theta_mean_deg, b.theta_mean_deg)) << c;
      EXPECT_TRUE(same(a.coordination_mean, b.coordination_mean)) << c;
      EXPECT_GT(b.coordination_mean, 0) << c;
      EXPECT_EQ(fa.id, fb.id) << c;
      EXPECT_EQ(fa.coordination, fb.coordination) << c;
      EXPECT_TRUE(same(fa.x, fb.x) && same(fa.radius, fb.radius) && same(fa.displacement, fb.displacement) &&
                  same(fa.theta_deg, fb.theta_deg) && same(fa.distance_change, fb.distance_change))
          << c;
    }
    EXPECT_EQ(shortcut.neighbour_searches(), full.neighbour_searches()) << c;
    if (&f == &unequal) {
      EXPECT_GE(shortcut.neighbour_searches(), 1u) << c;
    }
  }
}

// Points in an order, each array with kSortedPadding more.
struct SortedPoints {
  std::vector<double> x, y, z;
  Points points() const { return {x.data(), y.data(), z.data(), x.size() - kSortedPadding}; }
};

// The points of `f` in the order `order`.
SortedPoints sorted_points(const Frame &f, const std::vector<std::uint32_t> &order) {
  SortedPoints s;
  for (const std::uint32_t i : order) {
    s.x.push_back(f.x[i]);
    s.y.push_back(f.y[i]);
    s.z.push_back(f.z[i]);
  }
  for (std::vector<double> *v : {&s.x, &s.y, &s.z})
    v->resize(v->size() + kSortedPadding, 7.0); // padding near the points, to be ignored
  return s;
}

// search_cells with what it writes: the points in the order of the cells and the slot of each point.
struct SearchCells {
  std::optional<Binning> cells;
  SortedPoints sorted;
  std::vector<std::uint32_t> slot;
};
SearchCells search_cells_of(const Points &points, double cutoff, unsigned threads) {
  SearchCells s;
  for (std::vector<double> *v : {&s.sorted.x, &s.sorted.y, &s.sorted.z})
    v->assign(points.n + kSortedPadding, 7.0);
  s.slot.assign(points.n, 0);
  s.cells = search_cells(points, cutoff, threads,
                         {s.sorted.x.data(), s.sorted.y.data(), s.sorted.z.data(), s.slot.data()});
  return s;
}

// The order of the points by the search's cells, the identity without cells; the coordinates and slots
// that search_cells writes are checked against it.
std::vector<std::uint32_t> order_of(const Points &points, double cutoff, unsigned threads) {
  const SearchCells s = search_cells_of(points, cutoff, threads);
  std::vector<std::uint32_t> order(points.n);
  if (!s.cells) {
    std::iota(order.begin(), order.end(), 0u);
    return order;
  }
  order.assign(s.cells->point.begin(), s.cells->point.end());
  std::size_t k = 0;
  while (k < points.n && s.slot[order[k]] == k && s.sorted.x[k] == points.x[order[k]] &&
         s.sorted.y[k] == points.y[order[k]] && s.sorted.z[k] == points.z[order[k]])
    ++k;
  EXPECT_EQ(k, points.n) << "the first slot whose point or coordinates differ";
  return order;
}

TEST(Neighbours, SearchCellsOrderThePointsByCellAndKeepCellsTogether) {
  // With the cutoff 1, cells of 1/4 along x and 1 across from the origin (a point there fixes the grid);
  // the points lie away from their faces, so that the cell of each is known whatever margin the binning
  // adds to the edges.
  std::mt19937_64 rng(8);
  std::uniform_int_distribution<int> cell(0, 9);
  std::uniform_real_distribution<double> inside(0.05, 0.95);
  Frame f;
  f.resize(5000);
  f.x[0] = f.y[0] = f.z[0] = 0;
  for (std::size_t i = 1; i < f.size(); ++i)
    f.x[i] = (cell(rng) + inside(rng)) / 4, f.y[i] = cell(rng) + inside(rng),
    f.z[i] = cell(rng) + inside(rng);
  const Points points{f.x.data(), f.y.data(), f.z.data(), f.size()};
  const std::optional<Binning> cells = search_cells_of(points, 1, 2).cells;
  ASSERT_TRUE(cells);
  const std::vector<std::uint32_t> order = order_of(points, 1, 2);
  ASSERT_TRUE(std::equal(order.begin(), order.end(), cells->point.begin(), cells->point.end()));
  std::vector<std::uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::uint32_t k = 0; k < sorted.size(); ++k)
    ASSERT_EQ(sorted[k], k);
  // Row-major cells: their keys never decrease along the order, and within a cell the indices increase.
  const auto key = [&](std::uint32_t i) {
    return std::array<long, 3>{static_cast<long>(std::floor(f.z[i])), static_cast<long>(std::floor(f.y[i])),
                               static_cast<long>(std::floor(4 * f.x[i]))};
  };
  for (std::size_t k = 1; k < order.size(); ++k) {
    ASSERT_LE(key(order[k - 1]), key(order[k])) << k;
    if (key(order[k - 1]) == key(order[k])) {
      EXPECT_LT(order[k - 1], order[k]);
    }
  }
  // Each cell's slots start where the points of the cells before it end.
  ASSERT_EQ(cells->start.size(),
            static_cast<std::size_t>(cells->dims[0] * cells->dims[1] * cells->dims[2]) + 1);
  for (std::size_t c = 0; c + 1 < cells->start.size(); ++c)
    for (std::uint32_t slot = cells->start[c]; slot < cells->start[c + 1]; ++slot) {
      const std::uint32_t i = order[slot];
      const double r[3] = {f.x[i], f.y[i], f.z[i]};
      ASSERT_EQ(cells->cell_of(r), static_cast<std::ptrdiff_t>(c)) << slot;
    }
  // A far outlier leaves too few points per cell: no cells.
  f.x.push_back(1e9), f.y.push_back(0), f.z.push_back(0);
  EXPECT_FALSE(search_cells_of({f.x.data(), f.y.data(), f.z.data(), f.x.size()}, 1, 2).cells);
}

TEST(Neighbours, SortedPointsGiveTheListsOfTheSearchOfThosePoints) {
  // find_sorted_neighbours with the cells of the original points: the lists find_neighbours makes of the
  // sorted points, entry by entry, for uniform, lattice and clustered points.
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int shape = 0; shape < 3; ++shape)
    for (const double cutoff : {0.1, 0.35}) {
      Frame f;
      f.resize(4000);
      for (std::size_t i = 0; i < f.size(); ++i) {
        const double spread = shape == 2 && i % 2 ? 0.05 : 1;
        f.x[i] = shape == 1 ? cutoff * static_cast<double>(i % 16) : spread * u(rng);
        f.y[i] = shape == 1 ? cutoff * static_cast<double>(i / 16 % 16) : spread * u(rng);
        f.z[i] = shape == 1 ? cutoff * static_cast<double>(i / 256) : spread * u(rng);
      }
      const Points original{f.x.data(), f.y.data(), f.z.data(), f.size()};
      const SortedPoints s = sorted_points(f, order_of(original, cutoff, 2));
      const NeighbourLists expected = find_neighbours(s.points(), nullptr, cutoff, 2);
      EXPECT_GT(expected.pairs(), f.size() / 2);
      for (unsigned threads : {1u, 2u}) {
        std::optional<Binning> cells = search_cells_of(original, cutoff, threads).cells;
        ASSERT_TRUE(cells);
        cells->point = {}; // not needed by the search
        const NeighbourLists lists = find_sorted_neighbours(s.points(), std::move(*cells), cutoff, threads);
        EXPECT_EQ(lists.first, expected.first) << shape << " " << cutoff << " " << threads;
        EXPECT_EQ(lists.neighbour, expected.neighbour) << shape << " " << cutoff << " " << threads;
      }
    }
}

TEST(Neighbours, BinningIsAStableSortByCellOnAnyNumberOfThreads) {
  // Binning::make against std::stable_sort by cell (the order, the cells' first slots, the coordinates
  // and slots written) on 1, 2, 3 and 5 threads, for points spread evenly, all in one cell, nearly all in
  // the last or in the first cell, ~8 cells per point (buckets of many cells), two clusters, a line and 5
  // points. (Found by a review.)
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  struct Case {
    const char *what;
    std::size_t n;
    double edge[3];
    std::function<std::array<double, 3>(std::size_t)> point;
  };
  const std::size_t n = 150000;
  const Case cases[] = {
      {"even",
       n,
       {0.25, 1, 1},
       [&](std::size_t) {
         return std::array{30 * u(rng), 30 * u(rng), 30 * u(rng)};
       }},
      {"one cell",
       n,
       {0.25, 1, 1},
       [&](std::size_t) {
         return std::array{1.0, 2.0, 3.0};
       }},
      {"last cell",
       n,
       {0.25, 1, 1},
       [&](std::size_t k) {
         return k % 100 == 0 ? std::array{30 * u(rng), 30 * u(rng), 30 * u(rng)}
                             : std::array{30.0, 30.0, 30.0};
       }},
      {"first cell",
       n,
       {0.25, 1, 1},
       [&](std::size_t k) {
         return k % 50 == 7 ? std::array{30 * u(rng), 30 * u(rng), 30 * u(rng)} : std::array{0.0, 0.0, 0.0};
       }},
      {"sparse",
       n,
       {1, 1, 1},
       [&](std::size_t) {
         return std::array{105 * u(rng), 105 * u(rng), 105 * u(rng)};
       }},
      {"two clusters",
       n,
       {1, 1, 1},
       [&](std::size_t k) {
         const double o = k < n / 2 ? 0 : 50;
         return std::array{o + u(rng), o + u(rng), o + u(rng)};
       }},
      {"line",
       n,
       {1, 1, 1},
       [&](std::size_t) {
         return std::array{0.0, 0.0, 1000 * u(rng)};
       }},
      {"five", 5, {0.25, 1, 1}, [&](std::size_t) {
         return std::array{u(rng), u(rng), u(rng)};
       }}};
  for (const Case &c : cases) {
    std::vector<double> x(c.n), y(c.n), z(c.n);
    for (std::size_t k = 0; k < c.n; ++k)
      std::tie(x[k], y[k], z[k]) = std::tuple_cat(c.point(k));
    const Points p{x.data(), y.data(), z.data(), c.n};
    for (unsigned threads : {1u, 2u, 3u, 5u}) {
      std::vector<double> sx(c.n, -1), sy(c.n, -1), sz(c.n, -1);
      std::vector<std::uint32_t> slot(c.n, UINT32_MAX);
      const std::optional<Binning> b =
          Binning::make(p, c.edge, threads, {sx.data(), sy.data(), sz.data(), slot.data()});
      ASSERT_TRUE(b) << c.what;
      std::vector<std::ptrdiff_t> cell(c.n);
      for (std::size_t k = 0; k < c.n; ++k) {
        const double r[3] = {x[k], y[k], z[k]};
        cell[k] = b->cell_of(r);
      }
      std::vector<std::uint32_t> order(c.n);
      std::iota(order.begin(), order.end(), 0u);
      std::stable_sort(order.begin(), order.end(),
                       [&](std::uint32_t i, std::uint32_t j) { return cell[i] < cell[j]; });
      ASSERT_TRUE(std::equal(order.begin(), order.end(), b->point.begin(), b->point.end()))
          << c.what << ", " << threads << " threads";
      std::size_t s = 0;
      for (std::size_t k = 0; k + 1 < b->start.size(); ++k) {
        ASSERT_EQ(b->start[k], s) << c.what << ", cell " << k << ", " << threads << " threads";
        while (s < c.n && cell[order[s]] == static_cast<std::ptrdiff_t>(k))
          ++s;
      }
      ASSERT_EQ(s, c.n) << c.what;
      ASSERT_EQ(b->start.back(), c.n) << c.what;
      for (std::size_t k = 0; k < c.n; ++k) {
        ASSERT_EQ(slot[order[k]], k) << c.what;
        ASSERT_TRUE(sx[k] == x[order[k]] && sy[k] == y[order[k]] && sz[k] == z[order[k]])
            << c.what << " " << k;
      }
    }
  }
}

TEST(Neighbours, TheEarlyStopKeepsPairsThatFitOnAnyNumberOfThreads) {
  // 13 000 points within one cutoff, first in the cells' order, then a 100^3 lattice wider than the
  // cutoff: 8.4e7 pairs, far below the 2^32 - 1 the lists hold. Projected from the first queries of each
  // thread they once seemed 9.2e9 on 2 threads and more. (Found by a review.)
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 0.8);
  std::vector<double> x, y, z;
  for (int k = 0; k < 13000; ++k)
    x.push_back(u(rng)), y.push_back(u(rng)), z.push_back(u(rng) - 3);
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j)
      for (int l = 0; l < 100; ++l)
        x.push_back(1.6 * i), y.push_back(1.6 * j), z.push_back(1.6 * l);
  const Points points{x.data(), y.data(), z.data(), x.size()};
  for (unsigned threads : {1u, 2u, 5u})
    EXPECT_EQ(find_neighbours(points, nullptr, 1.5, threads).pairs(), std::size_t{13000} * 12999 / 2)
        << threads << " threads";
}

TEST(Neighbours, ListsAndSpatialOrderDoNotDependOnTheNumberOfThreads) {
  // Enough points (2^18) for every threaded step to run on several threads: the same order and the same
  // lists, entry by entry, on 1, 2 and 5 threads, in a free and in a periodic box, and for the points in
  // the order of the cells.
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(0, 60);
  Frame f;
  f.resize(std::size_t{1} << 18);
  for (std::size_t i = 0; i < f.size(); ++i)
    f.x[i] = u(rng), f.y[i] = u(rng), f.z[i] = u(rng);
  Box periodic;
  periodic.hi = {60, 60, 60};
  periodic.periodic = {true, true, true};
  const Points points{f.x.data(), f.y.data(), f.z.data(), f.size()};
  const auto order = order_of(points, 1.5, 1);
  const SortedPoints s = sorted_points(f, order);
  const auto sorted_lists = [&](unsigned threads) {
    return find_sorted_neighbours(s.points(), search_cells_of(points, 1.5, threads).cells.value(), 1.5,
                                  threads);
  };
  const NeighbourLists sorted = sorted_lists(1);
  for (const Box *box : {static_cast<const Box *>(nullptr), static_cast<const Box *>(&periodic)}) {
    const NeighbourLists lists = find_neighbours(points, box, 1.5, 1);
    EXPECT_GT(lists.pairs(), 2 * f.size());
    for (unsigned threads : {2u, 5u}) {
      EXPECT_EQ(order_of(points, 1.5, threads), order) << threads;
      const NeighbourLists other = find_neighbours(points, box, 1.5, threads);
      EXPECT_EQ(other.first, lists.first) << threads;
      EXPECT_EQ(other.neighbour, lists.neighbour) << threads;
    }
  }
  for (unsigned threads : {2u, 5u}) {
    const NeighbourLists other = sorted_lists(threads);
    EXPECT_EQ(other.first, sorted.first) << threads;
    EXPECT_EQ(other.neighbour, sorted.neighbour) << threads;
  }
}

} // namespace
} // namespace sinter::test
