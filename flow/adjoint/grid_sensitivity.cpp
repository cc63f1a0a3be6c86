#include "flow/adjoint/grid_sensitivity.hpp"

#include <algorithm>

#include "core/dual.hpp"
#include "core/errors.hpp"
#include "flow/adjoint/freestream_sensitivity.hpp"
#include "flow/adjoint/viscous_grid_sensitivity.hpp"
#include "flow/adjoint/viscous_sensitivities.hpp"
#include "flow/boundary_conditions.hpp"
#include "flow/boundary_face_lookup.hpp"
#include "flow/flow_geometry_active.hpp"
#include "grids/halo.hpp"
#include "grids/dual_metrics_impl.hpp"

namespace rmdo::flow::adjoint {

namespace {

bool masked(const FlowGeometry& g, Index i, int k) {
  return k >= 1 && k <= 3 && (g.symmetry_mask[static_cast<std::size_t>(i)] & (1u << (k - 1)));
}

/// Index into g.boundary of (node, patch) (sorted by node, then patch).
std::size_t boundary_index(const FlowGeometry& g, Index node, int patch) {
  const auto entry = find_boundary_face(g, node, patch);
  RMDO_ASSERT(entry.has_value(), "boundary face not found");
  return *entry;
}

std::vector<int> patch_of_tag(const grids::Mesh& mesh) {
  std::vector<int> out;
  for (std::size_t k = 0; k < mesh.patches.size(); ++k) {
    const int tag = mesh.patches[k].tag;
    if (tag < 0) continue;
    if (static_cast<std::size_t>(tag) >= out.size()) out.resize(static_cast<std::size_t>(tag) + 1, -1);
    out[static_cast<std::size_t>(tag)] = static_cast<int>(k);
  }
  return out;
}

std::vector<grids::Vector3<Dual<1>>> dual_coords(const grids::Mesh& mesh, std::span<const double> dx) {
  RMDO_CHECK(dx.size() == 3 * mesh.coords.size(), InputError,
             "grid tangent: " << dx.size() << " entries for " << mesh.coords.size() << " nodes");
  std::vector<grids::Vector3<Dual<1>>> x(mesh.coords.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    for (int c = 0; c < 3; ++c) x[i][c] = Dual<1>(mesh.coords[i][c], {dx[3 * i + c]});
  return x;
}

/// The least-squares gradient's share of ψᵀ∂R/∂X (Eq. A.23a): with ĝ_i = M_i⁻ᵀ ḡ_i per
/// variable, ḡᵀ δ∇w = Σ_i ĝ_iᵀ (δb_i − δM_i ∇w_i), b_i = Σ_e ω(r) r Δw (the same for both ends
/// of an edge), M_i = Σ_e ω(r) r rᵀ. Per edge, L_e(r) = Σ_v ω(r) [(ĝ_i + ĝ_j)·r Δw_v −
/// (ĝ_i·r)(r·∇w_i) − (ĝ_j·r)(r·∇w_j)] in Dual<3> gives its edge-vector adjoint.
void add_least_squares_geometry_adjoint(const FlowGeometry& g, GradientMethod method,
                                        const std::vector<Prim<double>>& prim, const std::vector<double>& gradients,
                                        const std::vector<double>& gbar, GeometryAdjoint& bar) {
  const Index n = g.n_nodes;
  const auto& inverses = lsq_inverses(g, method);
  std::vector<double> gh(static_cast<std::size_t>(15 * n), 0.0);
  // Owned nodes only: a ghost's ḡ has been added onto its owner (a ghost's stencil, hence its
  // normal matrix, may be incomplete on this rank).
  for (Index i = 0; i < g.n_owned; ++i) {
    const auto& m = inverses[static_cast<std::size_t>(i)];
    for (int v = 0; v < 5; ++v) {
      const double* gv = &gbar[15 * i + 3 * v];
      double* out = &gh[15 * i + 3 * v];
      out[0] = m[0] * gv[0] + m[3] * gv[1] + m[6] * gv[2];
      out[1] = m[1] * gv[0] + m[4] * gv[1] + m[7] * gv[2];
      out[2] = m[2] * gv[0] + m[5] * gv[1] + m[8] * gv[2];
    }
  }
  using D3 = Dual<3>;
  for (Index e = 0; e < g.edges.n_edges(); ++e) {
    const Index i = g.edges.nodes[e][0], j = g.edges.nodes[e][1];
    std::array<D3, 3> r;
    for (int d = 0; d < 3; ++d) r[d] = D3::variable(g.edge_vectors[e][d], d);
    const D3 w = lsq_weight(method, r);
    const auto wi = prim[i].as_vector(), wj = prim[j].as_vector();
    D3 l(0.0);
    for (int v = 0; v < 5; ++v) {
      const double* ghi = &gh[15 * i + 3 * v];
      const double* ghj = &gh[15 * j + 3 * v];
      const double* gi = &gradients[15 * i + 3 * v];
      const double* gj = &gradients[15 * j + 3 * v];
      const D3 hr = (ghi[0] + ghj[0]) * r[0] + (ghi[1] + ghj[1]) * r[1] + (ghi[2] + ghj[2]) * r[2];
      const D3 hir = ghi[0] * r[0] + ghi[1] * r[1] + ghi[2] * r[2];
      const D3 hjr = ghj[0] * r[0] + ghj[1] * r[1] + ghj[2] * r[2];
      const D3 rgi = gi[0] * r[0] + gi[1] * r[1] + gi[2] * r[2];
      const D3 rgj = gj[0] * r[0] + gj[1] * r[1] + gj[2] * r[2];
      l += w * (hr * (wj[v] - wi[v]) - hir * rgi - hjr * rgj);
    }
    for (int d = 0; d < 3; ++d) bar.edge_vectors[e][d] += l.deriv(d);
  }
}

}  // namespace

void add_gradient_geometry_adjoint(const FlowGeometry& g, GradientMethod method, const std::vector<Prim<double>>& prim,
                                   const std::vector<double>& gradients, const std::vector<double>& gbar,
                                   GeometryAdjoint& bar) {
  if (method != GradientMethod::green_gauss) {
    add_least_squares_geometry_adjoint(g, method, prim, gradients, gbar, bar);
    return;
  }
  // Green–Gauss (Eq. F.16): ∇w_i = (Σ_e ±½(w_i + w_j) S_e + Σ_b w_i S_b) / V_i, on the owned
  // nodes (partitioned: a ghost's ḡ has been added onto its owner).
  std::vector<double> gh(gbar.size(), 0.0);
  for (Index i = 0; i < g.n_owned; ++i) {
    const double v = g.metrics.dual_volumes[i];
    double acc = 0.0;
    for (int k = 0; k < 15; ++k) {
      gh[15 * i + k] = gbar[15 * i + k] / v;
      acc += gbar[15 * i + k] * gradients[15 * i + k];
    }
    bar.dual_volumes[static_cast<std::size_t>(i)] -= acc / v;
  }
  for (Index e = 0; e < g.edges.n_edges(); ++e) {
    const Index i = g.edges.nodes[e][0], j = g.edges.nodes[e][1];
    const auto pi = prim[i].as_vector(), pj = prim[j].as_vector();
    for (int v = 0; v < 5; ++v) {
      const double qf = 0.5 * (pi[v] + pj[v]);
      for (int d = 0; d < 3; ++d) bar.edge_areas[e][d] += qf * (gh[15 * i + 3 * v + d] - gh[15 * j + 3 * v + d]);
    }
  }
  for (std::size_t ib = 0; ib < g.boundary.size(); ++ib) {
    const auto& b = g.boundary[ib];
    const auto pw = prim[b.node].as_vector();
    for (int v = 0; v < 5; ++v)
      for (int d = 0; d < 3; ++d) bar.boundary[ib][d] += pw[v] * gh[15 * b.node + 3 * v + d];
  }
}

GeometryAdjoint GeometryAdjoint::zeros(const FlowGeometry& g) {
  GeometryAdjoint b;
  const auto ne = static_cast<std::size_t>(g.edges.n_edges());
  b.edge_areas.assign(ne, {0.0, 0.0, 0.0});
  b.edge_vectors.assign(ne, {0.0, 0.0, 0.0});
  b.boundary.assign(g.boundary.size(), {0.0, 0.0, 0.0});
  b.dual_volumes.assign(static_cast<std::size_t>(g.n_nodes), 0.0);
  b.coords.assign(static_cast<std::size_t>(g.n_nodes), {0.0, 0.0, 0.0});
  return b;
}

void add_residual_geometry_adjoint(const FlowGeometry& g, const ResidualParams& params, std::span<const double> q,
                                   std::span<const double> psi, GeometryAdjoint& bar,
                                   std::span<const double> eddy_viscosity, ParallelContext parallel,
                                   const std::vector<double>* frozen_limiter) {
  if (parallel.comm != nullptr && parallel.comm->size() == 1) parallel = {};
  RMDO_CHECK(g.n_owned == g.n_nodes || parallel.comm != nullptr, InputError,
             "grid sensitivities of a partitioned grid (" << g.n_nodes - g.n_owned
                                                          << " ghost nodes) need its ParallelContext");
  const bool viscous = params.viscous.enabled;
  if (viscous) {
    check_viscous_adjoint_supported(g, params, "grid sensitivities");
  } else {
    check_adjoint_supported(g, params, "grid sensitivities");
  }
  const bool second = params.reconstruction.order >= 2;
  const Index n = g.n_nodes;
  ResidualWorkspace<double> ws;
  if (viscous) ws.eddy_viscosity.assign(eddy_viscosity.begin(), eddy_viscosity.end());
  std::vector<double> r(static_cast<std::size_t>(n_eq * n));
  ResidualParams live = params;
  if (frozen_limiter != nullptr) {
    RMDO_CHECK(frozen_limiter->size() == static_cast<std::size_t>(10 * g.edges.n_edges()), InputError,
               "grid sensitivities: " << frozen_limiter->size() << " frozen limiter values for "
                                      << g.edges.n_edges() << " edges (10 per edge)");
    ws.limiter = *frozen_limiter;
    live.freeze_limiter = true;  // the primal's frozen values, held
  } else {
    if (params.freeze_limiter) ws.limiter.assign(static_cast<std::size_t>(10 * g.edges.n_edges()), 1.0);
    live.freeze_limiter = false;  // the limiter of this state, then held constant
  }
  compute_residual<double>(g, live, q, r, ws, parallel);  // partitioned: the ghosts' ∇w from their owners
  const bool limited = second && params.reconstruction.limiter != Limiter::none;
  const std::vector<Index>* global =
      parallel.mesh != nullptr && parallel.mesh->local_to_global.size() == static_cast<std::size_t>(n)
          ? &parallel.mesh->local_to_global
          : nullptr;

  // ψ̃: the rows the fluxes reach (owned: each rank differentiates Σ_owned ψ_iᵀ R_i, and the
  // ranks' shares sum to ψᵀR once).
  std::vector<double> w(static_cast<std::size_t>(5 * n), 0.0);
  for (Index i = 0; i < g.n_owned; ++i)
    for (int k = 0; k < 5; ++k)
      if (!masked(g, i, k)) w[5 * i + k] = psi[5 * i + k];
  std::vector<double> gbar(second ? static_cast<std::size_t>(15 * n) : 0, 0.0);

  // Edge kernels (reconstruction + Roe), Dual<16>: S (0–2), r (3–5), the increments of
  // ∇w_i·r (6–10) and −∇w_j·r (11–15).
  using D = Dual<16>;
  const RoeFlux<D> roe{params.roe};
  const double kappa = params.reconstruction.kappa;
  for (const Index e : g.active_edges) {
    const Index i = g.edges.nodes[e][0], j = g.edges.nodes[e][1];
    double lam[5];
    if (!edge_adjoint_difference(w, i, j, lam)) continue;
    std::array<D, 3> s, rv;
    for (int d = 0; d < 3; ++d) {
      s[d] = D::variable(g.metrics.edge_areas[e][d], d);
      rv[d] = D::variable(g.edge_vectors[e][d], 3 + d);
    }
    const auto pi = ws.prim[i].as_vector(), pj = ws.prim[j].as_vector();
    Vec<D, 5> qi, qj;
    for (int k = 0; k < 5; ++k) qi[k] = D(pi[k]), qj[k] = D(pj[k]);
    Prim<D> left = Prim<D>::from_vector(qi), right = Prim<D>::from_vector(qj);
    if (second) {
      Vec<D, 5> ti, tj, phil, phir;
      for (int v = 0; v < 5; ++v) {
        const double* gi = &ws.gradients[15 * i + 3 * v];
        const double* gj = &ws.gradients[15 * j + 3 * v];
        ti[v] = gi[0] * rv[0] + gi[1] * rv[1] + gi[2] * rv[2] + D::variable(0.0, 6 + v);
        tj[v] = -1.0 * (gj[0] * rv[0] + gj[1] * rv[1] + gj[2] * rv[2]) + D::variable(0.0, 11 + v);
        phil[v] = limited ? D(ws.limiter[10 * e + v]) : D(1.0);
        phir[v] = limited ? D(ws.limiter[10 * e + 5 + v]) : D(1.0);
      }
      const auto wl = Prim<D>::from_vector(umuscl_extrapolate(qi, qj, ti, phil, kappa));
      const auto wr = Prim<D>::from_vector(umuscl_extrapolate(qj, qi, tj, phir, kappa));
      if (is_physical(wl) && is_physical(wr)) {  // else the residual's frozen first-order fallback
        left = wl;
        right = wr;
      }
    }
    // Rotating frame / moving grid: the face speed is held (its own grid dependence is the
    // caller's: flow/adjoint/rotor_shape_gradients.hpp, Eq. AR.10).
    const double vs = params.ale ? params.ale->edge_face_speeds[static_cast<std::size_t>(e)] : 0.0;
    // F(w_L, w_R; S) = −F(w_R, w_L; −S) in value, but not in derivative where the flux is not
    // differentiable: |λ| at λ = 0 (abs'(0) = +1, core/dual.hpp), the shear/entropy wave on a
    // wall-parallel face of a no-slip wall (u = 0 at both ends and along the face). Evaluated in
    // the orientation of increasing global node id, as on one rank (edges run from the lower
    // index), so the subgradient picked there does not depend on the partition.
    Cons<D> f;
    if (global != nullptr && (*global)[static_cast<std::size_t>(i)] > (*global)[static_cast<std::size_t>(j)]) {
      const std::array<D, 3> sn = {-1.0 * s[0], -1.0 * s[1], -1.0 * s[2]};
      const Cons<D> fr = roe(right, left, sn, D(-vs));
      for (int k = 0; k < 5; ++k) f[k] = -1.0 * fr[k];
    } else {
      f = roe(left, right, s, D(vs));
    }
    D j_e(0.0);
    for (int k = 0; k < 5; ++k) j_e += lam[k] * f[k];
    for (int d = 0; d < 3; ++d) {
      bar.edge_areas[e][d] += j_e.deriv(d);
      bar.edge_vectors[e][d] += j_e.deriv(3 + d);
    }
    if (second) {
      const auto& rr = g.edge_vectors[e];
      for (int v = 0; v < 5; ++v)
        for (int d = 0; d < 3; ++d) {
          gbar[15 * i + 3 * v + d] += j_e.deriv(6 + v) * rr[d];
          gbar[15 * j + 3 * v + d] -= j_e.deriv(11 + v) * rr[d];
        }
    }
  }
  // Boundary kernels, Dual<3> in the face area.
  using D3 = Dual<3>;
  const Prim<double> winf = params.freestream.primitive(params.gas);
  for (std::size_t ib = 0; ib < g.boundary.size(); ++ib) {
    const auto& b = g.boundary[ib];
    const auto pw = ws.prim[b.node].as_vector();
    Vec<D3, 5> wd;
    for (int k = 0; k < 5; ++k) wd[k] = D3(pw[k]);
    std::array<D3, 3> a;
    for (int d = 0; d < 3; ++d) a[d] = D3::variable(b.area[d], d);
    const FlowPatch& patch = g.patches[static_cast<std::size_t>(b.patch)];
    const double vb = params.ale ? params.ale->boundary_face_speeds[ib] : 0.0;
    const auto f = boundary_flux(patch.kind, Prim<D3>::from_vector(wd), winf, a, params.gas, patch.values, D3(vb));
    D3 jb(0.0);
    for (int k = 0; k < 5; ++k) jb += w[5 * b.node + k] * f[k];
    for (int d = 0; d < 3; ++d) bar.boundary[ib][d] += jb.deriv(d);
  }
  if (viscous) add_viscous_flux_geometry_adjoint(g, params, ws, w, bar, parallel);
  if (second) {
    if (parallel.comm != nullptr) {  // transpose of the gradients' halo exchange
      grids::halo_accumulate(*parallel.comm, *parallel.mesh, gbar, 15);
      std::fill(gbar.begin() + 15 * static_cast<std::ptrdiff_t>(g.n_owned), gbar.end(), 0.0);
    }
    add_gradient_geometry_adjoint(g, params.gradient, ws.prim, ws.gradients, gbar, bar);
  }
}

void add_output_geometry_gradient(const OutputFunction& f, const OutputContext& ctx, std::span<const double> q,
                                  GeometryAdjoint& bar, std::span<const double> eddy_viscosity) {
  if (ctx.residual.viscous.enabled) {
    add_viscous_output_geometry_gradient(f, ctx, q, eddy_viscosity, bar);
    return;
  }
  const FlowGeometry& g = *ctx.geometry;
  const auto& gas = ctx.residual.gas;
  const double pinf = 1.0 / gas.gamma;
  std::vector<Prim<double>> prim(static_cast<std::size_t>(g.n_nodes));
  for (Index i = 0; i < g.n_nodes; ++i) {
    Cons<double> qi;
    for (int k = 0; k < n_eq; ++k) qi[k] = q[n_eq * i + k];
    prim[i] = to_primitive(qi, gas);
  }
  // f(loads): Dual<6> in the six summed loads.
  using D6 = Dual<6>;
  std::array<double, 6> loads{};
  for (const auto& b : g.boundary) {
    if (!is_wall(g.patches[static_cast<std::size_t>(b.patch)].kind)) continue;
    const auto& x = g.coords[static_cast<std::size_t>(b.node)];
    const std::array<double, 3> r = {x[0] - ctx.forces.moment_point[0], x[1] - ctx.forces.moment_point[1],
                                     x[2] - ctx.forces.moment_point[2]};
    const auto l = detail::wall_face_loads(prim[b.node].p, pinf, b.area, r);
    for (int k = 0; k < 6; ++k) loads[k] += l[k];
  }
  // Partitioned: the boundary entries are the owned nodes', so the loads sum over the ranks.
  if (ctx.comm != nullptr && ctx.comm->size() > 1) ctx.comm->all_reduce_sum(loads);
  std::array<D6, 6> ld;
  for (int k = 0; k < 6; ++k) ld[k] = D6::variable(loads[k], k);
  const auto c = detail::loads_to_coefficients(ld, ActiveFreestream<D6>::from(ctx.residual.freestream), ctx.forces);
  const D6 fv = evaluate_output(f, c);
  // Each wall face's loads in its area (0–2) and moment arm (3–5).
  for (std::size_t ib = 0; ib < g.boundary.size(); ++ib) {
    const auto& b = g.boundary[ib];
    if (!is_wall(g.patches[static_cast<std::size_t>(b.patch)].kind)) continue;
    const auto& x = g.coords[static_cast<std::size_t>(b.node)];
    std::array<D6, 3> a, r;
    for (int d = 0; d < 3; ++d) {
      a[d] = D6::variable(b.area[d], d);
      r[d] = D6::variable(x[d] - ctx.forces.moment_point[d], 3 + d);
    }
    const auto l = detail::wall_face_loads(D6(prim[b.node].p), pinf, a, r);
    D6 jf(0.0);
    for (int k = 0; k < 6; ++k) jf += fv.deriv(k) * l[k];
    for (int d = 0; d < 3; ++d) {
      bar.boundary[ib][d] += jf.deriv(d);
      bar.coords[static_cast<std::size_t>(b.node)][d] += jf.deriv(3 + d);
    }
  }
}

std::vector<double> geometry_to_coordinates(const grids::Mesh& mesh, const FlowGeometry& g, const GeometryAdjoint& bar) {
  RMDO_CHECK(mesh.n_nodes() == g.n_nodes, InputError, "grid sensitivities: mesh and geometry differ");
  std::vector<double> xbar(3 * static_cast<std::size_t>(g.n_nodes), 0.0);
  for (Index i = 0; i < g.n_nodes; ++i)
    for (int c = 0; c < 3; ++c) xbar[3 * i + c] += bar.coords[static_cast<std::size_t>(i)][c];
  for (Index e = 0; e < g.edges.n_edges(); ++e) {
    const Index i = g.edges.nodes[e][0], j = g.edges.nodes[e][1];
    for (int c = 0; c < 3; ++c) {
      xbar[3 * j + c] += bar.edge_vectors[e][c];
      xbar[3 * i + c] -= bar.edge_vectors[e][c];
    }
  }
  // Cells: the median-dual accumulation of one cell in Dual<24> (3 per cell node).
  using D24 = Dual<24>;
  grids::detail::for_each_cell(mesh, [&](grids::CellType type, const Index* cell) {
    const grids::CellTopology& t = grids::cell_topology(type);
    std::array<Index, 12> ge{}, local_edge{};
    std::array<int, 12> gs{};
    for (int e = 0; e < t.n_edges; ++e) {
      const Index a = cell[t.edges[e][0]], b = cell[t.edges[e][1]];
      ge[e] = g.edges.find(a, b);
      gs[e] = a < b ? 1 : -1;
      local_edge[e] = e;
    }
    static constexpr std::array<Index, 8> local_node = {0, 1, 2, 3, 4, 5, 6, 7};
    std::array<grids::Vector3<D24>, 8> x;
    for (int k = 0; k < t.n_nodes; ++k)
      for (int c = 0; c < 3; ++c) x[k][c] = D24::variable(mesh.coords[static_cast<std::size_t>(cell[k])][c], 3 * k + c);
    grids::DualMetrics<D24> m;
    m.edge_areas.assign(12, {D24(0.0), D24(0.0), D24(0.0)});
    m.dual_volumes.assign(8, D24(0.0));
    grids::detail::accumulate_cell(t, local_node.data(), local_edge.data(), gs.data(), x.data(), m);
    D24 j(0.0);
    for (int e = 0; e < t.n_edges; ++e)
      for (int c = 0; c < 3; ++c) j += bar.edge_areas[ge[e]][c] * m.edge_areas[e][c];
    for (int k = 0; k < t.n_nodes; ++k) j += bar.dual_volumes[static_cast<std::size_t>(cell[k])] * m.dual_volumes[k];
    for (int k = 0; k < t.n_nodes; ++k)
      for (int c = 0; c < 3; ++c) xbar[3 * cell[k] + c] += j.deriv(3 * k + c);
  });
  // Boundary faces: corner area vectors (tri: S/3 each; quad: the fan sub-areas).
  const auto pot = patch_of_tag(mesh);
  using D9 = Dual<9>;
  for (std::size_t f = 0; f < mesh.tris.size(); ++f) {
    const auto& tri = mesh.tris[f];
    const int p = pot[static_cast<std::size_t>(mesh.tri_tags[f])];
    std::array<grids::Vector3<D9>, 3> x;
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) x[k][c] = D9::variable(mesh.coords[static_cast<std::size_t>(tri[k])][c], 3 * k + c);
    const auto s = grids::detail::cross(grids::detail::sub(x[1], x[0]), grids::detail::sub(x[2], x[0]));
    D9 j(0.0);
    for (int k = 0; k < 3; ++k) {
      if (tri[k] >= g.n_owned) continue;  // a ghost corner has no boundary entry here (its owner's)
      const auto& bb = bar.boundary[boundary_index(g, tri[k], p)];
      for (int c = 0; c < 3; ++c) j += bb[c] * (s[c] * (1.0 / 6.0));
    }
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) xbar[3 * tri[k] + c] += j.deriv(3 * k + c);
  }
  using D12 = Dual<12>;
  for (std::size_t f = 0; f < mesh.quads.size(); ++f) {
    const auto& qd = mesh.quads[f];
    const int p = pot[static_cast<std::size_t>(mesh.quad_tags[f])];
    std::array<grids::Vector3<D12>, 4> x;
    for (int k = 0; k < 4; ++k)
      for (int c = 0; c < 3; ++c) x[k][c] = D12::variable(mesh.coords[static_cast<std::size_t>(qd[k])][c], 3 * k + c);
    static constexpr std::array<int, 4> idx = {0, 1, 2, 3};
    const auto fc = grids::detail::centroid(x.data(), idx.data(), 4);
    D12 j(0.0);
    for (int k = 0; k < 4; ++k) {
      const auto m_next = grids::detail::midpoint(x[k], x[(k + 1) % 4]);
      const auto m_prev = grids::detail::midpoint(x[(k + 3) % 4], x[k]);
      if (qd[k] >= g.n_owned) continue;  // a ghost corner has no boundary entry here (its owner's)
      const auto s = grids::detail::cross(grids::detail::sub(fc, x[k]), grids::detail::sub(m_prev, m_next));
      const auto& bb = bar.boundary[boundary_index(g, qd[k], p)];
      for (int c = 0; c < 3; ++c) j += bb[c] * (s[c] * 0.5);
    }
    for (int k = 0; k < 4; ++k)
      for (int c = 0; c < 3; ++c) xbar[3 * qd[k] + c] += j.deriv(3 * k + c);
  }
  return xbar;
}

std::vector<double> coordinate_sensitivity(const grids::Mesh& mesh, const OutputFunction& f, const OutputContext& ctx,
                                           std::span<const double> q, std::span<const double> psi,
                                           std::span<const double> eddy_viscosity, ParallelContext parallel) {
  if (parallel.comm != nullptr && parallel.comm->size() == 1) parallel = {};
  GeometryAdjoint bar = GeometryAdjoint::zeros(*ctx.geometry);
  add_residual_geometry_adjoint(*ctx.geometry, ctx.residual, q, psi, bar, eddy_viscosity, parallel);
  add_output_geometry_gradient(f, ctx, q, bar, eddy_viscosity);
  auto xbar = geometry_to_coordinates(mesh, *ctx.geometry, bar);
  if (parallel.comm != nullptr) {
    // Each rank differentiated its own share through every local coordinate it reads: the
    // ghosts' parts belong to their owners (summed there once), then the owners' totals go
    // back to the ghosts so every local entry holds the global x̄.
    grids::halo_accumulate(*parallel.comm, *parallel.mesh, xbar, 3);
    grids::halo_exchange(*parallel.comm, *parallel.mesh, xbar, 3);
  }
  return xbar;
}

void residual_coordinate_tangent(const grids::Mesh& mesh, const FlowGeometry& g, const ResidualParams& params,
                                 std::span<const double> q, std::span<const double> dx, std::span<double> out,
                                 std::span<const double> eddy_viscosity) {
  using D1 = Dual<1>;
  if (params.viscous.enabled) {
    check_viscous_adjoint_supported(g, params, "grid tangent");
  } else {
    check_adjoint_supported(g, params, "grid tangent");
  }
  const auto ag = build_active_geometry<D1>(mesh, g, dual_coords(mesh, dx));
  // The frozen limiter of the state: evaluate once in double on the passive geometry.
  ResidualWorkspace<D1> ws;
  if (params.viscous.enabled) ws.eddy_viscosity.assign(eddy_viscosity.begin(), eddy_viscosity.end());
  ResidualParams p = params;
  if (params.reconstruction.order >= 2 && params.reconstruction.limiter != Limiter::none) {
    ResidualWorkspace<double> wsd;
    if (params.viscous.enabled) wsd.eddy_viscosity.assign(eddy_viscosity.begin(), eddy_viscosity.end());
    std::vector<double> r(q.size());
    ResidualParams live = params;
    live.freeze_limiter = false;
    compute_residual<double>(g, live, q, r, wsd);
    ws.limiter = wsd.limiter;
    p.freeze_limiter = true;
  }
  std::vector<D1> qd(q.begin(), q.end()), rd(q.size());
  compute_residual<D1, D1>(ag, p, qd, rd, ws);
  for (std::size_t k = 0; k < q.size(); ++k) out[k] = rd[k].deriv(0);
}

double output_coordinate_tangent(const grids::Mesh& mesh, const OutputFunction& f, const OutputContext& ctx,
                                 std::span<const double> q, std::span<const double> dx,
                                 std::span<const double> eddy_viscosity) {
  using D1 = Dual<1>;
  const auto ag = build_active_geometry<D1>(mesh, *ctx.geometry, dual_coords(mesh, dx));
  std::vector<Prim<D1>> prim(static_cast<std::size_t>(ag.n_nodes));
  for (Index i = 0; i < ag.n_nodes; ++i) {
    Cons<D1> qi;
    for (int k = 0; k < n_eq; ++k) qi[k] = D1(q[n_eq * i + k]);
    prim[i] = to_primitive(qi, ctx.residual.gas);
  }
  const auto fs = ActiveFreestream<D1>::from(ctx.residual.freestream);
  if (ctx.residual.viscous.enabled) {
    const std::vector<D1> mu_t(eddy_viscosity.begin(), eddy_viscosity.end());
    const auto c = viscous_force_coefficients<D1>(ag, ctx.residual, std::span<const Prim<D1>>(prim), mu_t, fs,
                                                  ctx.forces, D1(1.0));
    return evaluate_output(f, c).deriv(0);
  }
  const auto c = force_coefficients<D1>(ag, std::span<const Prim<D1>>(prim), ctx.residual.gas, fs, ctx.forces);
  return evaluate_output(f, c).deriv(0);
}

}  // namespace rmdo::flow::adjoint
