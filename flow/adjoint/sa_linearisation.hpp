#pragma once
/// The exact linearisation of the coupled RANS–SA residual at one state, matrix-free, kernel
/// by kernel (docs/theory.md, "A. Discrete adjoint", Eqs. A.28–A.33): the unknowns are
/// (Q, ν̃), 6 per node, laid out as [Q (5 per node) | ν̃ (1 per node)], the residual
/// (R(Q, μ_t(Q, ν̃)), R_ν̃(Q, ν̃)).
///
/// SaLinearisation holds, for R_ν̃ (flow/turbulence/sa_residual.hpp, the full residual: the ν̃
/// node gradients are not frozen):
/// - per edge the 2×16 Jacobian of sa_edge_terms in (ν̃_i, ν̃_j, ν_i, ν_j, u_i, u_j, ∇ν̃_i,
///   ∇ν̃_j) (Dual<16>: convection of either order and the face-tangent diffusion);
/// - per open boundary face the 1×4 Jacobian of the inflow term in (u_i, ν̃_i) (Dual<4>);
/// - per off-wall node the 1×11 Jacobian of −V(P − D) in (ν̃, ν, ∇u) (Dual<11>, through the
///   vorticity; the wall distance is fixed);
/// - per node ∂w/∂Q (Dual<5>), ∂ν/∂w (Sutherland, Dual<5>) and ∂μ_t/∂(w, ν̃) (Dual<6>, Eq. T.10).
/// Wall rows are the strong ν̃ = 0 (unit rows). The velocity gradient (vorticity) and ∇ν̃ use the
/// viscous terms' gradient method; their transposes are gradient_transpose.hpp's.
///
/// RansLinearisation couples it with the mean-flow LinearisedResidual (viscous, eddy
/// viscosity μ_t(Q, ν̃) as its input): J v and Jᵀ ψ of the whole 6-per-node system.
///
/// Partitioned grids (a ParallelContext, as LinearisedResidual): the state, ν̃ and the wall
/// distance must hold their ghosts' values (the distance to the whole grid's walls,
/// grids::compute_wall_distance(comm, dm)); the rows are the owned nodes' (ghost rows zero).
/// RansLinearisation::apply exchanges the ghost entries of its input (δμ_t and the SA edge
/// terms read them) and the SA residual's ∇δν̃ as the residual exchanges ∇ν̃ (the vorticity is
/// an owned node's own); apply_transpose adds the ghosts' ∇ν̃ adjoint onto their owners before
/// its Gᵀ and, at the end, the ghost entries of the result onto their owners (the transposes of
/// those exchanges). Both are collective.
#include <span>
#include <vector>

#include "flow/adjoint/linearised_residual.hpp"
#include "flow/turbulence/sa_residual.hpp"

namespace rmdo::flow::adjoint {

/// The SA part of a RANS state: model parameters, ν̃ and the (fixed) wall distance per node.
struct TurbulenceState {
  SaParams sa;
  std::vector<double> nu_tilde;
  std::vector<double> wall_distance;
};

class SaLinearisation {
 public:
  /// Linearises R_ν̃ at (q, ν̃). `geometry` must outlive this object. `mean` gives the gas, the
  /// gradient method and the free stream. sa.freeze_gradient is ignored (the full residual).
  SaLinearisation(const FlowGeometry& geometry, const ResidualParams& mean, const SaParams& sa,
                  std::span<const double> q, std::span<const double> nu_tilde,
                  std::span<const double> wall_distance, ParallelContext parallel = {});

  /// out (1 per node) = ∂R_ν̃/∂Q δQ + ∂R_ν̃/∂ν̃ δν̃; dmut (1 per node) = δμ_t of the same
  /// perturbation. Both overwritten. Partitioned: dq and dnt must hold their ghosts' values;
  /// ghost rows of out are zero, dmut is every local node's.
  void apply(std::span<const double> dq, std::span<const double> dnt, std::span<double> out,
             std::span<double> dmut) const;
  /// For the adjoint ψ_ν̃ of R_ν̃ and μ̄_t (the mean flow's adjoint of its eddy viscosity):
  /// qbar (5 per node) += (∂R_ν̃/∂Q)ᵀ ψ_ν̃ + (∂μ_t/∂Q)ᵀ μ̄_t, ntbar (1 per node, overwritten)
  /// = (∂R_ν̃/∂ν̃)ᵀ ψ_ν̃ + (∂μ_t/∂ν̃)ᵀ μ̄_t. Partitioned: ψ_ν̃'s ghost entries are not read;
  /// the ghost entries of qbar and ntbar receive the ghosts' contributions, which the caller
  /// adds onto their owners (the transpose of the exchange of apply's input).
  void apply_transpose(std::span<const double> psi, std::span<const double> mutbar, std::span<double> qbar,
                       std::span<double> ntbar) const;

  /// R_ν̃ and μ_t at the linearisation state.
  const std::vector<double>& residual() const { return residual_; }
  const std::vector<double>& eddy_viscosity() const { return mu_t_; }
  /// ∂μ_t/∂Q (5 per node) and ∂μ_t/∂ν̃ (1 per node) at the linearisation state.
  void eddy_viscosity_jacobian(std::vector<double>& dq, std::vector<double>& dnt) const;
  std::size_t bytes() const;

 private:
  static constexpr int n_edge = 16;  // ν̃_i, ν̃_j, ν_i, ν_j, u_i (3), u_j (3), ∇ν̃_i (3), ∇ν̃_j (3)
  static constexpr int n_src = 11;   // ν̃, ν, ∂u_a/∂x_d (9, a-major)
  const FlowGeometry& g_;
  ParallelContext par_;
  GradientMethod method_ = GradientMethod::green_gauss;
  std::vector<double> residual_, mu_t_;
  std::vector<Block> prim_jacobian_;                 // per node ∂w/∂Q
  std::vector<std::array<double, 5>> dnu_;           // per node ∂ν/∂w
  std::vector<std::array<double, 6>> dmut_;          // per node ∂μ_t/∂(w, ν̃)
  std::vector<std::array<double, 2 * n_edge>> edge_; // per edge, rows (R_i, R_j)
  std::vector<std::array<double, 4>> open_;          // per boundary entry (zero unless open)
  std::vector<std::array<double, n_src>> source_;    // per node (zero on walls)
  std::vector<std::uint8_t> wall_;
};

class RansLinearisation {
 public:
  /// Linearises the coupled residual at (q, turbulence.nu_tilde); params.viscous.enabled must
  /// be set. `geometry` must outlive this object. Partitioned: `parallel` (whose views must
  /// outlive this object), q and `turbulence` with their ghosts' values.
  RansLinearisation(const FlowGeometry& geometry, const ResidualParams& params, std::span<const double> q,
                    const TurbulenceState& turbulence, bool store_edge_jacobians = true,
                    ParallelContext parallel = {});

  /// 6 per node: 5 n conservative entries, then n ν̃ entries.
  std::size_t n_unknowns() const { return static_cast<std::size_t>(6 * g_.n_nodes); }
  /// out = J v, out = Jᵀ ψ (both overwritten; layout [Q | ν̃]). Partitioned: v's and ψ's ghost
  /// entries are not read, ghost rows of out are zero; collective.
  void apply(std::span<const double> v, std::span<double> out) const;
  void apply_transpose(std::span<const double> psi, std::span<double> out) const;
  /// (R, R_ν̃) at the linearisation state, layout [Q | ν̃].
  const std::vector<double>& residual() const { return residual_; }
  const LinearisedResidual& mean() const { return mean_; }
  const SaLinearisation& turbulence() const { return sa_; }
  std::size_t bytes() const { return mean_.bytes() + sa_.bytes() + sizeof(double) * 3 * scratch_capacity(); }

 private:
  std::size_t scratch_capacity() const { return dmut_.capacity(); }
  static ResidualWorkspace<double> workspace(const ResidualParams& params, std::span<const double> q,
                                             const TurbulenceState& t);
  void exchange(std::span<double> x) const;    // Q part (5 a node) and ν̃ part: ghosts from owners
  void accumulate(std::span<double> x) const;  // its transpose: ghosts added onto owners, then zero
  const FlowGeometry& g_;
  ParallelContext par_;
  ResidualWorkspace<double> ws_;
  LinearisedResidual mean_;
  SaLinearisation sa_;
  std::vector<double> residual_;
  mutable std::vector<double> dmut_, ntbar_, vx_;
};

}  // namespace rmdo::flow::adjoint
