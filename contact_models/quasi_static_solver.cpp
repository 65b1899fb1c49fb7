#include "quasi_static_solver.h"

#include <cmath>

namespace sintering {

namespace {

void cross(const double *a, const double *b, double *out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

// Velocity of the contact point of i relative to that of j: its normal part vn and tangential slip s.
void contactVelocity(const DashpotContact &c, const double *p, double &vn, double *slip) {
  const double *pi = p + kDofsPerParticle * c.i;
  double relative[3] = {pi[0], pi[1], pi[2]};
  double spin[3] = {pi[3], pi[4], pi[5]};
  if (c.j >= 0) {
    const double *pj = p + kDofsPerParticle * c.j;
    for (int k = 0; k < 3; ++k) {
      relative[k] -= pj[k];
      spin[k] += pj[3 + k];
    }
  }
  vn = relative[0] * c.normal[0] + relative[1] * c.normal[1] + relative[2] * c.normal[2];
  double spin_cross_n[3];
  cross(spin, c.normal, spin_cross_n);
  for (int k = 0; k < 3; ++k)
    slip[k] = relative[k] - vn * c.normal[k] - c.lever * spin_cross_n[k];
}

// Adds the generalised force (force, torque) on i and the reaction on j: force on j is -force, the
// torque is the same on both (Sect. 2.1).
void addPairForce(const DashpotContact &c, const double *force, const double *torque, double *y) {
  double *yi = y + kDofsPerParticle * c.i;
  for (int k = 0; k < 3; ++k) {
    yi[k] += force[k];
    yi[3 + k] += torque[k];
  }
  if (c.j < 0)
    return;
  double *yj = y + kDofsPerParticle * c.j;
  for (int k = 0; k < 3; ++k) {
    yj[k] -= force[k];
    yj[3 + k] += torque[k];
  }
}

double dot(const std::vector<double> &a, const std::vector<double> &b, int n) {
  double sum = 0.0;
  for (int k = 0; k < n; ++k)
    sum += a[k] * b[k];
  return sum;
}

} // namespace

void addDashpotProduct(const std::vector<DashpotContact> &contacts, const double *p, double *y) {
  for (const DashpotContact &c : contacts) {
    double vn, slip[3];
    contactVelocity(c, p, vn, slip);
    // C p is minus the dashpot force and torque on i: c_n vn n + eta c_t s, and -lever n x (eta c_t s)
    // (the torque of F_t = -eta c_t s at -lever n from the centre is lever n x (eta c_t s)).
    double force[3], torque[3];
    for (int k = 0; k < 3; ++k)
      force[k] = c.normalDashpot * vn * c.normal[k] + c.tangentialDashpot * slip[k];
    double tangential[3] = {c.tangentialDashpot * slip[0], c.tangentialDashpot * slip[1],
                            c.tangentialDashpot * slip[2]};
    cross(c.normal, tangential, torque);
    for (double &t : torque)
      t *= -c.lever;
    addPairForce(c, force, torque, y);
  }
}

void addSinteringForces(const std::vector<DashpotContact> &contacts, double *b) {
  const double no_torque[3] = {0.0, 0.0, 0.0};
  for (const DashpotContact &c : contacts) {
    const double force[3] = {-c.attraction * c.normal[0], -c.attraction * c.normal[1],
                             -c.attraction * c.normal[2]};
    addPairForce(c, force, no_torque, b);
  }
}

void addDashpotDiagonal(const std::vector<DashpotContact> &contacts, double *d) {
  for (const DashpotContact &c : contacts) {
    const int ends[2] = {c.i, c.j};
    for (int end : ends) {
      if (end < 0)
        continue;
      double *de = d + kDofsPerParticle * end;
      for (int k = 0; k < 3; ++k) {
        const double n2 = c.normal[k] * c.normal[k];
        de[k] += c.normalDashpot * n2 + c.tangentialDashpot * (1.0 - n2);
        // (n x e_k)^2 summed: the rotation about axis k slides the contact by lever |n x e_k|.
        de[3 + k] += c.tangentialDashpot * c.lever * c.lever * (1.0 - n2);
      }
    }
  }
}

SolverResult solveQuasiStatic(const std::vector<DashpotContact> &contacts,
                              const std::vector<double> &mass_over_dt, std::vector<double> &velocity,
                              int owned, const SolverSettings &settings, const SolverComm &comm) {
  const std::size_t size = velocity.size();
  const int n = kDofsPerParticle * owned;
  auto apply = [&](std::vector<double> &p, std::vector<double> &out) {
    comm.updateGhosts(p.data());
    for (std::size_t k = 0; k < size; ++k)
      out[k] = 0.0;
    addDashpotProduct(contacts, p.data(), out.data());
    comm.foldGhosts(out.data());
    for (int k = 0; k < n; ++k)
      out[k] += mass_over_dt[k] * p[k];
  };

  std::vector<double> inverse_diagonal(size, 0.0);
  if (settings.preconditioner == Preconditioner::Jacobi) {
    addDashpotDiagonal(contacts, inverse_diagonal.data());
    comm.foldGhosts(inverse_diagonal.data());
  }
  for (int k = 0; k < n; ++k)
    inverse_diagonal[k] = 1.0 / (inverse_diagonal[k] + mass_over_dt[k]);

  // r = b - A v_old = F_s - C v_old (the mass terms cancel).
  std::vector<double> residual(size, 0.0), work(size, 0.0);
  addSinteringForces(contacts, residual.data());
  comm.foldGhosts(residual.data());
  std::vector<double> driving(residual.begin(), residual.begin() + n);
  apply(velocity, work);
  for (int k = 0; k < n; ++k)
    residual[k] -= work[k] - mass_over_dt[k] * velocity[k];

  auto weightedNorm2 = [&](const std::vector<double> &v) {
    double sum = 0.0;
    for (int k = 0; k < n; ++k)
      sum += v[k] * v[k] * inverse_diagonal[k];
    return comm.sumOverRanks(sum);
  };
  double reference = weightedNorm2(driving);
  std::vector<double> z(size, 0.0), direction(size, 0.0);
  for (int k = 0; k < n; ++k)
    z[k] = inverse_diagonal[k] * residual[k];
  double rz = comm.sumOverRanks(dot(residual, z, n));
  if (!(reference > 0.0))
    reference = rz;

  SolverResult result;
  result.residual = reference > 0.0 ? std::sqrt(rz / reference) : 0.0;
  direction.assign(z.begin(), z.end());
  while (result.residual > settings.tolerance && result.iterations < settings.maxIterations) {
    apply(direction, work);
    const double curvature = comm.sumOverRanks(dot(direction, work, n));
    if (!(curvature > 0.0))
      break;
    const double step = rz / curvature;
    for (int k = 0; k < n; ++k) {
      velocity[k] += step * direction[k];
      residual[k] -= step * work[k];
      z[k] = inverse_diagonal[k] * residual[k];
    }
    const double rz_next = comm.sumOverRanks(dot(residual, z, n));
    for (int k = 0; k < n; ++k)
      direction[k] = z[k] + (rz_next / rz) * direction[k];
    rz = rz_next;
    ++result.iterations;
    result.residual = std::sqrt(rz / reference);
  }
  result.converged = result.residual <= settings.tolerance;
  return result;
}

} // namespace sintering
