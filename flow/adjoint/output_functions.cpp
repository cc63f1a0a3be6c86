#include "flow/adjoint/output_functions.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <utility>

#include "core/dual.hpp"
#include "core/errors.hpp"

namespace rmdo::flow::adjoint {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

/// The global values P of f's probe terms (in term order; the owner's value, summed over the
/// ranks) and, with `variable`, their derivatives dP/dv at fixed Q.
struct ProbeValues {
  std::vector<double> value, derivative;
};

ProbeValues probe_values(const OutputFunction& f, const OutputContext& ctx, std::span<const Prim<double>> w,
                         std::optional<FreestreamVariable> variable) {
  using D1 = Dual<1>;
  auto fs = ActiveFreestream<D1>::from(ctx.residual.freestream);
  if (variable == FreestreamVariable::alpha_deg) fs.alpha_deg = D1::variable(ctx.residual.freestream.alpha_deg, 0);
  if (variable == FreestreamVariable::mach) fs.mach = D1::variable(ctx.residual.freestream.mach, 0);
  ProbeValues out;
  for (const auto& t : f.terms) {
    if (!t.probe) continue;
    D1 v(0.0);
    if (t.probe->node >= 0) {
      const auto& wi = w[static_cast<std::size_t>(t.probe->node)];
      const Prim<D1> wd{D1(wi.rho), {D1(wi.u[0]), D1(wi.u[1]), D1(wi.u[2])}, D1(wi.p)};
      v = probe_quantity_value(wd, t.probe->quantity, ctx.residual.gas, fs);
    }
    out.value.push_back(v.value());
    out.derivative.push_back(v.deriv(0));
  }
  if (ctx.comm != nullptr && ctx.comm->size() > 1) {
    ctx.comm->all_reduce_sum(std::span<double>(out.value));
    ctx.comm->all_reduce_sum(std::span<double>(out.derivative));
  }
  return out;
}

/// d/dP of w (P − P*)^p at P (Dual<1>, the same expression as the value).
double term_slope(const OutputTerm& t, double p) {
  const Dual<1> d = Dual<1>::variable(p, 0) - t.target;
  return (t.weight * (t.power == 1.0 ? d : rmdo::pow(d, t.power))).deriv(0);
}

double term_value(const OutputTerm& t, double p) {
  const double d = p - t.target;
  return t.weight * (t.power == 1.0 ? d : std::pow(d, t.power));
}

}  // namespace

ProbeQuantity probe_quantity_from_name(const std::string& name, const std::string& where) {
  static const std::pair<const char*, ProbeQuantity> names[] = {
      {"pressure", ProbeQuantity::pressure},       {"cp", ProbeQuantity::cp},
      {"density", ProbeQuantity::density},         {"mach", ProbeQuantity::mach},
      {"temperature", ProbeQuantity::temperature}, {"velocity_x", ProbeQuantity::velocity_x},
      {"velocity_y", ProbeQuantity::velocity_y},   {"velocity_z", ProbeQuantity::velocity_z}};
  for (const auto& [n, q] : names)
    if (name == n) return q;
  RMDO_THROW(InputError, where << ": probe quantity '" << name
                               << "' cannot be an adjoint output function (the adjoint differentiates pressure, cp, "
                                  "density, mach, temperature and velocity_x|y|z probes; nut and the skin friction "
                                  "cf_x|y|z are not linearised as probes)");
}

bool has_probe_terms(const std::vector<OutputFunction>& functions) {
  for (const auto& f : functions)
    for (const auto& t : f.terms)
      if (t.probe) return true;
  return false;
}

void resolve_probe_node(ProbeTarget& probe, Index global_node, std::span<const Index> l2g, Index n_owned,
                        const Communicator* comm) {
  probe.node = -1;
  for (Index i = 0; i < n_owned; ++i)
    if ((l2g.empty() ? i : l2g[static_cast<std::size_t>(i)]) == global_node) probe.node = i;
  const std::int64_t owners = comm != nullptr ? comm->all_reduce_sum(std::int64_t{probe.node >= 0 ? 1 : 0})
                                              : std::int64_t{probe.node >= 0 ? 1 : 0};
  RMDO_CHECK(owners == 1, InputError,
             "probe '" << probe.name << "': global node " << global_node << " is owned by " << owners
                       << " ranks (expected one)");
}

std::vector<Prim<double>> primitives(const FlowGeometry& g, std::span<const double> q, const GasModel& gas) {
  std::vector<Prim<double>> w(static_cast<std::size_t>(g.n_nodes));
  for (Index i = 0; i < g.n_nodes; ++i) {
    Cons<double> qi;
    for (int k = 0; k < n_eq; ++k) qi[k] = q[n_eq * i + k];
    w[static_cast<std::size_t>(i)] = to_primitive(qi, gas);
  }
  return w;
}

std::array<double, 6> global_wall_loads(const OutputContext& ctx, std::span<const Prim<double>> w) {
  auto loads = wall_loads<double>(*ctx.geometry, w, ctx.residual.gas, ctx.forces);
  if (ctx.comm != nullptr && ctx.comm->size() > 1) ctx.comm->all_reduce_sum(loads);
  return loads;
}

Coefficient coefficient_from_name(const std::string& name, const std::string& where) {
  const std::string n = lower(name);
  if (n == "cl") return Coefficient::cl;
  if (n == "cd") return Coefficient::cd;
  if (n == "cy") return Coefficient::cy;
  if (n == "cm" || n == "cmy") return Coefficient::cmy;
  if (n == "cmx") return Coefficient::cmx;
  if (n == "cmz") return Coefficient::cmz;
  RMDO_THROW(InputError, where << ": unknown coefficient '" << name
                               << "' (expected cl, cd, cy, cm, cmx, cmy or cmz)");
}

std::string coefficient_name(Coefficient c) {
  static const char* names[] = {"cl", "cd", "cy", "cmx", "cmy", "cmz"};
  return names[static_cast<int>(c)];
}

OutputFunction OutputFunction::coefficient(Coefficient c) { return {coefficient_name(c), {{c, 1.0, 0.0, 1.0}}}; }

FreestreamVariable freestream_variable_from_name(const std::string& name) {
  if (name == "alpha_deg") return FreestreamVariable::alpha_deg;
  if (name == "mach") return FreestreamVariable::mach;
  RMDO_THROW(InputError, "unknown free-stream design variable '" << name << "' (expected alpha_deg or mach)");
}

std::string freestream_variable_name(FreestreamVariable v) {
  return v == FreestreamVariable::alpha_deg ? "alpha_deg" : "mach";
}

double evaluate_output(const OutputFunction& f, const OutputContext& ctx, std::span<const double> q) {
  const auto w = primitives(*ctx.geometry, q, ctx.residual.gas);
  const auto c = detail::loads_to_coefficients(global_wall_loads(ctx, w),
                                               ActiveFreestream<double>::from(ctx.residual.freestream), ctx.forces);
  double v = evaluate_output(f, c);
  const auto pv = probe_values(f, ctx, w, std::nullopt);
  std::size_t k = 0;
  for (const auto& t : f.terms)
    if (t.probe) v += term_value(t, pv.value[k++]);
  return v;
}

void output_state_gradient(const OutputFunction& f, const OutputContext& ctx, std::span<const double> q,
                           std::span<double> dfdq) {
  using D5 = Dual<5>;
  using D6 = Dual<6>;
  const FlowGeometry& g = *ctx.geometry;
  const auto& gas = ctx.residual.gas;
  const auto fs = ActiveFreestream<double>::from(ctx.residual.freestream);
  // ∂f/∂C at the current coefficients (Dual<6>, one pass).
  const auto w = primitives(g, q, gas);
  const auto c = detail::loads_to_coefficients(global_wall_loads(ctx, w), fs, ctx.forces);
  std::array<D6, 6> cd;
  for (int k = 0; k < 6; ++k) cd[k] = D6::variable(c[k], k);
  const D6 fd = evaluate_output(f, cd);
  // The coefficients are linear in the summed loads: ∂C/∂loads from one Dual<6> pass too.
  std::array<D6, 6> unit_loads;
  for (int k = 0; k < 6; ++k) unit_loads[k] = D6::variable(0.0, k);
  const auto dc_dloads = detail::loads_to_coefficients(unit_loads, ActiveFreestream<D6>{D6(fs.mach), D6(fs.alpha_deg), fs.beta_deg}, ctx.forces);
  std::array<double, 6> df_dloads{};
  for (int l = 0; l < 6; ++l)
    for (int k = 0; k < 6; ++k) df_dloads[l] += fd.deriv(k) * dc_dloads[k].deriv(l);

  std::fill(dfdq.begin(), dfdq.begin() + n_eq * g.n_nodes, 0.0);
  const double pinf = 1.0 / gas.gamma;
  for (const auto& b : g.boundary) {
    if (!is_wall(g.patches[static_cast<std::size_t>(b.patch)].kind)) continue;
    Cons<D5> qi;
    for (int k = 0; k < n_eq; ++k) qi[k] = D5::variable(q[n_eq * b.node + k], k);
    const auto wi = to_primitive(qi, gas);
    const auto& x = g.coords[static_cast<std::size_t>(b.node)];
    const std::array<double, 3> r = {x[0] - ctx.forces.moment_point[0], x[1] - ctx.forces.moment_point[1],
                                     x[2] - ctx.forces.moment_point[2]};
    const auto l = detail::wall_face_loads(wi.p, pinf, b.area, r);
    for (int k = 0; k < 6; ++k)
      for (int m = 0; m < n_eq; ++m) dfdq[n_eq * b.node + m] += df_dloads[k] * l[k].deriv(m);
  }
  // Probe terms: d/dP (w (P − P*)^p) at the global P times dP/dQ at the owner's node.
  const auto pv = probe_values(f, ctx, w, std::nullopt);
  std::size_t k = 0;
  for (const auto& t : f.terms) {
    if (!t.probe) continue;
    const double slope = term_slope(t, pv.value[k++]);
    const Index i = t.probe->node;
    if (i < 0) continue;
    Cons<D5> qi;
    for (int m = 0; m < n_eq; ++m) qi[m] = D5::variable(q[n_eq * i + m], m);
    const auto pd = probe_quantity_value(to_primitive(qi, gas), t.probe->quantity, gas,
                                         ActiveFreestream<D5>{D5(fs.mach), D5(fs.alpha_deg), fs.beta_deg});
    for (int m = 0; m < n_eq; ++m) dfdq[n_eq * i + m] += slope * pd.deriv(m);
  }
}

double output_freestream_partial(const OutputFunction& f, const OutputContext& ctx, std::span<const double> q,
                                 FreestreamVariable v) {
  using D1 = Dual<1>;
  const FlowGeometry& g = *ctx.geometry;
  const auto w = primitives(g, q, ctx.residual.gas);
  // The loads do not depend on the free stream (fixed Q, p∞ = 1/γ): summed passive, once.
  const auto loads = global_wall_loads(ctx, w);
  std::array<D1, 6> ld;
  for (int k = 0; k < 6; ++k) ld[k] = D1(loads[k]);
  auto fs = ActiveFreestream<D1>::from(ctx.residual.freestream);
  if (v == FreestreamVariable::alpha_deg) {
    fs.alpha_deg = D1::variable(ctx.residual.freestream.alpha_deg, 0);
  } else {
    fs.mach = D1::variable(ctx.residual.freestream.mach, 0);
  }
  const auto c = detail::loads_to_coefficients(ld, fs, ctx.forces);
  double d = evaluate_output(f, c).deriv(0);
  const auto pv = probe_values(f, ctx, w, v);
  std::size_t k = 0;
  for (const auto& t : f.terms) {
    if (!t.probe) continue;
    d += term_slope(t, pv.value[k]) * pv.derivative[k];
    ++k;
  }
  return d;
}

}  // namespace rmdo::flow::adjoint
