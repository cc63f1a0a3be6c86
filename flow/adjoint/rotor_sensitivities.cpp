#include "flow/adjoint/rotor_sensitivities.hpp"

#include <cmath>
#include <complex>

#include "core/errors.hpp"
#include "flow/adjoint/complex_face_speed_change.hpp"
#include "flow/adjoint/freestream_sensitivity.hpp"
#include "flow/boundary_conditions.hpp"
#include "flow/residual_impl.hpp"

namespace rmdo::flow::adjoint {

namespace {

using C = std::complex<double>;

double dot_owned(const RotorAdjointContext& ctx, std::span<const double> a, std::span<const double> b) {
  double s = 0.0;
  const auto n = static_cast<std::size_t>(n_eq * ctx.outputs.flow.geometry->n_owned);
  for (std::size_t i = 0; i < n; ++i) s += a[i] * b[i];
  const Communicator* comm = ctx.outputs.flow.comm;
  return comm != nullptr && comm->size() > 1 ? comm->all_reduce_sum(s) : s;
}

/// dΩ*/dv: 1 for omega, 1/R for tip_mach (Ω* = M_tip / R).
double rate_per_variable(const RotorAdjointContext& ctx, RotorVariable v) {
  return v == RotorVariable::omega ? 1.0 : 1.0 / ctx.outputs.rotor.radius;
}

/// The rotation vector per unit rate: Ω / |Ω*|.
std::array<double, 3> unit_rotation(const RotatingFrame& f) {
  const auto w = f.omega_vector();
  const double s = std::abs(f.omega);
  return {w[0] / s, w[1] / s, w[2] / s};
}

}  // namespace

void check_rotor_adjoint_supported(const RotorAdjointContext& ctx, const char* what) {
  const auto& flow = ctx.outputs.flow;
  RMDO_CHECK(flow.geometry != nullptr, InputError, what << ": no geometry");
  check_adjoint_supported(*flow.geometry, flow.residual, what);
  RMDO_CHECK(flow.residual.ale != nullptr, InputError,
             what << ": the rotating-frame residual needs its face speeds (ResidualParams::ale)");
  RMDO_CHECK(ctx.frame.omega != 0.0, InputError, what << ": the frame does not rotate (omega = 0)");
  const double m = std::abs(ctx.frame.omega) * ctx.outputs.rotor.radius;
  RMDO_CHECK(std::abs(m - ctx.outputs.rotor.tip_mach) <= 1e-12 * ctx.outputs.rotor.tip_mach, InputError,
             what << ": |Omega*| R = " << m << " differs from the rotor's tip Mach " << ctx.outputs.rotor.tip_mach);
}

void residual_rotation_derivative(const LinearisedResidual& lin, const RotorAdjointContext& ctx,
                                  std::span<const double> q, RotorVariable v, std::span<double> drdv) {
  const FlowGeometry& g = *ctx.outputs.flow.geometry;
  const AleTerms& ale = *ctx.outputs.flow.residual.ale;
  // Face speeds ∝ |Ω*|: ∂s_f/∂Ω* = s_f / |Ω*| (Eq. AR.2); the source is linear in Ω (AR.3).
  const double per = rate_per_variable(ctx, v) / std::abs(ctx.frame.omega);
  std::vector<double> de(ale.edge_face_speeds.size()), db(ale.boundary_face_speeds.size());
  for (std::size_t k = 0; k < de.size(); ++k) de[k] = ale.edge_face_speeds[k] * per;
  for (std::size_t k = 0; k < db.size(); ++k) db[k] = ale.boundary_face_speeds[k] * per;
  lin.apply_face_speed_derivative(de, db, drdv);
  auto w = unit_rotation(ctx.frame);
  for (auto& x : w) x *= rate_per_variable(ctx, v);
  add_rotating_frame_source<double>(g, w, q, drdv);  // owned, non-strong rows only
}

RotorAdjointResult rotor_adjoint_gradients(FlowLinearSolver& solver, const RotorAdjointContext& ctx,
                                           std::span<const double> q,
                                           const std::vector<RotorOutputFunction>& functions,
                                           const std::vector<RotorVariable>& variables,
                                           const LinearCallback& on_iteration) {
  check_rotor_adjoint_supported(ctx, "rotor adjoint");
  const auto n = static_cast<std::size_t>(n_eq * ctx.outputs.flow.geometry->n_nodes);
  RotorAdjointResult out;
  out.variables = variables;
  std::vector<std::vector<double>> dfdq(functions.size(), std::vector<double>(n));
  for (std::size_t k = 0; k < functions.size(); ++k) rotor_output_state_gradient(functions[k], ctx.outputs, q, dfdq[k]);
  out.solve = solver.solve_adjoint(dfdq, out.adjoints, on_iteration);
  std::vector<std::vector<double>> drdv(variables.size(), std::vector<double>(n));
  for (std::size_t v = 0; v < variables.size(); ++v)
    residual_rotation_derivative(solver.linearisation(), ctx, q, variables[v], drdv[v]);
  for (std::size_t k = 0; k < functions.size(); ++k) {
    FunctionGradient fg;
    fg.name = functions[k].name;
    fg.value = evaluate_rotor_output(functions[k], ctx.outputs, q);
    for (std::size_t v = 0; v < variables.size(); ++v)
      fg.gradient.push_back(rotor_output_rotation_partial(functions[k], ctx.outputs, q, variables[v]) +
                            dot_owned(ctx, out.adjoints[k], drdv[v]));
    out.functions.push_back(std::move(fg));
  }
  return out;
}

RotorTangentResult rotor_tangent_derivatives(FlowLinearSolver& solver, const RotorAdjointContext& ctx,
                                             std::span<const double> q,
                                             const std::vector<RotorOutputFunction>& functions, RotorVariable v,
                                             const LinearCallback& on_iteration) {
  check_rotor_adjoint_supported(ctx, "rotor tangent");
  const auto n = static_cast<std::size_t>(n_eq * ctx.outputs.flow.geometry->n_nodes);
  RotorTangentResult out;
  out.variable = v;
  std::vector<double> drdv(n);
  residual_rotation_derivative(solver.linearisation(), ctx, q, v, drdv);
  out.solve = solver.solve_tangent(drdv, out.dq, on_iteration);
  std::vector<double> dfdq(n);
  for (const auto& f : functions) {
    rotor_output_state_gradient(f, ctx.outputs, q, dfdq);
    out.derivative.push_back(rotor_output_rotation_partial(f, ctx.outputs, q, v) + dot_owned(ctx, dfdq, out.dq));
  }
  return out;
}

ComplexStepResult rotor_complex_step_derivatives(const RotorAdjointContext& ctx, std::span<const double> q,
                                                 const std::vector<RotorOutputFunction>& functions, RotorVariable v,
                                                 const ComplexStepParams& params,
                                                 const std::vector<double>* frozen_limiter) {
  check_rotor_adjoint_supported(ctx, "rotor complex-step solve");
  const FlowGeometry& g = *ctx.outputs.flow.geometry;
  RMDO_CHECK(g.n_owned == g.n_nodes, InputError, "rotor complex-step solve: one rank only");
  const double h = params.step;
  // Ω* → Ω* (1 + i ε): face speeds and source scale by (1 + i ε), M_tip likewise.
  const double eps = h * rate_per_variable(ctx, v) / std::abs(ctx.frame.omega);
  const C scale(1.0, eps);
  const auto omega = ctx.frame.omega_vector();
  ResidualParams rp = ctx.outputs.flow.residual;
  const auto n = static_cast<std::size_t>(n_eq * g.n_nodes);
  const PointImplicitOperator pre(g, rp, q, params.preconditioner, {}, omega);
  std::vector<C> qc(n), rc(n), src(n);
  for (std::size_t i = 0; i < n; ++i) qc[i] = C(q[i], 0.0);
  ResidualWorkspace<C> ws;
  if (rp.freeze_limiter) {
    RMDO_CHECK(frozen_limiter != nullptr, InputError,
               "rotor complex-step solve: a frozen-limiter residual needs its limiter values");
    ws.limiter = *frozen_limiter;
  }
  ComplexStepResult out;
  ComplexDefectCorrection correction(n, params);
  const auto precondition = [&](const std::vector<double>& b, std::vector<double>& y) { pre.apply_inverse(b, y); };
  const bool limited = rp.reconstruction.order >= 2 && rp.reconstruction.limiter != Limiter::none;
  for (int it = 0;; ++it) {
    compute_residual<C>(g, rp, qc, rc, ws);
    RMDO_CHECK(ws.bad_node < 0, AnalysisError, "rotor complex-step solve: non-physical state at node " << ws.bad_node);
    if (limited) rp.freeze_limiter = true;  // frozen at q (iteration 0 evaluates it at the real state)
    std::fill(src.begin(), src.end(), C(0.0));
    add_rotating_frame_source<C>(g, omega, qc, src);
    for (std::size_t i = 0; i < n; ++i) rc[i] += scale * src[i];
    add_complex_face_speed_change(
        g, g, rp, ws, [&](Index e) { return C(rp.ale->edge_face_speeds[static_cast<std::size_t>(e)]) * scale; },
        [&](std::size_t ib) { return C(rp.ale->boundary_face_speeds[ib]) * scale; }, rc);
    if (correction.step(it, rc, qc, precondition, out)) break;
  }
  const auto loads = wall_loads<C>(g, std::span<const Prim<C>>(ws.prim), rp.gas, ctx.outputs.flow.forces);
  const C tip = ctx.outputs.rotor.tip_mach * scale;
  const auto c = detail::rotor_loads_to_coefficients<C>(loads, tip, ctx.outputs.rotor, ctx.outputs.flow.forces);
  for (const auto& f : functions) {
    const C val = evaluate_rotor_output(f, c);
    out.values.push_back(val.real());
    out.derivative.push_back(val.imag() / h);
  }
  return out;
}

}  // namespace rmdo::flow::adjoint
