#include "grids/shape/shape_parameterisation.hpp"

#include <algorithm>
#include <numeric>
#include <sstream>

#include "core/dual.hpp"
#include "core/errors.hpp"
#include "grids/deformation/mesh_motion.hpp"

namespace rmdo::grids::shape {

ShapeParameterisation::ShapeParameterisation(const Mesh& mesh, ShapeSpec spec) : spec_(std::move(spec)) {
  build(mesh, {});
}

ShapeParameterisation::ShapeParameterisation(const Communicator& comm, const DistributedMesh& dm, ShapeSpec spec)
    : spec_(std::move(spec)) {
  if (comm.size() == 1 || spec_.kind != ShapeKind::section) {
    build(dm.local, {});  // the FFD lattice is fixed in space: each node's weights are its own
    return;
  }
  RMDO_CHECK(!spec_.patches.empty(), InputError, "shape: no surface patch named (expected patches = [\"...\"])");
  // The whole surface in global node order: (global id, x, y, z) of every owned surface node.
  const auto mask = deformation::patch_node_mask(dm.local, spec_.patches);
  std::vector<double> mine;
  for (Index i = 0; i < dm.n_owned; ++i)
    if (mask[static_cast<std::size_t>(i)]) {
      mine.push_back(static_cast<double>(dm.local_to_global[static_cast<std::size_t>(i)]));
      for (int c = 0; c < 3; ++c) mine.push_back(dm.local.coords[static_cast<std::size_t>(i)][c]);
    }
  const auto all = comm.all_gather_v(mine);
  std::vector<std::size_t> order(all.size() / 4);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return all[4 * a] < all[4 * b]; });
  std::vector<Point> whole;
  whole.reserve(order.size());
  for (const std::size_t k : order) whole.push_back({all[4 * k + 1], all[4 * k + 2], all[4 * k + 3]});
  build(dm.local, whole);
}

void ShapeParameterisation::build(const Mesh& mesh, std::span<const Point> whole_surface) {
  RMDO_CHECK(!spec_.patches.empty(), InputError, "shape: no surface patch named (expected patches = [\"...\"])");
  const auto mask = deformation::patch_node_mask(mesh, spec_.patches);
  for (Index i = 0; i < mesh.n_nodes(); ++i)
    if (mask[static_cast<std::size_t>(i)]) nodes_.push_back(i);
  std::vector<Point> ref;
  ref.reserve(nodes_.size());
  for (const Index i : nodes_) ref.push_back(mesh.coords[static_cast<std::size_t>(i)]);
  if (spec_.kind == ShapeKind::section) {
    section_.emplace(ref, spec_.section, whole_surface);
    names_ = section_->names();
  } else {
    ffd_.emplace(ref, spec_.ffd);
    names_ = ffd_->names();
  }
}

int ShapeParameterisation::n_variables() const {
  return section_ ? section_->n_variables() : ffd_->n_variables();
}

int ShapeParameterisation::index_of(const std::string& name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  if (it != names_.end()) return static_cast<int>(it - names_.begin());
  std::ostringstream list;
  for (std::size_t k = 0; k < names_.size() && k < 12; ++k) list << (k ? ", " : "") << names_[k];
  if (names_.size() > 12) list << ", ...";
  RMDO_THROW(InputError, "shape variable '" << name << "' is not defined by [shape] (its variables: "
                                           << list.str() << ")");
}

template <class Scalar>
std::vector<Vec3<Scalar>> ShapeParameterisation::surface(std::span<const Scalar> d) const {
  RMDO_CHECK(static_cast<int>(d.size()) == n_variables(), InputError,
             "shape: design vector has " << d.size() << " entries, expected " << n_variables());
  std::vector<Vec3<Scalar>> out(nodes_.size());
  if (section_)
    section_->positions<Scalar>(d, out);
  else
    ffd_->positions<Scalar>(d, out);
  return out;
}

std::vector<double> ShapeParameterisation::tangent(std::span<const double> d, std::span<const double> dd) const {
  using D1 = Dual<1>;
  std::vector<D1> x(d.size());
  for (std::size_t k = 0; k < d.size(); ++k) x[k] = D1(d[k], {dd[k]});
  const auto p = surface<D1>(x);
  std::vector<double> out(3 * p.size());
  for (std::size_t n = 0; n < p.size(); ++n)
    for (int c = 0; c < 3; ++c) out[3 * n + c] = p[n][c].deriv(0);
  return out;
}

std::vector<double> ShapeParameterisation::transpose(std::span<const double> d, std::span<const double> xbar) const {
  RMDO_CHECK(xbar.size() == 3 * nodes_.size(), InputError,
             "shape: adjoint has " << xbar.size() << " entries, expected " << 3 * nodes_.size());
  using D1 = Dual<1>;
  std::vector<double> out(d.size(), 0.0);
  std::vector<D1> x(d.size());
  for (std::size_t v = 0; v < d.size(); ++v) {
    for (std::size_t k = 0; k < d.size(); ++k) x[k] = k == v ? D1::variable(d[k], 0) : D1(d[k]);
    const auto p = surface<D1>(x);
    double acc = 0.0;
    for (std::size_t n = 0; n < p.size(); ++n)
      for (int c = 0; c < 3; ++c) acc += p[n][c].deriv(0) * xbar[3 * n + c];
    out[v] = acc;
  }
  return out;
}

template std::vector<Vec3<double>> ShapeParameterisation::surface<double>(std::span<const double>) const;
template std::vector<Vec3<std::complex<double>>> ShapeParameterisation::surface<std::complex<double>>(
    std::span<const std::complex<double>>) const;
template std::vector<Vec3<Dual<1>>> ShapeParameterisation::surface<Dual<1>>(std::span<const Dual<1>>) const;

}  // namespace rmdo::grids::shape
