// The input parameters of the sintering models: one specification per `fix property/global`,
// used both to validate the values a script gives and to write the messages about them.
// Plain C++ with no LIGGGHTS types.
#ifndef SINTERING_PARAMETERS_H
#define SINTERING_PARAMETERS_H

#include <limits>
#include <string>

namespace sintering {

enum class Shape { Scalar, PerTypePair };

struct ParameterSpec {
  const char *name;    // camelCase name of the fix property/global
  const char *meaning; // symbol of the paper and what it is
  const char *unit;    // unit the script gives the value in
  Shape shape;
  double lower;
  double upper;
  bool lowerIncluded;
  bool upperIncluded;
};

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Table 1 and Eqs. (2a)-(2c) of the paper.
inline constexpr ParameterSpec kBoundaryDiffusivity{
    "boundaryDiffusivity",
    "delta_b D_0b, grain-boundary thickness times diffusivity prefactor, Eq. (2c)",
    "m^3/s",
    Shape::PerTypePair,
    0.0,
    kInfinity,
    false,
    false};
inline constexpr ParameterSpec kActivationEnergy{
    "activationEnergy",
    "Q_b, activation energy of grain-boundary diffusion, Eq. (2c)",
    "J/mol",
    Shape::PerTypePair,
    0.0,
    kInfinity,
    true,
    false};
inline constexpr ParameterSpec kAtomicVolume{
    "atomicVolume", "Omega, atomic volume, Eq. (2c)", "m^3", Shape::PerTypePair, 0.0, kInfinity, false,
    false};
inline constexpr ParameterSpec kSurfaceEnergy{"solidSurfaceEnergy",
                                              "gamma_s, surface energy, Eq. (2a)",
                                              "J/m^2",
                                              Shape::PerTypePair,
                                              0.0,
                                              kInfinity,
                                              false,
                                              false};
inline constexpr ParameterSpec kDihedralAngle{"dihedralAngle",
                                              "psi, dihedral angle, Eq. (2a)",
                                              "degrees",
                                              Shape::PerTypePair,
                                              0.0,
                                              180.0,
                                              false,
                                              false};
inline constexpr ParameterSpec kTangentialViscosity{"tangentialViscosity",
                                                    "eta, dimensionless tangential viscosity, Eq. (2b)",
                                                    "1",
                                                    Shape::PerTypePair,
                                                    0.0,
                                                    kInfinity,
                                                    true,
                                                    false};
inline constexpr ParameterSpec kTemperature{"sinteringTemperature",
                                            "T, sintering temperature, Eq. (2c)",
                                            "K",
                                            Shape::Scalar,
                                            0.0,
                                            kInfinity,
                                            false,
                                            false};
inline constexpr ParameterSpec kMassScaling{
    "massScaling", "beta, factor the densities were multiplied by (mass scaling)",
    "1",           Shape::Scalar,
    0.0,           kInfinity,
    false,         false};

// "(0, 180) degrees" style description of the accepted range.
std::string describeRange(const ParameterSpec &spec);

// Empty when the value is finite and inside the range, otherwise a message that names the
// parameter, the value and the accepted range.
std::string checkValue(const ParameterSpec &spec, double value);

} // namespace sintering

#endif
