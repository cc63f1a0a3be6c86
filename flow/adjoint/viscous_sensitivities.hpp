#pragma once
/// Output functions and gradients of the viscous (laminar and RANS–SA) flow adjoint
/// (docs/theory.md, Eqs. A.35–A.38): the force coefficients with the skin friction of
/// flow/forces.hpp (−τ_i·S_b on every wall entry, τ from the node's viscous gradient and
/// μ + μ_t) as templates on Scalar, ∂f/∂(Q, ν̃) kernel by kernel (Dual<21> per wall face in
/// (w_i, ∇w_i, μ_t,i), then the viscous gradient's transpose and the eddy-viscosity chain),
/// ∂f/∂v and ∂R/∂v (farfield; with a Reynolds number at the free-stream Mach,
/// [viscous] reference_mach = 0, the viscous factor M/Re moves with M∞ too), the adjoint and
/// tangent gradients and the complex step of the whole coupled solver (the reference).
///
/// Variables: alpha_deg and mach. With reference_mach = 0 the SA model's factor s = M/Re
/// moves with M∞ as well: its edge terms are linear in s and its sources read s only as s/d²,
/// so ∂R_ν̃/∂M∞ and the complex step follow from the kernels with a scaled wall distance
/// (Eq. A.36). One rank.
#include <array>
#include <complex>
#include <span>
#include <vector>

#include "flow/adjoint/complex_solve.hpp"
#include "flow/adjoint/output_functions.hpp"
#include "flow/adjoint/sensitivities.hpp"
#include "flow/adjoint/viscous_linear_solver.hpp"
#include "flow/flow_geometry_active.hpp"
#include "flow/viscous_flux.hpp"

namespace rmdo::flow::adjoint {

/// CL, CD, CY, CMX, CMY, CMZ with pressure and skin friction from the node primitives and the
/// eddy viscosity (empty: laminar), as integrate_forces(geometry, residual, ws, ...) forms them;
/// the friction is multiplied by `viscous_factor` (1, or M/M∞ for an active Mach number whose
/// Reynolds number moves with it). Instantiated for double, complex and Dual<1>.
template <class Scalar>
std::array<Scalar, 6> viscous_force_coefficients(const FlowGeometry& geometry, const ResidualParams& residual,
                                                 std::span<const Prim<Scalar>> prim, std::span<const Scalar> mu_t,
                                                 const ActiveFreestream<Scalar>& fs, const ForceParams& forces,
                                                 const Scalar& viscous_factor);

namespace detail {
/// −factor τ_i·S_b and its moment r × (·) about the reference point (Eq. V.12), one wall entry:
/// τ from the node's primitive gradient (15 values) and μ(T_i) + μ_t. The area and arm types A
/// may be double or active (grid sensitivities).
template <class Scalar, class A>
std::array<Scalar, 6> friction_face_loads(const ResidualParams& rp, const Prim<Scalar>& w, const Scalar* grad15,
                                          const Scalar& mu_t, const std::array<A, 3>& area,
                                          const std::array<A, 3>& r, const Scalar& factor) {
  const double mach = rp.viscous.reference_mach > 0.0 ? rp.viscous.reference_mach : rp.freestream.mach;
  const ViscousFlux<Scalar> vflux{rp.viscous, rp.gas.gamma, mach};
  const auto g = velocity_temperature_gradient(w, grad15, rp.gas);
  const auto tau = vflux.stress(g, vflux.laminar_viscosity(temperature(w, rp.gas)) + mu_t);
  std::array<Scalar, 3> f;
  for (int a = 0; a < 3; ++a)
    f[a] = -factor * (tau[3 * a] * area[0] + tau[3 * a + 1] * area[1] + tau[3 * a + 2] * area[2]);
  return {f[0], f[1], f[2], r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]};
}
}  // namespace detail

/// The same on an active geometry (coordinates complex or Dual<1>: ∂f/∂X by complex step or
/// tangent; flow_geometry_active.hpp).
template <class Scalar>
std::array<Scalar, 6> viscous_force_coefficients(const ActiveFlowGeometry<Scalar>& geometry,
                                                 const ResidualParams& residual, std::span<const Prim<Scalar>> prim,
                                                 std::span<const Scalar> mu_t, const ActiveFreestream<Scalar>& fs,
                                                 const ForceParams& forces, const Scalar& viscous_factor);

/// True when the viscous terms scale with M∞ ([viscous] reference_mach = 0).
inline bool viscous_factor_follows_mach(const ResidualParams& p) { return p.viscous.reference_mach <= 0.0; }

/// μ_t/μ∞ per node at (q, turbulence->nu_tilde); empty for a laminar run (null).
std::vector<double> eddy_viscosity(const ResidualParams& params, std::span<const double> q,
                                   const TurbulenceState* turbulence);

/// f at (q, ν̃) with the friction forces.
double viscous_output_value(const OutputFunction& f, const OutputContext& ctx, std::span<const double> q,
                            const TurbulenceState* turbulence);
/// ∂f/∂x (x = Q, or [Q | ν̃] with turbulence: 5 or 6 per node, overwritten).
void viscous_output_state_gradient(const OutputFunction& f, const OutputContext& ctx, std::span<const double> q,
                                   const TurbulenceState* turbulence, std::span<double> dfdx);
/// ∂f/∂v at fixed (Q, ν̃), per degree for alpha_deg.
double viscous_output_freestream_partial(const OutputFunction& f, const OutputContext& ctx, std::span<const double> q,
                                         const TurbulenceState* turbulence, FreestreamVariable v);
/// ∂R/∂v at fixed (Q, ν̃) (5 or 6 per node, overwritten; strongly imposed rows zero).
void viscous_residual_freestream_derivative(const FlowGeometry& geometry, const ResidualParams& params,
                                            std::span<const double> q, const TurbulenceState* turbulence,
                                            FreestreamVariable v, std::span<double> drdv,
                                            ParallelContext parallel = {});

/// The viscous counterparts of adjoint_gradients / tangent_derivatives (sensitivities.hpp);
/// adjoints and dq have solver.n_unknowns() entries.
AdjointResult viscous_adjoint_gradients(ViscousLinearSolver& solver, const OutputContext& ctx,
                                        std::span<const double> q, const TurbulenceState* turbulence,
                                        const std::vector<OutputFunction>& functions,
                                        const std::vector<FreestreamVariable>& variables,
                                        const LinearCallback& on_iteration = {});
TangentResult viscous_tangent_derivatives(ViscousLinearSolver& solver, const OutputContext& ctx,
                                          std::span<const double> q, const TurbulenceState* turbulence,
                                          const std::vector<OutputFunction>& functions, FreestreamVariable variable,
                                          const LinearCallback& on_iteration = {});

/// Complex step of the whole viscous solver (Eq. A.18): the complex mean-flow and SA residuals
/// driven from the converged real (q, ν̃) by defect correction with the real preconditioner of
/// viscous_linear_solver.hpp (real and imaginary parts alike), then Im f / h.
ComplexStepResult viscous_complex_step_derivatives(const OutputContext& ctx, std::span<const double> q,
                                                   const TurbulenceState* turbulence,
                                                   const std::vector<OutputFunction>& functions,
                                                   FreestreamVariable variable, const ComplexStepParams& params = {});

/// The same for a change of the node coordinates (Re xc = the coordinates ctx.geometry was
/// built from, Im xc = step · δX; a shape variable through grids/shape/surface_to_volume): the
/// viscous residual, the SA residual with the exact wall distance at the complex coordinates,
/// and the forces with friction on the active geometry of `mesh`.
ComplexStepResult viscous_complex_step_coordinate_derivatives(const OutputContext& ctx, const grids::Mesh& mesh,
                                                              const std::vector<grids::Vector3<std::complex<double>>>& xc,
                                                              std::span<const double> q,
                                                              const TurbulenceState* turbulence,
                                                              const std::vector<OutputFunction>& functions,
                                                              const ComplexStepParams& params = {});

}  // namespace rmdo::flow::adjoint
