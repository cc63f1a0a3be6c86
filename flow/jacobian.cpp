#include "flow/jacobian.hpp"

#include <algorithm>
#include <vector>

#include "core/dual.hpp"
#include "flow/boundary_conditions.hpp"
#include "flow/roe_jacobian.hpp"

namespace rmdo::flow {

namespace {

/// ∂w/∂q of the primitive state w = (ρ, u, v, w, p) of a conservative state (Eq. F.2), row-major.
Block primitive_jacobian(const double* q, double gamma) {
  const double rho = q[0], inv = 1.0 / rho;
  const double u[3] = {q[1] * inv, q[2] * inv, q[3] * inv};
  const double g1 = gamma - 1.0;
  Block m{};
  m[0] = 1.0;
  for (int k = 0; k < 3; ++k) {
    m[5 * (1 + k) + 0] = -u[k] * inv;
    m[5 * (1 + k) + 1 + k] = inv;
    m[5 * 4 + 1 + k] = -g1 * u[k];
  }
  m[5 * 4 + 0] = 0.5 * g1 * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  m[5 * 4 + 4] = g1;
  return m;
}

/// f · dw for dw = primitive_jacobian(q): block_multiply's sums in its order, less the terms
/// whose dw factor is a structural zero (row 0 is e₀; column 1+k has entries in rows 1+k and
/// 4 only; column 4 in row 4 only), hence its values (adding a ±0 product is exact).
inline void multiply_primitive_jacobian(const Block& f, const Block& dw, Block& c) {
  for (int r = 0; r < 5; ++r) {
    const double* fr = &f[static_cast<std::size_t>(5 * r)];
    double cr[5];  // local: a store to c could otherwise alias f or dw
    cr[0] = fr[0] * dw[0] + fr[1] * dw[5] + fr[2] * dw[10] + fr[3] * dw[15] + fr[4] * dw[20];
    for (int k = 1; k < 4; ++k) cr[k] = fr[k] * dw[static_cast<std::size_t>(6 * k)] + fr[4] * dw[static_cast<std::size_t>(20 + k)];
    cr[4] = fr[4] * dw[24];
    for (int k = 0; k < 5; ++k) c[static_cast<std::size_t>(5 * r + k)] = cr[k];
  }
}

}  // namespace

void assemble_first_order_jacobian(const FlowGeometry& g, const ResidualParams& params,
                                   std::span<const double> q, BlockJacobian& jac,
                                   std::span<const double> eddy_viscosity, FluxJacobian method) {
  // The flux is differentiated with respect to the primitive node states (10 directions, the
  // two conversions q → w left out of the forward-mode pass), then chained with the exact
  // ∂w/∂q of each node, computed once per node: the blocks are the derivatives of the same
  // first-order kernel, ∂F/∂q = (∂F/∂w)(∂w/∂q), to round-off.
  using D10 = Dual<10>;
  using D5 = Dual<5>;
  const auto n = static_cast<std::size_t>(g.n_nodes);
  jac.diagonal.assign(n, Block{});
  jac.edge_left.resize(static_cast<std::size_t>(g.edges.n_edges()));
  jac.edge_right.resize(static_cast<std::size_t>(g.edges.n_edges()));
  std::vector<Prim<double>> w(n);
  std::vector<Block> dw(n);
  for (std::size_t i = 0; i < n; ++i) {
    Cons<double> qi;
    for (int k = 0; k < n_eq; ++k) qi[k] = q[n_eq * i + k];
    w[i] = to_primitive(qi, params.gas);
    dw[i] = primitive_jacobian(&q[n_eq * i], params.gas.gamma);
  }
  const RoeFlux<D10> roe{params.roe};
  const bool viscous = params.viscous.enabled;
  const ViscousFlux<D10> vflux{params.viscous, params.gas.gamma,
                               params.viscous.reference_mach > 0.0 ? params.viscous.reference_mach
                                                                   : params.freestream.mach};
  const VelocityTemperatureGradient<D10> zero_gradient{};
  const auto mu_t = [&](Index i) { return eddy_viscosity.empty() ? D10(0.0) : D10(eddy_viscosity[i]); };
  const auto seed = [](const Prim<double>& v, int first) {
    Prim<D10> d;
    d.rho = D10::variable(v.rho, first);
    for (int k = 0; k < 3; ++k) d.u[k] = D10::variable(v.u[k], first + 1 + k);
    d.p = D10::variable(v.p, first + 4);
    return d;
  };
  const bool by_dual = method == FluxJacobian::dual;
  // The 2-D mode (flow/two_dimensional.hpp): a velocity component that is a strong symmetry row
  // at every node, exactly zero in every state and every edge area: the planar Roe Jacobian
  // (roe_flux_jacobian<double, span>, the same blocks with the span derivatives skipped).
  int planar = -1;
  for (int a = 0; a < 3 && planar < 0 && !by_dual; ++a) {
    bool all = g.n_nodes > 0 && g.n_owned == g.n_nodes && g.symmetry_mask.size() == n;  // serial, as the 2-D mode
    for (std::size_t i = 0; i < n && all; ++i)
      all = (g.symmetry_mask[i] & (1u << a)) != 0 && w[i].u[static_cast<std::size_t>(a)] == 0.0;
    for (const Index e : g.active_edges) {
      if (!all) break;
      all = g.metrics.edge_areas[static_cast<std::size_t>(e)][static_cast<std::size_t>(a)] == 0.0;
    }
    if (all) planar = a;
  }
  for (const Index e : g.active_edges) {
    const Index i = g.edges.nodes[e][0], j = g.edges.nodes[e][1];
    // Moving faces (ALE, rotating frame): the flux through the face at its speed (Eq. U.9).
    const double vs = params.ale ? params.ale->edge_face_speeds[static_cast<std::size_t>(e)] : 0.0;
    Block fl, fr;  // ∂F/∂w_i, ∂F/∂w_j
    if (by_dual || viscous) {
      const auto wi = seed(w[i], 0), wj = seed(w[j], 5);
      Cons<D10> f{};
      if (by_dual) f = roe(wi, wj, g.metrics.edge_areas[e], D10(vs));
      if (viscous) {
        const auto fv = vflux(wi, wj, zero_gradient, zero_gradient, mu_t(i), mu_t(j), g.edge_vectors[e],
                              g.metrics.edge_areas[e]);
        for (int k = 0; k < n_eq; ++k) f[k] -= fv[k];
      }
      for (int r = 0; r < 5; ++r)
        for (int c = 0; c < 5; ++c) {
          fl[5 * r + c] = f[r].deriv(c);
          fr[5 * r + c] = f[r].deriv(5 + c);
        }
    }
    if (!by_dual) {
      Block al, ar;
      switch (planar) {
        case 0: roe_flux_jacobian<double, 0>(params.roe, w[i], w[j], g.metrics.edge_areas[e], vs, al, ar); break;
        case 1: roe_flux_jacobian<double, 1>(params.roe, w[i], w[j], g.metrics.edge_areas[e], vs, al, ar); break;
        case 2: roe_flux_jacobian<double, 2>(params.roe, w[i], w[j], g.metrics.edge_areas[e], vs, al, ar); break;
        default: roe_flux_jacobian(params.roe, w[i], w[j], g.metrics.edge_areas[e], vs, al, ar);
      }
      if (viscous) {
        for (int k = 0; k < 25; ++k) {
          fl[k] += al[k];
          fr[k] += ar[k];
        }
      } else {
        fl = al;
        fr = ar;
      }
    }
    Block& bl = jac.edge_left[e];
    Block& br = jac.edge_right[e];
    multiply_primitive_jacobian(fl, dw[i], bl);
    multiply_primitive_jacobian(fr, dw[j], br);
    Block& di = jac.diagonal[i];
    Block& dj = jac.diagonal[j];
    for (int k = 0; k < 25; ++k) {
      di[k] += bl[k];
      dj[k] -= br[k];
    }
  }
  const Prim<double> winf = params.freestream.primitive(params.gas);
  for (std::size_t ib = 0; ib < g.boundary.size(); ++ib) {
    const auto& b = g.boundary[ib];
    const D5 vb(params.ale ? params.ale->boundary_face_speeds[ib] : 0.0);
    Cons<D5> qi;
    for (int k = 0; k < n_eq; ++k) qi[k] = D5::variable(q[n_eq * b.node + k], k);
    const FlowPatch& patch = g.patches[static_cast<std::size_t>(b.patch)];
    const Prim<double> wout =
        farfield_outside_state(params, patch.kind, g.coords[b.node][0], g.coords[b.node][2], winf);
    const auto f = boundary_flux(patch.kind, to_primitive(qi, params.gas), wout, b.area, params.gas, patch.values, vb);
    Block& d = jac.diagonal[b.node];
    for (int r = 0; r < 5; ++r)
      for (int c = 0; c < 5; ++c) d[5 * r + c] += f[r].deriv(c);
  }
}

}  // namespace rmdo::flow
