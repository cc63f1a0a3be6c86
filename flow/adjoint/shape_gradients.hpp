#pragma once
/// Gradients of output functions with respect to shape variables (docs/theory.md, Eqs.
/// A.25–A.27; DESIGN §3 eqs. 13, 14, 16 for a steady flow):
///   x̄_f = ∂f/∂X + ψ_fᵀ ∂R/∂X           (grid sensitivity, grid_sensitivity.hpp)
///   df/dD = (dX/dD)ᵀ x̄_f                 (elasticity transpose, grids/shape/surface_to_volume)
/// and the tangent of one shape variable for the dual-consistency check,
///   J δQ = −∂R/∂X δX,  df/dD_v = ∂f/∂X δX + ∂f/∂Q δQ,  δX = dX/dD e_v.
#include <span>
#include <string>
#include <vector>

#include "flow/adjoint/linear_solver.hpp"
#include "flow/adjoint/output_functions.hpp"
#include "flow/adjoint/viscous_linear_solver.hpp"
#include "grids/shape/surface_to_volume.hpp"

namespace rmdo::flow::adjoint {

struct ShapeGradients {
  std::vector<std::string> variables;           ///< shape variable names, design order
  std::vector<std::vector<double>> gradient;    ///< [function][variable]
  std::vector<std::vector<double>> sensitivity; ///< [function] x̄_f, 3 per node (surface field)
};

/// Shape gradients of every function, given its adjoint ψ_f (Jᵀψ = −∂f/∂Qᵀ) at the converged
/// state q on the grid `mesh` = X(design) (ctx.geometry built from it). Partitioned: `mesh`
/// the local grid, `parallel` its context, `chain` the parallel SurfaceToVolume; the gradients
/// are global on every rank, the sensitivity fields per local node. Collective.
ShapeGradients shape_gradients(const grids::Mesh& mesh, const OutputContext& ctx, std::span<const double> q,
                               const std::vector<OutputFunction>& functions,
                               const std::vector<std::vector<double>>& adjoints,
                               const grids::shape::SurfaceToVolume& chain, std::span<const double> design,
                               ParallelContext parallel = {});

/// df/dD_v of every function by the tangent (one linear solve).
std::vector<double> shape_tangent(FlowLinearSolver& solver, const grids::Mesh& mesh, const OutputContext& ctx,
                                  std::span<const double> q, const std::vector<OutputFunction>& functions,
                                  const grids::shape::SurfaceToVolume& chain, std::span<const double> design,
                                  int variable, LinearSolveResult* solve = nullptr);

/// Viscous and RANS–SA runs (viscous_sensitivities.hpp): adjoints with 5 (laminar,
/// `turbulence` null) or 6 entries per node ([ψ_Q | ψ_ν̃]); x̄_f adds the viscous fluxes, the
/// skin friction and, with turbulence, the SA residual's grid sensitivity (Eqs. A.40–A.45).
/// Laminar also partitioned (`parallel`, as shape_gradients); RANS–SA one rank.
ShapeGradients viscous_shape_gradients(const grids::Mesh& mesh, const OutputContext& ctx, std::span<const double> q,
                                       const TurbulenceState* turbulence, const std::vector<OutputFunction>& functions,
                                       const std::vector<std::vector<double>>& adjoints,
                                       const grids::shape::SurfaceToVolume& chain, std::span<const double> design,
                                       ParallelContext parallel = {});

/// df/dD_v of every function by the viscous tangent (one linear solve; laminar or RANS–SA).
std::vector<double> viscous_shape_tangent(ViscousLinearSolver& solver, const grids::Mesh& mesh,
                                          const OutputContext& ctx, std::span<const double> q,
                                          const TurbulenceState* turbulence,
                                          const std::vector<OutputFunction>& functions,
                                          const grids::shape::SurfaceToVolume& chain, std::span<const double> design,
                                          int variable, LinearSolveResult* solve = nullptr);

}  // namespace rmdo::flow::adjoint
