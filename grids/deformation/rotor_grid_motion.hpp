#pragma once
/// The volume grid of a rotor at one time level (DESIGN §2, Eq. 7; docs/theory.md, Eqs.
/// U.12–U.14): the blade surfaces, given in the rotating (hub) frame, move the grid by linear
/// elasticity from the reference grid, and the deformed grid is then turned rigidly by the
/// rotor azimuth about the shaft:
///
///   X = c + R_shaft(φ) (X̂ + u − c),   K u = 0 off the blades,  u = X_s − X̂_s on blade b,
///
/// every other boundary (farfield, symmetry planes) fixed in the rotating frame. The blade
/// surface positions come either from prescribed articulation (pitch θ(ψ) about the pitch axis,
/// lag ζ(ψ) and flap β(ψ) about their hinges, each blade at its own azimuth) or from the
/// comprehensive analysis (coupling/), so both paths use the same deformation.
///
/// Conventions (those of grids/rotor/blade_geometry.hpp): ψ = 0 is `psi_zero` (the tail, +x),
/// azimuth grows in the sense of rotation; blade b's span axis e_r is psi_zero turned by its
/// reference azimuth ψ_b about the shaft, the pitch axis is the radial line through the hub
/// along e_r, the flap and lag hinges lie on that line at radii `flap_hinge` and `lag_hinge`.
/// Angles are relative to the reference grid (which already holds the built-in collective):
/// θ > 0 nose up, β > 0 tip up (along the shaft), ζ > 0 lag (tip against the rotation).
/// Hinge sequence from the hub: flap, lag, pitch.
///
/// Rigid blade regions (optional, RigidBladeRegion; docs/theory.md, Eqs. U.17–U.19; issue 8 item
/// 3): each blade's surface motion splits into its rigid part T_r,b (the least-squares rigid
/// motion of the surface, Kabsch: the blade's average pitch, flap and lag, plus its mean
/// displacement) and the remainder. The grid nodes within `inner` of blade b and outboard of
/// its root (the rigid region Ω_b) move with T_r,b, and the elasticity takes the blades' remainder and carries the
/// rigid regions' motion out to the fixed far field (the regions are Dirichlet nodes of K):
///
///   u = T_r,b x̂ − x̂ on Ω_b,  u = X_s − X̂_s on blade b  (= T_r,b X̂_s − X̂_s + remainder),
///   K u = 0 on the other free nodes,  u = 0 on the other boundaries.
///
/// A rigid articulation leaves no remainder: the blade and its region move exactly rigidly
/// (volume ratio 1 there, the near-wall cells keep their shape exactly), and the cells outside
/// absorb the motion. Measured on the tiny Caradonna–Tung grid (docs/verification.md): the
/// global minimum volume ratio does not improve on the elasticity alone (its worst cells lie
/// between the blade roots), so the regions are off by default.
///
/// The stiffness matrix is assembled once on the reference grid (total-Lagrangian: the same
/// operator every step, one GMRES solve per time level from a zero initial guess, so a step
/// recomputed after a restart gives bitwise the same coordinates).
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/mpi_comm.hpp"
#include "grids/deformation/elasticity_system.hpp"
#include "grids/distributed_mesh.hpp"
#include "grids/mesh.hpp"

namespace rmdo::grids::deformation {

/// The rotor's axes in grid coordinates.
struct RotorFrame {
  Point hub{0.0, 0.0, 0.0};
  Point shaft{0.0, 0.0, 1.0};     ///< thrust direction (normalised on use)
  Point psi_zero{1.0, 0.0, 0.0};  ///< in-plane direction of ψ = 0 (made orthogonal to the shaft)
  double sense = 1.0;             ///< +1: right-handed about `shaft` (ccw seen from above); −1: cw
};

/// A periodic blade angle [rad] of the azimuth ψ: harmonics a₀ + Σ_k (a_kc cos kψ + a_ks sin kψ)
/// stored as {a₀, a₁c, a₁s, a₂c, a₂s, …}, or, when `table_psi` is set, the periodic piecewise-
/// linear interpolation of (table_psi [rad, increasing, within one period], table_value).
struct BladeAngle {
  std::vector<double> harmonics;
  std::vector<double> table_psi;
  std::vector<double> table_value;
  double operator()(double psi) const;
  bool is_zero() const;
};

/// The rigid blade regions of RotorGridMotion (case key `[motion] rigid_blade_region`).
struct RigidBladeRegion {
  bool enabled = false;
  /// Ω_b: the nodes within this distance [grid units] of blade b's reference surface nodes and
  /// outboard of its root section (the hub between the roots is left to the elasticity);
  /// 0 picks 0.2 d_bb (d_bb: the smallest distance between nodes of different blades, so that
  /// regions never touch and leave room between them), capped at half the smallest distance
  /// from a blade node to a node of another boundary.
  double inner = 0.0;
};

/// Prescribed articulation of every blade (each at its own azimuth ψ_b(t) = ψ_b + φ(t)).
struct BladeArticulation {
  BladeAngle pitch;  ///< θ(ψ) = θ₀ + θ₁c cos ψ + θ₁s sin ψ (+ higher harmonics)
  BladeAngle flap;   ///< β(ψ)
  BladeAngle lag;    ///< ζ(ψ)
  double flap_hinge = 0.0;  ///< radius of the flap hinge, grid units
  double lag_hinge = 0.0;   ///< radius of the lag hinge, grid units
};

/// Position of the blade point `x` (reference grid) after pitch θ, lag ζ and flap β of a blade
/// whose span axis is `span_axis` (unit, in the rotor plane); rotating frame, no azimuth.
Point articulated_position(const RotorFrame& frame, const Point& span_axis, const BladeArticulation& a,
                           double theta, double beta, double zeta, const Point& x);

/// x turned by `angle` [rad] about the shaft through the hub in the sense of rotation.
Point rotate_azimuth(const RotorFrame& frame, const Point& x, double angle);

class RotorGridMotion {
 public:
  /// Serial. `mesh` is the reference grid; `blade_patches[b]` names blade b's surface patch
  /// (InputError naming an unknown patch); `blade_azimuths[b]` its reference azimuth ψ_b [rad]
  /// (empty: 2π b / N_b, the rotor-grid convention).
  RotorGridMotion(const Mesh& mesh, RotorFrame frame, std::vector<std::string> blade_patches,
                  std::vector<double> blade_azimuths = {}, DeformationSolverParams params = {},
                  RigidBladeRegion rigid = {});
  /// Parallel, collective on `comm` (the communicator `mesh` was distributed on); every local
  /// node (owned and ghost) gets coordinates. `mesh` need not outlive the object.
  RotorGridMotion(const Communicator& comm, const DistributedMesh& mesh, RotorFrame frame,
                  std::vector<std::string> blade_patches, std::vector<double> blade_azimuths = {},
                  DeformationSolverParams params = {}, RigidBladeRegion rigid = {});

  /// The rigid regions in use, with the default distance filled in (InputError at construction
  /// when inner < 0).
  const RigidBladeRegion& rigid_region() const { return rigid_; }
  /// The blade whose rigid region holds local node i (−1: none; always −1 when off).
  int rigid_region_of(Index i) const { return region_.empty() ? -1 : region_[static_cast<std::size_t>(i)]; }
  /// The rigid part of blade b's motion in the last coordinates() call: x ↦ rotation·x + shift
  /// (row-major rotation; identity and zero when the regions are off).
  const std::array<double, 9>& rigid_rotation(int b) const { return fit_rotation_.at(static_cast<std::size_t>(b)); }
  const Point& rigid_shift(int b) const { return fit_shift_.at(static_cast<std::size_t>(b)); }

  int n_blades() const { return static_cast<int>(blade_nodes_.size()); }
  const RotorFrame& frame() const { return frame_; }
  /// Local indices of blade b's surface nodes (owned and ghost), ascending.
  std::span<const Index> blade_nodes(int b) const { return blade_nodes_.at(static_cast<std::size_t>(b)); }
  /// Their reference positions, in the order of blade_nodes(b).
  std::vector<Point> reference_surface(int b) const;
  /// Reference azimuth ψ_b [rad] and unit span axis e_r of blade b.
  double blade_azimuth(int b) const { return azimuths_.at(static_cast<std::size_t>(b)); }
  Point span_axis(int b) const;
  /// Blade b's surface in the rotating frame under `articulation` with the rotor turned by φ
  /// (the blade is at ψ = ψ_b + φ). Not collective.
  std::vector<Point> articulated_surface(int b, const BladeArticulation& articulation, double phi) const;

  /// Volume coordinates (one per local node) with every blade surface at `surfaces[b]` (rotating
  /// frame, one point per blade_nodes(b) entry) and the rotor turned by φ [rad, sense of
  /// rotation]. Surfaces equal to the reference skip the solve. Collective. Throws InputError
  /// on size mismatches; the report says whether the elasticity solve converged.
  SolveReport coordinates(double phi, const std::vector<std::vector<Point>>& surfaces,
                          std::vector<Point>& coords) const;
  /// The same for prescribed articulation. Collective.
  SolveReport coordinates(double phi, const BladeArticulation& articulation, std::vector<Point>& coords) const;

  /// The reference grid's local coordinates.
  const std::vector<Point>& reference_coordinates() const { return reference_; }

 private:
  void setup(const Mesh& local, Index n_owned, std::vector<std::string> patches, std::vector<double> azimuths);
  /// Ω_b membership (region_) and the Dirichlet flags of K; collective.
  DeformationBoundary rigid_regions(const Mesh& local, RigidBladeRegion rigid);
  void fit_rigid_parts(const std::vector<std::vector<Point>>& surfaces) const;

  RigidBladeRegion rigid_;
  std::vector<int> region_;  ///< blade index of each local node's rigid region, −1 outside
  mutable std::vector<std::array<double, 9>> fit_rotation_;
  mutable std::vector<Point> fit_shift_;

  Communicator comm_;
  RotorFrame frame_;
  std::vector<Point> reference_;
  std::vector<std::vector<Index>> blade_nodes_;
  std::vector<double> azimuths_;
  Index n_owned_ = 0;
  std::unique_ptr<ElasticitySystem> system_;
};

}  // namespace rmdo::grids::deformation
