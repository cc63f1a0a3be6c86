#pragma once
/// The reference-grid chain D → X_s(D) → X(D) of DESIGN §2 eq. (2): the shape's surface
/// displacement drives the linear-elasticity deformation of the whole reference grid, and its
/// transpose carries a grid sensitivity ∂L/∂X back to the design variables through the
/// elasticity adjoint (docs/theory.md, Eqs. SH.8–SH.10):
///
///   X = X̂ + P A⁻¹ b(d(D)),   d = E (X_s(D) − X̂_s)                                        (SH.8)
///   dL/dD = (dX_s/dD)ᵀ Eᵀ (∂b/∂d)ᵀ Λ,   Aᵀ Λ = Pᵀ ∂L/∂X                                  (SH.10)
///
/// Dirichlet nodes: the moving surface and every boundary node that is not on a symmetry
/// plane (farfield, other walls: held fixed). Symmetry-plane nodes are free; on a grid
/// extruded from 2D (one layer between two symmetry planes) P zeroes the span component of
/// the displacement so both planes stay planar, elsewhere P = I.
#include <complex>
#include <optional>
#include <span>
#include <vector>

#include "grids/deformation/elasticity_system.hpp"
#include "grids/mesh.hpp"
#include "grids/shape/shape_parameterisation.hpp"

namespace rmdo::grids::shape {

class SurfaceToVolume {
 public:
  /// Assembles the elasticity system on `reference` (kept by reference with `shape`; both
  /// must outlive this object).
  SurfaceToVolume(const Mesh& reference, const ShapeParameterisation& shape,
                  const deformation::DeformationSolverParams& params);
  /// Partitioned: `reference` is distributed on `comm` and `shape` built on it (its parallel
  /// constructor); the elasticity system is the parallel one (owned rows). Vectors are 3 per
  /// LOCAL node: coordinates() and tangent() return every local node (ghosts exchanged),
  /// gradient() reads x̄ at the owned nodes (ghost entries ignored: add them onto their owners
  /// first) and returns the gradient summed over the ranks. Every member is collective.
  SurfaceToVolume(const Communicator& comm, const DistributedMesh& reference, const ShapeParameterisation& shape,
                  const deformation::DeformationSolverParams& params);

  /// X(D), every node. `report` (optional) receives the elasticity solve's report; an
  /// unconverged solve throws AnalysisError.
  std::vector<Point> coordinates(std::span<const double> d, deformation::SolveReport* report = nullptr) const;
  /// The complex-step instantiation (real and imaginary parts solved with the real operator).
  std::vector<Vec3<std::complex<double>>> coordinates(std::span<const std::complex<double>> d) const;
  /// dX/dD · dd at d (3 per node).
  std::vector<double> tangent(std::span<const double> d, std::span<const double> dd) const;
  /// (dX/dD)ᵀ x̄ at d (x̄: 3 per node): one transposed elasticity solve (Eq. SH.10).
  std::vector<double> gradient(std::span<const double> d, std::span<const double> xbar) const;

  /// The span axis zeroed by P (−1: none).
  int planar_axis() const { return planar_axis_; }
  const deformation::ElasticitySystem& system() const { return system_; }

 private:
  static deformation::DeformationBoundary boundary_of(const Mesh& mesh, const ShapeParameterisation& shape);
  static deformation::DeformationBoundary boundary_of(const Communicator& comm, const DistributedMesh& mesh,
                                                      const ShapeParameterisation& shape);
  void check(const deformation::SolveReport& r, const char* what) const;

  const Mesh& mesh_;
  const ShapeParameterisation& shape_;
  int planar_axis_ = -1;
  Index n_owned_ = 0;                        ///< all nodes when serial
  std::optional<Communicator> comm_;         ///< partitioned only
  deformation::ElasticitySystem system_;
};

}  // namespace rmdo::grids::shape
