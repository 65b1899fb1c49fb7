#include "fix_sinter_implicit.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_wall_gran.h"
#include "force.h"
#include "group.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair_gran.h"
#include "update.h"

using namespace LAMMPS_NS;

namespace sintering {
namespace liggghts {

FixSinterImplicit::FixSinterImplicit(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg), parameters_(lmp) {
  if (igroup != 0)
    error->fix_error(FLERR, this, "must be applied to group all (every particle takes part in the solve)");
  auto readNonNegative = [&](const std::string &key, const std::string &value) {
    const double number = parseNumber(value);
    if (!(number >= 0.0) || !std::isfinite(number))
      error->fix_error(FLERR, this, rangeMessage(key, value, number, "[0, inf)").c_str());
    return number;
  };
  auto readYesNo = [&](const std::string &key, const std::string &value) {
    if (value != "yes" && value != "no")
      error->fix_error(FLERR, this, (key + " = " + value + " is not one of yes, no").c_str());
    return value == "yes";
  };
  for (int k = 3; k < narg; k += 2) {
    if (k + 1 >= narg)
      error->fix_error(FLERR, this, (std::string("missing value after '") + arg[k] + "'").c_str());
    const std::string key = arg[k], value = arg[k + 1];
    if (key == "tolerance") {
      settings_.tolerance = parseNumber(value);
      if (!(settings_.tolerance > 0.0 && settings_.tolerance < 1.0))
        error->fix_error(FLERR, this, rangeMessage(key, value, settings_.tolerance, "(0, 1)").c_str());
    } else if (key == "maxIterations") {
      // Read whole (force->inumeric's atoi wrapped 1e10 around to a negative count).
      char *end = nullptr;
      errno = 0;
      const long long count = std::strtoll(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || errno == ERANGE || count < 1 || count > INT_MAX)
        error->fix_error(
            FLERR, this,
            ("maxIterations = " + value + " is not a whole number in [1, " + std::to_string(INT_MAX) + "]")
                .c_str());
      settings_.maxIterations = static_cast<int>(count);
    } else if (key == "preconditioner") {
      if (value == "mass")
        settings_.preconditioner = Preconditioner::Mass;
      else if (value == "jacobi")
        settings_.preconditioner = Preconditioner::Jacobi;
      else
        error->fix_error(FLERR, this, ("preconditioner = " + value + " is not one of mass, jacobi").c_str());
    } else if (key == "maxDisplacement") {
      max_displacement_ = readNonNegative(key, value);
    } else if (key == "neckAveraging") {
      neck_averaging_ = readYesNo(key, value);
    } else if (key == "retry") {
      retry_ = readYesNo(key, value);
    } else if (key == "maxOverlapChange") {
      max_overlap_change_ = readNonNegative(key, value);
    } else {
      error->fix_error(FLERR, this, ("unknown keyword '" + key + "'").c_str());
    }
  }
  if (max_overlap_change_ < 0.0)
    max_overlap_change_ = neck_averaging_ ? 0.0 : 1.0;
  time_integrate = 1;
  vector_flag = 1;
  size_vector = 6;
  global_freq = 1;
  extvector = 0;
  comm_forward = kDofsPerParticle;
  comm_reverse = kDofsPerParticle;
}

int FixSinterImplicit::setmask() { return FixConst::INITIAL_INTEGRATE | FixConst::PRE_FORCE; }

void FixSinterImplicit::init() {
  PairGran *const pair = sinteringPair(lmp);
  if (!pair)
    error->fix_error(FLERR, this, "needs pair_style gran model sintering");
  tangential_ = pair->contact_match("tangential", "sintering");
  if (!comm->ghost_velocity)
    error->fix_error(FLERR, this, "needs ghost velocities: add 'communicate single vel yes'");
  for (int k = 0; k < modify->nfix; ++k) {
    auto *wall = dynamic_cast<FixWallGran *>(modify->fix[k]);
    if (wall && !wall->contact_match("normal", "sintering"))
      error->fix_error(FLERR, this,
                       (std::string("solves the sintering law only; fix ") + modify->fix[k]->id + " (" +
                        modify->fix[k]->style + ") must use model sintering")
                           .c_str());
  }
  for (int k = 0; k < modify->nfix; ++k)
    if (modify->fix[k] != this && modify->fix[k]->time_integrate)
      error->fix_error(FLERR, this,
                       (std::string("replaces time integration; remove fix ") + modify->fix[k]->id + " (" +
                        modify->fix[k]->style + ")")
                           .c_str());
  parameters_.connect("fix sinter/implicit", tangential_);
}

void FixSinterImplicit::addWallContact(const WallContact &contact) {
  const double *v = contact.wall_velocity;
  if (v[0] != 0.0 || v[1] != 0.0 || v[2] != 0.0) {
    std::ostringstream out;
    out << "fix sinter/implicit: the wall touching atom " << atom->tag[contact.i] << " moves (velocity "
        << v[0] << " " << v[1] << " " << v[2]
        << " m/s); the implicit solve takes walls at rest: stop the wall, or integrate with fix nve/sphere";
    stopOnThisRank(lmp, out.str());
  }
  wall_contacts_.push_back(contact);
}

void FixSinterImplicit::addContact(int i, int j, int type_j, const double *normal, double lever,
                                   double overlap, double radius_j, bool tangential, double share) {
  const Coefficients &c = parameters_.at(atom->type[i], type_j);
  const ContactGeometry g = contactGeometry(c, j < 0, atom->radius[i], radius_j, overlap);
  DashpotContact contact{};
  contact.i = i;
  contact.j = j;
  for (int k = 0; k < 3; ++k)
    contact.normal[k] = normal[k];
  contact.lever = lever;
  contact.normalDashpot =
      share * (neck_averaging_ ? stepAveragedNormalDashpot(c, g.equivalent_radius, overlap, update->dt)
                               : normalDashpot(c, g.neck_radius_squared));
  contact.tangentialDashpot =
      tangential ? share * tangentialDashpot(c, g.equivalent_radius, g.neck_radius_squared) : 0.0;
  contact.attraction = share * sinteringForce(c, g.equivalent_radius, g.neck_radius);
  contacts_.push_back(contact);
  geometry_.push_back(g);
  overlap_.push_back(overlap);
}

void FixSinterImplicit::gatherContacts() {
  contacts_.clear();
  geometry_.clear();
  overlap_.clear();
  const double *radius = atom->radius;
  const int *type = atom->type;
  forEachOverlappingPair(lmp, [&](int i, int j, const double *delta, double rsq, double radsum) {
    const double r = std::sqrt(rsq);
    requireOverlapWithinLaw(lmp, "fix sinter/implicit", i, j, radsum - r, radius[i], radius[j]);
    const double normal[3] = {delta[0] / r, delta[1] / r, delta[2] / r};
    addContact(i, j, type[j], normal, 0.5 * r, radsum - r, radius[j], tangential_, 1.0);
  });
  for (const WallContact &w : wall_contacts_) {
    requireOverlapWithinLaw(lmp, "fix sinter/implicit", w.i, -1, w.overlap, radius[w.i], 0.0);
    addContact(w.i, -1, w.wall_type, w.normal, w.lever, w.overlap, 0.0, w.tangential, w.area_ratio);
  }
}

void FixSinterImplicit::foldGhosts(double *vector) {
  if (force->newton_pair) {
    comm_vector_ = vector;
    comm->reverse_comm_fix(this);
  }
  const int nall = atom->nlocal + atom->nghost;
  for (int k = kDofsPerParticle * atom->nlocal; k < kDofsPerParticle * nall; ++k)
    vector[k] = 0.0;
}

void FixSinterImplicit::solve(double dt) {
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  gatherContacts();

  velocity_.assign(kDofsPerParticle * nall, 0.0);
  mass_over_dt_.assign(kDofsPerParticle * nlocal, 0.0);
  for (int i = 0; i < nall; ++i)
    for (int k = 0; k < 3; ++k) {
      velocity_[kDofsPerParticle * i + k] = atom->v[i][k];
      velocity_[kDofsPerParticle * i + 3 + k] = atom->omega[i][k];
    }
  for (int i = 0; i < nlocal; ++i) {
    const double inertia = kSphereInertia * atom->rmass[i] * atom->radius[i] * atom->radius[i];
    for (int k = 0; k < 3; ++k) {
      mass_over_dt_[kDofsPerParticle * i + k] = atom->rmass[i] / dt;
      mass_over_dt_[kDofsPerParticle * i + 3 + k] = inertia / dt;
    }
  }

  const SolverComm solver_comm{[this](double *vector) {
                                 comm_vector_ = vector;
                                 comm->forward_comm_fix(this);
                               },
                               [this](double *vector) { foldGhosts(vector); },
                               [this](double value) {
                                 double sum = 0.0;
                                 MPI_Allreduce(&value, &sum, 1, MPI_DOUBLE, MPI_SUM, world);
                                 return sum;
                               }};
  const SolverResult result =
      solveQuasiStatic(contacts_, mass_over_dt_, velocity_, nlocal, settings_, solver_comm);
  last_iterations_ = result.iterations;
  last_residual_ = result.residual;
  force_evaluations_ += result.iterations + 2; // the starting residual and the pair style's own pass
  if (!std::isfinite(result.residual))
    reportOverflow(result);
  if (!result.converged) {
    std::ostringstream out;
    out << "fix sinter/implicit: conjugate gradients stopped after " << result.iterations
        << " iterations at step " << update->ntimestep << " with relative residual " << result.residual
        << " > tolerance " << settings_.tolerance
        << "; raise maxIterations, loosen the tolerance, reduce the time step, or try "
        << "'preconditioner jacobi'";
    error->all(FLERR, out.str().c_str());
  }
  solver_comm.updateGhosts(velocity_.data());
}

void FixSinterImplicit::reportOverflow(const SolverResult &result) {
  // The largest dashpot and sintering force of all contacts (every rank is here: the residual is a global
  // sum).
  double local[2] = {0.0, 0.0};
  for (const DashpotContact &c : contacts_) {
    local[0] = std::max({local[0], c.normalDashpot, c.tangentialDashpot});
    local[1] = std::max(local[1], c.attraction);
  }
  double global[2] = {0.0, 0.0};
  MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_MAX, world);
  std::ostringstream out;
  out << "fix sinter/implicit: the solve at step " << update->ntimestep
      << " left the doubles (relative residual " << result.residual << " after " << result.iterations
      << " iterations): its contacts have dashpots up to " << global[0]
      << " N s/m and sintering forces up to " << global[1] << " N (Eqs. 2a, 2b; the dashpots grow like "
      << "1 / Delta_b) at sinteringTemperature = " << parameters_.temperature()
      << " K, whose products with the velocities overflow: sinteringTemperature, activationEnergy, "
         "boundaryDiffusivity, atomicVolume, solidSurfaceEnergy or tangentialViscosity this far from a "
         "material's are beyond what the solve can take (fix nve/sphere with the implicit dashpot takes "
         "them)";
  error->all(FLERR, out.str().c_str());
}

void FixSinterImplicit::initial_integrate(int) {
  solve(update->dt);
  // retry yes: a step that would move a particle too far is solved again with half the time step.
  for (int halvings = 0; displacementTooLarge(update->dt, retry_ && halvings < kMaxHalvings); ++halvings) {
    halveTimeStep();
    solve(update->dt);
  }
  const double dt = update->dt;
  checkOverlapChanges(dt);

  for (int i = 0; i < atom->nlocal; ++i)
    for (int k = 0; k < 3; ++k) {
      atom->v[i][k] = velocity_[kDofsPerParticle * i + k];
      atom->omega[i][k] = velocity_[kDofsPerParticle * i + 3 + k];
      atom->x[i][k] += dt * atom->v[i][k];
    }
  simulated_time_ += dt;
}

void FixSinterImplicit::halveTimeStep() {
  ++retries_;
  setTimeStep(lmp, 0.5 * update->dt, true);
}

void FixSinterImplicit::checkOverlapChanges(double dt) {
  if (max_overlap_change_ <= 0.0)
    return;
  for (std::size_t k = 0; k < contacts_.size(); ++k) {
    const DashpotContact &c = contacts_[k];
    static constexpr double kAtRest[3] = {0.0, 0.0, 0.0};
    const bool wall = c.j < 0;
    const double *vi = &velocity_[kDofsPerParticle * c.i];
    const double *vj = wall ? kAtRest : &velocity_[kDofsPerParticle * c.j];
    double vn = 0.0;
    for (int d = 0; d < 3; ++d)
      vn += (vi[d] - vj[d]) * c.normal[d];
    const double ratio = overlapChangeRatio(vn, dt, overlap_[k], geometry_[k].equivalent_radius);
    if (ratio > max_overlap_change_)
      reportOverlapJump(lmp, "fix sinter/implicit", atom->tag[c.i], wall ? 0 : atom->tag[c.j], wall, ratio,
                        max_overlap_change_, overlap_[k], geometry_[k].equivalent_radius, dt);
  }
}

bool FixSinterImplicit::displacementTooLarge(double dt, bool may_retry) {
  if (max_displacement_ <= 0.0)
    return false;
  int worst = -1;
  double largest = 0.0;
  for (int i = 0; i < atom->nlocal; ++i) {
    const double *v = &velocity_[kDofsPerParticle * i];
    const double step = dt * std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) / atom->radius[i];
    if (step > largest) {
      largest = step;
      worst = i;
    }
  }
  double global = 0.0;
  MPI_Allreduce(&largest, &global, 1, MPI_DOUBLE, MPI_MAX, world);
  if (global <= max_displacement_)
    return false;
  if (may_retry)
    return true;
  if (largest < global) // another rank holds the particle and stops the run
    return false;
  std::ostringstream out;
  out << "fix sinter/implicit: atom " << atom->tag[worst] << " would move by " << largest
      << " radii in one step (dt = " << dt << " s"
      << (retry_ ? ", after " + std::to_string(kMaxHalvings) + " halvings with 'retry yes'" : std::string())
      << "), more than maxDisplacement = " << max_displacement_
      << ". Either the step is long for the sintering kinetics here (young necks grow fast;"
      << " fix sinter/adapt keeps the displacement per step bounded), or the contacts hardly resist this"
      << " motion (a nearly free mechanism, e.g. no-slip constraints that are almost degenerate with eta > 0"
      << " in a loose packing), so that its massless velocity is bounded only by the mass. Choose a smaller"
      << " timestep or fix sinter/adapt" << (retry_ ? "" : " (or 'retry yes')")
      << ", a larger massScaling (densities scaled "
         "accordingly),"
      << " or eta = 0";
  stopOnThisRank(lmp, out.str());
}

double FixSinterImplicit::compute_vector(int index) {
  switch (index) {
  case 0:
    return last_iterations_;
  case 1:
    return force_evaluations_;
  case 2:
    return last_residual_;
  case 3:
    return simulated_time_;
  case 4:
    return update->dt;
  default:
    return retries_;
  }
}

// LIGGGHTS' Comm sends (returned count) x (number of atoms): pack functions return the count per atom.
int FixSinterImplicit::pack_comm(int n, int *list, double *buf, int, int *) {
  int m = 0;
  for (int k = 0; k < n; ++k)
    for (int d = 0; d < kDofsPerParticle; ++d)
      buf[m++] = comm_vector_[kDofsPerParticle * list[k] + d];
  return kDofsPerParticle;
}

void FixSinterImplicit::unpack_comm(int n, int first, double *buf) {
  int m = 0;
  for (int i = first; i < first + n; ++i)
    for (int d = 0; d < kDofsPerParticle; ++d)
      comm_vector_[kDofsPerParticle * i + d] = buf[m++];
}

int FixSinterImplicit::pack_reverse_comm(int n, int first, double *buf) {
  int m = 0;
  for (int i = first; i < first + n; ++i)
    for (int d = 0; d < kDofsPerParticle; ++d)
      buf[m++] = comm_vector_[kDofsPerParticle * i + d];
  return kDofsPerParticle;
}

void FixSinterImplicit::unpack_reverse_comm(int n, int *list, double *buf) {
  int m = 0;
  for (int k = 0; k < n; ++k)
    for (int d = 0; d < kDofsPerParticle; ++d)
      comm_vector_[kDofsPerParticle * list[k] + d] += buf[m++];
}

} // namespace liggghts
} // namespace sintering
