#include "flow/adjoint/viscous_sensitivities.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <type_traits>

#include "core/dual.hpp"
#include "core/errors.hpp"
#include "flow/adjoint/freestream_sensitivity.hpp"
#include "flow/adjoint/gradient_transpose.hpp"
#include "flow/boundary_conditions.hpp"
#include "flow/flow_geometry_active.hpp"
#include "flow/residual_impl.hpp"
#include "flow/turbulence/sa_residual_impl.hpp"
#include "grids/halo.hpp"
#include "grids/wall_distance_active.hpp"

namespace rmdo::flow::adjoint {

namespace {

using C = std::complex<double>;

double reference_mach(const ResidualParams& rp) {
  return rp.viscous.reference_mach > 0.0 ? rp.viscous.reference_mach : rp.freestream.mach;
}

bool masked(const FlowGeometry& g, Index i, int k) {
  return k >= 1 && k <= 3 && (g.symmetry_mask[static_cast<std::size_t>(i)] & (1u << (k - 1)));
}

std::array<double, 3> moment_arm(const FlowGeometry& g, Index node, const ForceParams& fp) {
  const auto& x = g.coords[static_cast<std::size_t>(node)];
  return {x[0] - fp.moment_point[0], x[1] - fp.moment_point[1], x[2] - fp.moment_point[2]};
}

/// The viscous terms' share of R (−F_v to i, +F_v to j, −F_v,b on open faces), strongly
/// imposed rows zero, from the primitives, viscous gradients and eddy viscosity of a residual
/// evaluation: R is linear in the factor M/Re, so this is (M/Re) ∂R/∂(M/Re).
template <class Scalar>
std::vector<Scalar> viscous_residual_part(const FlowGeometry& g, const ResidualParams& rp,
                                          const ResidualWorkspace<Scalar>& ws) {
  const auto n = static_cast<std::size_t>(g.n_nodes);
  std::vector<Scalar> part(5 * n, Scalar(0.0));
  const ViscousFlux<Scalar> vflux{rp.viscous, rp.gas.gamma, reference_mach(rp)};
  const auto& vg = ws.viscous_gradient_values();
  const bool turbulent = !ws.eddy_viscosity.empty();
  const auto mu_t = [&](Index i) { return turbulent ? ws.eddy_viscosity[static_cast<std::size_t>(i)] : Scalar(0.0); };
  const auto vtg = [&](Index i) { return velocity_temperature_gradient(ws.prim[i], &vg[15 * static_cast<std::size_t>(i)], rp.gas); };
  for (const Index e : g.active_edges) {
    const Index i = g.edges.nodes[e][0], j = g.edges.nodes[e][1];
    const auto fv = vflux(ws.prim[i], ws.prim[j], vtg(i), vtg(j), mu_t(i), mu_t(j), g.edge_vectors[e],
                          g.metrics.edge_areas[e]);
    for (int k = 0; k < n_eq; ++k) {
      part[5 * i + k] -= fv[k];
      part[5 * j + k] += fv[k];
    }
  }
  for (const auto& b : g.boundary) {
    if (!has_boundary_viscous_flux(g.patches[static_cast<std::size_t>(b.patch)].kind)) continue;
    const auto fv = vflux.boundary(ws.prim[b.node], vtg(b.node), mu_t(b.node), b.area);
    for (int k = 0; k < n_eq; ++k) part[5 * b.node + k] -= fv[k];
  }
  for (Index i = 0; i < g.n_nodes; ++i)
    for (int k = 1; k <= 3; ++k)
      if (masked(g, i, k)) part[5 * i + k] = Scalar(0.0);
  return part;
}

/// R_ν̃ at the SA factor s·ratio minus R_ν̃ at s, from a workspace of compute_sa_residual at s
/// (Eq. A.36): the edge terms are conv + s·diffusion, so their change is (c(s) − c(0))(ratio − 1);
/// the source terms read s only as s/d² (Eqs. T.3–T.9), so their change is that of the wall
/// distance d/√ratio. Exact for any Scalar (complex ratio: the complex step; Dual<1>: ∂/∂ratio).
template <class Scalar>
void add_sa_scale_change(const FlowGeometry& g, const SaParams& sa, std::span<const Scalar> nt,
                         std::span<const double> dist, const SaWorkspace<Scalar>& ws, const Scalar& ratio,
                         std::span<Scalar> r) {
  SaParams zero = sa;
  zero.viscous_scale = 0.0;
  const Scalar change = ratio - 1.0;
  for (const Index e : g.active_edges) {
    const Index i = g.edges.nodes[e][0], j = g.edges.nodes[e][1];
    const auto c1 = sa_edge_terms(sa, nt[i], nt[j], ws.nu_laminar[i], ws.nu_laminar[j], ws.prim[i].u, ws.prim[j].u,
                                  &ws.gradient[3 * i], &ws.gradient[3 * j], g.edge_vectors[e], g.metrics.edge_areas[e]);
    const auto c0 = sa_edge_terms(zero, nt[i], nt[j], ws.nu_laminar[i], ws.nu_laminar[j], ws.prim[i].u, ws.prim[j].u,
                                  &ws.gradient[3 * i], &ws.gradient[3 * j], g.edge_vectors[e], g.metrics.edge_areas[e]);
    if (!ws.wall[static_cast<std::size_t>(i)]) r[i] += (c1[0] - c0[0]) * change;
    if (!ws.wall[static_cast<std::size_t>(j)]) r[j] += (c1[1] - c0[1]) * change;
  }
  const Scalar root = rmdo::sqrt(ratio);
  for (Index i = 0; i < g.n_owned; ++i) {
    if (ws.wall[static_cast<std::size_t>(i)] || !std::isfinite(dist[i])) continue;
    const auto s1 = sa_source(sa, nt[i], ws.nu_laminar[i], ws.vorticity[i], Scalar(dist[i]) / root);
    const auto s0 = sa_source(sa, nt[i], ws.nu_laminar[i], ws.vorticity[i], Scalar(dist[i]));
    r[i] -= g.metrics.dual_volumes[i] * ((s1.production - s1.destruction) - (s0.production - s0.destruction));
  }
}

std::vector<Prim<double>> primitives_of(std::span<const double> q, std::size_t n, const GasModel& gas) {
  std::vector<Prim<double>> w(n);
  for (std::size_t i = 0; i < n; ++i) {
    Cons<double> qi;
    for (int k = 0; k < n_eq; ++k) qi[k] = q[n_eq * i + k];
    w[i] = to_primitive(qi, gas);
  }
  return w;
}

double dot(std::span<const double> a, std::span<const double> b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

bool partitioned(const Communicator* comm) { return comm != nullptr && comm->size() > 1; }

/// The wall loads summed over the ranks (each rank's boundary entries are its owned nodes'):
/// values, and for Dual<1> the derivative with them. Other scalars: one rank only.
template <class Scalar>
void sum_loads_over_ranks(std::array<Scalar, 6>& loads, const Communicator* comm) {
  if (!partitioned(comm)) return;
  if constexpr (std::is_same_v<Scalar, double>) {
    comm->all_reduce_sum(std::span<double>(loads));
  } else if constexpr (std::is_same_v<Scalar, Dual<1>>) {
    std::array<double, 12> v{};
    for (int k = 0; k < 6; ++k) v[k] = loads[k].value(), v[6 + k] = loads[k].deriv(0);
    comm->all_reduce_sum(std::span<double>(v));
    for (int k = 0; k < 6; ++k) loads[k] = Dual<1>(v[k], {v[6 + k]});
  } else {
    RMDO_THROW(InputError, "viscous force coefficients in this scalar type run on one rank");
  }
}

/// viscous_force_coefficients on the passive or an active geometry (Geo = FlowGeometry or
/// ActiveFlowGeometry<Scalar>: the friction's areas, moment arms and node gradients move with X).
template <class Scalar, class Geo>
std::array<Scalar, 6> friction_force_coefficients(const Geo& g, const ResidualParams& rp,
                                                  std::span<const Prim<Scalar>> prim, std::span<const Scalar> mu_t,
                                                  const ActiveFreestream<Scalar>& fs, const ForceParams& fp,
                                                  const Scalar& factor, const Communicator* comm = nullptr) {
  const double pinf = 1.0 / rp.gas.gamma;
  const auto n = static_cast<std::size_t>(g.n_nodes);
  std::vector<Scalar> grad;
  if (rp.viscous.enabled) {
    grad.resize(15 * n);
    compute_gradients<Scalar>(g, viscous_gradient_method(rp), prim, grad);
  }
  std::array<Scalar, 6> loads;
  for (auto& l : loads) l = Scalar(0.0);
  for (const auto& b : g.boundary) {
    if (!is_wall(g.patches[static_cast<std::size_t>(b.patch)].kind)) continue;
    const auto& x = g.coords[static_cast<std::size_t>(b.node)];
    using Arm = std::remove_cvref_t<decltype(x[0])>;
    const std::array<Arm, 3> r = {x[0] - fp.moment_point[0], x[1] - fp.moment_point[1], x[2] - fp.moment_point[2]};
    const auto l = detail::wall_face_loads(prim[b.node].p, pinf, b.area, r);
    for (int k = 0; k < 6; ++k) loads[k] += l[k];
    if (rp.viscous.enabled) {
      const Scalar mt = mu_t.empty() ? Scalar(0.0) : mu_t[b.node];
      const auto lf = detail::friction_face_loads(rp, prim[b.node], &grad[15 * static_cast<std::size_t>(b.node)], mt,
                                                  b.area, r, factor);
      for (int k = 0; k < 6; ++k) loads[k] += lf[k];
    }
  }
  sum_loads_over_ranks(loads, comm);
  return detail::loads_to_coefficients(loads, fs, fp);
}

}  // namespace

template <class Scalar>
std::array<Scalar, 6> viscous_force_coefficients(const FlowGeometry& g, const ResidualParams& rp,
                                                 std::span<const Prim<Scalar>> prim, std::span<const Scalar> mu_t,
                                                 const ActiveFreestream<Scalar>& fs, const ForceParams& fp,
                                                 const Scalar& factor) {
  return friction_force_coefficients<Scalar, FlowGeometry>(g, rp, prim, mu_t, fs, fp, factor);
}

template <class Scalar>
std::array<Scalar, 6> viscous_force_coefficients(const ActiveFlowGeometry<Scalar>& g, const ResidualParams& rp,
                                                 std::span<const Prim<Scalar>> prim, std::span<const Scalar> mu_t,
                                                 const ActiveFreestream<Scalar>& fs, const ForceParams& fp,
                                                 const Scalar& factor) {
  return friction_force_coefficients<Scalar, ActiveFlowGeometry<Scalar>>(g, rp, prim, mu_t, fs, fp, factor);
}

template std::array<C, 6> viscous_force_coefficients<C>(const ActiveFlowGeometry<C>&, const ResidualParams&,
                                                        std::span<const Prim<C>>, std::span<const C>,
                                                        const ActiveFreestream<C>&, const ForceParams&, const C&);
template std::array<Dual<1>, 6> viscous_force_coefficients<Dual<1>>(const ActiveFlowGeometry<Dual<1>>&,
                                                                    const ResidualParams&,
                                                                    std::span<const Prim<Dual<1>>>,
                                                                    std::span<const Dual<1>>,
                                                                    const ActiveFreestream<Dual<1>>&,
                                                                    const ForceParams&, const Dual<1>&);
template std::array<double, 6> viscous_force_coefficients<double>(const FlowGeometry&, const ResidualParams&,
                                                                  std::span<const Prim<double>>, std::span<const double>,
                                                                  const ActiveFreestream<double>&, const ForceParams&,
                                                                  const double&);
template std::array<C, 6> viscous_force_coefficients<C>(const FlowGeometry&, const ResidualParams&,
                                                        std::span<const Prim<C>>, std::span<const C>,
                                                        const ActiveFreestream<C>&, const ForceParams&, const C&);
template std::array<Dual<1>, 6> viscous_force_coefficients<Dual<1>>(const FlowGeometry&, const ResidualParams&,
                                                                    std::span<const Prim<Dual<1>>>,
                                                                    std::span<const Dual<1>>,
                                                                    const ActiveFreestream<Dual<1>>&,
                                                                    const ForceParams&, const Dual<1>&);

std::vector<double> eddy_viscosity(const ResidualParams& params, std::span<const double> q,
                                   const TurbulenceState* t) {
  std::vector<double> mu_t;
  if (t) compute_eddy_viscosity<double>(params.gas, t->sa, q.first(5 * t->nu_tilde.size()), t->nu_tilde, mu_t);
  return mu_t;
}

double viscous_output_value(const OutputFunction& f, const OutputContext& ctx, std::span<const double> q,
                            const TurbulenceState* t) {
  const FlowGeometry& g = *ctx.geometry;
  const auto w = primitives_of(q, static_cast<std::size_t>(g.n_nodes), ctx.residual.gas);
  const auto mu_t = eddy_viscosity(ctx.residual, q, t);
  const auto c = friction_force_coefficients<double, FlowGeometry>(
      g, ctx.residual, w, mu_t, ActiveFreestream<double>::from(ctx.residual.freestream), ctx.forces, 1.0, ctx.comm);
  return evaluate_output(f, c);
}

void viscous_output_state_gradient(const OutputFunction& f, const OutputContext& ctx, std::span<const double> q,
                                   const TurbulenceState* t, std::span<double> dfdx) {
  using D6 = Dual<6>;
  using D21 = Dual<21>;
  const FlowGeometry& g = *ctx.geometry;
  const ResidualParams& rp = ctx.residual;
  const auto n = static_cast<std::size_t>(g.n_nodes);
  const auto fs = ActiveFreestream<double>::from(rp.freestream);
  const auto w = primitives_of(q, n, rp.gas);
  const auto mu_t = eddy_viscosity(rp, q, t);
  // ∂f/∂C at the coefficients with friction, and ∂C/∂loads (linear), as output_state_gradient.
  const auto c = friction_force_coefficients<double, FlowGeometry>(g, rp, w, mu_t, fs, ctx.forces, 1.0, ctx.comm);
  std::array<D6, 6> cd;
  for (int k = 0; k < 6; ++k) cd[k] = D6::variable(c[k], k);
  const D6 fd = evaluate_output(f, cd);
  std::array<D6, 6> unit_loads;
  for (int k = 0; k < 6; ++k) unit_loads[k] = D6::variable(0.0, k);
  const auto dc_dloads =
      detail::loads_to_coefficients(unit_loads, ActiveFreestream<D6>{D6(fs.mach), D6(fs.alpha_deg), fs.beta_deg}, ctx.forces);
  std::array<double, 6> df_dloads{};
  for (int l = 0; l < 6; ++l)
    for (int k = 0; k < 6; ++k) df_dloads[l] += fd.deriv(k) * dc_dloads[k].deriv(l);

  const GradientMethod method = viscous_gradient_method(rp);
  std::vector<double> grad(15 * n);
  compute_gradients<double>(g, method, std::span<const Prim<double>>(w), grad);
  std::vector<double> wbar(5 * n, 0.0), gbar(15 * n, 0.0), mutbar(n, 0.0);
  const double pinf = 1.0 / rp.gas.gamma;
  for (const auto& b : g.boundary) {
    if (!is_wall(g.patches[static_cast<std::size_t>(b.patch)].kind)) continue;
    const auto i = static_cast<std::size_t>(b.node);
    const auto v = w[i].as_vector();
    Vec<D21, 5> wd;
    for (int k = 0; k < 5; ++k) wd[k] = D21::variable(v[k], k);
    const auto wp = Prim<D21>::from_vector(wd);
    std::array<D21, 15> gd;
    for (int k = 0; k < 15; ++k) gd[k] = D21::variable(grad[15 * i + k], 5 + k);
    const D21 mt = D21::variable(mu_t.empty() ? 0.0 : mu_t[i], 20);
    const auto r = moment_arm(g, b.node, ctx.forces);
    const auto l = detail::wall_face_loads(wp.p, pinf, b.area, r);
    std::array<D21, 6> lf{};
    if (rp.viscous.enabled) lf = detail::friction_face_loads(rp, wp, gd.data(), mt, b.area, r, D21(1.0));
    for (int k = 0; k < 6; ++k) {
      for (int m = 0; m < 5; ++m) wbar[5 * i + m] += df_dloads[k] * (l[k].deriv(m) + lf[k].deriv(m));
      for (int m = 0; m < 15; ++m) gbar[15 * i + m] += df_dloads[k] * lf[k].deriv(5 + m);
      mutbar[i] += df_dloads[k] * lf[k].deriv(20);
    }
  }
  if (rp.viscous.enabled) gradient_transpose(g, method, gbar, wbar);
  if (partitioned(ctx.comm)) {  // the friction's node gradients reach ghost rows: their owners'
    // μ̄_t sits on the owned wall nodes only (the boundary entries are the owned nodes').
    RMDO_CHECK(ctx.mesh != nullptr, InputError, "viscous output gradient on a partitioned grid: needs OutputContext::mesh");
    grids::halo_accumulate(*ctx.comm, *ctx.mesh, wbar, 5);
    std::fill(wbar.begin() + 5 * static_cast<std::ptrdiff_t>(g.n_owned), wbar.end(), 0.0);
  }
  const std::size_t total = t ? 6 * n : 5 * n;
  std::fill(dfdx.begin(), dfdx.begin() + static_cast<std::ptrdiff_t>(total), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    Cons<D6> qi;
    for (int k = 0; k < n_eq; ++k) qi[k] = D6::variable(q[n_eq * i + k], k);
    const auto wq = to_primitive(qi, rp.gas);
    const auto wv = wq.as_vector();
    for (int c2 = 0; c2 < 5; ++c2) {
      double acc = 0.0;
      for (int r = 0; r < 5; ++r) acc += wv[r].deriv(c2) * wbar[5 * i + r];
      dfdx[5 * i + c2] = acc;
    }
    if (t) {  // μ_t(Q, ν̃) (Eq. T.10)
      const D6 nu = sa_laminar_nu(wq, rp.gas, t->sa.sutherland_ratio);
      const D6 mt = sa_eddy_viscosity(wq.rho, D6::variable(t->nu_tilde[i], 5), nu, t->sa.c);
      for (int c2 = 0; c2 < 5; ++c2) dfdx[5 * i + c2] += mutbar[i] * mt.deriv(c2);
      dfdx[5 * n + i] = mutbar[i] * mt.deriv(5);
    }
  }
}

double viscous_output_freestream_partial(const OutputFunction& f, const OutputContext& ctx, std::span<const double> q,
                                         const TurbulenceState* t, FreestreamVariable v) {
  using D1 = Dual<1>;
  const FlowGeometry& g = *ctx.geometry;
  const ResidualParams& rp = ctx.residual;
  const auto n = static_cast<std::size_t>(g.n_nodes);
  const auto w = primitives_of(q, n, rp.gas);
  const auto mu_t = eddy_viscosity(rp, q, t);
  std::vector<Prim<D1>> wd(n);
  for (std::size_t i = 0; i < n; ++i) wd[i] = {D1(w[i].rho), {D1(w[i].u[0]), D1(w[i].u[1]), D1(w[i].u[2])}, D1(w[i].p)};
  std::vector<D1> mtd(mu_t.begin(), mu_t.end());
  auto fs = ActiveFreestream<D1>::from(rp.freestream);
  D1 factor(1.0);
  if (v == FreestreamVariable::alpha_deg) {
    fs.alpha_deg = D1::variable(rp.freestream.alpha_deg, 0);
  } else {
    fs.mach = D1::variable(rp.freestream.mach, 0);
    if (viscous_factor_follows_mach(rp)) factor = fs.mach / rp.freestream.mach;
  }
  const auto c = friction_force_coefficients<D1, FlowGeometry>(g, rp, wd, mtd, fs, ctx.forces, factor, ctx.comm);
  return evaluate_output(f, c).deriv(0);
}

void viscous_residual_freestream_derivative(const FlowGeometry& g, const ResidualParams& params,
                                            std::span<const double> q, const TurbulenceState* t,
                                            FreestreamVariable v, std::span<double> drdv, ParallelContext parallel) {
  using D1 = Dual<1>;
  check_viscous_adjoint_supported(g, params, "free-stream sensitivity");
  if (parallel.comm != nullptr && parallel.comm->size() == 1) parallel = {};
  RMDO_CHECK(g.n_owned == g.n_nodes || parallel.comm != nullptr, InputError,
             "viscous free-stream sensitivity on a partitioned grid: needs its ParallelContext");
  const auto n = static_cast<std::size_t>(g.n_nodes);
  std::fill(drdv.begin(), drdv.begin() + static_cast<std::ptrdiff_t>(t ? 6 * n : 5 * n), 0.0);
  // The farfield kernel with the free stream active (Eq. A.15).
  auto fs = ActiveFreestream<D1>::from(params.freestream);
  if (v == FreestreamVariable::alpha_deg) {
    fs.alpha_deg = D1::variable(params.freestream.alpha_deg, 0);
  } else {
    fs.mach = D1::variable(params.freestream.mach, 0);
  }
  const Prim<D1> winf = fs.primitive(params.gas);
  for (const auto& b : g.boundary) {
    const FlowPatch& patch = g.patches[static_cast<std::size_t>(b.patch)];
    Cons<D1> qi;
    for (int k = 0; k < n_eq; ++k) qi[k] = D1(q[n_eq * b.node + k]);
    const auto f = boundary_flux(patch.kind, to_primitive(qi, params.gas), winf, b.area, params.gas, patch.values);
    for (int k = 0; k < n_eq; ++k)
      if (!masked(g, b.node, k)) drdv[n_eq * b.node + k] += f[k].deriv(0);
  }
  if (v == FreestreamVariable::mach && viscous_factor_follows_mach(params) && params.viscous.enabled) {
    // R_v ∝ M/Re: ∂R/∂M∞ gains R_v/M∞ (Eq. A.36).
    ResidualWorkspace<double> ws;
    ws.eddy_viscosity = eddy_viscosity(params, q, t);
    std::vector<double> r(5 * n);
    compute_residual<double>(g, params, q.first(5 * n), r, ws, parallel);  // the ghosts' gradients exchanged
    const auto part = viscous_residual_part<double>(g, params, ws);
    // Owned rows only (a ghost's row is its owner's).
    for (std::size_t k = 0; k < 5 * static_cast<std::size_t>(g.n_owned); ++k) drdv[k] += part[k] / params.freestream.mach;
    if (t) {  // the SA factor s = M/Re too: ∂R_ν̃/∂M∞ = ∂R_ν̃/∂ratio / M∞, ratio = s'/s (Dual<1>)
      using D1b = Dual<1>;
      std::vector<D1b> qd(q.begin(), q.begin() + static_cast<std::ptrdiff_t>(5 * n));
      std::vector<D1b> ntd(t->nu_tilde.begin(), t->nu_tilde.end()), rs(n);
      SaWorkspace<D1b> saws;
      SaParams sa = t->sa;
      sa.freeze_gradient = false;
      compute_sa_residual<D1b>(g, params, sa, qd, ntd, t->wall_distance, rs, saws);
      if (parallel.comm != nullptr) {
        // The edge terms read the ghosts' ∇ν̃: their owners' (as the residual exchanges it; a
        // constant here, only the ratio is active).
        std::vector<double> gv(saws.gradient.size());
        for (std::size_t k = 0; k < gv.size(); ++k) gv[k] = saws.gradient[k].value();
        grids::halo_exchange(*parallel.comm, *parallel.mesh, gv, 3);
        for (std::size_t k = 3 * static_cast<std::size_t>(g.n_owned); k < gv.size(); ++k) saws.gradient[k] = D1b(gv[k]);
      }
      std::fill(rs.begin(), rs.end(), D1b(0.0));
      add_sa_scale_change<D1b>(g, sa, ntd, t->wall_distance, saws, D1b(1.0, {1.0 / params.freestream.mach}), rs);
      for (std::size_t i = 0; i < static_cast<std::size_t>(g.n_owned); ++i) drdv[5 * n + i] = rs[i].deriv(0);
    }
  }
}

AdjointResult viscous_adjoint_gradients(ViscousLinearSolver& solver, const OutputContext& ctx,
                                        std::span<const double> q, const TurbulenceState* t,
                                        const std::vector<OutputFunction>& functions,
                                        const std::vector<FreestreamVariable>& variables,
                                        const LinearCallback& on_iteration) {
  const FlowGeometry& g = *ctx.geometry;
  check_viscous_adjoint_supported(g, ctx.residual, "flow adjoint");
  const std::size_t n = solver.n_unknowns();
  AdjointResult out;
  out.variables = variables;
  std::vector<std::vector<double>> dfdx(functions.size(), std::vector<double>(n));
  for (std::size_t k = 0; k < functions.size(); ++k) viscous_output_state_gradient(functions[k], ctx, q, t, dfdx[k]);
  out.solve = solver.solve_adjoint(dfdx, out.adjoints, on_iteration);
  std::vector<std::vector<double>> drdv(variables.size(), std::vector<double>(n));
  for (std::size_t v = 0; v < variables.size(); ++v)
    viscous_residual_freestream_derivative(g, ctx.residual, q, t, variables[v], drdv[v], solver.parallel());
  for (std::size_t k = 0; k < functions.size(); ++k) {
    FunctionGradient fg;
    fg.name = functions[k].name;
    fg.value = viscous_output_value(functions[k], ctx, q, t);
    for (std::size_t v = 0; v < variables.size(); ++v)
      fg.gradient.push_back(viscous_output_freestream_partial(functions[k], ctx, q, t, variables[v]) +
                            solver.dot_owned(out.adjoints[k], drdv[v]));
    out.functions.push_back(std::move(fg));
  }
  return out;
}

TangentResult viscous_tangent_derivatives(ViscousLinearSolver& solver, const OutputContext& ctx,
                                          std::span<const double> q, const TurbulenceState* t,
                                          const std::vector<OutputFunction>& functions, FreestreamVariable variable,
                                          const LinearCallback& on_iteration) {
  const FlowGeometry& g = *ctx.geometry;
  check_viscous_adjoint_supported(g, ctx.residual, "flow tangent");
  const std::size_t n = solver.n_unknowns();
  TangentResult out;
  out.variable = variable;
  std::vector<double> drdv(n);
  viscous_residual_freestream_derivative(g, ctx.residual, q, t, variable, drdv);
  out.solve = solver.solve_tangent(drdv, out.dq, on_iteration);
  std::vector<double> dfdx(n);
  for (const auto& f : functions) {
    viscous_output_state_gradient(f, ctx, q, t, dfdx);
    out.derivative.push_back(viscous_output_freestream_partial(f, ctx, q, t, variable) + dot(dfdx, out.dq));
  }
  return out;
}

namespace {

/// The defect correction of the whole viscous solver in complex arithmetic (Eq. A.18), from the
/// converged real (q, ν̃): `residual(x, r, ws, saws)` forms R(x) (5 or 6 per node) and
/// `coefficients(ws)` the forces at the end; the real preconditioner of viscous_linear_solver.hpp
/// acts on the real and imaginary parts alike.
template <class Residual, class Coefficients>
ComplexStepResult drive_viscous_complex_solve(const OutputContext& ctx, std::span<const double> q,
                                              const TurbulenceState* t, const std::vector<OutputFunction>& functions,
                                              const ComplexStepParams& params, const Residual& residual,
                                              const Coefficients& coefficients) {
  const FlowGeometry& g = *ctx.geometry;
  const ResidualParams& rp = ctx.residual;
  const auto n = static_cast<std::size_t>(g.n_nodes);
  const PointImplicitOperator pre(g, rp, q, params.preconditioner);
  std::unique_ptr<SaPointImplicit> sa_pre;
  if (t) sa_pre = std::make_unique<SaPointImplicit>(g, rp, t->sa, q, t->nu_tilde, t->wall_distance, params.preconditioner);
  const std::size_t nx = t ? 6 * n : 5 * n;
  std::vector<C> x(nx), rc(nx);
  for (std::size_t i = 0; i < 5 * n; ++i) x[i] = C(q[i], 0.0);
  if (t)
    for (std::size_t i = 0; i < n; ++i) x[5 * n + i] = C(t->nu_tilde[i], 0.0);
  ResidualWorkspace<C> ws;
  SaWorkspace<C> saws;
  const auto precondition = [&](const std::vector<double>& b, std::vector<double>& y) {
    pre.apply_inverse(std::span<const double>(b).first(5 * n), std::span<double>(y).first(5 * n));
    if (sa_pre) sa_pre->apply_inverse(std::span<const double>(b).subspan(5 * n, n), std::span<double>(y).subspan(5 * n, n));
  };
  ComplexStepResult out;
  ComplexDefectCorrection correction(nx, params);
  for (int it = 0;; ++it) {
    residual(std::span<const C>(x), std::span<C>(rc), ws, saws);
    RMDO_CHECK(ws.bad_node < 0, AnalysisError, "complex-step solve: non-physical state at node " << ws.bad_node);
    if (correction.step(it, rc, x, precondition, out)) break;
  }
  const auto c = coefficients(ws);
  for (const auto& f : functions) {
    const C v = evaluate_output(f, c);
    out.values.push_back(v.real());
    out.derivative.push_back(v.imag() / params.step);
  }
  return out;
}

}  // namespace

ComplexStepResult viscous_complex_step_derivatives(const OutputContext& ctx, std::span<const double> q,
                                                   const TurbulenceState* t,
                                                   const std::vector<OutputFunction>& functions,
                                                   FreestreamVariable variable, const ComplexStepParams& params) {
  const FlowGeometry& g = *ctx.geometry;
  const ResidualParams& rp = ctx.residual;
  check_viscous_adjoint_supported(g, rp, "complex-step solve");
  const auto n = static_cast<std::size_t>(g.n_nodes);
  const double h = params.step;
  auto fs = ActiveFreestream<C>::from(rp.freestream);
  C factor(1.0);
  if (variable == FreestreamVariable::alpha_deg) {
    fs.alpha_deg = C(rp.freestream.alpha_deg, h);
  } else {
    fs.mach = C(rp.freestream.mach, h);
    if (viscous_factor_follows_mach(rp)) factor = fs.mach / rp.freestream.mach;
  }
  SaParams sa_params;
  if (t) {
    sa_params = t->sa;
    sa_params.freeze_gradient = false;
  }
  const auto residual = [&](std::span<const C> x, std::span<C> rc, ResidualWorkspace<C>& ws, SaWorkspace<C>& saws) {
    const std::span<const C> qc = x.first(5 * n);
    if (t) {
      const std::span<const C> ntc = x.subspan(5 * n, n);
      compute_eddy_viscosity<C>(rp.gas, t->sa, qc, ntc, ws.eddy_viscosity);
      compute_sa_residual<C>(g, rp, sa_params, qc, ntc, t->wall_distance, rc.subspan(5 * n, n), saws);
    }
    compute_residual<C>(g, rp, qc, rc.first(5 * n), ws);
    if (ws.bad_node >= 0) return;
    add_complex_freestream_change(g, rp, fs, ws.prim, rc.first(5 * n));
    if (variable == FreestreamVariable::mach && viscous_factor_follows_mach(rp)) {
      const auto part = viscous_residual_part<C>(g, rp, ws);  // R_v at the real factor: R(M + ih) adds R_v ih/M
      for (std::size_t k = 0; k < 5 * n; ++k) rc[k] += part[k] * (factor - 1.0);
      if (t)  // R_ν̃ at s (M∞ + ih)/M∞
        add_sa_scale_change<C>(g, sa_params, x.subspan(5 * n, n), t->wall_distance, saws, factor, rc.subspan(5 * n, n));
    }
  };
  const auto coefficients = [&](const ResidualWorkspace<C>& ws) {
    return viscous_force_coefficients<C>(g, rp, std::span<const Prim<C>>(ws.prim), ws.eddy_viscosity, fs, ctx.forces,
                                         factor);
  };
  return drive_viscous_complex_solve(ctx, q, t, functions, params, residual, coefficients);
}

ComplexStepResult viscous_complex_step_coordinate_derivatives(const OutputContext& ctx, const grids::Mesh& mesh,
                                                              const std::vector<grids::Vector3<C>>& xc,
                                                              std::span<const double> q, const TurbulenceState* t,
                                                              const std::vector<OutputFunction>& functions,
                                                              const ComplexStepParams& params) {
  const FlowGeometry& g = *ctx.geometry;
  const ResidualParams& rp = ctx.residual;
  check_viscous_adjoint_supported(g, rp, "complex-step solve");
  const auto n = static_cast<std::size_t>(g.n_nodes);
  const auto ag = build_active_geometry<C>(mesh, g, xc);
  const auto fs = ActiveFreestream<C>::from(rp.freestream);
  std::vector<C> dist;  // the exact wall distance at the complex coordinates (Eq. A.44)
  SaParams sa_params;
  if (t) {
    dist = grids::active_wall_distance(grids::wall_distance_links(mesh), xc);
    sa_params = t->sa;
    sa_params.freeze_gradient = false;
  }
  const auto residual = [&](std::span<const C> x, std::span<C> rc, ResidualWorkspace<C>& ws, SaWorkspace<C>& saws) {
    const std::span<const C> qc = x.first(5 * n);
    if (t) {
      const std::span<const C> ntc = x.subspan(5 * n, n);
      compute_eddy_viscosity<C>(rp.gas, t->sa, qc, ntc, ws.eddy_viscosity);
      compute_sa_residual<C>(ag, rp, sa_params, qc, ntc, dist, rc.subspan(5 * n, n), saws);
    }
    compute_residual<C, C>(ag, rp, qc, rc.first(5 * n), ws);
  };
  const auto coefficients = [&](const ResidualWorkspace<C>& ws) {
    return viscous_force_coefficients<C>(ag, rp, std::span<const Prim<C>>(ws.prim), ws.eddy_viscosity, fs, ctx.forces,
                                         C(1.0));
  };
  return drive_viscous_complex_solve(ctx, q, t, functions, params, residual, coefficients);
}

}  // namespace rmdo::flow::adjoint
