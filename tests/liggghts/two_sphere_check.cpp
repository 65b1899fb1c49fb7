// Compares a two-sphere CSV (t,h,a,vn) written by cases/two_spheres/in.two_spheres with the exact
// quasi-static solution of sintering_law.h, within a tolerance derived from the error formulas:
//
//   The simulated overlap runs behind (or ahead of) the exact one by a time offset dt_off, so
//   |h - h_exact| / h <= dt_off * f(h) / h with f = dh/dt of the exact solution, where
//   dt_off <= (dt/2) ln(f(h0)/f(h)) + dt      (forward-Euler positions: a left Riemann sum of 1/f)
//           + 2 m_c / c_n(h0)                 (inertia: start from rest and the lag m/c_n df/dt,
//                                              integral of (m/c_n) |f'|/f dh <= m/c_n(h0) for
//                                              f ~ h^-2, c_n ~ h^2).
//   The bound is multiplied by a safety factor of 2 (f is only close to a power law).
// With --slip FILE (t,ut from -var slip) and --eta, it also checks that a seeded sliding velocity
// decays as du/dt = -(eta c_t / m_t) u (Eq. 2b), m_t the sliding-mode mass of sintering_law.h:
// ln(u/u0) = -integral of eta c_t(h(t)) / m_t dt, to 1 % of the integral (trapezoid rule over the
// rows; the implicit kick adds a relative error of about k dt / 2, the explicit one about the same).
// With --neck-change TOL (fix sinter/adapt), dt is the first step and the offset grows by 2 TOL t.
// With --ramp (K/s) the temperature rises linearly (a heating schedule) and the exact solution is
// taken in the reduced time s = integral dt / tau(T(t)), in which it does not depend on T.
// Exit status 0 when every row is within its tolerance and the last row's tolerance is below
// --max-final-tolerance (so that the comparison means something), 1 otherwise.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "sintering_law.h"

namespace {

using namespace sintering;

struct Row {
  double t, h, a, vn;
};

std::vector<Row> readCsv(const std::string &path) {
  std::ifstream in(path);
  std::string line;
  std::vector<Row> rows;
  if (!std::getline(in, line) || line != "t,h,a,vn") {
    std::cerr << path << ": expected the header t,h,a,vn, got '" << line << "'\n";
    std::exit(2);
  }
  while (std::getline(in, line)) {
    Row r{};
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &r.t, &r.h, &r.a, &r.vn) != 4) {
      std::cerr << path << ": bad row '" << line << "'\n";
      std::exit(2);
    }
    rows.push_back(r);
  }
  return rows;
}

// Compares ln(u/u0) with -integral of k(h(t)) dt while u/u0 > 1e-6.
template <typename Rate>
bool slipDecays(const std::string &path, const std::vector<Row> &rows, double u0, Rate rate) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  if (line != "t,ut") {
    std::cerr << path << ": expected the header t,ut\n";
    return false;
  }
  double integral = 0.0, t_previous = 0.0, k_previous = rate(rows.front().h), worst = 0.0;
  std::size_t checked = 0;
  for (const Row &r : rows) {
    double t = 0.0, u = 0.0;
    if (!std::getline(in, line) || std::sscanf(line.c_str(), "%lf,%lf", &t, &u) != 2 || t != r.t) {
      std::cerr << path << ": rows do not match the overlap file at t = " << r.t << "\n";
      return false;
    }
    const double k = rate(r.h);
    integral += 0.5 * (k + k_previous) * (t - t_previous);
    t_previous = t;
    k_previous = k;
    if (u < 1e-6 * u0)
      break;
    const double error = std::fabs(-std::log(u / u0) - integral) / integral;
    worst = std::max(worst, error);
    ++checked;
    if (!(error < 0.01)) {
      std::cerr << path << ": t = " << t << ", ln(u0/u) = " << -std::log(u / u0) << ", predicted " << integral
                << " (relative error " << error << ")\n";
      return false;
    }
  }
  std::cout << path << ": slip decay over " << checked << " rows down to ln(u0/u) = " << integral
            << ", max relative error " << worst << "\n";
  return checked >= 100 && integral > 3.0;
}

} // namespace

int main(int argc, char **argv) {
  std::map<std::string, double> opt{
      {"radius1", 22e-6}, {"radius2", 22e-6}, {"temperature", 1323.15},      {"beta", 1.0},    {"dt", 1.0},
      {"h0", 0.01},       {"density", 8960},  {"max-final-tolerance", 0.02}, {"eta", 0.0},     {"ut0", 0.0},
      {"wall", 0.0},      {"ramp", 0.0},      {"neck-change", 0.0},          {"min-rows", 200}};
  std::string csv, slip;
  for (int k = 1; k + 1 < argc; k += 2) {
    const std::string key = std::string(argv[k]).substr(2);
    if (key == "csv")
      csv = argv[k + 1];
    else if (key == "slip")
      slip = argv[k + 1];
    else if (opt.count(key))
      opt[key] = std::atof(argv[k + 1]);
    else {
      std::cerr << "unknown option " << argv[k] << "\n";
      return 2;
    }
  }
  // Copper, Table 1 (cases/include/copper.in).
  const Material copper{5.12e-15, 1.05e5, 1.18e-29, 1.72, 146.0 * kPi / 180.0, opt["eta"]};
  const double r1 = opt["radius1"], r2 = opt["radius2"];
  // --wall 1: sphere 1 on a flat wall, R* = 2 R1 and meff = m1 (the limit R2 -> infinity).
  const bool wall = opt["wall"] != 0.0;
  const double rstar = wall ? wallEquivalentRadius(r1) : equivalentRadius(r1, r2);
  // --ramp K/s: the heating schedule T(t) = temperature + ramp t (variable sinteringTemperature).
  const double t0 = opt["temperature"], ramp = opt["ramp"];
  auto temperatureAt = [&](double t) { return t0 + ramp * t; };
  const double delta_b = diffusionParameter(copper, t0);
  const Coefficients c = makeCoefficients(copper, t0);
  // Reduced time s(t) = integral of dt / tau(T(t)) (Simpson's rule, 64 panels per interval): the exact
  // solution in s does not depend on T, so h(t) = h_exact(s(t)).
  auto reducedTimeIncrement = [&](double ta, double tb) {
    const int panels = 64;
    const double width = (tb - ta) / panels;
    double sum = 0.0;
    for (int k = 0; k <= panels; ++k) {
      const double weight = (k == 0 || k == panels) ? 1.0 : (k % 2 ? 4.0 : 2.0);
      const double delta = diffusionParameter(copper, temperatureAt(ta + k * width));
      sum += weight / exact::timeUnit(rstar, delta, copper.surfaceEnergy);
    }
    return sum * width / 3.0;
  };
  const double h0 = opt["h0"] * rstar;
  const double dt = opt["dt"];
  const double mass1 = opt["beta"] * opt["density"] * 4.0 / 3.0 * kPi * r1 * r1 * r1;
  const double mass2 = opt["beta"] * opt["density"] * 4.0 / 3.0 * kPi * r2 * r2 * r2;
  const double meff = wall ? mass1 : mass1 * mass2 / (mass1 + mass2);
  auto rateAt = [&](double h, double temperature) {
    const Coefficients ct = makeCoefficients(copper, temperature);
    const double a = neckRadius(ct, rstar, h);
    return sinteringForce(ct, rstar, a) / normalDashpot(ct, a * a);
  };
  auto rate = [&](double h) { return rateAt(h, t0); };
  const double inertial_delay = 2.0 * meff / normalDashpot(c, neckRadiusSquared(c, rstar, h0));

  const std::vector<Row> rows = readCsv(csv);
  if (rows.size() < opt["min-rows"]) {
    std::cerr << csv << ": " << rows.size() << " rows, expected at least " << opt["min-rows"] << "\n";
    return 1;
  }
  // A sliding pair is not the symmetric problem of the exact solution (the slide also moves the
  // centres apart), so only the decay of the slip is checked.
  if (!slip.empty())
    return slipDecays(slip, rows, opt["ut0"],
                      [&](double h) {
                        const double a = neckRadius(c, rstar, h);
                        const double lever = 0.5 * (r1 + r2 - h);
                        return tangentialDashpot(c, rstar, a * a) *
                               slidingMobility(mass1, r1, mass2, r2, lever);
                      })
               ? 0
               : 1;
  double worst_ratio = 0.0, worst_error = 0.0, final_tolerance = 0.0, final_error = 0.0;
  int failures = 0;
  double reduced_time = 0.0, t_previous = 0.0;
  const double x0 = std::sqrt(2.0 * h0 / rstar);
  for (const Row &r : rows) {
    reduced_time += reducedTimeIncrement(t_previous, r.t);
    t_previous = r.t;
    const double x = exact::neckRatio(x0, reduced_time, copper.dihedralAngle);
    const double h_exact = 0.5 * x * x * rstar;
    const double f = rateAt(h_exact, temperatureAt(r.t));
    // Adaptive steps (--neck-change TOL) change h by eps = 2 TOL per step (h ~ a^2): the same left
    // Riemann sum then runs ahead by about eps t.
    const double adaptive_offset = 2.0 * opt["neck-change"] * r.t;
    const double offset =
        0.5 * dt * std::log(rate(h0) / rate(h_exact)) + dt + inertial_delay + adaptive_offset;
    const double tolerance = 2.0 * offset * f / h_exact + 1e-9;
    const double error = std::fabs(r.h - h_exact) / h_exact;
    const double neck_error = std::fabs(r.a - std::sqrt(2.0 * rstar * r.h)) / r.a;
    if (!(error <= tolerance) || !(neck_error < 1e-9)) {
      if (failures++ < 5)
        std::cerr << "t = " << r.t << ": h = " << r.h << ", exact " << h_exact << ", relative error " << error
                  << " > tolerance " << tolerance << " (or a != sqrt(2 R* h): " << neck_error << ")\n";
    }
    worst_ratio = std::max(worst_ratio, error / tolerance);
    worst_error = std::max(worst_error, error);
    final_tolerance = tolerance;
    final_error = error;
  }
  std::cout << csv << ": " << rows.size() << " rows, R* = " << rstar
            << " m, tau = " << exact::timeUnit(rstar, delta_b, copper.surfaceEnergy)
            << " s, h_end/R* = " << rows.back().h / rstar << ", max relative error " << worst_error
            << ", final relative error " << final_error << ", max error/tolerance " << worst_ratio
            << ", final tolerance " << final_tolerance << "\n";
  if (final_tolerance > opt["max-final-tolerance"]) {
    std::cerr << "the final tolerance " << final_tolerance << " exceeds " << opt["max-final-tolerance"]
              << ": the run does not test the law; choose a longer tend, a smaller dt or beta\n";
    return 1;
  }
  if (failures)
    std::cerr << failures << " rows outside tolerance\n";
  return failures ? 1 : 0;
}
