#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "flow/farfield_vortex_update.hpp"

namespace rmdo::flow {

double farfield_vortex_circulation(const FlowGeometry& g, std::span<const double> q, const ResidualParams& residual,
                                   const ForceParams& forces, const Communicator& comm) {
  std::vector<Prim<double>> prim(static_cast<std::size_t>(g.n_nodes));
  // Only the wall nodes' pressures are read; the others are set for a well-defined vector.
  for (Index i = 0; i < g.n_nodes; ++i) {
    Cons<double> qi;
    for (int k = 0; k < n_eq; ++k) qi[k] = q[static_cast<std::size_t>(n_eq * i + k)];
    prim[static_cast<std::size_t>(i)] = to_primitive(qi, residual.gas);
  }
  const ForceResult f = integrate_forces(g, prim, residual.gas, residual.freestream, forces, comm);
  const auto l = residual.freestream.lift_direction();
  const double lift = f.total.force[0] * l[0] + f.total.force[1] * l[1] + f.total.force[2] * l[2];
  return vortex_circulation(lift, residual.farfield_vortex.span, residual.freestream);
}

double one_layer_span(const FlowGeometry& g, const Communicator& comm, const std::string& where) {
  double lo = HUGE_VAL, hi = -HUGE_VAL, extent = 0.0;
  for (Index i = 0; i < g.n_owned; ++i) {
    lo = std::min(lo, g.coords[i][1]);
    hi = std::max(hi, g.coords[i][1]);
    extent = std::max({extent, std::abs(g.coords[i][0]), std::abs(g.coords[i][2])});
  }
  lo = comm.all_reduce_min(lo);
  hi = comm.all_reduce_max(hi);
  extent = comm.all_reduce_max(extent);
  // A node off both planes by more than round-off of the grid's size: not a one-layer extrusion.
  const double tol = 1e-9 * std::max(extent, hi - lo);
  std::int64_t off = 0;
  for (Index i = 0; i < g.n_owned; ++i) {
    const double y = g.coords[i][1];
    if (std::abs(y - lo) > tol && std::abs(y - hi) > tol) ++off;
  }
  off = comm.all_reduce_sum(off);
  if (hi - lo <= tol) return 0.0;  // every node on one plane: the 2-D mode's folded points
  RMDO_CHECK(off == 0, InputError,
             where << ": the far-field vortex correction is a 2-D model: it needs a one-layer extrusion along y "
                   "(a 2-D section in the x-z plane, as `rotormdo grid airfoil` writes); "
                   << off << " nodes of this grid lie off its planes y = " << lo << " and y = " << hi);
  return hi - lo;
}

}  // namespace rmdo::flow
