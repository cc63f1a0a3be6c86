#pragma once
/// The steady residual R(Q) of the second-order node-centred scheme (docs/theory.md,
/// Eqs. F.15 and V.11): R_i = Σ_edges ±(F_Roe(q_L, q_R; S_ij) − F_v(q_i, q_j, ∇q; S_ij))
///                          + Σ_boundary (F_bc(q_i; S_b) − F_v,b(q_i, ∇q_i; S_b)),
/// the viscous terms only when ResidualParams::viscous.enabled.
///
/// One edge driver, gather → reconstruct → flux → scatter; every kernel it calls is a template
/// on Scalar. Instantiated for double, std::complex<double>, Dual<1> (Jacobian-vector
/// products) in flow_inst.cpp; include residual_impl.hpp for other types.
#include <optional>
#include <span>
#include <vector>

#include "core/mpi_comm.hpp"
#include "flow/farfield_vortex.hpp"
#include "flow/flow_geometry.hpp"
#include "flow/gas.hpp"
#include "flow/reconstruction.hpp"
#include "flow/roe_flux.hpp"
#include "flow/unsteady/ale_terms.hpp"
#include "flow/viscous_flux.hpp"
#include "grids/distributed_mesh.hpp"

namespace rmdo::flow {

/// What the residual depends on besides the grid and the state.
struct ResidualParams {
  GasModel gas;
  RoeParams roe;
  ReconstructionParams reconstruction;
  /// Node gradients of the UMUSCL reconstruction (Eqs. F.16–F.17a).
  GradientMethod gradient = GradientMethod::green_gauss;
  /// Node gradients of the viscous terms, the wall stress and the SA model (vorticity, ν̃);
  /// empty: the same as `gradient`. Wall-clustered grids want unweighted least squares for the
  /// reconstruction and weighted least squares here (docs/theory.md, "Gradients on
  /// wall-clustered grids").
  std::optional<GradientMethod> viscous_gradient;
  Freestream freestream;
  /// Use the limiter values stored in the workspace (constants) instead of recomputing them:
  /// the frozen-limiter operator whose linearisation the adjoint transposes.
  bool freeze_limiter = false;
  /// Laminar Navier–Stokes terms (Eqs. V.1–V.7); off: the Euler residual, unchanged.
  ViscousParams viscous;
  /// Moving grid (non-owning, optional): face speeds of every edge and boundary face, used
  /// by the Roe flux and the boundary kernels (Eq. U.9). nullptr: a fixed grid, the residual
  /// is unchanged bit for bit.
  const AleTerms* ale = nullptr;
  /// Far-field point-vortex correction of 2-D lifting cases (flow/farfield_vortex.hpp): the
  /// farfield kernel's outside state from Eq. F.12a; disabled by default (uniform free stream).
  FarfieldVortex farfield_vortex;
};

/// The parallel layout of a partitioned run (non-owning views; both outlive the residual).
struct ParallelContext {
  const Communicator* comm = nullptr;
  const grids::DistributedMesh* mesh = nullptr;
};

/// Scratch of one residual evaluation, reused across calls (no allocation after the first).
template <class Scalar>
struct ResidualWorkspace {
  std::vector<Prim<Scalar>> prim;     ///< per local node
  std::vector<Scalar> gradients;      ///< 15 per node: ∂(ρ,u,v,w,p)/∂(x,y,z), variable-major
  /// The viscous terms' node gradients (same layout) when their method differs from the
  /// reconstruction's in a second-order run; empty otherwise (`gradients` serves both).
  std::vector<Scalar> viscous_gradients;
  /// Input, not scratch: the eddy viscosity μ_t/μ∞ per local node (ghosts included), set by
  /// the turbulence model before the call; empty = laminar. Read only when viscous.enabled.
  std::vector<Scalar> eddy_viscosity;
  /// Limiter values, 10 per edge (left side 5, right side 5); filled whenever not frozen.
  std::vector<double> limiter;
  /// Venkatakrishnan scratch: min and max neighbour differences (10 per node: 5 min, 5 max)
  /// and the node limiter values (5 per node, ghosts exchanged).
  std::vector<Scalar> limiter_bounds;
  std::vector<Scalar> node_limiter;
  /// First owned node with a non-physical state (−1 when none) in the last evaluation.
  Index bad_node = -1;
  /// Edges whose reconstructed state was non-physical and fell back to first order.
  Index n_first_order_fallbacks = 0;

  /// The node gradients the viscous terms used in the last evaluation (15 per node).
  const std::vector<Scalar>& viscous_gradient_values() const {
    return viscous_gradients.empty() ? gradients : viscous_gradients;
  }
};

/// R(Q) on the owned nodes. `q` holds 5 conservative values per local node (ghosts already
/// exchanged by the caller on a partitioned grid); `r` receives 5 per local node, entries of
/// ghost nodes set to zero. Non-physical node states do not throw: ws.bad_node is set and the
/// caller decides (collectively) what to do. With `parallel` set, the node gradients are halo
/// exchanged (double and complex only; a Dual evaluation must be serial).
/// Viscous runs (params.viscous.enabled): node gradients are formed whatever the order (the
/// viscous face gradient needs them); ws.eddy_viscosity, when not empty, must hold one
/// value per local node (ghosts exchanged) and is added to the laminar viscosity.
template <class Scalar>
void compute_residual(const FlowGeometry& geometry, const ResidualParams& params,
                      std::span<const Scalar> q, std::span<Scalar> r, ResidualWorkspace<Scalar>& ws,
                      const ParallelContext& parallel = {});

/// The outside state a boundary kernel of `kind` at (x, z) sees: with the far-field vortex
/// correction enabled, a farfield node's Eq. F.12a state; otherwise the free stream `winf`.
inline Prim<double> farfield_outside_state(const ResidualParams& params, BcKind kind, double x, double z,
                                           const Prim<double>& winf) {
  if (!params.farfield_vortex.enabled || kind != BcKind::farfield) return winf;
  return vortex_farfield_state<double>(params.farfield_vortex, params.freestream, params.gas, x, z);
}

/// The gradient method of the viscous terms: params.viscous_gradient, else params.gradient.
inline GradientMethod viscous_gradient_method(const ResidualParams& params) {
  return params.viscous_gradient.value_or(params.gradient);
}

/// Node gradients of the primitive variables (15 per node, [var][dir]) by the chosen method,
/// complete on the owned nodes. Exposed for the gradient tests.
template <class Scalar>
void compute_gradients(const FlowGeometry& geometry, GradientMethod method,
                       std::span<const Prim<Scalar>> prim, std::span<Scalar> gradients);

}  // namespace rmdo::flow
