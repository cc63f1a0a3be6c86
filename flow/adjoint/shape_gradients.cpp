#include "flow/adjoint/shape_gradients.hpp"

#include "core/errors.hpp"
#include "flow/adjoint/grid_sensitivity.hpp"
#include "flow/adjoint/viscous_grid_sensitivity.hpp"
#include "flow/adjoint/viscous_sensitivities.hpp"

namespace rmdo::flow::adjoint {

ShapeGradients shape_gradients(const grids::Mesh& mesh, const OutputContext& ctx, std::span<const double> q,
                               const std::vector<OutputFunction>& functions,
                               const std::vector<std::vector<double>>& adjoints,
                               const grids::shape::SurfaceToVolume& chain, std::span<const double> design,
                               ParallelContext parallel) {
  RMDO_CHECK(adjoints.size() == functions.size(), InputError,
             "shape gradients: " << adjoints.size() << " adjoints for " << functions.size() << " functions");
  ShapeGradients out;
  for (std::size_t f = 0; f < functions.size(); ++f) {
    out.sensitivity.push_back(coordinate_sensitivity(mesh, functions[f], ctx, q, adjoints[f], {}, parallel));
    out.gradient.push_back(chain.gradient(design, out.sensitivity.back()));
  }
  return out;
}

std::vector<double> shape_tangent(FlowLinearSolver& solver, const grids::Mesh& mesh, const OutputContext& ctx,
                                  std::span<const double> q, const std::vector<OutputFunction>& functions,
                                  const grids::shape::SurfaceToVolume& chain, std::span<const double> design,
                                  int variable, LinearSolveResult* solve) {
  std::vector<double> e(design.size(), 0.0);
  RMDO_CHECK(variable >= 0 && variable < static_cast<int>(design.size()), InputError,
             "shape tangent: variable " << variable << " outside the design vector");
  e[static_cast<std::size_t>(variable)] = 1.0;
  const auto dx = chain.tangent(design, e);
  std::vector<double> drdx(q.size()), dq;
  residual_coordinate_tangent(mesh, *ctx.geometry, ctx.residual, q, dx, drdx);
  const auto res = solver.solve_tangent(drdx, dq);
  if (solve) *solve = res;
  std::vector<double> out, dfdq(q.size());
  for (const auto& f : functions) {
    output_state_gradient(f, ctx, q, dfdq);
    double s = output_coordinate_tangent(mesh, f, ctx, q, dx);
    for (std::size_t k = 0; k < q.size(); ++k) s += dfdq[k] * dq[k];
    out.push_back(s);
  }
  return out;
}

ShapeGradients viscous_shape_gradients(const grids::Mesh& mesh, const OutputContext& ctx, std::span<const double> q,
                                       const TurbulenceState* turbulence, const std::vector<OutputFunction>& functions,
                                       const std::vector<std::vector<double>>& adjoints,
                                       const grids::shape::SurfaceToVolume& chain, std::span<const double> design,
                                       ParallelContext parallel) {
  RMDO_CHECK(adjoints.size() == functions.size(), InputError,
             "shape gradients: " << adjoints.size() << " adjoints for " << functions.size() << " functions");
  const auto n = static_cast<std::size_t>(ctx.geometry->n_nodes);
  ShapeGradients out;
  for (std::size_t f = 0; f < functions.size(); ++f) {
    RMDO_CHECK(adjoints[f].size() == (turbulence ? 6 : 5) * n, InputError,
               "shape gradients: adjoint of " << adjoints[f].size() << " entries for " << n << " nodes");
    out.sensitivity.push_back(
        viscous_coordinate_sensitivity(mesh, functions[f], ctx, q, turbulence, adjoints[f], parallel));
    out.gradient.push_back(chain.gradient(design, out.sensitivity.back()));
  }
  return out;
}

std::vector<double> viscous_shape_tangent(ViscousLinearSolver& solver, const grids::Mesh& mesh,
                                          const OutputContext& ctx, std::span<const double> q,
                                          const TurbulenceState* turbulence,
                                          const std::vector<OutputFunction>& functions,
                                          const grids::shape::SurfaceToVolume& chain, std::span<const double> design,
                                          int variable, LinearSolveResult* solve) {
  RMDO_CHECK(variable >= 0 && variable < static_cast<int>(design.size()), InputError,
             "shape tangent: variable " << variable << " outside the design vector");
  std::vector<double> e(design.size(), 0.0);
  e[static_cast<std::size_t>(variable)] = 1.0;
  const auto dx = chain.tangent(design, e);
  const std::size_t nx = solver.n_unknowns();
  std::vector<double> drdx(nx), dq;
  viscous_residual_coordinate_tangent(mesh, ctx, q, turbulence, dx, drdx);
  auto res = solver.solve_tangent(drdx, dq);
  // One step of iterative refinement, J e = −(∂R/∂X δX + J δQ), δQ += e: the solve's stopping
  // test is on ‖[R_Q | R_ν̃]‖, which the SA rows dominate, so the mean-flow part of δQ carries
  // fewer correct digits than the stated orders (SA plate: 2e-10 on dCD/dD at 13 orders).
  std::vector<double> jdq(nx), defect(nx), refinement;
  solver.apply(dq, jdq);
  for (std::size_t k = 0; k < nx; ++k) defect[k] = drdx[k] + jdq[k];
  const auto refine = solver.solve_tangent(defect, refinement);
  for (std::size_t k = 0; k < nx; ++k) dq[k] += refinement[k];
  res.iterations += refine.iterations;
  res.converged = res.converged && refine.converged;
  if (solve) *solve = res;
  const auto mu_t = eddy_viscosity(ctx.residual, q, turbulence);
  std::vector<double> out, dfdx(nx);
  for (const auto& f : functions) {
    viscous_output_state_gradient(f, ctx, q, turbulence, dfdx);
    double s = output_coordinate_tangent(mesh, f, ctx, q, dx, mu_t);
    for (std::size_t k = 0; k < nx; ++k) s += dfdx[k] * dq[k];
    out.push_back(s);
  }
  return out;
}

}  // namespace rmdo::flow::adjoint
