#pragma once
/// Far-field point-vortex correction of 2-D lifting cases (`[boundary] farfield_vortex = true`,
/// docs/theory.md "Far-field point-vortex correction", docs/user-guide.md): the state outside
/// the farfield boundary is the free stream plus the velocity of the compressible point vortex
/// of the airfoil's circulation (Usab & Murman 1983; Thomas & Salas 1986, the form of FLO82
/// and CFL3D's farfield option), instead of the uniform free stream. A finite far field then
/// sees the lift's own 1/r disturbance, and the lift of a short far field approaches that of
/// an infinite one (the error falls from O(c/R) to O((c/R)²)).
///
/// In the plane of the 2-D section (x, z: ours are extruded along y, α turns about y) with
/// (r, θ) polar about the vortex centre x_c, β = √(1 − M∞²), U∞ = M∞ (a∞ = 1) and Γ > 0 for
/// positive lift (clockwise):
///   u = U∞ cos α + Γ β / (2π r) · sin θ / (1 − M∞² sin²(θ − α)),
///   w = U∞ sin α − Γ β / (2π r) · cos θ / (1 − M∞² sin²(θ − α)),            (Eq. F.12a)
/// the gradient of the Prandtl–Glauert vortex potential φ = −Γ/(2π) atan(β y′/x′) in wind
/// axes (x′ along u∞, y′ normal to it in the plane); its circulation about any curve around
/// x_c is −Γ. Entropy and total enthalpy are the free stream's: a² = 1 + (γ−1)/2 (U∞² − |u|²),
/// ρ = a^{2/(γ−1)}, p = ρ a²/γ. Γ = L′/(ρ∞ U∞) (Kutta–Joukowski) with L′ the lift per unit
/// span, here the pressure lift of the current state over the grid's span (SteadySolver
/// updates Γ at the start of every iteration from the state it is about to take the residual
/// of, so a converged state satisfies R(Q; Γ(Q)) = 0; the Jacobian omits ∂Γ/∂Q).
#include <array>
#include <cmath>
#include <numbers>

#include "core/scalar.hpp"
#include "flow/gas.hpp"

namespace rmdo::flow {

/// The correction's parameters (ResidualParams::farfield_vortex). Disabled: the farfield
/// kernel sees the uniform free stream, bit for bit the uncorrected residual.
struct FarfieldVortex {
  bool enabled = false;
  /// Γ in grid units × a∞ (positive for positive lift: clockwise in the x–z plane seen from +y).
  double circulation = 0.0;
  /// Vortex centre (its y is not read); the case's [reference] moment_center.
  std::array<double, 3> center = {0.25, 0.0, 0.0};
  /// Span of the 2-D section's grid (the layer thickness of the one-layer extrusion): the lift
  /// per unit span of Γ = L′/(ρ∞ U∞) is the integrated lift over it.
  double span = 1.0;
};

/// Γ = L′/(ρ∞ U∞) of a lift `lift` (force along Freestream::lift_direction) on a section of
/// span `span`: ρ∞ = 1, U∞ = M∞.
inline double vortex_circulation(double lift, double span, const Freestream& fs) {
  return lift / (span * fs.mach);
}

/// Velocity (x and z components) of the compressible point vortex alone, Eq. F.12a without the
/// free stream, at the offset (dx, dz) from its centre. Scalar may be active (positions).
template <class Scalar>
std::array<Scalar, 2> point_vortex_velocity(const Scalar& dx, const Scalar& dz, double circulation, double mach,
                                            double alpha_rad) {
  const double beta = std::sqrt(1.0 - mach * mach);
  const double ca = std::cos(alpha_rad), sa = std::sin(alpha_rad);
  // x′ = r cos(θ − α), y′ = r sin(θ − α): the wind-axes offsets; r² (1 − M² sin²(θ − α))
  // = x′² + β² y′².
  const Scalar xw = dx * ca + dz * sa;
  const Scalar yw = dz * ca - dx * sa;
  const Scalar denominator = xw * xw + beta * beta * yw * yw;
  const Scalar k = circulation * beta / (2.0 * std::numbers::pi) / denominator;
  // Γβ/(2π r) sin θ / D = Γβ dz / (2π r² D), cos θ likewise with dx.
  return {k * dz, -k * dx};
}

/// Far-field state at a point x of the farfield boundary: the free stream plus the point
/// vortex (Eq. F.12a), isentropic with the free stream's total enthalpy. Requires
/// 0 < M∞ < 1 and no sideslip (checked where the case is read).
template <class Scalar>
Prim<Scalar> vortex_farfield_state(const FarfieldVortex& v, const Freestream& fs, const GasModel& gas,
                                   const Scalar& x, const Scalar& z) {
  const double g = gas.gamma;
  const double alpha = fs.alpha_deg * std::numbers::pi / 180.0;
  const Prim<double> winf = fs.primitive(gas);
  const auto uv = point_vortex_velocity<Scalar>(x - v.center[0], z - v.center[2], v.circulation, fs.mach, alpha);
  Prim<Scalar> w;
  w.u = {winf.u[0] + uv[0], Scalar(winf.u[1]), winf.u[2] + uv[1]};
  const Scalar q2 = w.u[0] * w.u[0] + w.u[1] * w.u[1] + w.u[2] * w.u[2];
  const Scalar a2 = 1.0 + 0.5 * (g - 1.0) * (fs.mach * fs.mach - q2);
  w.rho = rmdo::pow(a2, 1.0 / (g - 1.0));
  w.p = w.rho * a2 / g;
  return w;
}

}  // namespace rmdo::flow
