#include "sintering_law.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

namespace sintering {

double diffusionParameter(const Material &material, double temperature) {
  // Eq. (2c) with D_b = D_0b exp(-Q_b / (R T)).
  const double boundary_diffusion =
      material.boundaryDiffusivity * std::exp(-material.activationEnergy / (kGasConstant * temperature));
  return material.atomicVolume * boundary_diffusion / (kBoltzmann * temperature);
}

Coefficients makeCoefficients(const Material &material, double temperature) {
  const double delta_b = diffusionParameter(material, temperature);
  const double half_angle = 0.5 * material.dihedralAngle;
  Coefficients c{};
  c.radiusDriving = kPi * material.surfaceEnergy * 4.0 * (1.0 - std::cos(half_angle));
  c.neckDriving = kPi * material.surfaceEnergy * std::sin(half_angle);
  c.normalViscosity = kPi / (8.0 * delta_b);
  c.tangentialViscosity = material.tangentialViscosity * kPi / (8.0 * delta_b);
  c.maxNeckRatio = std::sin(half_angle);
  c.dihedralAngle = material.dihedralAngle;
  c.inverseTimeUnit = 8.0 * delta_b * material.surfaceEnergy;
  return c;
}

double stepAveragedNormalDashpot(const Coefficients &c, double equivalent_radius, double overlap, double dt) {
  const double a2 = neckRadiusSquared(c, equivalent_radius, overlap);
  const double a = std::sqrt(a2);
  const double r2 = equivalent_radius * equivalent_radius;
  const double reduced_step = dt * c.inverseTimeUnit / (r2 * r2);
  const double x = exact::neckRatio(a / equivalent_radius, reduced_step, c.dihedralAngle);
  const double growth = 0.5 * x * x * equivalent_radius - std::max(overlap, 0.0);
  if (!(growth > 0.0))
    return normalDashpot(c, a2);
  return sinteringForce(c, equivalent_radius, a) * dt / growth;
}

void CoefficientTable::setMaterials(int ntypes, std::vector<Material> materials) {
  stride_ = ntypes + 1;
  materials_ = std::move(materials);
  coefficients_.assign(materials_.size(), Coefficients{});
  temperature_ = 0.0;
}

bool CoefficientTable::setTemperature(double temperature) {
  if (temperature == temperature_)
    return false;
  temperature_ = temperature;
  problem_.clear();
  for (std::size_t k = 0; k < materials_.size(); ++k) {
    coefficients_[k] = makeCoefficients(materials_[k], temperature);
    const int itype = static_cast<int>(k) / stride_, jtype = static_cast<int>(k) % stride_;
    if (itype > 0 && jtype > 0 && problem_.empty()) {
      const std::string problem = coefficientProblem(materials_[k], coefficients_[k], temperature);
      if (!problem.empty())
        problem_ = problem + " (atom types " + std::to_string(itype) + " " + std::to_string(jtype) + ")";
    }
  }
  return true;
}

std::string coefficientProblem(const Material &m, const Coefficients &c, double temperature) {
  const double delta_b = diffusionParameter(m, temperature);
  const bool delta_b_usable = delta_b >= std::numeric_limits<double>::min() && std::isfinite(delta_b);
  if (delta_b_usable && std::isfinite(c.tangentialViscosity) && std::isfinite(c.inverseTimeUnit))
    return {};
  std::ostringstream out;
  out << "at T = " << temperature << " K ";
  if (!delta_b_usable) {
    out << "the diffusion parameter Delta_b = Omega delta_b D_0b exp(-Q_b / (R T)) / (k T) of Eq. (2c) is "
        << delta_b << " m^5/(N s) (activationEnergy = " << m.activationEnergy
        << " J/mol, boundaryDiffusivity = " << m.boundaryDiffusivity
        << " m^3/s, atomicVolume = " << m.atomicVolume
        << " m^3), outside the doubles: its dashpots 1 / Delta_b are not finite; a temperature, activation "
           "energy or diffusivity nearer the material's";
    return out.str();
  }
  out << "tangentialViscosity = " << m.tangentialViscosity << " and solidSurfaceEnergy = " << m.surfaceEnergy
      << " J/m^2 with Delta_b = " << delta_b
      << " m^5/(N s) give dashpot or time-scale coefficients beyond the doubles (Eqs. 2a, 2b)";
  return out.str();
}

namespace exact {

namespace {
struct DrivingTerms {
  double a; // A = 4 (1 - cos(psi/2))
  double b; // B = sin(psi/2)
};
DrivingTerms drivingTerms(double dihedral_angle) {
  return {4.0 * (1.0 - std::cos(0.5 * dihedral_angle)), std::sin(0.5 * dihedral_angle)};
}
// integral_0^x s^5 / (A + B s) ds = (1/A) sum_n (-B/A)^n x^(6+n) / (6+n); B x / A <= cos^2(psi/4)/2 <= 1/2
// for x <= sin(psi/2), so the series converges at least like 2^-n and has no cancellation.
double primitive(double x, DrivingTerms d) {
  const double q = -d.b * x / d.a;
  double power = std::pow(x, 6);
  double sum = 0.0;
  for (int n = 0; n < 200; ++n) {
    const double term = power / (6 + n);
    sum += term;
    if (std::fabs(term) <= 1e-18 * std::fabs(sum))
      break;
    power *= q;
  }
  return sum / d.a;
}
} // namespace

double timeUnit(double equivalent_radius, double diffusion_parameter, double surface_energy) {
  const double r2 = equivalent_radius * equivalent_radius;
  return r2 * r2 / (8.0 * diffusion_parameter * surface_energy);
}

double reducedTime(double x0, double x, double dihedral_angle) {
  const DrivingTerms d = drivingTerms(dihedral_angle);
  return primitive(x, d) - primitive(x0, d);
}

double neckRatio(double x0, double reduced_time, double dihedral_angle) {
  const DrivingTerms d = drivingTerms(dihedral_angle);
  const double x_max = d.b;
  const double target = primitive(x0, d) + reduced_time;
  if (target >= primitive(x_max, d))
    return x_max;
  // Newton from the leading-order guess x^6 / (6 A), kept inside the bracket [lo, hi].
  double lo = x0, hi = x_max;
  double x = std::clamp(std::pow(6.0 * d.a * target, 1.0 / 6.0), lo, hi);
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double residual = primitive(x, d) - target;
    if (residual > 0.0)
      hi = x;
    else
      lo = x;
    const double slope = std::pow(x, 5) / (d.a + d.b * x);
    double next = slope > 0.0 ? x - residual / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi))
      next = 0.5 * (lo + hi);
    if (std::fabs(next - x) <= 1e-15 * x)
      return next;
    x = next;
  }
  return x;
}

double overlap(double h0, double t, double equivalent_radius, double diffusion_parameter,
               double surface_energy, double dihedral_angle) {
  const double tau = timeUnit(equivalent_radius, diffusion_parameter, surface_energy);
  const double x0 = std::sqrt(2.0 * h0 / equivalent_radius);
  const double x = neckRatio(x0, t / tau, dihedral_angle);
  return 0.5 * x * x * equivalent_radius;
}

} // namespace exact

} // namespace sintering
