#include "fix_sinter_adapt.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

using namespace LAMMPS_NS;

namespace sintering {
namespace liggghts {

namespace {
constexpr double kMaxGrowth = 2.0;
}

FixSinterAdapt::FixSinterAdapt(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg), parameters_(lmp) {
  if (igroup != 0)
    error->fix_error(FLERR, this, "must be applied to group all (the time step is the whole system's)");
  bool has_change = false, has_min = false, has_max = false;
  for (int k = 3; k < narg; k += 2) {
    if (k + 1 >= narg)
      error->fix_error(FLERR, this, (std::string("missing value after '") + arg[k] + "'").c_str());
    const std::string key = arg[k], text = arg[k + 1];
    const double value = parseNumber(text);
    auto require = [&](bool ok, const char *range) {
      if (!ok || !std::isfinite(value))
        error->fix_error(FLERR, this, rangeMessage(key, text, value, range).c_str());
    };
    if (key == "neckChange") {
      require(value > 0.0 && value < 1.0, "(0, 1)");
      neck_change_ = value;
      has_change = true;
    } else if (key == "dtMin") {
      require(value > 0.0 && value <= kLongestStep, kStepRange);
      dt_min_ = value;
      has_min = true;
    } else if (key == "dtMax") {
      require(value > 0.0 && value <= kLongestStep, kStepRange);
      dt_max_ = value;
      has_max = true;
    } else if (key == "displacement") {
      require(value > 0.0, "(0, inf) radii");
      displacement_ = value;
    } else if (key == "until") {
      require(value > 0.0, "(0, inf) s");
      until_ = value;
    } else if (key == "neckFloor") {
      require(value > 0.0 && value <= 1.0, "(0, 1]");
      neck_floor_ = value;
    } else {
      error->fix_error(FLERR, this, ("unknown keyword '" + key + "'").c_str());
    }
  }
  if (!has_change || !has_min || !has_max)
    error->fix_error(FLERR, this, "needs neckChange, dtMin and dtMax");
  if (dt_min_ > dt_max_) {
    std::ostringstream out;
    out << "dtMin = " << dt_min_ << " s exceeds dtMax = " << dt_max_ << " s";
    error->fix_error(FLERR, this, out.str().c_str());
  }
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extvector = 0;
  comm_forward = 3; // the velocities, for the ghosts of largestNeckRate
}

int FixSinterAdapt::setmask() { return FixConst::END_OF_STEP | FixConst::PRE_FORCE; }

void FixSinterAdapt::init() {
  // Its neck rates are those of the sintering law (it had taken any granular pair style, e.g. hertz, whose
  // contacts it then timed as sintering necks).
  if (!sinteringPair(lmp))
    error->fix_error(FLERR, this, "needs pair_style gran model sintering");
  for (int k = 0; k < modify->nfix; ++k)
    if (modify->fix[k] != this && std::string(modify->fix[k]->style) == style)
      error->fix_error(FLERR, this,
                       ("a second fix sinter/adapt ('" + std::string(modify->fix[k]->id) +
                        "') would set the time step too: keep one")
                           .c_str());
  parameters_.connect("fix sinter/adapt", false);
}

double FixSinterAdapt::largestNeckRate() {
  double **v = atom->v;
  const double *radius = atom->radius;
  const int *type = atom->type;
  double largest = 0.0;
  // vn: the approach rate -dh/dt of a contact of R* and neck a.
  auto consider = [&](const ContactGeometry &g, double vn) {
    // Necks below the floor are left to the integrator (fix sinter/implicit steps over their formation
    // with the exact pair solution; the models' maxOverlapChange guards the others).
    if (g.neck_radius < neck_floor_ * g.equivalent_radius)
      return;
    // da/dt = R* (dh/dt) / a with dh/dt = -vn, relative to the neck.
    largest = std::max(largest, g.equivalent_radius * std::fabs(vn) / g.neck_radius_squared);
  };
  forEachOverlappingPair(lmp, [&](int i, int j, const double *delta, double rsq, double radsum) {
    const double r = std::sqrt(rsq);
    double vn = 0.0;
    for (int k = 0; k < 3; ++k)
      vn += (v[i][k] - v[j][k]) * delta[k] / r;
    consider(contactGeometry(parameters_.at(type[i], type[j]), false, radius[i], radius[j], radsum - r), vn);
  });
  for (const WallContact &w : wall_contacts_) {
    double vn = 0.0;
    for (int k = 0; k < 3; ++k)
      vn += (v[w.i][k] - w.wall_velocity[k]) * w.normal[k];
    consider(contactGeometry(parameters_.at(type[w.i], w.wall_type), true, radius[w.i], 0.0, w.overlap), vn);
  }
  double global = 0.0;
  MPI_Allreduce(&largest, &global, 1, MPI_DOUBLE, MPI_MAX, world);
  return global;
}

double FixSinterAdapt::largestSpeedPerRadius() {
  double largest = 0.0;
  for (int i = 0; i < atom->nlocal; ++i) {
    const double *v = atom->v[i];
    largest = std::max(largest, std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) / atom->radius[i]);
  }
  double global = 0.0;
  MPI_Allreduce(&largest, &global, 1, MPI_DOUBLE, MPI_MAX, world);
  return global;
}

void FixSinterAdapt::end_of_step() {
  // The ghosts' velocities are those communicated after initial_integrate: with fix nve/sphere the half-step
  // ones, while the owners' are now the full-step ones. A contact with a ghost (across a processor boundary
  // or a periodic one) had mixed the two, so that the time step differed between 1 and 2 ranks.
  comm->forward_comm_fix(this);
  const double rate = largestNeckRate();
  last_change_ = rate * update->dt;
  double dt = rate > 0.0 ? neck_change_ / rate : dt_max_;
  const double speed = largestSpeedPerRadius();
  if (speed > 0.0)
    dt = std::min(dt, displacement_ / speed);
  useStep(boundedStep(std::min(dt, kMaxGrowth * update->dt)));
}

void FixSinterAdapt::setup_pre_force(int) {
  useStep(boundedStep(update->dt));
  wall_contacts_.clear();
}

double FixSinterAdapt::boundedStep(double dt) const {
  dt = std::clamp(dt, dt_min_, dt_max_);
  // Past `until` (the rest of a run chunk) the steps shrink to dtMin, so that time hardly advances.
  const double remaining = until_ - update->get_cur_time();
  if (until_ > 0.0)
    dt = remaining > 0.0 ? std::min(dt, remaining) : dt_min_;
  return dt;
}

void FixSinterAdapt::useStep(double dt) {
  if (dt != update->dt)
    setTimeStep(lmp, dt, false);
}

int FixSinterAdapt::pack_comm(int n, int *list, double *buf, int, int *) {
  int m = 0;
  for (int k = 0; k < n; ++k)
    for (int d = 0; d < 3; ++d)
      buf[m++] = atom->v[list[k]][d];
  return 3;
}

void FixSinterAdapt::unpack_comm(int n, int first, double *buf) {
  int m = 0;
  for (int i = first; i < first + n; ++i)
    for (int d = 0; d < 3; ++d)
      atom->v[i][d] = buf[m++];
}

double FixSinterAdapt::compute_vector(int index) {
  switch (index) {
  case 0:
    return update->dt;
  case 1:
    return last_change_;
  default:
    return update->get_cur_time();
  }
}

} // namespace liggghts
} // namespace sintering
