// What the LIGGGHTS adapters of the sintering law share: the model IDs, the parameters read from
// `fix property/global` (validated, with the derived coefficients of sintering_law.h refreshed once
// per step when the temperature changes) and the per-atom contact counts used to share a
// particle's mass among its contacts.
#ifndef SINTERING_LIGGGHTS_H
#define SINTERING_LIGGGHTS_H

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "atom.h"
#include "fix_property_atom.h"
#include "force.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "pointers.h"
#include "settings.h"
#include "sintering_law.h"
#include "sintering_parameters.h"
#include "update.h"

namespace LAMMPS_NS {
class Fix;
class FixPropertyGlobal;
class PairGran;
} // namespace LAMMPS_NS

namespace LIGGGHTS {
namespace ContactModels {
// 6-bit IDs not used by the Debian build (normal {0-4,8-12}, tangential {0,1,2,4}).
enum SinteringModelId { NORMAL_SINTERING = 40, TANGENTIAL_SINTERING = 40 };
} // namespace ContactModels
} // namespace LIGGGHTS

namespace sintering {
namespace liggghts {

// Name of the equal-style variable that, when defined, gives the temperature in K at every step.
inline constexpr const char *kTemperatureVariable = "sinteringTemperature";
// Name of the per-atom contact count the pair model maintains.
inline constexpr const char *kContactCountName = "sinterContacts";

class Parameters : protected LAMMPS_NS::Pointers {
public:
  explicit Parameters(LAMMPS_NS::LAMMPS *lmp) : Pointers(lmp) {}

  // Reads and validates every property (the tangential viscosity only when `tangential`),
  // stopping with an error that names a missing or invalid property and its accepted range.
  void connect(const char *caller, bool tangential);

  // Coefficients of the type pair at the current step's temperature.
  const Coefficients &at(int itype, int jtype) {
    if (update_step_ != currentStep())
      refresh();
    return table_.at(itype, jtype);
  }
  double massScaling() const { return mass_scaling_; }
  // Temperature of the coefficients last made [K].
  double temperature() const { return table_.temperature(); }

private:
  std::int64_t currentStep() const { return static_cast<std::int64_t>(update->ntimestep); }
  void refresh();
  double readPairValue(const ParameterSpec &spec, int itype, int jtype, const char *caller);
  LAMMPS_NS::FixPropertyGlobal *findScalar(const ParameterSpec &spec, const char *caller);
  // Stops when the property is defined, but with another shape than its specification's (it had been taken
  // for missing, or, for the optional massScaling, silently ignored).
  void rejectOtherShape(const ParameterSpec &spec, const char *caller);
  // Stops naming the size of a per-type-pair property's matrix that does not match the number of atom types.
  void rejectMatrixSize(const ParameterSpec &spec, const LAMMPS_NS::Fix *fix, const char *caller);

  CoefficientTable table_;
  double constant_temperature_ = 0.0;
  int temperature_variable_ = -1;
  double mass_scaling_ = 1.0;
  std::int64_t update_step_ = -1;
};

// Number of sintering contacts of every local and ghost atom, counted by the pair model at the
// start of each force pass and stored in a `fix property/atom` communicated to ghosts.
class ContactCounts : protected LAMMPS_NS::Pointers {
public:
  explicit ContactCounts(LAMMPS_NS::LAMMPS *lmp) : Pointers(lmp) {}
  void connect();
  void count(); // pair model only: loops over the pair's neighbour list, then communicates
  // 0 when the pair style does not count (not `model sintering`: then only walls are).
  double at(int atom) const { return pair_counts_ ? fix_->vector_atom[atom] : 0.0; }
  // contactMobility of the contact of i with j (a wall contact counts as one more of i's contacts).
  double mobility(double pair_mobility, int i, int j, bool wall) const {
    return wall ? contactMobility(pair_mobility, at(i) + 1.0, 1.0)
                : contactMobility(pair_mobility, at(i), at(j));
  }

private:
  LAMMPS_NS::FixPropertyAtom *fix_ = nullptr;
  bool pair_counts_ = false; // the pair style is `model sintering`, whose passes count
};

// Calls visit(i, j, delta, rsq, radsum) for every pair of the pair style's neighbour list whose spheres
// overlap (delta = x_i - x_j, rsq = |delta|^2, radsum = R_i + R_j; j may be a ghost).
template <typename Visit> void forEachOverlappingPair(LAMMPS_NS::LAMMPS *lmp, Visit visit) {
  const LAMMPS_NS::NeighList *list = lmp->force->pair->list;
  double **x = lmp->atom->x;
  const double *radius = lmp->atom->radius;
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    const int *neighbours = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; ++jj) {
      const int j = neighbours[jj] & NEIGHMASK;
      const double delta[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      const double rsq = delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2];
      const double radsum = radius[i] + radius[j];
      if (rsq < radsum * radsum)
        visit(i, j, delta, rsq, radsum);
    }
  }
}

// A sphere's contact with a wall in one force pass, as fix wall/gran hands it to the normal model.
struct WallContact {
  int i;                   // local atom
  int wall_type;           // atom type of the wall: its property values
  double normal[3];        // unit vector from the wall to the centre
  double lever;            // distance from the centre to the contact point on the wall
  double overlap;          // h
  double area_ratio;       // share of the contact (a mesh contact may be split over triangles)
  double wall_velocity[3]; // of the wall at the contact point
  bool tangential;         // the wall uses `tangential sintering`
};

// Receives the wall contacts of every force pass: fix sinter/implicit puts them into its solve, fix
// sinter/adapt lets their necks limit the time step.
class WallContactSink {
public:
  virtual void addWallContact(const WallContact &contact) = 0;

protected:
  ~WallContactSink() = default;
};

// What both sintering models hold: parameters, contact counts and the integrator settings
//   implicitDashpot on|off (default on), stabilityCheck on|off (default on),
//   maxOverlapChange X (default 1; 0 switches the check off).
class ModelState {
public:
  explicit ModelState(LAMMPS_NS::LAMMPS *lmp) : parameters(lmp), contacts(lmp), lmp_(lmp) {}
  void registerSettings(Settings &settings);
  void connect(const char *caller, bool tangential);
  // Dashpot force gain on the contact's share of mobility (contactMobility): 1 for the explicit
  // dashpot, implicitFactor() for the implicit one.
  double gain(double dashpot, double dt, double mobility) const {
    return implicit ? implicitFactor(dashpot, dt, mobility) : 1.0;
  }
  // True when the explicit dashpot is checked and beyond its stability limit.
  bool unstable(double dashpot, double dt, double mobility) const {
    return drives_motion && !implicit && stability_check &&
           stabilityNumber(dashpot, dt, mobility) > kExplicitStabilityLimit;
  }
  // The contact counts enter only the mass shares of the implicit dashpot and of the stability check (also
  // under fix sinter/implicit, whose pair forces are not used for the motion but are the forces LIGGGHTS
  // reports).
  bool needsContactCounts() const { return implicit || stability_check; }
  // True when the overlap would change in one step by more than maxOverlapChange (overlapChangeRatio).
  bool jumps(double overlap_rate, double dt, double overlap, double equivalent_radius) const {
    return drives_motion && max_overlap_change > 0.0 &&
           overlapChangeExceeds(overlap_rate, dt, overlap, equivalent_radius, max_overlap_change);
  }

  Parameters parameters;
  ContactCounts contacts;
  bool implicit = true;
  bool stability_check = true;
  double max_overlap_change = 1.0;
  // False under fix sinter/implicit, which moves the particles itself (and checks its own steps):
  // the forces of the model then do not drive the motion and are not checked.
  bool drives_motion = true;
  // The fixes the wall models hand their contacts to (sinter/implicit, sinter/adapt).
  std::vector<WallContactSink *> wall_sinks;

private:
  // Stops when a setting of this model in the command being read has no value or a bad one.
  void checkSettingWords() const;

  LAMMPS_NS::LAMMPS *lmp_;
};

// R* and the Coble neck of a contact (sintering_law.h); a wall is the limit R2 -> infinity.
struct ContactGeometry {
  double equivalent_radius;
  double neck_radius_squared;
  double neck_radius;
};
inline ContactGeometry contactGeometry(const Coefficients &c, bool wall, double radius_i, double radius_j,
                                       double overlap) {
  const double rstar = wall ? wallEquivalentRadius(radius_i) : equivalentRadius(radius_i, radius_j);
  const double a2 = neckRadiusSquared(c, rstar, overlap);
  return {rstar, a2, std::sqrt(a2)};
}

// The number a keyword's value spells out in full (strtod; 1e999 gives inf), or NaN for any other text.
// LIGGGHTS' force->numeric stopped on text with a message that named neither the keyword nor the value.
inline double parseNumber(const std::string &text) {
  char *end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  return !text.empty() && *end == '\0' ? value : std::nan("");
}

// "KEY = TEXT is outside the accepted range RANGE", or "is not a number in ..." when `value` (parseNumber of
// TEXT) is NaN.
inline std::string rangeMessage(const std::string &key, const std::string &text, double value,
                                const std::string &range) {
  return key + " = " + text +
         (std::isnan(value) ? " is not a number in the accepted range " : " is outside the accepted range ") +
         range;
}

// The pair style when it is `pair_style gran model sintering`, else null.
LAMMPS_NS::PairGran *sinteringPair(LAMMPS_NS::LAMMPS *lmp);

// Sets the time step to dt and tells the pair style and every fix (reset_dt). this_step: dt applies to the
// step under way, the steps before it keep their time; else from the next step on, the steps so far keep
// theirs (LIGGGHTS reckons time = atime + (ntimestep - atimestep) dt).
void setTimeStep(LAMMPS_NS::LAMMPS *lmp, double dt, bool this_step);

// Stops the run from one rank with `message`, like error->one, but written to the screen and the log file
// and flushed first: error->one of LIGGGHTS 3.8 writes to the screen only and aborts without flushing, so
// with the output redirected to a file or a pipe (a batch job) its message would be lost.
[[noreturn]] void stopOnThisRank(LAMMPS_NS::LAMMPS *lmp, const std::string &message);

// Stops the run when the explicit dashpot of a contact (on the contact's share of mobility) is beyond
// c dt / m = 2, with the values and the smallest stable mass scaling and largest time step.
void reportUnstableDashpot(LAMMPS_NS::LAMMPS *lmp, const char *which, int atom_i, int atom_j, bool wall,
                           double dashpot, double dt, double mobility, double mass_scaling,
                           double neck_ratio);

// Stops at the contact of local atom i with a wall whose atom type is not one of the simulation's.
[[noreturn]] void reportWallType(LAMMPS_NS::LAMMPS *lmp, int i, int wall_type);

// Stops at the contact of local atoms i and j (j < 0: a wall) whose overlap reached `largest`.
[[noreturn]] void reportOverlapBeyondLaw(LAMMPS_NS::LAMMPS *lmp, const char *who, int i, int j,
                                         double overlap, double largest);
// Stops when the overlap of the contact of local atoms i and j (j < 0: a wall), of radii radius_i and
// radius_j, is not below largestOverlap (also when it is NaN).
inline void requireOverlapWithinLaw(LAMMPS_NS::LAMMPS *lmp, const char *who, int i, int j, double overlap,
                                    double radius_i, double radius_j) {
  const double largest = largestOverlap(radius_i, radius_j, j < 0);
  if (!(overlap < largest))
    reportOverlapBeyondLaw(lmp, who, i, j, overlap, largest);
}

// Stops the run when a contact's overlap would change in one step by more than `limit` times
// max(h, kOverlapFloor R*), with the largest time step that would not.
void reportOverlapJump(LAMMPS_NS::LAMMPS *lmp, const char *who, int atom_i, int atom_j, bool wall,
                       double ratio, double limit, double overlap, double equivalent_radius, double dt);

} // namespace liggghts
} // namespace sintering

#endif
