#include "coupling/wall_traction.hpp"

namespace rmdo::coupling {

std::vector<std::array<double, 9>> wall_viscous_stress(const flow::ResidualParams& rp,
                                                       const flow::ResidualWorkspace<double>& ws,
                                                       std::span<const Index> nodes) {
  std::vector<std::array<double, 9>> out;
  if (!rp.viscous.enabled) return out;
  const auto& grad = ws.viscous_gradient_values();
  RMDO_CHECK(!ws.prim.empty() && grad.size() == 15 * ws.prim.size(), InputError,
             "wall viscous stress: the residual workspace holds no gradients (evaluate the residual first)");
  out.assign(ws.prim.size(), std::array<double, 9>{});
  for (const Index i : nodes) {
    const auto k = static_cast<std::size_t>(i);
    RMDO_CHECK(k < ws.prim.size(), InputError,
               "wall viscous stress: node " << i << " outside the workspace's " << ws.prim.size() << " nodes");
    const double mu_t = ws.eddy_viscosity.empty() ? 0.0 : ws.eddy_viscosity[k];
    out[k] = node_viscous_stress<double>(rp, ws.prim[k], &grad[15 * k], mu_t);
  }
  return out;
}

}  // namespace rmdo::coupling
