// The fully implicit (quasi-static) solver of contact_models/quasi_static_solver.h: the dashpot
// operator against an independent dense assembly, the solution against Gaussian elimination, the
// massless two-sphere limit of Eq. (2a), and momentum conservation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "quasi_static_solver.h"

namespace {

using namespace sintering;

const SolverComm kSerial{[](double *) {}, [](double *) {}, [](double x) { return x; }};

std::vector<DashpotContact> randomContacts(int particles, int count, unsigned seed, bool with_wall) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), positive(0.5, 2.0);
  std::vector<DashpotContact> contacts;
  for (int k = 0; k < count; ++k) {
    DashpotContact c{};
    c.i = k % particles;
    c.j = (with_wall && k == count - 1) ? -1 : (k + 1 + k / particles) % particles;
    double n[3] = {unit(rng), unit(rng), unit(rng)};
    const double norm = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int d = 0; d < 3; ++d)
      c.normal[d] = n[d] / norm;
    c.lever = positive(rng);
    c.normalDashpot = 10.0 * positive(rng);
    c.tangentialDashpot = positive(rng);
    c.attraction = positive(rng);
    contacts.push_back(c);
  }
  return contacts;
}

// Dissipation c_n vn^2 + eta c_t |s|^2 of the velocities p, computed from the definitions.
double dissipation(const std::vector<DashpotContact> &contacts, const std::vector<double> &p) {
  double sum = 0.0;
  for (const DashpotContact &c : contacts) {
    double rel[3], spin[3];
    for (int d = 0; d < 3; ++d) {
      rel[d] = p[6 * c.i + d] - (c.j >= 0 ? p[6 * c.j + d] : 0.0);
      spin[d] = p[6 * c.i + 3 + d] + (c.j >= 0 ? p[6 * c.j + 3 + d] : 0.0);
    }
    const double vn = rel[0] * c.normal[0] + rel[1] * c.normal[1] + rel[2] * c.normal[2];
    const double wxn[3] = {spin[1] * c.normal[2] - spin[2] * c.normal[1],
                           spin[2] * c.normal[0] - spin[0] * c.normal[2],
                           spin[0] * c.normal[1] - spin[1] * c.normal[0]};
    double s2 = 0.0;
    for (int d = 0; d < 3; ++d) {
      const double s = rel[d] - vn * c.normal[d] - c.lever * wxn[d];
      s2 += s * s;
    }
    sum += c.normalDashpot * vn * vn + c.tangentialDashpot * s2;
  }
  return sum;
}

std::vector<double> product(const std::vector<DashpotContact> &contacts, const std::vector<double> &p) {
  std::vector<double> y(p.size(), 0.0);
  addDashpotProduct(contacts, p.data(), y.data());
  return y;
}

double dot(const std::vector<double> &a, const std::vector<double> &b) {
  double s = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k)
    s += a[k] * b[k];
  return s;
}

TEST(DashpotOperator, SymmetricAndEqualToTheDissipation) {
  const int particles = 5;
  const auto contacts = randomContacts(particles, 9, 12345u, true);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<double> p(6 * particles), q(6 * particles);
  for (auto &v : p)
    v = unit(rng);
  for (auto &v : q)
    v = unit(rng);
  // p.Cq = q.Cp, and p.Cp = 2 x (dissipation / 2) from the definitions of vn and s.
  EXPECT_NEAR(dot(p, product(contacts, q)), dot(q, product(contacts, p)), 1e-12);
  EXPECT_NEAR(dot(p, product(contacts, p)), dissipation(contacts, p), 1e-12);
  EXPECT_GT(dissipation(contacts, p), 0.0);
  // The diagonal is e_k . C e_k.
  std::vector<double> diagonal(6 * particles, 0.0);
  addDashpotDiagonal(contacts, diagonal.data());
  for (int k = 0; k < 6 * particles; ++k) {
    std::vector<double> e(6 * particles, 0.0);
    e[k] = 1.0;
    EXPECT_NEAR(diagonal[k], product(contacts, e)[k], 1e-12) << "row " << k;
  }
}

// Dense assembly of M/dt + C, column by column, and Gaussian elimination with partial pivoting.
std::vector<double> denseSolve(const std::vector<DashpotContact> &contacts,
                               const std::vector<double> &mass_over_dt, const std::vector<double> &rhs) {
  const int n = static_cast<int>(rhs.size());
  std::vector<std::vector<double>> a(n, std::vector<double>(n + 1, 0.0));
  for (int col = 0; col < n; ++col) {
    std::vector<double> e(n, 0.0);
    e[col] = 1.0;
    const auto y = product(contacts, e);
    for (int row = 0; row < n; ++row)
      a[row][col] = y[row] + (row == col ? mass_over_dt[row] : 0.0);
  }
  for (int row = 0; row < n; ++row)
    a[row][n] = rhs[row];
  for (int col = 0; col < n; ++col) {
    int pivot = col;
    for (int row = col + 1; row < n; ++row)
      if (std::fabs(a[row][col]) > std::fabs(a[pivot][col]))
        pivot = row;
    std::swap(a[col], a[pivot]);
    for (int row = col + 1; row < n; ++row) {
      const double f = a[row][col] / a[col][col];
      for (int k = col; k <= n; ++k)
        a[row][k] -= f * a[col][k];
    }
  }
  std::vector<double> x(n, 0.0);
  for (int row = n - 1; row >= 0; --row) {
    double s = a[row][n];
    for (int k = row + 1; k < n; ++k)
      s -= a[row][k] * x[k];
    x[row] = s / a[row][row];
  }
  return x;
}

TEST(QuasiStaticSolver, MatchesGaussianElimination) {
  const int particles = 6;
  const auto contacts = randomContacts(particles, 11, 99u, true);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), positive(0.1, 1.0);
  std::vector<double> mass_over_dt(6 * particles), v_old(6 * particles);
  for (auto &m : mass_over_dt)
    m = positive(rng);
  for (auto &v : v_old)
    v = unit(rng);
  std::vector<double> rhs(6 * particles, 0.0);
  addSinteringForces(contacts, rhs.data());
  for (int k = 0; k < 6 * particles; ++k)
    rhs[k] += mass_over_dt[k] * v_old[k];
  const auto expected = denseSolve(contacts, mass_over_dt, rhs);

  for (Preconditioner preconditioner : {Preconditioner::Mass, Preconditioner::Jacobi}) {
    std::vector<double> v = v_old;
    SolverSettings settings;
    settings.tolerance = 1e-12;
    settings.preconditioner = preconditioner;
    const SolverResult result = solveQuasiStatic(contacts, mass_over_dt, v, particles, settings, kSerial);
    EXPECT_TRUE(result.converged);
    EXPECT_LE(result.iterations, 2 * 6 * particles); // n in exact arithmetic; round-off costs some more
    for (int k = 0; k < 6 * particles; ++k)
      EXPECT_NEAR(v[k], expected[k], 1e-9 * (1.0 + std::fabs(expected[k])));
  }
}

TEST(QuasiStaticSolver, TwoSpheresReachTheMasslessApproachVelocity) {
  // Eq. (2a) with N = 0: vn = -F_s / c_n, shared by the two spheres in inverse proportion to their masses.
  DashpotContact c{0, 1, {1.0, 0.0, 0.0}, 1.0, 4.0e4, 0.0, 2.0};
  const double m1 = 1e-9, m2 = 3e-9, dt = 10.0;
  std::vector<double> mass_over_dt = {m1 / dt, m1 / dt, m1 / dt, m1 / dt, m1 / dt, m1 / dt,
                                      m2 / dt, m2 / dt, m2 / dt, m2 / dt, m2 / dt, m2 / dt};
  std::vector<double> v(12, 0.0);
  const SolverResult result = solveQuasiStatic({c}, mass_over_dt, v, 2, SolverSettings{}, kSerial);
  EXPECT_TRUE(result.converged);
  const double vn = v[0] - v[6];
  EXPECT_NEAR(vn, -c.attraction / c.normalDashpot, 1e-9 * c.attraction / c.normalDashpot);
  // The mass preconditioner keeps the momentum of the undamped translation at zero.
  EXPECT_NEAR(m1 * v[0] + m2 * v[6], 0.0, 1e-9 * m1 * std::fabs(v[0]))
      << v[0] << " " << v[6] << " iterations " << result.iterations;
}

TEST(QuasiStaticSolver, ConservesMomentumAndKeepsRigidMotion) {
  const int particles = 8;
  auto contacts = randomContacts(particles, 14, 2024u, false);
  std::vector<double> mass_over_dt(6 * particles), v(6 * particles, 0.0);
  for (int p = 0; p < particles; ++p)
    for (int d = 0; d < 6; ++d)
      mass_over_dt[6 * p + d] = 1e-6 * (1.0 + p);
  // A common translation, which no dashpot resists.
  for (int p = 0; p < particles; ++p)
    v[6 * p + 1] = 0.25;
  double momentum_before[3] = {0, 0, 0};
  for (int p = 0; p < particles; ++p)
    for (int d = 0; d < 3; ++d)
      momentum_before[d] += mass_over_dt[6 * p + d] * v[6 * p + d];
  SolverSettings settings;
  settings.tolerance = 1e-12;
  settings.maxIterations = 5000;
  const SolverResult result = solveQuasiStatic(contacts, mass_over_dt, v, particles, settings, kSerial);
  EXPECT_TRUE(result.converged) << result.residual;
  for (int d = 0; d < 3; ++d) {
    double momentum = 0.0;
    for (int p = 0; p < particles; ++p)
      momentum += mass_over_dt[6 * p + d] * v[6 * p + d];
    EXPECT_NEAR(momentum, momentum_before[d], 1e-9 * (std::fabs(momentum_before[d]) + 1e-6)) << "axis " << d;
  }
}

} // namespace
