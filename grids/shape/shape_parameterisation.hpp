#pragma once
/// The design variables of a shape: the surface nodes of the named wall patches move by a
/// section parameterisation (twist, thickness and camber bumps) or a free-form deformation
/// lattice. X_s(D) and its exact derivatives dX_s/dD (tangent and transpose) from Dual<1>
/// instantiations of the same template (docs/theory.md, Eqs. SH.1–SH.7).
#include <complex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/mpi_comm.hpp"
#include "grids/distributed_mesh.hpp"
#include "grids/mesh.hpp"
#include "grids/shape/ffd_lattice.hpp"
#include "grids/shape/section_shape.hpp"

namespace rmdo::grids::shape {

enum class ShapeKind { section, ffd };

struct ShapeSpec {
  ShapeKind kind = ShapeKind::section;
  std::vector<std::string> patches;   ///< the moving surface (patch names of the mesh)
  SectionShapeParams section;
  FfdParams ffd;
};

class ShapeParameterisation {
 public:
  /// InputError naming an unknown patch (with the mesh's patches) or a bad parameter.
  ShapeParameterisation(const Mesh& mesh, ShapeSpec spec);
  /// A partitioned grid (collective on `comm`, the communicator `mesh` was distributed on):
  /// the surface nodes are this rank's local ones (owned and ghost), and a section
  /// parameterisation finds its sections (leading and trailing edges, chords) on the whole
  /// surface, gathered from every rank's owned nodes in global order, so X_s(D) of a node does
  /// not depend on the rank count. On one rank the same as the serial constructor.
  ShapeParameterisation(const Communicator& comm, const DistributedMesh& mesh, ShapeSpec spec);

  int n_variables() const;
  /// Case-file names in design-vector order (shape:twist:k, shape:thickness:k:m, ...).
  const std::vector<std::string>& names() const { return names_; }
  /// Index of a variable by name; InputError listing the names when it is not one.
  int index_of(const std::string& name) const;
  /// Mesh nodes of the moving surface, increasing.
  const std::vector<Index>& surface_nodes() const { return nodes_; }
  const ShapeSpec& spec() const { return spec_; }

  /// Positions of the surface nodes (one per surface_nodes() entry) for the design vector d.
  template <class Scalar>
  std::vector<Vec3<Scalar>> surface(std::span<const Scalar> d) const;
  /// dX_s/dD · dd at d (3 per surface node).
  std::vector<double> tangent(std::span<const double> d, std::span<const double> dd) const;
  /// (dX_s/dD)ᵀ x̄ at d (x̄: 3 per surface node); one Dual<1> pass per variable.
  std::vector<double> transpose(std::span<const double> d, std::span<const double> xbar) const;

 private:
  void build(const Mesh& mesh, std::span<const Point> whole_surface);

  ShapeSpec spec_;
  std::vector<Index> nodes_;
  std::vector<std::string> names_;
  std::optional<SectionShape> section_;
  std::optional<FfdLattice> ffd_;
};

/// A design vector of zeros (the reference shape).
inline std::vector<double> reference_design(const ShapeParameterisation& s) {
  return std::vector<double>(static_cast<std::size_t>(s.n_variables()), 0.0);
}

}  // namespace rmdo::grids::shape
