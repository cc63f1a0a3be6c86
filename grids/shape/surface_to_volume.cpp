#include "grids/shape/surface_to_volume.hpp"

#include "core/errors.hpp"
#include "grids/deformation/mesh_motion.hpp"
#include "grids/halo.hpp"

namespace rmdo::grids::shape {

namespace gd = deformation;

namespace {

bool is_symmetry(int code) { return code >= 6661 && code <= 6663; }

int planar_axis_of(const Mesh& mesh) {
  if (!mesh.extruded_from_2d) return -1;
  for (const auto& p : mesh.patches)
    if (is_symmetry(p.bc_code)) return p.bc_code - 6661;
  return -1;
}

}  // namespace

gd::DeformationBoundary SurfaceToVolume::boundary_of(const Mesh& mesh, const ShapeParameterisation& shape) {
  std::vector<std::string> fixed;
  for (const auto& p : mesh.patches)
    if (!is_symmetry(p.bc_code)) fixed.push_back(p.name);
  gd::DeformationBoundary b;
  b.dirichlet = gd::patch_node_mask(mesh, fixed);
  b.wall.assign(b.dirichlet.size(), 0);
  for (const Index i : shape.surface_nodes()) {
    b.dirichlet[static_cast<std::size_t>(i)] = 1;
    b.wall[static_cast<std::size_t>(i)] = 1;
  }
  return b;
}

gd::DeformationBoundary SurfaceToVolume::boundary_of(const Communicator& comm, const DistributedMesh& mesh,
                                                     const ShapeParameterisation& shape) {
  // A ghost need not carry the boundary faces its owner has: the owners' flags, exchanged.
  auto b = boundary_of(mesh.local, shape);
  std::vector<std::int64_t> flags(b.dirichlet.size());
  for (std::size_t i = 0; i < flags.size(); ++i) flags[i] = b.dirichlet[i] + 2 * b.wall[i];
  halo_exchange(comm, mesh, flags, 1);
  for (std::size_t i = 0; i < flags.size(); ++i) {
    b.dirichlet[i] = static_cast<std::uint8_t>(flags[i] & 1);
    b.wall[i] = static_cast<std::uint8_t>((flags[i] >> 1) & 1);
  }
  return b;
}

SurfaceToVolume::SurfaceToVolume(const Mesh& reference, const ShapeParameterisation& shape,
                                 const gd::DeformationSolverParams& params)
    : mesh_(reference),
      shape_(shape),
      planar_axis_(planar_axis_of(reference)),
      n_owned_(reference.n_nodes()),
      system_(reference, boundary_of(reference, shape), params) {}

SurfaceToVolume::SurfaceToVolume(const Communicator& comm, const DistributedMesh& reference,
                                 const ShapeParameterisation& shape, const gd::DeformationSolverParams& params)
    : mesh_(reference.local),
      shape_(shape),
      planar_axis_(planar_axis_of(reference.local)),
      n_owned_(reference.n_owned),
      comm_(comm),
      system_(comm, reference, boundary_of(comm, reference, shape), params) {}

void SurfaceToVolume::check(const gd::SolveReport& r, const char* what) const {
  RMDO_CHECK(r.converged, AnalysisError,
             "shape: the " << what << " elasticity solve did not converge (" << r.iterations
                           << " iterations, relative residual " << r.relative_residual() << ")");
}

std::vector<Point> SurfaceToVolume::coordinates(std::span<const double> d, gd::SolveReport* report) const {
  const auto xs = shape_.surface<double>(d);
  std::vector<double> disp(system_.vector_size(), 0.0), u(system_.vector_size());
  const auto& nodes = shape_.surface_nodes();
  for (std::size_t n = 0; n < nodes.size(); ++n)
    for (int c = 0; c < 3; ++c)
      disp[3 * nodes[n] + c] = xs[n][c] - mesh_.coords[static_cast<std::size_t>(nodes[n])][c];
  const auto r = system_.solve(disp, u);
  if (report) *report = r;
  check(r, "shape");
  std::vector<Point> x = mesh_.coords;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (int c = 0; c < 3; ++c)
      if (c != planar_axis_) x[i][c] += u[3 * i + c];
  // The surface is exactly X_s(D), not X̂_s + (a solve's round-off).
  for (std::size_t n = 0; n < nodes.size(); ++n) x[static_cast<std::size_t>(nodes[n])] = xs[n];
  return x;
}

std::vector<Vec3<std::complex<double>>> SurfaceToVolume::coordinates(std::span<const std::complex<double>> d) const {
  using C = std::complex<double>;
  const auto xs = shape_.surface<C>(d);
  std::vector<C> disp(system_.vector_size(), 0.0), u(system_.vector_size());
  const auto& nodes = shape_.surface_nodes();
  for (std::size_t n = 0; n < nodes.size(); ++n)
    for (int c = 0; c < 3; ++c)
      disp[3 * nodes[n] + c] = xs[n][c] - mesh_.coords[static_cast<std::size_t>(nodes[n])][c];
  check(system_.solve(disp, u), "complex shape");
  std::vector<Vec3<C>> x(mesh_.coords.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    for (int c = 0; c < 3; ++c) x[i][c] = mesh_.coords[i][c] + (c != planar_axis_ ? u[3 * i + c] : C(0.0));
  for (std::size_t n = 0; n < nodes.size(); ++n) x[static_cast<std::size_t>(nodes[n])] = xs[n];
  return x;
}

std::vector<double> SurfaceToVolume::tangent(std::span<const double> d, std::span<const double> dd) const {
  const auto ts = shape_.tangent(d, dd);
  std::vector<double> disp(system_.vector_size(), 0.0), u(system_.vector_size());
  const auto& nodes = shape_.surface_nodes();
  for (std::size_t n = 0; n < nodes.size(); ++n)
    for (int c = 0; c < 3; ++c) disp[3 * nodes[n] + c] = ts[3 * n + c];
  check(system_.solve(disp, u), "tangent");
  for (std::size_t i = 0; i < mesh_.coords.size(); ++i)
    if (planar_axis_ >= 0) u[3 * i + static_cast<std::size_t>(planar_axis_)] = 0.0;
  for (std::size_t n = 0; n < nodes.size(); ++n)
    for (int c = 0; c < 3; ++c) u[3 * nodes[n] + c] = ts[3 * n + c];
  return u;
}

std::vector<double> SurfaceToVolume::gradient(std::span<const double> d, std::span<const double> xbar) const {
  RMDO_CHECK(xbar.size() == system_.vector_size(), InputError,
             "shape: grid sensitivity has " << xbar.size() << " entries, expected " << system_.vector_size());
  std::vector<double> ubar(xbar.begin(), xbar.end());
  const auto& nodes = shape_.surface_nodes();
  // The surface rows of X are X_s itself (coordinates() overwrites them), so their x̄ goes to
  // X_s directly and not through the solve.
  std::vector<double> xs_bar(3 * nodes.size(), 0.0);
  for (std::size_t n = 0; n < nodes.size(); ++n)
    for (int c = 0; c < 3; ++c) {
      xs_bar[3 * n + c] = ubar[3 * nodes[n] + c];
      ubar[3 * nodes[n] + c] = 0.0;
    }
  if (planar_axis_ >= 0)
    for (std::size_t i = 0; i < mesh_.coords.size(); ++i) ubar[3 * i + static_cast<std::size_t>(planar_axis_)] = 0.0;
  // Partitioned: the owned rows only (a ghost's x̄ is its owner's, and the transposed solve
  // and the (∂b/∂d)ᵀ product are zero on ghost entries), so each surface node counts once.
  for (std::size_t n = 0; n < nodes.size(); ++n)
    if (nodes[n] >= n_owned_)
      for (int c = 0; c < 3; ++c) xs_bar[3 * n + c] = 0.0;
  std::vector<double> lambda(system_.vector_size()), dbar(system_.vector_size());
  check(system_.solve_transpose(ubar, lambda), "adjoint");
  system_.rhs_transpose(lambda, dbar);
  for (std::size_t n = 0; n < nodes.size(); ++n)
    for (int c = 0; c < 3; ++c) xs_bar[3 * n + c] += dbar[3 * nodes[n] + c];
  auto out = shape_.transpose(d, xs_bar);
  if (comm_) comm_->all_reduce_sum(out);
  return out;
}

}  // namespace rmdo::grids::shape
