// The sintering law (contact_models/sintering_law.h) against values computed by hand from
// Eqs. (2a)-(2c) and Table 1, and the exact two-sphere solution against numerical quadrature.
#include <gtest/gtest.h>

#include <cmath>

#include "sintering_law.h"
#include "sintering_parameters.h"

namespace {

using namespace sintering;

constexpr double kDegree = kPi / 180.0;

Material copper(double eta = 0.4) { return Material{5.12e-15, 1.05e5, 1.18e-29, 1.72, 146.0 * kDegree, eta}; }

TEST(DiffusionParameter, MatchesTable1ValuesOfPhysicsNotes) {
  // Delta_b = Omega delta_b D0b exp(-Qb/(R T)) / (k T), evaluated by hand at 1050 C:
  // exp(-105000 / (8.314462618 * 1323.15)) = 7.2103e-5; 1.18e-29 * 5.12e-15 * 7.2103e-5 / (1.380649e-23 *
  // 1323.15).
  const double t = 1323.15;
  const double by_hand = 1.18e-29 * 5.12e-15 * std::exp(-105000.0 / (8.314462618 * t)) / (1.380649e-23 * t);
  EXPECT_NEAR(diffusionParameter(copper(), t), by_hand, 1e-12 * by_hand);
  EXPECT_NEAR(diffusionParameter(copper(), t), 2.37e-28, 0.005 * 2.37e-28);
  EXPECT_NEAR(diffusionParameter(copper(), 1123.15), 5.10e-29, 0.005 * 5.10e-29);
  EXPECT_NEAR(diffusionParameter(copper(), 1223.15), 1.17e-28, 0.005 * 1.17e-28);
}

TEST(Coefficients, DrivingTermsAtPsi146) {
  const Coefficients c = makeCoefficients(copper(), 1323.15);
  // A = 4 (1 - cos 73 deg) = 2.830513, B = sin 73 deg = 0.956305 (physics notes).
  EXPECT_NEAR(c.radiusDriving / (kPi * 1.72), 2.830513, 1e-6);
  EXPECT_NEAR(c.neckDriving / (kPi * 1.72), 0.956305, 1e-6);
  EXPECT_NEAR(c.maxNeckRatio, 0.956305, 1e-6);
  const double delta_b = diffusionParameter(copper(), 1323.15);
  EXPECT_DOUBLE_EQ(c.normalViscosity, kPi / (8.0 * delta_b));
  EXPECT_DOUBLE_EQ(c.tangentialViscosity, 0.4 * kPi / (8.0 * delta_b));
}

TEST(Geometry, EquivalentRadiusAndCobleNeck) {
  EXPECT_DOUBLE_EQ(equivalentRadius(2.0, 2.0), 2.0);
  EXPECT_DOUBLE_EQ(equivalentRadius(1.0, 3.0), 1.5); // 2*1*3/4
  EXPECT_DOUBLE_EQ(equivalentRadius(3.0, 1.0), equivalentRadius(1.0, 3.0));
  EXPECT_DOUBLE_EQ(wallEquivalentRadius(2.0), 4.0);
  const Coefficients c = makeCoefficients(copper(), 1323.15);
  EXPECT_DOUBLE_EQ(neckRadius(c, 1.5, 0.03), std::sqrt(2.0 * 1.5 * 0.03));
  EXPECT_EQ(neckRadius(c, 1.5, 0.0), 0.0);
  EXPECT_EQ(neckRadius(c, 1.5, -0.1), 0.0);
  // Capped at R* sin(psi/2).
  EXPECT_DOUBLE_EQ(neckRadius(c, 1.5, 10.0), 1.5 * std::sin(73.0 * kDegree));
  EXPECT_DOUBLE_EQ(neckRadiusSquared(c, 1.5, 0.03), 2.0 * 1.5 * 0.03);
  EXPECT_DOUBLE_EQ(neckRadiusSquared(c, 1.5, 10.0), std::pow(1.5 * std::sin(73.0 * kDegree), 2));
  EXPECT_EQ(neckRadiusSquared(c, 1.5, -0.1), 0.0);
}

TEST(Forces, NormalLawByHand) {
  // 22 um spheres, h = 0.02 R*, 1050 C.
  const double rstar = 22e-6, h = 0.02 * rstar;
  const Coefficients c = makeCoefficients(copper(), 1323.15);
  const double a = neckRadius(c, rstar, h);
  const double delta_b = diffusionParameter(copper(), 1323.15);
  const double fs =
      kPi * 1.72 * (4.0 * rstar * (1.0 - std::cos(73.0 * kDegree)) + a * std::sin(73.0 * kDegree));
  EXPECT_NEAR(sinteringForce(c, rstar, a), fs, 1e-12 * fs);
  const double cn = kPi * std::pow(a, 4) / (8.0 * delta_b);
  EXPECT_NEAR(normalDashpot(c, a * a), cn, 1e-12 * cn);
  const double ct = 0.4 * kPi * a * a * rstar * rstar / (8.0 * delta_b);
  EXPECT_NEAR(tangentialDashpot(c, rstar, a * a), ct, 1e-12 * ct);
  // c_t / c_n = eta (R*/a)^2 (physics notes).
  EXPECT_NEAR(tangentialDashpot(c, rstar, a * a) / normalDashpot(c, a * a), 0.4 * rstar * rstar / (a * a),
              1e-12);
  // Independent numbers: F_s = pi 1.72 (2.830513 * 22e-6 + 0.956305 * sqrt(0.04) * 22e-6) = 3.5921e-4 N.
  EXPECT_NEAR(sinteringForce(c, rstar, a), 3.5921e-4, 1e-3 * 3.5921e-4);
}

TEST(Forces, ZeroOverlapIsFiniteAndUndamped) {
  const Coefficients c = makeCoefficients(copper(), 1323.15);
  const double a = neckRadius(c, 22e-6, 0.0);
  EXPECT_EQ(normalDashpot(c, a * a), 0.0);
  EXPECT_EQ(tangentialDashpot(c, 22e-6, a * a), 0.0);
  EXPECT_NEAR(sinteringForce(c, 22e-6, a), kPi * 1.72 * 2.830513 * 22e-6, 1e-9);
  EXPECT_DOUBLE_EQ(implicitFactor(0.0, 1.0, 1.0), 1.0);
}

TEST(Integrator, ImplicitKickReachesQuasiStaticVelocity) {
  // One backward-Euler kick v_new = v + dt/m (F - c v_new) with F_eff = (F - c v) * implicitFactor.
  const double force = 2.0, dashpot = 5.0, mass = 3.0, dt = 0.7, v = 0.25;
  const double v_new = (v + dt * force / mass) / (1.0 + dashpot * dt / mass);
  const double f_eff = (force - dashpot * v) * implicitFactor(dashpot, dt, 1.0 / mass);
  EXPECT_NEAR(v + dt * f_eff / mass, v_new, 1e-15);
  // Stiff dashpot: one kick gives the quasi-static F/c, up to the remembered m v / (c dt).
  const double stiff = 1e12;
  const double v_stiff = v + dt * (force - stiff * v) * implicitFactor(stiff, dt, 1.0 / mass) / mass;
  EXPECT_NEAR(v_stiff, force / stiff, 1.001 * mass * v / (stiff * dt));
  EXPECT_NEAR(stabilityNumber(dashpot, dt, 1.0 / mass), dashpot * dt / mass, 1e-15);
}

TEST(Integrator, ContactMassShareBoundsGershgorinSum) {
  // The share of meff = 6 is meff / max(zi, zj, 1): mobility 1/6, 1/2 and 1/6 (no contacts counted).
  EXPECT_DOUBLE_EQ(contactMobility(1.0 / 6.0, 1, 1), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(contactMobility(1.0 / 6.0, 3, 2), 0.5);
  EXPECT_DOUBLE_EQ(contactMobility(1.0 / 6.0, 0, 0), 1.0 / 6.0);
  // Equal spheres, sliding mode: 1/m = 2/m + 2 (d/2)^2 / (2/5 m R^2) = 7/m for d = 2R (physics notes).
  const double m = 2.0, r = 0.5;
  EXPECT_NEAR(slidingMobility(m, r, m, r, r), 7.0 / m, 1e-14);
  // Wall: 1/m + r^2 / I = 1/m + 5/(2m) = 3.5/m.
  EXPECT_NEAR(sphereSlidingMobility(m, r, r), 3.5 / m, 1e-14);
  // Unequal spheres at lever l: 1/m1 + 1/m2 + l^2 / (0.4 m1 r1^2) + l^2 / (0.4 m2 r2^2).
  const double m1 = 1.5, r1 = 0.7, m2 = 0.2, r2 = 0.3, l = 0.45;
  const double expected = 1 / m1 + 1 / m2 + l * l / (0.4 * m1 * r1 * r1) + l * l / (0.4 * m2 * r2 * r2);
  EXPECT_NEAR(slidingMobility(m1, r1, m2, r2, l), expected, 1e-14 * expected);
}

TEST(Integrator, OverlapChangeCheckMatchesItsRatio) {
  // |dh/dt| dt / max(h, 0.01 R*): 2e-9 * 10 / max(1e-8, 0.01 * 2e-5) = 2e-8 / 2e-7 = 0.1.
  EXPECT_NEAR(overlapChangeRatio(-2e-9, 10.0, 1e-8, 2e-5), 0.1, 1e-15);
  EXPECT_NEAR(overlapChangeRatio(2e-9, 10.0, 4e-7, 2e-5), 0.05, 1e-15);
  EXPECT_TRUE(overlapChangeExceeds(-2e-9, 10.0, 1e-8, 2e-5, 0.09));
  EXPECT_FALSE(overlapChangeExceeds(-2e-9, 10.0, 1e-8, 2e-5, 0.11));
  EXPECT_FALSE(overlapChangeExceeds(2e-9, 10.0, 4e-7, 2e-5, 0.051));
}

TEST(CoefficientTable, RecomputesOnlyWhenTemperatureChanges) {
  CoefficientTable table;
  Material other = copper(0.1);
  other.surfaceEnergy = 2.0;
  table.setMaterials(
      2, {Material{}, Material{}, Material{}, Material{}, copper(), other, Material{}, other, copper()});
  EXPECT_TRUE(table.setTemperature(1323.15));
  EXPECT_FALSE(table.setTemperature(1323.15));
  EXPECT_DOUBLE_EQ(table.at(1, 2).neckDriving, kPi * 2.0 * std::sin(73.0 * kDegree));
  EXPECT_DOUBLE_EQ(table.at(2, 2).neckDriving, kPi * 1.72 * std::sin(73.0 * kDegree));
  const double hot = table.at(1, 1).normalViscosity;
  EXPECT_TRUE(table.setTemperature(1123.15));
  EXPECT_NEAR(table.at(1, 1).normalViscosity / hot, 2.37e-28 / 5.10e-29, 0.01 * 2.37 / 0.51);
}

// Composite Gauss-Legendre (5 points) of s^5 / (A + B s): an independent check of the series.
double quadrature(double x0, double x, double psi) {
  const double a = 4.0 * (1.0 - std::cos(0.5 * psi)), b = std::sin(0.5 * psi);
  const double nodes[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                           0.9061798459386640};
  const double weights[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665, 0.2369268850561891,
                             0.2369268850561891};
  const int panels = 2000;
  const double width = (x - x0) / panels;
  double sum = 0.0;
  for (int p = 0; p < panels; ++p) {
    const double mid = x0 + (p + 0.5) * width;
    for (int k = 0; k < 5; ++k) {
      const double s = mid + 0.5 * width * nodes[k];
      sum += 0.5 * width * weights[k] * std::pow(s, 5) / (a + b * s);
    }
  }
  return sum;
}

TEST(ExactSolution, SeriesMatchesQuadrature) {
  for (double psi : {60.0 * kDegree, 146.0 * kDegree, 179.0 * kDegree}) {
    for (double x : {0.01, 0.1, 0.5, std::sin(0.5 * psi)}) {
      const double expected = quadrature(0.0, x, psi);
      EXPECT_NEAR(exact::reducedTime(0.0, x, psi), expected, 1e-12 * expected) << "psi " << psi << " x " << x;
    }
  }
  // Physics notes: from a0 = 0.1 R, h/R = 0.2 (a/R = sqrt(0.4)) at t/tau = 3.19e-3.
  EXPECT_NEAR(exact::reducedTime(0.1, std::sqrt(0.4), 146.0 * kDegree), 3.19e-3, 0.005 * 3.19e-3);
}

TEST(ExactSolution, InverseAndPhysicalTimes) {
  const double psi = 146.0 * kDegree;
  for (double x : {0.05, 0.3, 0.9}) {
    const double t = exact::reducedTime(0.02, x, psi);
    EXPECT_NEAR(exact::neckRatio(0.02, t, psi), x, 1e-12);
  }
  EXPECT_DOUBLE_EQ(exact::neckRatio(0.02, 10.0, psi), std::sin(0.5 * psi));
  // tau = R^4 / (8 Delta_b gamma_s): 7.19e7 s for 22 um at 1050 C; 64 h from a0 = 0.1 R to h = 0.2 R.
  const double delta_b = diffusionParameter(copper(), 1323.15);
  const double tau = exact::timeUnit(22e-6, delta_b, 1.72);
  EXPECT_NEAR(tau, 7.19e7, 0.01 * 7.19e7);
  EXPECT_NEAR(exact::reducedTime(0.1, std::sqrt(0.4), psi) * tau / 3600.0, 64.0, 1.0);
  // Time from point contact to a = 0.1 R: 4.1 s.
  EXPECT_NEAR(exact::reducedTime(0.0, 0.1, psi) * tau, 4.1, 0.1);
  // overlap(): h = x^2 R*/2 from h0.
  const double h = exact::overlap(0.005 * 22e-6, 1e4, 22e-6, delta_b, 1.72, psi);
  const double x = exact::neckRatio(0.1, 1e4 / tau, psi);
  EXPECT_NEAR(h, 0.5 * x * x * 22e-6, 1e-12 * h);
}

TEST(Parameters, MessagesNameValueAndRange) {
  EXPECT_EQ(checkValue(kDihedralAngle, 146.0), "");
  const std::string angle = checkValue(kDihedralAngle, 180.0);
  EXPECT_NE(angle.find("dihedralAngle = 180"), std::string::npos) << angle;
  EXPECT_NE(angle.find("(0, 180) degrees"), std::string::npos) << angle;
  EXPECT_NE(checkValue(kDihedralAngle, 0.0), "");
  EXPECT_EQ(checkValue(kTangentialViscosity, 0.0), "");
  EXPECT_NE(checkValue(kTangentialViscosity, -0.1).find("[0, inf) 1"), std::string::npos);
  EXPECT_NE(checkValue(kTemperature, 0.0).find("sinteringTemperature = 0 is outside"), std::string::npos);
  EXPECT_NE(checkValue(kBoundaryDiffusivity, std::nan("")).find("is not finite"), std::string::npos);
  EXPECT_NE(checkValue(kSurfaceEnergy, INFINITY).find("is not finite"), std::string::npos);
}

} // namespace

namespace {

TEST(StepAveragedDashpot, GivesTheExactPairApproachOverAnyStep) {
  using namespace sintering;
  const Coefficients c = makeCoefficients(copper(), 1323.15);
  const double rstar = 22e-6, delta_b = diffusionParameter(copper(), 1323.15);
  for (double h0 : {0.0, 1e-6 * rstar, 0.01 * rstar, 0.1 * rstar}) {
    for (double dt : {1e-3, 1.0, 1e3, 1e5}) {
      const double dashpot = stepAveragedNormalDashpot(c, rstar, h0, dt);
      ASSERT_TRUE(std::isfinite(dashpot) && dashpot > 0.0) << h0 << " " << dt;
      const double a = neckRadius(c, rstar, h0);
      const double h1 = h0 + dt * sinteringForce(c, rstar, a) / dashpot;
      const double expected = exact::overlap(std::max(h0, 0.0), dt, rstar, delta_b, 1.72, c.dihedralAngle);
      EXPECT_NEAR(h1, expected, 1e-9 * expected) << "h0 " << h0 << " dt " << dt;
    }
  }
  // Small steps: the dashpot of the start of the step, to first order in the relative neck change.
  const double h = 0.05 * rstar, a = neckRadius(c, rstar, h);
  const double small = stepAveragedNormalDashpot(c, rstar, h, 1e-3);
  EXPECT_NEAR(small / normalDashpot(c, a * a), 1.0, 1e-6);
  EXPECT_GT(small, normalDashpot(c, a * a)); // the rate falls as the neck grows
}

} // namespace
