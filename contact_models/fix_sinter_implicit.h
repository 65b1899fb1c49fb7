// fix ID all sinter/implicit [tolerance T] [maxIterations N] [preconditioner mass|jacobi]
//                            [neckAveraging yes|no] [maxOverlapChange X] [maxDisplacement D] [retry yes|no]
//
// Fully implicit, quasi-static integration of a sintering packing, replacing fix nve/sphere:
// every step solves (M/dt + C) v_new = M v/dt + F_s(x) for all velocities and angular velocities
// (quasi_static_solver.h) over the contacts of pair_style gran model sintering, then moves the
// particles by dt v_new. With real masses (massScaling 1) it is the massless limit of Eqs. (2a)-(2b).
// neckAveraging yes (default): each contact's normal dashpot is the step average that gives an isolated
// pair the exact quasi-static approach over the step (sintering_law.h stepAveragedNormalDashpot), so
// that contacts forming during the run (h -> 0, c_n -> 0) are stepped over correctly; no: c_n(a) of the
// start of the step, the plain backward-Euler velocities. A step that would change an overlap by more
// than X times max(h, 0.01 R*) stops the run (sintering_liggghts.h reportOverlapJump); X defaults to 1
// without neck averaging and to 0 (no check) with it. A step that would move a particle by more than
// D R (default 0.05) stops the run too: near-degenerate no-slip constraints (eta > 0 in loose
// packings) give massless velocities like 1/sigma of the constraints, bounded only by the mass term.
// retry yes: such a step is solved again with half the time step (up to 30 times) instead; the time
// step stays halved (fix sinter/adapt lets it grow again).
// Walls (fix wall/gran model sintering, at rest) enter the solve as contacts with a body at rest:
// the wall models hand the fix their contacts of each force pass (WallContactSink).
// Global vector for thermo output: [1] CG iterations of the last step, [2] force evaluations so far
// (products with C, plus the pair style's own evaluation each step), [3] last relative residual,
// [4] simulated time since the fix was defined, [5] time step, [6] halvings by retry so far.
#ifndef FIX_SINTER_IMPLICIT_H
#define FIX_SINTER_IMPLICIT_H

#include <vector>

#include "fix.h"
#include "quasi_static_solver.h"
#include "sintering_liggghts.h"

namespace sintering {
namespace liggghts {

class FixSinterImplicit : public LAMMPS_NS::Fix, public WallContactSink {
public:
  FixSinterImplicit(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg);
  int setmask() override;
  void init() override;
  void setup_pre_force(int) override { wall_contacts_.clear(); }
  void pre_force(int) override { wall_contacts_.clear(); }
  void addWallContact(const WallContact &contact) override;
  void initial_integrate(int) override;
  double compute_vector(int index) override;
  int pack_comm(int n, int *list, double *buf, int pbc_flag, int *pbc) override;
  void unpack_comm(int n, int first, double *buf) override;
  int pack_reverse_comm(int n, int first, double *buf) override;
  void unpack_reverse_comm(int n, int *list, double *buf) override;

private:
  // Gathers the contacts and solves the velocities of a step dt into velocity_ (ghost rows updated).
  void solve(double dt);
  void gatherContacts();
  // Appends the contact of i with j (j < 0: a wall at rest) to the solve, its dashpots and sintering
  // force times `share`.
  void addContact(int i, int j, int type_j, const double *normal, double lever, double overlap,
                  double radius_j, bool tangential, double share);
  void foldGhosts(double *vector);
  // Stops when the solve's residual is not finite, naming the largest dashpot and force and the temperature.
  void reportOverflow(const SolverResult &result);
  void checkOverlapChanges(double dt);
  // True when a particle would move more than maxDisplacement radii over dt and may_retry; without
  // may_retry such a step stops the run with a message (the rank holding the particle reports it).
  bool displacementTooLarge(double dt, bool may_retry);
  // This step with half the time step, LIGGGHTS' clock kept right for the steps before it.
  void halveTimeStep();

  Parameters parameters_;
  SolverSettings settings_;
  bool tangential_ = false;
  std::vector<DashpotContact> contacts_;
  std::vector<ContactGeometry> geometry_; // R* and neck of each contact, and below its overlap
  std::vector<double> overlap_;
  std::vector<WallContact> wall_contacts_; // of the last force pass, at the positions of this step
  double max_overlap_change_ = -1.0;       // negative: the default of the neck-averaging choice
  bool neck_averaging_ = true;
  double max_displacement_ = 0.05;
  bool retry_ = false;
  static constexpr int kMaxHalvings = 30; // dt / 2^30 ~ 1e-9 dt
  double retries_ = 0.0;
  std::vector<double> velocity_;
  std::vector<double> mass_over_dt_;
  double *comm_vector_ = nullptr;
  int last_iterations_ = 0;
  double last_residual_ = 0.0;
  double force_evaluations_ = 0.0;
  double simulated_time_ = 0.0;
};

} // namespace liggghts
} // namespace sintering

#endif
