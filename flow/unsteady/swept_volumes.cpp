#include "flow/unsteady/swept_volumes.hpp"

#include <algorithm>

#include "core/errors.hpp"
#include "flow/boundary_face_lookup.hpp"
#include "grids/edges.hpp"

namespace rmdo::flow {

namespace {

using grids::Point;

Point lerp(const Point& a, const Point& b) { return {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])}; }

Point half_area(const Point& a, const Point& b, const Point& c) {
  const Point u = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const Point v = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  return {0.5 * (u[1] * v[2] - u[2] * v[1]), 0.5 * (u[2] * v[0] - u[0] * v[2]), 0.5 * (u[0] * v[1] - u[1] * v[0])};
}

template <std::size_t N>
Point mean(const std::array<Point, N>& x, const int* idx, int n) {
  Point c{0.0, 0.0, 0.0};
  for (int k = 0; k < n; ++k)
    for (int d = 0; d < 3; ++d) c[d] += x[static_cast<std::size_t>(idx[k])][d];
  for (int d = 0; d < 3; ++d) c[d] *= 1.0 / n;
  return c;
}

}  // namespace

double swept_triangle_volume(const Point& p0, const Point& p1, const Point& p2, const Point& q0, const Point& q1,
                             const Point& q2) {
  // x(t) linear in t: ∫_T ẋ·dS = mean(ẋ)·S(t) (ẋ linear on the flat triangle), S(t)
  // quadratic, so Simpson's rule integrates it exactly.
  const Point s0 = half_area(p0, p1, p2);
  const Point s1 = half_area(q0, q1, q2);
  const Point sh = half_area(lerp(p0, q0), lerp(p1, q1), lerp(p2, q2));
  double w = 0.0;
  for (int d = 0; d < 3; ++d) {
    const double disp = ((q0[d] - p0[d]) + (q1[d] - p1[d]) + (q2[d] - p2[d])) / 3.0;
    w += disp * (s0[d] + 4.0 * sh[d] + s1[d]) / 6.0;
  }
  return w;
}

SweptVolumes compute_swept_volumes(const grids::Mesh& mesh, const FlowGeometry& g, std::span<const Point> from,
                                   std::span<const Point> to) {
  RMDO_CHECK(static_cast<Index>(from.size()) == g.n_nodes && static_cast<Index>(to.size()) == g.n_nodes,
             InputError, "swept volumes: coordinate sets do not match the " << g.n_nodes << " nodes");
  SweptVolumes w;
  w.edges.assign(static_cast<std::size_t>(g.edges.n_edges()), 0.0);
  w.boundary.assign(g.boundary.size(), 0.0);
  static constexpr std::array<int, 8> identity = {0, 1, 2, 3, 4, 5, 6, 7};

  // Facets, cell by cell, in the loop structure of grids::detail::accumulate_cell.
  grids::detail::for_each_cell(mesh, [&](grids::CellType type, const Index* cell) {
    const grids::CellTopology& t = grids::cell_topology(type);
    std::array<Point, 8> xa{}, xb{};
    for (int k = 0; k < t.n_nodes; ++k) {
      xa[static_cast<std::size_t>(k)] = from[static_cast<std::size_t>(cell[k])];
      xb[static_cast<std::size_t>(k)] = to[static_cast<std::size_t>(cell[k])];
    }
    const Point ca = mean(xa, identity.data(), t.n_nodes), cb = mean(xb, identity.data(), t.n_nodes);
    for (int f = 0; f < t.n_faces; ++f) {
      const int n = t.face_size[f];
      const Point fa = mean(xa, t.faces[f].data(), n), fb = mean(xb, t.faces[f].data(), n);
      for (int k = 0; k < n; ++k) {
        const int e = t.face_edge[f][k];
        const Index a = cell[t.edges[e][0]], b = cell[t.edges[e][1]];
        const Index ge = g.edges.find(a, b);
        RMDO_CHECK(ge >= 0, InputError, "swept volumes: edge " << a << "-" << b << " not in the edge list");
        const int sign = t.face_edge_sign[f][k] * (a < b ? 1 : -1);
        const auto e0 = static_cast<std::size_t>(t.edges[e][0]), e1 = static_cast<std::size_t>(t.edges[e][1]);
        const Point ma = lerp(xa[e0], xa[e1]), mb = lerp(xb[e0], xb[e1]);
        // Area vector ½ (C − M) × (F − M), as in the metrics.
        w.edges[static_cast<std::size_t>(ge)] += sign * swept_triangle_volume(ma, ca, fa, mb, cb, fb);
      }
    }
  });

  // Boundary sub-faces of each corner: (x_k, m_next, F) and (x_k, F, m_prev).
  std::vector<int> patch_of_tag;
  for (std::size_t k = 0; k < g.patches.size(); ++k) {
    const int tag = g.patches[k].tag;
    if (tag < 0) continue;
    if (static_cast<std::size_t>(tag) >= patch_of_tag.size()) patch_of_tag.resize(static_cast<std::size_t>(tag) + 1, -1);
    patch_of_tag[static_cast<std::size_t>(tag)] = static_cast<int>(k);
  }
  const auto add_face = [&](const Index* nodes, int n, int tag) {
    const int patch = patch_of_tag.at(static_cast<std::size_t>(tag));
    std::array<Point, 4> xa{}, xb{};
    for (int k = 0; k < n; ++k) {
      xa[static_cast<std::size_t>(k)] = from[static_cast<std::size_t>(nodes[k])];
      xb[static_cast<std::size_t>(k)] = to[static_cast<std::size_t>(nodes[k])];
    }
    const Point fa = mean(xa, identity.data(), n), fb = mean(xb, identity.data(), n);
    for (int k = 0; k < n; ++k) {
      const auto entry = find_boundary_face(g, nodes[k], patch);
      if (!entry) continue;  // not owned
      const auto kk = static_cast<std::size_t>(k), kn = static_cast<std::size_t>((k + 1) % n),
                 kp = static_cast<std::size_t>((k + n - 1) % n);
      const Point na = lerp(xa[kk], xa[kn]), nb = lerp(xb[kk], xb[kn]);
      const Point pa = lerp(xa[kp], xa[kk]), pb = lerp(xb[kp], xb[kk]);
      w.boundary[*entry] +=
          swept_triangle_volume(xa[kk], na, fa, xb[kk], nb, fb) + swept_triangle_volume(xa[kk], fa, pa, xb[kk], fb, pb);
    }
  };
  for (std::size_t f = 0; f < mesh.tris.size(); ++f) add_face(mesh.tris[f].data(), 3, mesh.tri_tags[f]);
  for (std::size_t f = 0; f < mesh.quads.size(); ++f) add_face(mesh.quads[f].data(), 4, mesh.quad_tags[f]);
  return w;
}

}  // namespace rmdo::flow
