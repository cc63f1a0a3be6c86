#pragma once
/// Grid sensitivities of the steady Euler residual and of the force functions (docs/theory.md,
/// "Grid sensitivities", Eqs. A.19–A.24): the adjoint-weighted products ψᵀ ∂R/∂X and ∂f/∂X,
/// assembled kernel by kernel in two stages,
///   1. per kernel, the adjoint of the geometric quantities it reads — dual-face areas S_e
///      and edge vectors r_e (Roe flux with its UMUSCL reconstruction, Dual<16> per edge:
///      S, r and the two reconstruction increments, whose adjoint is the node-gradient
///      adjoint ḡ), boundary dual-face areas (BC kernels, Dual<3>), the Green–Gauss weights
///      (S, boundary areas, dual volumes: closed form from ḡ), and the wall loads (Dual<6>);
///   2. from those to the coordinates, per cell through the median-dual metrics of
///      grids/dual_metrics (accumulate_cell in Dual<3·nodes>) and per boundary face.
/// Never a finite difference; the forward product ∂R/∂X δX comes from the residual itself on
/// an ActiveFlowGeometry<Dual<1>>, and both are checked against the complex residual.
/// Euler (partitioned grids too), viscous and SA (one rank); Green–Gauss or least-squares
/// gradients, frozen limiter (the operator the flow adjoint transposes).
///
/// Partitioned grids (a ParallelContext): each rank differentiates its share Σ_owned ψ_iᵀR_i
/// (ψ̃ zero on ghosts) through every local coordinate that share reads, the ghosts' state
/// gradients from their owners as the residual exchanges them (so their ḡ is added onto the
/// owners before the gradient operator's transpose, which runs on the owned nodes), the force
/// functions' loads summed over the ranks from the owned boundary entries; x̄ of a ghost is
/// then added onto its owner, so a node shared by several ranks collects each share once.
#include <array>
#include <span>
#include <vector>

#include "flow/adjoint/output_functions.hpp"
#include "flow/residual.hpp"
#include "grids/mesh.hpp"

namespace rmdo::flow::adjoint {

/// Adjoints of the geometric quantities the residual and the outputs read.
struct GeometryAdjoint {
  std::vector<std::array<double, 3>> edge_areas;    ///< per edge
  std::vector<std::array<double, 3>> edge_vectors;  ///< per edge
  std::vector<std::array<double, 3>> boundary;      ///< per FlowGeometry::boundary entry
  std::vector<double> dual_volumes;                 ///< per node
  std::vector<std::array<double, 3>> coords;        ///< direct use of the coordinates (moment arms)
  /// Zeros sized for `g`.
  static GeometryAdjoint zeros(const FlowGeometry& g);
};

/// Adds ψᵀ ∂R/∂(geometry) of the mean-flow residual at the state q (5 per node) to `bar`:
/// Euler, and with params.viscous.enabled the viscous fluxes too (viscous_grid_sensitivity.hpp;
/// `eddy_viscosity` per node, empty = laminar). InputError for what the grid sensitivities do
/// not cover (a partitioned grid without its `parallel` context). Collective on parallel.comm
/// when given; partitioned, `eddy_viscosity` holds the ghosts' values too. The Roe edge flux is
/// differentiated in the orientation of increasing global node id, as on one rank, so the
/// subgradient at |u_n| = 0 (no-slip walls) is the same on every partition. The limiter is the one of q, held constant; with
/// `frozen_limiter` (10 per edge) it is those values instead (a primal that froze its limiter
/// and converged the frozen residual, e.g. the rotating-frame hover).
void add_residual_geometry_adjoint(const FlowGeometry& g, const ResidualParams& params, std::span<const double> q,
                                   std::span<const double> psi, GeometryAdjoint& bar,
                                   std::span<const double> eddy_viscosity = {}, ParallelContext parallel = {},
                                   const std::vector<double>* frozen_limiter = nullptr);

/// λ = w_i − w_j (5 values) of edge (i, j): the adjoint weight of an edge flux scattered +F to i
/// and −F to j; false when it vanishes (the edge adds nothing).
inline bool edge_adjoint_difference(std::span<const double> w, Index i, Index j, double lam[5]) {
  bool any = false;
  for (int k = 0; k < 5; ++k) {
    lam[k] = w[5 * i + k] - w[5 * j + k];
    any = any || lam[k] != 0.0;
  }
  return any;
}

/// Adds ∂f/∂(geometry) at the state q to `bar` (with skin friction for a viscous run).
void add_output_geometry_gradient(const OutputFunction& f, const OutputContext& ctx, std::span<const double> q,
                                  GeometryAdjoint& bar, std::span<const double> eddy_viscosity = {});

/// Adds the geometry adjoint of a node-gradient operator: Σ ḡ_i·∇w_i (15 per node, the
/// primitive gradients `gradients` of `prim` by `method`) differentiated w.r.t. the
/// Green–Gauss weights (S, S_b, V) or the least-squares edge vectors (Eq. A.23a).
void add_gradient_geometry_adjoint(const FlowGeometry& g, GradientMethod method, const std::vector<Prim<double>>& prim,
                                   const std::vector<double>& gradients, const std::vector<double>& gbar,
                                   GeometryAdjoint& bar);

/// x̄ = Σ bar · ∂(geometry)/∂X, 3 per node (the transpose of the metrics of `mesh`, whose
/// coordinates `g` was built from).
std::vector<double> geometry_to_coordinates(const grids::Mesh& mesh, const FlowGeometry& g, const GeometryAdjoint& bar);

/// ∂f/∂X + ψᵀ ∂R/∂X (3 per node): the grid sensitivity the grid adjoint transposes (DESIGN §3
/// eq. 13; ψ solves Jᵀψ = −∂f/∂Qᵀ). Partitioned (`parallel`, and ctx.comm for the loads):
/// every local entry, ghosts included, holds the global x̄ of its node. Collective.
std::vector<double> coordinate_sensitivity(const grids::Mesh& mesh, const OutputFunction& f, const OutputContext& ctx,
                                           std::span<const double> q, std::span<const double> psi,
                                           std::span<const double> eddy_viscosity = {}, ParallelContext parallel = {});

/// ∂R/∂X δX (5 per node) by the residual on an ActiveFlowGeometry<Dual<1>> (viscous terms
/// with the given eddy viscosity, held fixed: μ_t does not depend on X).
void residual_coordinate_tangent(const grids::Mesh& mesh, const FlowGeometry& g, const ResidualParams& params,
                                 std::span<const double> q, std::span<const double> dx, std::span<double> out,
                                 std::span<const double> eddy_viscosity = {});

/// ∂f/∂X δX by Dual<1> coordinates.
double output_coordinate_tangent(const grids::Mesh& mesh, const OutputFunction& f, const OutputContext& ctx,
                                 std::span<const double> q, std::span<const double> dx,
                                 std::span<const double> eddy_viscosity = {});

}  // namespace rmdo::flow::adjoint
