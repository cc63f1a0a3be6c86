#include "flow/adjoint/complex_solve.hpp"

#include <cmath>
#include <complex>

#include "core/errors.hpp"
#include "flow/adjoint/freestream_sensitivity.hpp"
#include "flow/flow_geometry_active.hpp"

namespace rmdo::flow::adjoint {

namespace {

using C = std::complex<double>;

/// Drives a complex residual (real preconditioner, real and imaginary parts alike) from the
/// real state q until its imaginary part has dropped `params.imaginary_drop_orders`; then
/// evaluates the functions from the final primitives. `residual(qc, rc, ws)` and
/// `coefficients(prim)` are the two places the perturbed variable enters.
template <class Residual, class Coefficients>
ComplexStepResult drive_complex_solve(const OutputContext& ctx, std::span<const double> q,
                                      const std::vector<OutputFunction>& functions, const ComplexStepParams& params,
                                      const ActiveFreestream<C>& fs, Residual&& residual,
                                      Coefficients&& coefficients) {
  const FlowGeometry& g = *ctx.geometry;
  const auto n = static_cast<std::size_t>(n_eq * g.n_nodes);
  const PointImplicitOperator pre(g, ctx.residual, q, params.preconditioner);
  std::vector<C> qc(n), rc(n);
  for (std::size_t i = 0; i < n; ++i) qc[i] = C(q[i], 0.0);
  ResidualWorkspace<C> ws;
  ComplexStepResult out;
  ComplexDefectCorrection correction(n, params);
  const auto precondition = [&](const std::vector<double>& b, std::vector<double>& y) { pre.apply_inverse(b, y); };
  for (int it = 0;; ++it) {
    residual(qc, rc, ws);
    RMDO_CHECK(ws.bad_node < 0, AnalysisError, "complex-step solve: non-physical state at node " << ws.bad_node);
    if (correction.step(it, rc, qc, precondition, out)) break;
  }
  const std::array<C, 6> c = coefficients(ws.prim);
  for (const auto& f : functions) {
    const C v = evaluate_output(f, c) +
                probe_terms_value<C>(f, std::span<const Prim<C>>(ws.prim), ctx.residual.gas, fs);
    out.values.push_back(v.real());
    out.derivative.push_back(v.imag() / params.step);
  }
  return out;
}

}  // namespace

ComplexDefectCorrection::ComplexDefectCorrection(std::size_t n_unknowns, const ComplexStepParams& params)
    : params_(params), re_(n_unknowns), im_(n_unknowns), dre_(n_unknowns), dim_(n_unknowns) {}

bool ComplexDefectCorrection::step(int it, std::span<const C> r, std::span<C> x, const Preconditioner& precondition,
                                   ComplexStepResult& out) {
  double sr = 0.0, si = 0.0;
  for (std::size_t i = 0; i < re_.size(); ++i) {
    re_[i] = -r[i].real();
    im_[i] = -r[i].imag();
    sr += re_[i] * re_[i];
    si += im_[i] * im_[i];
  }
  out.real_residual_l2 = std::sqrt(sr);
  const double imn = std::sqrt(si);
  if (it == 0) im0_ = imn;
  out.iterations = it;
  out.imaginary_orders = im0_ > 0.0 ? std::log10(im0_ / imn) : 99.0;
  if (imn <= std::pow(10.0, -params_.imaginary_drop_orders) * im0_) {
    out.converged = true;
    return true;
  }
  if (it == params_.max_iterations) return true;
  precondition(re_, dre_);
  precondition(im_, dim_);
  for (std::size_t i = 0; i < re_.size(); ++i) x[i] += C(dre_[i], dim_[i]);
  return false;
}

ComplexStepResult complex_step_derivatives(const OutputContext& ctx, std::span<const double> q,
                                           const std::vector<OutputFunction>& functions,
                                           FreestreamVariable variable, const ComplexStepParams& params) {
  const FlowGeometry& g = *ctx.geometry;
  check_adjoint_supported(g, ctx.residual, "complex-step solve");
  const double h = params.step;
  auto fs = ActiveFreestream<C>::from(ctx.residual.freestream);
  if (variable == FreestreamVariable::alpha_deg) {
    fs.alpha_deg = C(ctx.residual.freestream.alpha_deg, h);
  } else {
    fs.mach = C(ctx.residual.freestream.mach, h);
  }
  return drive_complex_solve(
      ctx, q, functions, params, fs,
      [&](std::span<const C> qc, std::span<C> rc, ResidualWorkspace<C>& ws) {
        compute_residual<C>(g, ctx.residual, qc, rc, ws);
        add_complex_freestream_change(g, ctx.residual, fs, ws.prim, rc);
      },
      [&](const std::vector<Prim<C>>& prim) {
        return force_coefficients<C>(g, std::span<const Prim<C>>(prim), ctx.residual.gas, fs, ctx.forces);
      });
}

ComplexStepResult complex_step_coordinate_derivatives(const OutputContext& ctx, const grids::Mesh& mesh,
                                                      const std::vector<grids::Vector3<std::complex<double>>>& x,
                                                      std::span<const double> q,
                                                      const std::vector<OutputFunction>& functions,
                                                      const ComplexStepParams& params) {
  const FlowGeometry& g = *ctx.geometry;
  check_adjoint_supported(g, ctx.residual, "complex-step solve");
  const auto ag = build_active_geometry<C>(mesh, g, x);
  const auto fs = ActiveFreestream<C>::from(ctx.residual.freestream);
  return drive_complex_solve(
      ctx, q, functions, params, fs,
      [&](std::span<const C> qc, std::span<C> rc, ResidualWorkspace<C>& ws) {
        compute_residual<C, C>(ag, ctx.residual, qc, rc, ws);
      },
      [&](const std::vector<Prim<C>>& prim) {
        return force_coefficients<C>(ag, std::span<const Prim<C>>(prim), ctx.residual.gas, fs, ctx.forces);
      });
}

}  // namespace rmdo::flow::adjoint
