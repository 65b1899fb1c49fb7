// Grain-boundary-diffusion sintering law of Wang & Chen, Acta Mech. Sin. 28 (2012) 146,
// Eqs. (2a)-(2c), with the conventions of the README (model page, "Description"):
//   h   total overlap R1 + R2 - |x1 - x2| (> 0 overlapping)
//   R*  = 2 R1 R2 / (R1 + R2)             (Sect. 2.2; R2 -> infinity for a wall: R* = 2 R1)
//   a   = sqrt(2 R* h)                     (Coble neck, Eq. 2a), capped at R* sin(psi/2)
//   N   = c_n dh/dt - F_s                  (Eq. 2a, positive = repulsive)
//   T   = -eta c_t du/dt                   (Eq. 2b)
// Plain C++ with no LIGGGHTS types: the LIGGGHTS models in normal_model_sintering.h and
// tangential_model_sintering.h only adapt it.
#ifndef SINTERING_LAW_H
#define SINTERING_LAW_H

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace sintering {

inline constexpr double kBoltzmann = 1.380649e-23;  // k [J/K]
inline constexpr double kGasConstant = 8.314462618; // R [J/(mol K)]
inline constexpr double kPi = 3.14159265358979323846;

// The longest time step the law takes: beyond it its products overflow (the time scale of 22 um copper
// spheres at 1050 C is 7e7 s). kStepRange says so in messages.
inline constexpr double kLongestStep = 1e20;
inline constexpr const char *kStepRange = "(0, 1e20] s";

// The explicit (velocity-Verlet) dashpot is stable while c dt / m <= 2.
inline constexpr double kExplicitStabilityLimit = 2.0;

// Table 1 of the paper, per pair of materials, in SI units.
struct Material {
  double boundaryDiffusivity; // delta_b D_0b [m^3/s]
  double activationEnergy;    // Q_b [J/mol]
  double atomicVolume;        // Omega [m^3]
  double surfaceEnergy;       // gamma_s [J/m^2]
  double dihedralAngle;       // psi [rad]
  double tangentialViscosity; // eta [-], Eq. (2b)
};

// Coefficients derived from a Material at one temperature, computed once per type pair.
struct Coefficients {
  double radiusDriving;       // pi gamma_s 4 (1 - cos(psi/2))  [N/m], times R* in F_s (Eq. 2a)
  double neckDriving;         // pi gamma_s sin(psi/2)          [N/m], times a in F_s (Eq. 2a)
  double normalViscosity;     // pi / (8 Delta_b)               c_n = normalViscosity a^4 (Eq. 2a)
  double tangentialViscosity; // eta pi / (8 Delta_b)           c_t = tangentialViscosity a^2 R*^2 (Eq. 2b)
  double maxNeckRatio;        // sin(psi/2): the neck stops growing at a = R* sin(psi/2)
  double dihedralAngle;       // psi [rad]
  double inverseTimeUnit;     // 8 Delta_b gamma_s: the two-sphere time unit is tau = R*^4 / inverseTimeUnit
};

// Eq. (2c): Delta_b = Omega delta_b D_0b exp(-Q_b / (R T)) / (k T)  [m^5 / (N s)].
double diffusionParameter(const Material &material, double temperature);

Coefficients makeCoefficients(const Material &material, double temperature);

// R* = 2 R1 R2 / (R1 + R2) (Sect. 2.2).
inline double equivalentRadius(double radius1, double radius2);
// R* of a sphere on a flat wall, the limit R2 -> infinity.
inline double wallEquivalentRadius(double radius);

// Coble neck a^2 = 2 R* h, capped at (R* sin(psi/2))^2; zero for h <= 0. The dashpots depend on a^2
// only, so that the square root of a stays off their path.
inline double neckRadiusSquared(const Coefficients &c, double equivalent_radius, double overlap);
// Coble neck a = sqrt(2 R* h), capped at R* sin(psi/2); zero for h <= 0.
inline double neckRadius(const Coefficients &c, double equivalent_radius, double overlap);
// F_s = pi gamma_s [4 R* (1 - cos(psi/2)) + a sin(psi/2)], the attraction of Eq. (2a).
inline double sinteringForce(const Coefficients &c, double equivalent_radius, double neck_radius);
// c_n = pi a^4 / (8 Delta_b), Eq. (2a), from a^2.
inline double normalDashpot(const Coefficients &c, double neck_radius_squared);
// eta c_t = eta pi a^2 R*^2 / (8 Delta_b), Eq. (2b), from a^2.
inline double tangentialDashpot(const Coefficients &c, double equivalent_radius, double neck_radius_squared);

// Overlaps below this fraction of R* count as this much when judging how fast an overlap changes, so
// that a contact that just formed (h -> 0) is judged by its absolute change.
inline constexpr double kOverlapFloor = 0.01;

// max(h, kOverlapFloor R*): the overlap against which a contact's change in one step is judged.
inline double overlapScale(double overlap, double equivalent_radius);
// |dh/dt| dt / overlapScale(h, R*): how much a contact's overlap changes in one step, relative to
// itself. Far above 1 the step jumps over the neck kinetics (its error grows like this ratio).
inline double overlapChangeRatio(double overlap_rate, double dt, double overlap, double equivalent_radius);
// overlapChangeRatio(...) > limit, without its division (evaluated on every contact and step).
inline bool overlapChangeExceeds(double overlap_rate, double dt, double overlap, double equivalent_radius,
                                 double limit);

// The integrator works with mobilities 1/m, which add up where masses would need divisions.
// Dimensionless c dt / m = c dt mobility of a dashpot c acting over a step dt.
inline double stabilityNumber(double dashpot, double dt, double mobility);
// Factor 1 / (1 + c dt / m) that turns the explicit dashpot force F - c v into the force of the
// implicit (backward Euler) kick of the same step: v_new = (v + dt F / m) / (1 + c dt / m).
inline double implicitFactor(double dashpot, double dt, double mobility);

// Mobility of the share of a pair's effective mass that one contact may use when particles i and j
// carry zi and zj contacts: max(zi, zj, 1) / meff. Bounds the Gershgorin sum of c dt / m over all
// contacts of a particle, so that a particle with Z contacts stays stable.
inline double contactMobility(double pair_mobility, double contacts_i, double contacts_j);

// Moment of inertia of a sphere in units of m r^2, as LIGGGHTS integrates spheres (I = 2/5 m r^2).
inline constexpr double kSphereInertia = 0.4;
// A sphere's share of the mobility of a sliding mode whose tangential force acts at the lever arm l
// from its centre: 1/m + l^2/I = (r^2 + l^2 / kSphereInertia) / (m r^2).
inline double sphereSlidingMobility(double mass, double radius, double lever_arm);
// Mobility of the sliding mode of a pair: the sum of both spheres' shares (a wall adds nothing).
inline double slidingMobility(double mass_i, double radius_i, double mass_j, double radius_j,
                              double lever_arm);

// Per-contact functions are defined here, inline: they run once or more per contact and step.
inline double equivalentRadius(double radius1, double radius2) {
  return 2.0 * radius1 * radius2 / (radius1 + radius2);
}
inline double wallEquivalentRadius(double radius) { return 2.0 * radius; }
inline double neckRadiusSquared(const Coefficients &c, double equivalent_radius, double overlap) {
  if (overlap <= 0.0)
    return 0.0;
  const double largest = c.maxNeckRatio * equivalent_radius;
  return std::min(2.0 * equivalent_radius * overlap, largest * largest);
}
inline double neckRadius(const Coefficients &c, double equivalent_radius, double overlap) {
  return std::sqrt(neckRadiusSquared(c, equivalent_radius, overlap));
}
inline double sinteringForce(const Coefficients &c, double equivalent_radius, double neck_radius) {
  return c.radiusDriving * equivalent_radius + c.neckDriving * neck_radius;
}
inline double normalDashpot(const Coefficients &c, double neck_radius_squared) {
  return c.normalViscosity * neck_radius_squared * neck_radius_squared;
}
inline double tangentialDashpot(const Coefficients &c, double equivalent_radius, double neck_radius_squared) {
  return c.tangentialViscosity * neck_radius_squared * equivalent_radius * equivalent_radius;
}
inline double overlapScale(double overlap, double equivalent_radius) {
  return std::max(overlap, kOverlapFloor * equivalent_radius);
}
inline double overlapChangeRatio(double overlap_rate, double dt, double overlap, double equivalent_radius) {
  return std::fabs(overlap_rate) * dt / overlapScale(overlap, equivalent_radius);
}
inline bool overlapChangeExceeds(double overlap_rate, double dt, double overlap, double equivalent_radius,
                                 double limit) {
  return std::fabs(overlap_rate) * dt > limit * overlapScale(overlap, equivalent_radius);
}
inline double stabilityNumber(double dashpot, double dt, double mobility) { return dashpot * dt * mobility; }
inline double implicitFactor(double dashpot, double dt, double mobility) {
  return 1.0 / (1.0 + stabilityNumber(dashpot, dt, mobility));
}
inline double contactMobility(double pair_mobility, double contacts_i, double contacts_j) {
  return pair_mobility * std::max({contacts_i, contacts_j, 1.0});
}
inline double sphereSlidingMobility(double mass, double radius, double lever_arm) {
  const double r2 = radius * radius;
  return (r2 + lever_arm * lever_arm * (1.0 / kSphereInertia)) / (mass * r2);
}
inline double slidingMobility(double mass_i, double radius_i, double mass_j, double radius_j,
                              double lever_arm) {
  return sphereSlidingMobility(mass_i, radius_i, lever_arm) +
         sphereSlidingMobility(mass_j, radius_j, lever_arm);
}

// The normal dashpot that, with the sintering force of the start of a step, gives an isolated pair the
// mean approach velocity of the exact quasi-static solution over the whole step:
//   c_eff = F_s(h) dt / (h_exact(h, dt) - h).
// Equal to c_n(a) for small steps; finite for a contact that just formed (h -> 0), whose exact overlap
// grows like (t)^(1/3) while c_n(a) -> 0. Used by fix sinter/implicit to step over neck formation.
double stepAveragedNormalDashpot(const Coefficients &c, double equivalent_radius, double overlap, double dt);

// Coefficients for every pair of types 1..n (row-major, index 0 unused), recomputed only when the
// temperature changes.
class CoefficientTable {
public:
  void setMaterials(int ntypes, std::vector<Material> materials);
  // Returns true when the coefficients were recomputed; problem() then says whether they are usable.
  bool setTemperature(double temperature);
  // Empty, or what makes the coefficients of the last temperature unusable (coefficientProblem), with the
  // atom types.
  const std::string &problem() const { return problem_; }
  const Coefficients &at(int itype, int jtype) const { return coefficients_[itype * stride_ + jtype]; }
  const Material &material(int itype, int jtype) const { return materials_[itype * stride_ + jtype]; }
  double temperature() const { return temperature_; }

private:
  int stride_ = 0;
  double temperature_ = 0.0;
  std::vector<Material> materials_;
  std::vector<Coefficients> coefficients_;
  std::string problem_;
};

// Empty when Delta_b (Eq. 2c) is a positive, finite double at `temperature` and so are the coefficients
// made from it; otherwise what is wrong, naming the temperature and the properties: values inside their
// ranges may still leave the doubles (exp(-Q_b / (R T)) is 0 for copper below about 15 K), and the
// dashpots 1 / Delta_b would be infinite.
std::string coefficientProblem(const Material &material, const Coefficients &c, double temperature);

// The overlap h a contact may reach: the radius of its smaller sphere (of the sphere, at a wall). The
// attraction of Eq. (2a) never ends, so a long enough run pulls the centres together, where the contact
// has no direction.
inline double largestOverlap(double radius_i, double radius_j, bool wall) {
  return wall ? radius_i : std::min(radius_i, radius_j);
}

// The exact quasi-static (massless) two-sphere solution: N = 0 gives
//   dh/dt = F_s / c_n = 8 Delta_b gamma_s (A R* + B a) / a^4,  A = 4 (1 - cos(psi/2)), B = sin(psi/2),
// which is separable in x = a / R*:  dt / tau = x^5 / (A + B x) dx,  tau = R*^4 / (8 Delta_b gamma_s).
namespace exact {
// tau = R*^4 / (8 Delta_b gamma_s) [s].
double timeUnit(double equivalent_radius, double diffusion_parameter, double surface_energy);
// (t(x) - t(x0)) / tau = integral from x0 to x of s^5 / (A + B s) ds, for 0 <= x0 <= x <= sin(psi/2).
double reducedTime(double x0, double x, double dihedral_angle);
// Inverse of reducedTime: the neck ratio x = a / R* reached after the reduced time t / tau from x0.
double neckRatio(double x0, double reduced_time, double dihedral_angle);
// Total overlap h(t) of two spheres starting from h0 at t = 0 (h = x^2 R* / 2).
double overlap(double h0, double t, double equivalent_radius, double diffusion_parameter,
               double surface_energy, double dihedral_angle);
} // namespace exact

} // namespace sintering

#endif
