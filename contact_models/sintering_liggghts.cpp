#include "sintering_liggghts.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix.h"
#include "fix_property_atom.h"
#include "fix_property_global.h"
#include "force.h"
#include "input.h"
#include "modify.h"
#include "mpi.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "pair_gran.h"
#include "update.h"
#include "variable.h"

using namespace LAMMPS_NS;

namespace sintering {
namespace liggghts {

namespace {
constexpr double kDegree = kPi / 180.0;

std::string missingMessage(const ParameterSpec &spec, const char *caller) {
  std::ostringstream out;
  out << caller << ": missing property " << spec.name << " (" << spec.meaning << ", " << describeRange(spec)
      << "); define it with 'fix ID all property/global " << spec.name
      << (spec.shape == Shape::Scalar ? " scalar VALUE'" : " peratomtypepair NTYPES V11 V12 ... VNN'");
  if (spec.name == kTemperature.name)
    out << " or as an equal-style variable '" << kTemperatureVariable << "' for a heating schedule";
  return out.str();
}

// Stops with `caller: problem` (and `context`) when the value is outside the range of its specification.
void requireValid(Error *error, const ParameterSpec &spec, double value, const char *caller,
                  const std::string &context = "") {
  const std::string problem = checkValue(spec, value);
  if (!problem.empty())
    error->all(FLERR, (std::string(caller) + ": " + problem + context).c_str());
}

// "atom I with atom J" or "atom I with a wall".
std::string contactName(int atom_i, int atom_j, bool wall) {
  return "atom " + std::to_string(atom_i) + " with " +
         (wall ? std::string("a wall") : "atom " + std::to_string(atom_j));
}
} // namespace

FixPropertyGlobal *Parameters::findScalar(const ParameterSpec &spec, const char *caller) {
  auto *fix = static_cast<FixPropertyGlobal *>(
      modify->find_fix_property(spec.name, "property/global", "scalar", 0, 0, caller, false));
  if (!fix)
    rejectOtherShape(spec, caller);
  return fix;
}

void Parameters::rejectOtherShape(const ParameterSpec &spec, const char *caller) {
  const bool scalar = spec.shape == Shape::Scalar;
  // Without a length (0, 0): a matrix smaller than the types is found too.
  for (const char *shape : {"scalar", "vector", "matrix", "peratomtype", "peratomtypepair"}) {
    const bool expected = std::string(shape) == (scalar ? "scalar" : "peratomtypepair");
    if (expected)
      continue;
    Fix *found = modify->find_fix_property(spec.name, "property/global", shape, 0, 0, caller, false);
    if (!found)
      continue;
    // A per-type-pair matrix of another size than the atom types (it had been called another shape).
    if (!scalar && std::string(shape) == "matrix")
      rejectMatrixSize(spec, found, caller);
    std::ostringstream out;
    out << caller << ": property " << spec.name << " has another shape than "
        << (scalar ? "a scalar: 'fix ID all property/global "
                   : "per atom type pair: 'fix ID all property/global ")
        << spec.name << (scalar ? " scalar VALUE'" : " peratomtypepair NTYPES V11 V12 ... VNN'")
        << " (found as a " << shape << ")";
    error->all(FLERR, out.str().c_str());
  }
}

void Parameters::rejectMatrixSize(const ParameterSpec &spec, const Fix *fix, const char *caller) {
  const int ntypes = atom->ntypes;
  std::ostringstream out;
  out << caller << ": property " << spec.name << " is a " << fix->size_array_rows << "x"
      << fix->size_array_cols << " matrix, but there are " << ntypes
      << " atom types: it needs one value per pair of types, 'fix ID all "
      << "property/global " << spec.name << " peratomtypepair " << ntypes << " V11 V12 ... V" << ntypes
      << ntypes << "' (" << ntypes * ntypes << " values, symmetric)";
  error->all(FLERR, out.str().c_str());
}

double Parameters::readPairValue(const ParameterSpec &spec, int itype, int jtype, const char *caller) {
  const int ntypes = atom->ntypes;
  auto *fix = static_cast<FixPropertyGlobal *>(modify->find_fix_property(
      spec.name, "property/global", "peratomtypepair", ntypes, ntypes, caller, false));
  if (!fix) {
    rejectOtherShape(spec, caller);
    error->all(FLERR, missingMessage(spec, caller).c_str());
  }
  // LIGGGHTS finds a `matrix` of enough rows but too few columns too (and stopped reading it, naming no
  // property).
  if (fix->size_array_rows < ntypes || fix->size_array_cols < ntypes)
    rejectMatrixSize(spec, fix, caller);
  const double value = fix->compute_array(itype - 1, jtype - 1);
  requireValid(error, spec, value, caller,
               " for atom types " + std::to_string(itype) + " " + std::to_string(jtype));
  return value;
}

void Parameters::connect(const char *caller, bool tangential) {
  const int ntypes = atom->ntypes;
  std::vector<Material> materials((ntypes + 1) * (ntypes + 1), Material{});
  for (int i = 1; i <= ntypes; ++i) {
    for (int j = 1; j <= ntypes; ++j) {
      Material &m = materials[i * (ntypes + 1) + j];
      m.boundaryDiffusivity = readPairValue(kBoundaryDiffusivity, i, j, caller);
      m.activationEnergy = readPairValue(kActivationEnergy, i, j, caller);
      m.atomicVolume = readPairValue(kAtomicVolume, i, j, caller);
      m.surfaceEnergy = readPairValue(kSurfaceEnergy, i, j, caller);
      m.dihedralAngle = readPairValue(kDihedralAngle, i, j, caller) * kDegree;
      m.tangentialViscosity = tangential ? readPairValue(kTangentialViscosity, i, j, caller) : 0.0;
    }
  }
  table_.setMaterials(ntypes, std::move(materials));

  FixPropertyGlobal *temperature = findScalar(kTemperature, caller);
  temperature_variable_ = input->variable->find(const_cast<char *>(kTemperatureVariable));
  if (temperature && temperature_variable_ >= 0) {
    std::ostringstream out;
    out << caller << ": the temperature is given twice, as fix property/global " << kTemperature.name
        << " and as variable " << kTemperatureVariable << "; keep one";
    error->all(FLERR, out.str().c_str());
  }
  if (temperature_variable_ >= 0 && !input->variable->equalstyle(temperature_variable_)) {
    std::ostringstream out;
    out << caller << ": variable " << kTemperatureVariable << " must be equal-style (temperature in K)";
    error->all(FLERR, out.str().c_str());
  }
  if (!temperature && temperature_variable_ < 0)
    error->all(FLERR, missingMessage(kTemperature, caller).c_str());
  if (temperature) {
    constant_temperature_ = temperature->compute_scalar();
    requireValid(error, kTemperature, constant_temperature_, caller);
    // A constant temperature's coefficients are checked here, on every rank alike (refresh() then finds
    // them made).
    if (table_.setTemperature(constant_temperature_) && !table_.problem().empty())
      error->all(FLERR, (std::string(caller) + ": " + table_.problem()).c_str());
  }

  FixPropertyGlobal *scaling = findScalar(kMassScaling, caller);
  mass_scaling_ = scaling ? scaling->compute_scalar() : 1.0;
  requireValid(error, kMassScaling, mass_scaling_, caller);

  update_step_ = -1;
}

void Parameters::refresh() {
  update_step_ = currentStep();
  double temperature = constant_temperature_;
  if (temperature_variable_ >= 0) {
    temperature = input->variable->compute_equal(temperature_variable_);
    const std::string problem = checkValue(kTemperature, temperature);
    if (!problem.empty()) {
      std::ostringstream out;
      out << "sintering: variable " << kTemperatureVariable << " at step " << update_step_ << ": " << problem;
      stopOnThisRank(lmp, out.str());
    }
  }
  // LIGGGHTS' timestep command takes any number; the law integrates forward only.
  if (!(update->dt > 0.0 && update->dt <= kLongestStep)) {
    std::ostringstream out;
    out << "sintering: timestep = " << update->dt << " s at step " << update_step_
        << " is outside the accepted range " << kStepRange;
    stopOnThisRank(lmp, out.str());
  }
  if (table_.setTemperature(temperature) && !table_.problem().empty())
    stopOnThisRank(lmp, "sintering: at step " + std::to_string(update_step_) + ", " + table_.problem());
}

PairGran *sinteringPair(LAMMPS *lmp) {
  auto *pair = dynamic_cast<PairGran *>(lmp->force->pair_match("gran", 0));
  return pair && pair->contact_match("normal", "sintering") ? pair : nullptr;
}

void ContactCounts::connect() {
  pair_counts_ = sinteringPair(lmp) != nullptr;
  fix_ = static_cast<FixPropertyAtom *>(
      modify->find_fix_property(kContactCountName, "property/atom", "scalar", 0, 0, "sintering", false));
  if (fix_)
    return;
  // Default value "none": LIGGGHTS then leaves the values alone. With a number it set every atom to it in the
  // set-up of the first run, after the set-up's pair pass had counted and before the walls' pass, whose
  // implicit dashpots then took the particles for free of contacts (the first force differed from that of any
  // later run). The pair model counts every local and ghost atom before the values are used in a pass.
  const char *args[] = {
      kContactCountName, "all", "property/atom", kContactCountName, "scalar", "no", "yes", "yes", "none"};
  modify->add_fix(9, const_cast<char **>(args));
  fix_ = static_cast<FixPropertyAtom *>(
      modify->find_fix_property(kContactCountName, "property/atom", "scalar", 0, 0, "sintering"));
  fix_->set_all(0.0);
}

void ContactCounts::count() {
  double *counts = fix_->vector_atom;
  const int nall = atom->nlocal + atom->nghost;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nall; ++i)
    counts[i] = 0.0;
  const bool newton = force->newton_pair;
  forEachOverlappingPair(lmp, [&](int i, int j, const double *, double, double) {
    counts[i] += 1.0;
    if (newton || j < nlocal)
      counts[j] += 1.0;
  });
  if (newton)
    fix_->do_reverse_comm();
  fix_->do_forward_comm();
}

void ModelState::registerSettings(Settings &settings) {
  settings.registerOnOff("implicitDashpot", implicit, true);
  settings.registerOnOff("stabilityCheck", stability_check, true);
  settings.registerDoubleSetting("maxOverlapChange", max_overlap_change, 1.0);
  checkSettingWords();
}

void ModelState::checkSettingWords() const {
  // LIGGGHTS 3.8's Settings read the word after a keyword without looking whether there is one (at the
  // end of a fix wall/gran line a crash, of a pair_style line text of an earlier command) and take any
  // text for a number (atof): so the words of the command being read (pair_style or fix wall/gran, whose
  // model this is) are checked before they parse them.
  // The settings come after the model words (the fix ID, group and style before them may be any names).
  const int narg = lmp_->input->narg;
  char **const arg = lmp_->input->arg;
  int first = 0;
  while (first < narg && std::string(arg[first]) != "model")
    ++first;
  for (int k = first + 1; k < narg; ++k) {
    const std::string key = arg[k];
    const bool on_off = key == "implicitDashpot" || key == "stabilityCheck";
    if (!on_off && key != "maxOverlapChange")
      continue;
    const std::string accepted = on_off ? "on or off" : "a number in [0, inf), 0 = off";
    if (k + 1 >= narg)
      lmp_->error->all(FLERR, ("sintering: " + key + " needs a value (" + accepted + ")").c_str());
    const std::string value = arg[k + 1];
    const double number = parseNumber(value);
    const bool valid = on_off ? value == "on" || value == "off" : number >= 0.0 && std::isfinite(number);
    if (!valid)
      lmp_->error->all(FLERR, ("sintering: " + key + " = " + value + " is not " + accepted).c_str());
  }
}

void ModelState::connect(const char *caller, bool tangential) {
  parameters.connect(caller, tangential);
  contacts.connect();
  drives_motion = lmp_->modify->find_fix_style("sinter/implicit", 0) == nullptr;
  wall_sinks.clear();
  for (int k = 0; k < lmp_->modify->nfix; ++k)
    if (auto *sink = dynamic_cast<WallContactSink *>(lmp_->modify->fix[k]))
      wall_sinks.push_back(sink);
}

void setTimeStep(LAMMPS *lmp, double dt, bool this_step) {
  Update *update = lmp->update;
  if (this_step) {
    update->atime += static_cast<double>(update->ntimestep - 1 - update->atimestep) * update->dt;
    update->atimestep = update->ntimestep - 1;
  } else {
    update->update_time();
  }
  update->dt = dt;
  if (lmp->force->pair)
    lmp->force->pair->reset_dt();
  for (int k = 0; k < lmp->modify->nfix; ++k)
    lmp->modify->fix[k]->reset_dt();
}

void stopOnThisRank(LAMMPS *lmp, const std::string &message) {
  int rank = 0;
  MPI_Comm_rank(lmp->world, &rank);
  for (FILE *out : {lmp->screen, lmp->logfile})
    if (out) {
      std::fprintf(out, "ERROR on proc %d: %s\n", rank, message.c_str());
      std::fflush(out);
    }
  MPI_Abort(lmp->world, 1);
  std::abort(); // MPI_Abort does not return
}

void reportUnstableDashpot(LAMMPS *lmp, const char *which, int atom_i, int atom_j, bool wall, double dashpot,
                           double dt, double mobility, double mass_scaling, double neck_ratio) {
  const double ratio = stabilityNumber(dashpot, dt, mobility);
  const double mass = 1.0 / mobility;
  std::ostringstream out;
  out << "sintering: explicit " << which << " dashpot unstable at the contact of "
      << contactName(atom_i, atom_j, wall) << ": c dt / m = " << ratio << " > " << kExplicitStabilityLimit
      << " (c = " << dashpot << " N s/m, m = " << mass << " kg, dt = " << dt << " s, a/R* = " << neck_ratio
      << ", massScaling = " << mass_scaling
      << "). Stable here: massScaling >= " << mass_scaling * ratio / kExplicitStabilityLimit
      << " (the densities scaled accordingly) or timestep <= " << kExplicitStabilityLimit * mass / dashpot
      << " s; the neck keeps growing, so allow a margin, or use 'implicitDashpot on'";
  stopOnThisRank(lmp, out.str());
}

void reportWallType(LAMMPS *lmp, int i, int wall_type) {
  std::ostringstream out;
  out << "sintering: the wall touching atom " << lmp->atom->tag[i] << " has atom type " << wall_type
      << ", outside the atom types [1, " << lmp->atom->ntypes
      << "] whose properties are defined: give its fix mesh/surface a type in that range";
  stopOnThisRank(lmp, out.str());
}

void reportOverlapBeyondLaw(LAMMPS *lmp, const char *who, int i, int j, double overlap, double largest) {
  const int *tag = lmp->atom->tag;
  std::ostringstream out;
  out << who << ": the overlap of the contact of " << contactName(tag[i], j < 0 ? 0 : tag[j], j < 0)
      << " is h = " << overlap
      << (std::isfinite(overlap) ? " m, as large as the radius " : " m, not finite, against the radius ")
      << largest
      << " m of the smaller sphere: the attraction of Eq. (2a) never ends, so the law pulls the centres "
         "together (where the contact has no direction), far beyond the neck's equilibrium size; the run "
         "went on past the end of sintering, or the spheres were placed into each other";
  stopOnThisRank(lmp, out.str());
}

void reportOverlapJump(LAMMPS *lmp, const char *who, int atom_i, int atom_j, bool wall, double ratio,
                       double limit, double overlap, double equivalent_radius, double dt) {
  std::ostringstream out;
  out << who << ": the overlap of the contact of " << contactName(atom_i, atom_j, wall) << " would change by "
      << ratio << " times max(h, " << kOverlapFloor << " R*) in one step (h = " << overlap
      << " m, R* = " << equivalent_radius << " m, dt = " << dt
      << " s), more than maxOverlapChange = " << limit
      << ": the time step jumps over the neck kinetics (a new contact, or too small a mass). Choose timestep "
         "<= "
      << dt * limit / ratio << " s";
  // fix sinter/adapt bounds the step by the neck change and the displacement, not by this check.
  if (lmp->modify->n_fixes_style_strict("sinter/adapt") > 0)
    out << " (fix sinter/adapt: a smaller dtMin, dtMax or neckChange)";
  else
    out << ", fix sinter/adapt for an adaptive time step";
  out << ", or a larger massScaling";
  stopOnThisRank(lmp, out.str());
}

} // namespace liggghts
} // namespace sintering
