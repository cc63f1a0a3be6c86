#pragma once
// The change of the residual's face-speed terms under complex face speeds, shared by the
// rotation-rate sensitivity (rotor_sensitivities.cpp: speeds s·(1 + iε)) and the rotating-frame
// grid sensitivity's complex step (rotor_shape_gradients.cpp: speeds of complex coordinates).
// The residual takes its face speeds as real constants (AleTerms), so the complex part of the
// speeds is added here: the residual's own gather and frozen-limiter reconstruction, repeated.

#include <complex>
#include <span>
#include <vector>

#include "flow/boundary_conditions.hpp"
#include "flow/residual_impl.hpp"

namespace rmdo::flow::adjoint {

/// r += R(Q; s_c) − R(Q; s_ale) of the face-speed terms: each edge's Roe flux and each boundary
/// flux at the complex face states of this evaluation (`ws`), at the complex face speed
/// `edge_speed(e)` / `boundary_speed(ib)` minus the held real one; strong and ghost rows
/// untouched. `geo` is the geometry the residual ran on (FlowGeometry, or the active complex
/// geometry of a coordinate perturbation: the same members); `g` the real geometry for the
/// patches and symmetry masks.
template <class Geo, class EdgeSpeed, class BoundarySpeed>
void add_complex_face_speed_change(const Geo& geo, const FlowGeometry& g, const ResidualParams& params,
                                   ResidualWorkspace<std::complex<double>>& ws, EdgeSpeed edge_speed,
                                   BoundarySpeed boundary_speed, std::span<std::complex<double>> r) {
  using C = std::complex<double>;
  const AleTerms& ale = *params.ale;
  const bool second = params.reconstruction.order >= 2;
  const bool limited = second && params.reconstruction.limiter != Limiter::none;
  const double kappa = params.reconstruction.kappa;
  const RoeFlux<C> roe{params.roe};
  const Vec<C, 5> ones = {1.0, 1.0, 1.0, 1.0, 1.0};
  std::vector<C> change(static_cast<std::size_t>(n_eq * g.n_nodes), C(0.0));
  for (const Index e : geo.active_edges) {
    const Index i = geo.edges.nodes[e][0], j = geo.edges.nodes[e][1];
    Prim<C> left = ws.prim[static_cast<std::size_t>(i)], right = ws.prim[static_cast<std::size_t>(j)];
    if (second) {
      const auto& rij = geo.edge_vectors[e];
      const auto qi = left.as_vector(), qj = right.as_vector();
      const auto gi = flow::detail::grad_dot(&ws.gradients[15 * static_cast<std::size_t>(i)], rij, 1.0);
      const auto gj = flow::detail::grad_dot(&ws.gradients[15 * static_cast<std::size_t>(j)], rij, -1.0);
      Vec<C, 5> phil = ones, phir = ones;
      if (limited)
        for (int k = 0; k < 5; ++k) {
          phil[k] = ws.limiter[static_cast<std::size_t>(10 * e + k)];
          phir[k] = ws.limiter[static_cast<std::size_t>(10 * e + 5 + k)];
        }
      const auto wl = Prim<C>::from_vector(umuscl_extrapolate(qi, qj, gi, phil, kappa));
      const auto wr = Prim<C>::from_vector(umuscl_extrapolate(qj, qi, gj, phir, kappa));
      if (is_physical(wl) && is_physical(wr)) {
        left = wl;
        right = wr;
      }
    }
    const auto& area = geo.metrics.edge_areas[e];
    const auto fc = roe(left, right, area, edge_speed(e));
    const auto fr = roe(left, right, area, C(ale.edge_face_speeds[static_cast<std::size_t>(e)]));
    for (int k = 0; k < n_eq; ++k) {
      change[static_cast<std::size_t>(n_eq * i + k)] += fc[k] - fr[k];
      change[static_cast<std::size_t>(n_eq * j + k)] -= fc[k] - fr[k];
    }
  }
  const Prim<double> winf = params.freestream.primitive(params.gas);
  for (std::size_t ib = 0; ib < geo.boundary.size(); ++ib) {
    const auto& b = geo.boundary[ib];
    const FlowPatch& patch = g.patches[static_cast<std::size_t>(b.patch)];
    const auto& w = ws.prim[static_cast<std::size_t>(b.node)];
    const auto fc = boundary_flux(patch.kind, w, winf, b.area, params.gas, patch.values, boundary_speed(ib));
    const auto fr = boundary_flux(patch.kind, w, winf, b.area, params.gas, patch.values, C(ale.boundary_face_speeds[ib]));
    for (int k = 0; k < n_eq; ++k) change[static_cast<std::size_t>(n_eq * b.node + k)] += fc[k] - fr[k];
  }
  for (Index i = 0; i < g.n_owned; ++i)
    for (int k = 0; k < n_eq; ++k) {
      const bool strong = k >= 1 && k <= 3 && (g.symmetry_mask[static_cast<std::size_t>(i)] & (1u << (k - 1)));
      if (!strong) r[static_cast<std::size_t>(n_eq * i + k)] += change[static_cast<std::size_t>(n_eq * i + k)];
    }
}

}  // namespace rmdo::flow::adjoint
