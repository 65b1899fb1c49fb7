// Fully implicit (backward Euler) velocities of a packing under the sintering law:
//   (M/dt + C) v_new = M v/dt + F_s(x)
// for the velocities and angular velocities of all particles (6 unknowns per particle, at 6 k),
// C the dashpot matrix of Eqs. (2a)-(2b) summed over the contacts, F_s the sintering forces.
// Jacobi- or mass-preconditioned conjugate gradients over the contact list.
// Plain C++: the parallel parts (ghost exchange, global sums) are supplied by the caller.
#ifndef QUASI_STATIC_SOLVER_H
#define QUASI_STATIC_SOLVER_H

#include <functional>
#include <vector>

namespace sintering {

inline constexpr int kDofsPerParticle = 6; // vx vy vz wx wy wz

// One sintering contact between particles i and j (j may be a ghost copy or, with j < 0, a wall
// at rest). Velocities map to the contact through
//   vn = (v_i - v_j) . n,   s = (v_i - v_j) - vn n - lever (w_i + w_j) x n
// and the dashpot forces on i are -normalDashpot vn n - tangentialDashpot s, with the torque
// (-lever n) x F_t on both particles (Sect. 2.1); the sintering force on i is -attraction n.
struct DashpotContact {
  int i;
  int j;
  double normal[3];         // n = (x_i - x_j) / r
  double lever;             // distance from each centre to the contact point
  double normalDashpot;     // c_n = pi a^4 / (8 Delta_b), Eq. (2a)
  double tangentialDashpot; // eta c_t = eta pi a^2 R*^2 / (8 Delta_b), Eq. (2b)
  double attraction;        // F_s, Eq. (2a)
};

// y += C p over the contacts (rows of ghost particles included).
void addDashpotProduct(const std::vector<DashpotContact> &contacts, const double *p, double *y);
// b += F_s over the contacts.
void addSinteringForces(const std::vector<DashpotContact> &contacts, double *b);
// d += diag(C) over the contacts.
void addDashpotDiagonal(const std::vector<DashpotContact> &contacts, double *d);

// What the solver needs from a distributed caller. Vectors hold 6 entries for each of the
// `owned` particles followed by the ghosts.
struct SolverComm {
  std::function<void(double *)> updateGhosts; // copy owners' entries of a vector to its ghost rows
  std::function<void(double *)> foldGhosts;   // add ghost rows to their owners (newton on), or drop them
  std::function<double(double)> sumOverRanks; // global sum
};

enum class Preconditioner {
  // z = (dt/M) r: keeps every iterate's momentum in each mode no dashpot resists (rigid-body motion,
  // free spins, rolling, and sliding at eta = 0) exactly what it was, because F_s does no work on
  // those modes: the selection of the massless solution that the mass term makes.
  Mass,
  // z = diag(M/dt + C)^-1 r: fewer iterations where the dashpots differ much between contacts, but
  // the iterates feed the undamped modes at the level of the solver tolerance.
  Jacobi
};

struct SolverSettings {
  double tolerance = 1e-8; // on the preconditioner-weighted residual, relative to that of F_s
  int maxIterations = 1000;
  Preconditioner preconditioner = Preconditioner::Mass;
};

struct SolverResult {
  int iterations = 0;    // conjugate-gradient iterations (one product with C each)
  double residual = 0.0; // final relative residual
  bool converged = false;
};

// Solves (diag(mass_over_dt) + C) v = mass_over_dt * v_old + F_s for v, starting from v = v_old, so
// that motion the dashpots do not resist (rigid-body modes, free spins, rolling) keeps the momentum it
// had instead of being fed by the iteration: the starting residual F_s - C v_old has no component there.
// `velocity` holds v_old on entry (owned and ghost rows) and v on return (owned rows).
SolverResult solveQuasiStatic(const std::vector<DashpotContact> &contacts,
                              const std::vector<double> &mass_over_dt, std::vector<double> &velocity,
                              int owned, const SolverSettings &settings, const SolverComm &comm);

} // namespace sintering

#endif
