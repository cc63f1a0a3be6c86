#pragma once
// The rotating frame's face speeds ∫ (Ω × (x − x₀)) · dS over the median-dual facets, written
// once on Scalar coordinates: flow/rotating_frame.cpp forms the residual's AleTerms from them in
// double, flow/adjoint/rotor_shape_gradients.cpp differentiates them with respect to the grid.

#include <algorithm>
#include <array>
#include <cstddef>
#include <utility>
#include <vector>

#include "core/errors.hpp"
#include "flow/boundary_face_lookup.hpp"
#include "flow/flow_geometry.hpp"
#include "grids/dual_metrics.hpp"
#include "grids/edges.hpp"

namespace rmdo::flow::face_speed_detail {

template <class S>
using P3 = grids::Vector3<S>;

template <class S>
P3<S> midpoint(const P3<S>& a, const P3<S>& b) {
  return {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
}

template <class S, std::size_t N>
P3<S> mean(const std::array<P3<S>, N>& x, const int* idx, int n) {
  P3<S> c{S(0.0), S(0.0), S(0.0)};
  for (int k = 0; k < n; ++k)
    for (int d = 0; d < 3; ++d) c[d] += x[static_cast<std::size_t>(idx[k])][d];
  for (int d = 0; d < 3; ++d) c[d] *= 1.0 / n;
  return c;
}

/// ∫_T (Ω × (x − x₀)) · dS over the flat triangle (a, b, c), oriented along ½ (b − a) × (c − a):
/// the integrand is linear, so its centroid value times the area vector is exact. Written as
/// Ω · ((centroid − x₀) × S).
struct TriangleSpeed {
  std::array<double, 3> omega;
  grids::Point origin;
  template <class S>
  S operator()(const P3<S>& a, const P3<S>& b, const P3<S>& c) const {
    const P3<S> u = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const P3<S> v = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const P3<S> s = {0.5 * (u[1] * v[2] - u[2] * v[1]), 0.5 * (u[2] * v[0] - u[0] * v[2]),
                     0.5 * (u[0] * v[1] - u[1] * v[0])};
    const P3<S> x = {(a[0] + b[0] + c[0]) / 3.0 - origin[0], (a[1] + b[1] + c[1]) / 3.0 - origin[1],
                     (a[2] + b[2] + c[2]) / 3.0 - origin[2]};
    const P3<S> w = {omega[1] * x[2] - omega[2] * x[1], omega[2] * x[0] - omega[0] * x[2],
                     omega[0] * x[1] - omega[1] * x[0]};
    return w[0] * s[0] + w[1] * s[1] + w[2] * s[2];
  }
};

inline constexpr std::array<int, 8> identity = {0, 1, 2, 3, 4, 5, 6, 7};

/// The interior facets of one cell (edge midpoint M, cell centroid C, face centroid F):
/// sink(global edge, signed speed of the facet).
template <class S, class Sink>
void cell_facet_speeds(const FlowGeometry& g, const grids::CellTopology& t, const Index* cell,
                       const std::array<P3<S>, 8>& xc, const TriangleSpeed& speed, Sink&& sink) {
  const P3<S> c = mean(xc, identity.data(), t.n_nodes);
  for (int f = 0; f < t.n_faces; ++f) {
    const P3<S> fc = mean(xc, t.faces[f].data(), t.face_size[f]);
    for (int k = 0; k < t.face_size[f]; ++k) {
      const int e = t.face_edge[f][k];
      const Index a = cell[t.edges[e][0]], b = cell[t.edges[e][1]];
      const Index ge = g.edges.find(a, b);
      RMDO_CHECK(ge >= 0, InputError, "rotating frame: edge " << a << "-" << b << " not in the edge list");
      const int sign = t.face_edge_sign[f][k] * (a < b ? 1 : -1);
      const P3<S> m = midpoint(xc[static_cast<std::size_t>(t.edges[e][0])], xc[static_cast<std::size_t>(t.edges[e][1])]);
      sink(ge, static_cast<double>(sign) * speed(m, c, fc));
    }
  }
}

inline std::vector<int> patch_of_tag(const FlowGeometry& g) {
  std::vector<int> out;
  for (std::size_t k = 0; k < g.patches.size(); ++k) {
    const int tag = g.patches[k].tag;
    if (tag < 0) continue;
    if (static_cast<std::size_t>(tag) >= out.size()) out.resize(static_cast<std::size_t>(tag) + 1, -1);
    out[static_cast<std::size_t>(tag)] = static_cast<int>(k);
  }
  return out;
}

/// The boundary sub-faces of one surface face: sink(boundary entry, speed) per owned corner
/// ((x_k, m_next, F) + (x_k, F, m_prev)).
template <class S, class Sink>
void face_corner_speeds(const FlowGeometry& g, const Index* nodes, int n, int patch, const std::array<P3<S>, 4>& xf,
                        const TriangleSpeed& speed, Sink&& sink) {
  const P3<S> fc = mean(xf, identity.data(), n);
  for (int k = 0; k < n; ++k) {
    const auto entry = find_boundary_face(g, nodes[k], patch);
    if (!entry) continue;  // not owned
    const auto kk = static_cast<std::size_t>(k), kn = static_cast<std::size_t>((k + 1) % n),
               kp = static_cast<std::size_t>((k + n - 1) % n);
    const P3<S> next = midpoint(xf[kk], xf[kn]), prev = midpoint(xf[kp], xf[kk]);
    sink(*entry, speed(xf[kk], next, fc) + speed(xf[kk], fc, prev));
  }
}

/// Calls body(nodes, n, patch) for every surface triangle and quadrilateral of the mesh.
template <class Body>
void for_each_surface_face(const grids::Mesh& mesh, const FlowGeometry& g, Body&& body) {
  const auto pot = patch_of_tag(g);
  for (std::size_t f = 0; f < mesh.tris.size(); ++f)
    body(mesh.tris[f].data(), 3, pot.at(static_cast<std::size_t>(mesh.tri_tags[f])));
  for (std::size_t f = 0; f < mesh.quads.size(); ++f)
    body(mesh.quads[f].data(), 4, pot.at(static_cast<std::size_t>(mesh.quad_tags[f])));
}

}  // namespace rmdo::flow::face_speed_detail
