#pragma once
/// Output functions of the flow adjoint (docs/theory.md, Eqs. A.12–A.14): the pressure-force
/// coefficients of flow/forces.hpp (Eqs. F.20–F.22) written as templates on Scalar so that the
/// state, the Mach number and the angle of attack can all be active, and composites
///   f = Σ_k w_k (C_k − C_k*)^{p_k}
/// of them, whose terms may also be point probes P of [[output.probe]] (a node quantity at the
/// grid node nearest to the probe's location, flow/flow_outputs.hpp): f = Σ w (C − C*)^p +
/// Σ w (P − P*)^p (docs/theory.md, Eq. A.47). ∂f/∂Q comes from Dual<5> per wall face (and at
/// each probe node), ∂f/∂α and ∂f/∂M∞ from Dual<1>. A probe takes a grid node, not an
/// interpolation, so its value does not depend on the coordinates (∂P/∂X = 0).
#include <array>
#include <optional>
#include <numbers>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "core/scalar.hpp"
#include "flow/forces.hpp"
#include "flow/residual.hpp"

namespace rmdo::flow::adjoint {

/// The integrated coefficients an output function may use, in wind axes (CL, CD, CY) and body
/// axes (moments; CMY is the pitching moment CM).
enum class Coefficient { cl = 0, cd, cy, cmx, cmy, cmz };
inline constexpr int n_coefficients = 6;

/// "cl", "cd", "cy", "cm" (= "cmy"), "cmx", "cmy", "cmz" (case-insensitive); InputError
/// naming `where` and the accepted names otherwise.
Coefficient coefficient_from_name(const std::string& name, const std::string& where);
/// The lower-case name of a coefficient ("cm" is reported as "cmy").
std::string coefficient_name(Coefficient c);

/// The probe quantities an output function may use: the node quantities of flow_outputs.hpp
/// that depend on the state (and the free stream) alone. nut and the skin friction cf_x|y|z
/// are not among them (probe_quantity_from_name refuses them).
enum class ProbeQuantity { pressure, cp, density, mach, temperature, velocity_x, velocity_y, velocity_z };
/// The [[output.probe]] quantity name; InputError naming `where` for nut, cf_x|y|z or an
/// unknown name.
ProbeQuantity probe_quantity_from_name(const std::string& name, const std::string& where);

/// A probe P of an output term: the [[output.probe]] entry `name`, its quantity, and the
/// local index of the grid node it samples on the rank that owns that node (−1 on the others,
/// or until resolve_probe_nodes has run).
struct ProbeTarget {
  std::string name;
  ProbeQuantity quantity = ProbeQuantity::cp;
  Index node = -1;
};

/// One term w (C − C*)^p of a composite, or w (P − P*)^p when `probe` is set (then
/// `coefficient` is not used).
struct OutputTerm {
  Coefficient coefficient = Coefficient::cl;
  double weight = 1.0;
  double target = 0.0;
  double power = 1.0;  ///< a positive integer for a target that C may cross (C − C* < 0)
  std::optional<ProbeTarget> probe;
};

/// f = Σ terms; a plain coefficient is one term with weight 1, target 0, power 1.
struct OutputFunction {
  std::string name;
  std::vector<OutputTerm> terms;
  /// The plain coefficient c, named after it.
  static OutputFunction coefficient(Coefficient c);
};

/// The design variables of the free stream.
enum class FreestreamVariable { alpha_deg, mach };
/// "alpha_deg" or "mach"; InputError otherwise.
FreestreamVariable freestream_variable_from_name(const std::string& name);
std::string freestream_variable_name(FreestreamVariable v);

/// Mach number and incidence of a free stream with either active (FUN3D's wind axes,
/// gas.hpp): u∞ = M (cos α cos β, −sin β, sin α cos β).
template <class Scalar>
struct ActiveFreestream {
  Scalar mach;
  Scalar alpha_deg;
  double beta_deg = 0.0;

  static ActiveFreestream from(const Freestream& fs) { return {Scalar(fs.mach), Scalar(fs.alpha_deg), fs.beta_deg}; }
  /// The same operations as Freestream::primitive, so the value is identical to the primal's.
  Prim<Scalar> primitive(const GasModel& gas) const {
    const Scalar a = alpha_deg * (std::numbers::pi / 180.0);
    const double b = beta_deg * (std::numbers::pi / 180.0);
    const Scalar ca = rmdo::cos(a), sa = rmdo::sin(a);
    Prim<Scalar> w;
    w.rho = Scalar(1.0);
    w.u = {mach * (ca * std::cos(b)), mach * Scalar(-std::sin(b)), mach * (sa * std::cos(b))};
    w.p = Scalar(1.0 / gas.gamma);
    return w;
  }
};

/// The node quantity q of flow_outputs.hpp's node_quantity with the state and the free stream
/// possibly active (the same operations, so the double value is identical): cp = (p − p∞)/q∞
/// with p∞ = 1/γ and q∞ = ½ M∞² (FUN3D's scaling), T = γ p/ρ, Mach |u|/a.
template <class Scalar>
Scalar probe_quantity_value(const Prim<Scalar>& w, ProbeQuantity q, const GasModel& gas,
                            const ActiveFreestream<Scalar>& fs) {
  switch (q) {
    case ProbeQuantity::pressure: return w.p;
    case ProbeQuantity::density: return w.rho;
    case ProbeQuantity::cp: {
      const Scalar qinf = 0.5 * fs.mach * fs.mach;
      return (w.p - 1.0 / gas.gamma) / qinf;
    }
    case ProbeQuantity::temperature: return gas.gamma * w.p / w.rho;
    case ProbeQuantity::mach:
      return rmdo::sqrt(dot3(w.u, w.u)) / sound_speed(w, gas);
    case ProbeQuantity::velocity_x: return w.u[0];
    case ProbeQuantity::velocity_y: return w.u[1];
    case ProbeQuantity::velocity_z: return w.u[2];
  }
  return w.p;
}

namespace detail {

/// Force and moment (body axes) of one wall face with pressure p: (p − p∞) S, r × F.
/// The area and the moment arm may be active (grid sensitivities).
template <class Scalar, class A = double, class R = double>
std::array<Scalar, 6> wall_face_loads(const Scalar& p, double pinf, const std::array<A, 3>& area,
                                      const std::array<R, 3>& r) {
  const Scalar dp = p - pinf;
  const std::array<Scalar, 3> f = {dp * area[0], dp * area[1], dp * area[2]};
  return {f[0], f[1], f[2], r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2],
          r[0] * f[1] - r[1] * f[0]};
}

/// Coefficients from the summed loads (Eqs. F.20–F.22), the freestream possibly active.
template <class Scalar, class Load>
std::array<Scalar, 6> loads_to_coefficients(const std::array<Load, 6>& loads,
                                            const ActiveFreestream<Scalar>& fs, const ForceParams& fp) {
  const Scalar a = fs.alpha_deg * (std::numbers::pi / 180.0);
  const double b = fs.beta_deg * (std::numbers::pi / 180.0);
  const Scalar ca = rmdo::cos(a), sa = rmdo::sin(a);
  const std::array<Scalar, 3> lift = {-sa, Scalar(0.0), ca};
  const std::array<Scalar, 3> drag = {ca * std::cos(b), Scalar(-std::sin(b)), sa * std::cos(b)};
  // side = lift × drag
  const std::array<Scalar, 3> side = {lift[1] * drag[2] - lift[2] * drag[1],
                                      lift[2] * drag[0] - lift[0] * drag[2],
                                      lift[0] * drag[1] - lift[1] * drag[0]};
  const Scalar qs = 0.5 * fs.mach * fs.mach * fp.reference_area;
  const auto dot = [&](const std::array<Scalar, 3>& d) {
    return (loads[0] * d[0] + loads[1] * d[1] + loads[2] * d[2]) / qs;
  };
  return {dot(lift), dot(drag), dot(side), loads[3] / (qs * fp.reference_length),
          loads[4] / (qs * fp.reference_length), loads[5] / (qs * fp.reference_length)};
}

}  // namespace detail

/// Pressure force and moment (body axes, about fp.moment_point) summed over the wall faces of
/// this rank's owned nodes: (F_x, F_y, F_z, M_x, M_y, M_z).
template <class Scalar, class Geo = FlowGeometry>
std::array<Scalar, 6> wall_loads(const Geo& g, std::span<const Prim<Scalar>> prim, const GasModel& gas,
                                 const ForceParams& fp) {
  const double pinf = 1.0 / gas.gamma;  // p∞ does not depend on M∞ or α (FUN3D scaling)
  std::array<Scalar, 6> loads{};
  for (auto& l : loads) l = Scalar(0.0);
  for (const auto& b : g.boundary) {
    if (!is_wall(g.patches[static_cast<std::size_t>(b.patch)].kind)) continue;
    const auto& x = g.coords[static_cast<std::size_t>(b.node)];
    using X = std::remove_cvref_t<decltype(x[0])>;
    const std::array<X, 3> r = {x[0] - fp.moment_point[0], x[1] - fp.moment_point[1],
                                x[2] - fp.moment_point[2]};
    const auto l = detail::wall_face_loads(prim[b.node].p, pinf, b.area, r);
    for (int k = 0; k < 6; ++k) loads[k] += l[k];
  }
  return loads;
}

/// CL, CD, CY, CMX, CMY, CMZ (index = Coefficient) from the node primitives `prim`, with the
/// same wall faces, pressures and reference quantities as integrate_forces (one rank).
/// `Geo` is FlowGeometry or an ActiveFlowGeometry<Scalar> (coordinates active, ∂f/∂X).
template <class Scalar, class Geo = FlowGeometry>
std::array<Scalar, 6> force_coefficients(const Geo& g, std::span<const Prim<Scalar>> prim,
                                         const GasModel& gas, const ActiveFreestream<Scalar>& fs,
                                         const ForceParams& fp) {
  return detail::loads_to_coefficients(wall_loads<Scalar, Geo>(g, prim, gas, fp), fs, fp);
}

/// The coefficient terms of f: Σ w (C − C*)^p over the terms without a probe (the probe terms
/// are added by probe_terms_value; they do not depend on the coordinates).
template <class Scalar>
Scalar evaluate_output(const OutputFunction& f, const std::array<Scalar, 6>& c) {
  Scalar sum(0.0);
  for (const auto& t : f.terms) {
    if (t.probe) continue;
    const Scalar d = c[static_cast<int>(t.coefficient)] - t.target;
    sum += t.weight * (t.power == 1.0 ? d : rmdo::pow(d, t.power));
  }
  return sum;
}

/// The probe terms of f, Σ w (P − P*)^p, on one rank (every probe node local): `prim` the
/// node primitives, the free stream possibly active (the complex step of the whole solve).
template <class Scalar>
Scalar probe_terms_value(const OutputFunction& f, std::span<const Prim<Scalar>> prim, const GasModel& gas,
                         const ActiveFreestream<Scalar>& fs) {
  Scalar sum(0.0);
  for (const auto& t : f.terms) {
    if (!t.probe) continue;
    const Scalar d = probe_quantity_value(prim[static_cast<std::size_t>(t.probe->node)], t.probe->quantity, gas, fs) -
                     t.target;
    sum += t.weight * (t.power == 1.0 ? d : rmdo::pow(d, t.power));
  }
  return sum;
}

/// True when some term of some function is a probe.
bool has_probe_terms(const std::vector<OutputFunction>& functions);

/// Everything an output function needs to be evaluated and differentiated.
struct OutputContext {
  const FlowGeometry* geometry = nullptr;
  ResidualParams residual;
  ForceParams forces;
  /// Partitioned grid: the communicator it was distributed on (the loads are summed over all
  /// ranks, so values and ∂f/∂v are global and ∂f/∂Q is the owned rows' part); nullptr: one rank.
  const Communicator* comm = nullptr;
  /// Partitioned grid: its DistributedMesh, for the functions whose ∂f/∂Q reaches ghost rows
  /// (the skin friction through the node gradients: added onto the owners); nullptr: one rank.
  const grids::DistributedMesh* mesh = nullptr;
};

/// The primitive state of every node of q (5 per node).
std::vector<Prim<double>> primitives(const FlowGeometry& g, std::span<const double> q, const GasModel& gas);
/// The loads of every rank's wall faces, summed over ctx.comm (doubles: the state is passive in
/// all their uses; the rotor functions share them).
std::array<double, 6> global_wall_loads(const OutputContext& ctx, std::span<const Prim<double>> w);

/// Sets every probe term's ProbeTarget::node: `global_node` is the global id of the node the
/// probe samples (flow::evaluate_probes picks it), `local_to_global` the global id of each
/// local node (the identity when empty); the node is set on the rank that owns it (local
/// index < n_owned), −1 elsewhere. InputError when no rank owns it.
void resolve_probe_node(ProbeTarget& probe, Index global_node, std::span<const Index> local_to_global, Index n_owned,
                        const Communicator* comm);

/// f at the conservative state q (5 per node).
double evaluate_output(const OutputFunction& f, const OutputContext& ctx, std::span<const double> q);
/// ∂f/∂Q at q (5 per node, overwritten): Dual<5> per wall face through the primitive map.
void output_state_gradient(const OutputFunction& f, const OutputContext& ctx, std::span<const double> q,
                           std::span<double> dfdq);
/// ∂f/∂v at fixed Q (the explicit dependence through q∞ and the wind axes), per unit of v
/// (per degree for alpha_deg).
double output_freestream_partial(const OutputFunction& f, const OutputContext& ctx,
                                 std::span<const double> q, FreestreamVariable v);

}  // namespace rmdo::flow::adjoint
