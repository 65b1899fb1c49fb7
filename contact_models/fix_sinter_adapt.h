// fix ID all sinter/adapt neckChange TOL dtMin DTMIN dtMax DTMAX [neckFloor F] [displacement D] [until T]
//
// Adaptive time step that follows the sintering kinetics: after every step the next dt is chosen so
// that the largest relative change of any neck in one step, |da/dt| dt / a with da/dt = R* (dh/dt) / a
// (Coble, a^2 = 2 R* h), stays at TOL; dt grows by at most a factor 2 per step and stays in
// [DTMIN, DTMAX]. Necks smaller than F R* (default F = 0.05) do not limit dt: their relative growth
// diverges as they form, fix sinter/implicit steps over their formation with the exact pair solution,
// and the models' maxOverlapChange check guards the other integrators. dt also keeps the largest
// displacement of a particle per step below D radii (default 0.01). Wall contacts (fix wall/gran model
// sintering, handed over by the wall models) count like pair contacts. With `until T` the steps also
// end exactly at the simulated time T (s), and take DTMIN after it.
// Global vector for thermo output: [1] dt, [2] largest relative neck change of the last step,
// [3] simulated time.
#ifndef FIX_SINTER_ADAPT_H
#define FIX_SINTER_ADAPT_H

#include <vector>

#include "fix.h"
#include "sintering_liggghts.h"

namespace sintering {
namespace liggghts {

class FixSinterAdapt : public LAMMPS_NS::Fix, public WallContactSink {
public:
  FixSinterAdapt(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg);
  int setmask() override;
  void init() override;
  // The first step of a run, the script's timestep, is bounded as the later ones are: before the set-up's
  // force pass, whose forces (the implicit dashpot's gain, the models' checks) depend on it.
  void setup_pre_force(int) override;
  void pre_force(int) override { wall_contacts_.clear(); }
  void addWallContact(const WallContact &contact) override { wall_contacts_.push_back(contact); }
  void end_of_step() override;
  double compute_vector(int index) override;
  int pack_comm(int n, int *list, double *buf, int pbc_flag, int *pbc) override;
  void unpack_comm(int n, int first, double *buf) override;

private:
  // dt within [dtMin, dtMax], and ending by `until` (dtMin past it).
  double boundedStep(double dt) const;
  // Sets the time step from the next step on when it differs.
  void useStep(double dt);
  double largestNeckRate();
  double largestSpeedPerRadius();

  Parameters parameters_;
  std::vector<WallContact> wall_contacts_; // of the last force pass
  double neck_change_ = 0.0;
  double dt_min_ = 0.0;
  double dt_max_ = 0.0;
  double neck_floor_ = 0.05;
  double until_ = -1.0;
  double displacement_ = 0.01;
  double last_change_ = 0.0;
};

} // namespace liggghts
} // namespace sintering

#endif
