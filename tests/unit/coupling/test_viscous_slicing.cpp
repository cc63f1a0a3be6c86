// Viscous tractions in the boundary slicing (coupling/wall_traction.hpp, docs/theory.md Eqs.
// C.40–C.42): with strips tiling a no-slip wall, Σ sectional force × Δr equals the flow's own
// pressure + skin-friction force integral (flow::integrate_forces) — to round-off on a
// triangulated wall, within the quad splitting's discretisation error on a quadrilateral one —
// and the viscous part is a real share of it; without a stress the loads are those of
// pressure_section_loads bit for bit (the Euler path).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coupling/tight_rotor.hpp"
#include "coupling/wall_traction.hpp"
#include "flow/forces.hpp"
#include "grids/generators/box.hpp"
#include "unit/flow/flow_test_support.hpp"

namespace rc = rmdo::coupling;
namespace rf = rmdo::flow;
using rmdo::grids::Index;

namespace {

struct WallCase {
  rmdo::grids::Mesh mesh;
  rf::ResidualParams rp;
  rf::ResidualWorkspace<double> ws;
  rf::FlowGeometry geom;
  std::vector<std::array<Index, 3>> tris;
  std::vector<Index> wall_nodes;
  std::vector<double> dp;
};

// Unit box, the ymin side a no-slip wall (tag 3), a smooth non-uniform state, a laminar run
// at Re = 50 per grid unit so that the skin friction is O(10 %) of the pressure force.
WallCase wall_case(rmdo::grids::BoxElements elements) {
  WallCase c;
  rmdo::grids::BoxParams bp;
  bp.cells = {6, 4, 4};
  bp.elements = elements;
  bp.perturbation = 0.15;
  bp.bc_codes = {5000, 5000, 4000, 5000, 5000, 5000};
  c.mesh = rmdo::grids::generate_box(bp);
  c.rp.freestream = {0.5, 1.25, 0.7};
  c.rp.viscous.enabled = true;
  c.rp.viscous.reynolds = 50.0;
  c.geom = rf::build_flow_geometry(c.mesh);
  const auto q = rf::testing::smooth_state(c.mesh, c.rp.freestream, c.rp.gas, 0.08);
  std::vector<double> r(q.size());
  rf::compute_residual<double>(c.geom, c.rp, q, r, c.ws);
  for (std::size_t f = 0; f < c.mesh.tris.size(); ++f)
    if (c.mesh.tri_tags[f] == 3) c.tris.push_back(c.mesh.tris[f]);
  for (std::size_t f = 0; f < c.mesh.quads.size(); ++f)
    if (c.mesh.quad_tags[f] == 3) {
      const auto& qd = c.mesh.quads[f];
      c.tris.push_back({qd[0], qd[1], qd[2]});
      c.tris.push_back({qd[0], qd[2], qd[3]});
    }
  std::vector<std::uint8_t> seen(c.mesh.coords.size(), 0);
  for (const auto& t : c.tris)
    for (const Index v : t)
      if (!seen[static_cast<std::size_t>(v)]++) c.wall_nodes.push_back(v);
  const double pinf = c.rp.freestream.primitive(c.rp.gas).p;
  for (const auto& w : c.ws.prim) c.dp.push_back(w.p - pinf);
  return c;
}

// Five strips of width 0.2 along x tiling the wall (the end planes pushed out so that the
// wall's edges lie inside), chord direction z.
std::vector<rc::SliceStation<double>> strips() {
  std::vector<rc::SliceStation<double>> s;
  for (int k = 0; k < 5; ++k)
    s.push_back(rc::centred_station<double>({0.1 + 0.2 * k, 0.0, 0.5}, {1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, 0.2));
  s.front().inner.point[0] = -0.05;
  s.back().outer.point[0] = 1.05;
  return s;
}

std::array<double, 3> summed_force(const std::vector<rc::SectionLoads<double>>& loads,
                                   const std::vector<rc::SliceStation<double>>& st) {
  std::array<double, 3> f{};
  for (std::size_t k = 0; k < loads.size(); ++k) {
    const auto e = rc::detail::section_frame(st[k]);
    for (int r = 0; r < 3; ++r)
      for (int d = 0; d < 3; ++d) f[d] += e[r][d] * loads[k].force[r] * st[k].width;
  }
  return f;
}

double norm(const std::array<double, 3>& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

void check_sum(rmdo::grids::BoxElements elements, double tolerance) {
  auto c = wall_case(elements);
  const auto stress = rc::wall_viscous_stress(c.rp, c.ws, c.wall_nodes);
  ASSERT_EQ(stress.size(), c.mesh.coords.size());
  const auto st = strips();
  const auto loads = rc::wall_section_loads(c.mesh.coords, c.tris, c.dp, stress, st);
  const auto sliced = summed_force(loads, st);
  rf::ForceParams fp;
  const auto flow = rf::integrate_forces(c.geom, c.rp, c.ws, fp, rmdo::Communicator::serial()).total.force;
  const auto pressure_only = summed_force(rc::wall_section_loads(c.mesh.coords, c.tris, c.dp, {}, st), st);
  std::array<double, 3> diff{}, visc{};
  for (int d = 0; d < 3; ++d) {
    diff[d] = sliced[d] - flow[d];
    visc[d] = sliced[d] - pressure_only[d];
  }
  std::printf("%s wall: sliced (%.6e %.6e %.6e), flow (%.6e %.6e %.6e), viscous part %.3e, rel. diff %.2e\n",
              rmdo::grids::box_elements_name(elements), sliced[0], sliced[1], sliced[2], flow[0], flow[1], flow[2],
              norm(visc), norm(diff) / norm(flow));
  EXPECT_GT(norm(visc), 0.02 * norm(flow));  // the skin friction is a real share of the load
  EXPECT_LE(norm(diff), tolerance * norm(flow));
}

TEST(ViscousSlicing, SumEqualsFlowForceOnTriangulatedWall) {
  // Triangles: S_i = Σ_f A_f n_f / 3, the same sum; round-off of ~100 O(1) terms.
  check_sum(rmdo::grids::BoxElements::tetra, 1e-13);
}

TEST(ViscousSlicing, SumMatchesFlowForceOnQuadWallWithinSplittingError) {
  // Quads split along one diagonal: the corner weights 1/3 of each half against the median
  // dual's 1/4 of the quad; the difference is the traction's variation across the quad,
  // O(h) relative (h = 1/6 here).
  check_sum(rmdo::grids::BoxElements::hexa, 0.05);
}

TEST(ViscousSlicing, WithoutStressIsThePressurePathBitForBit) {
  const auto c = wall_case(rmdo::grids::BoxElements::tetra);
  const auto st = strips();
  const auto a = rc::wall_section_loads(c.mesh.coords, c.tris, c.dp, {}, st);
  const auto b = rc::pressure_section_loads(c.mesh.coords, c.tris, c.dp, st);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].force, b[k].force);
    EXPECT_EQ(a[k].moment, b[k].moment);
  }
  // Inviscid runs have no stress to add.
  auto inviscid = c.rp;
  inviscid.viscous.enabled = false;
  EXPECT_TRUE(rc::wall_viscous_stress(inviscid, c.ws, c.wall_nodes).empty());
  EXPECT_THROW(rc::wall_section_loads(c.mesh.coords, c.tris, c.dp, std::vector<std::array<double, 9>>(3), st),
               rmdo::InputError);
}

TEST(ViscousSlicing, TransposeDotProduct) {
  // ⟨f̄, S(Δp, τ)⟩ = ⟨Δp̄, Δp⟩ + ⟨τ̄, τ⟩ for random Δp, τ, f̄ on the perturbed tetra wall.
  const auto c = wall_case(rmdo::grids::BoxElements::tetra);
  const auto st = strips();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> dp(c.mesh.coords.size());
  std::vector<std::array<double, 9>> tau(c.mesh.coords.size());
  for (auto& v : dp) v = u(rng);
  for (auto& t : tau)
    for (auto& v : t) v = u(rng);
  std::vector<rc::SectionLoads<double>> bar(st.size());
  for (auto& b : bar)
    for (int d = 0; d < 3; ++d) {
      b.force[d] = u(rng);
      b.moment[d] = u(rng);
    }
  const auto f = rc::wall_section_loads(c.mesh.coords, c.tris, dp, tau, st);
  const auto [dp_bar, tau_bar] = rc::wall_section_loads_transpose(c.mesh.coords, c.tris, bar, st);
  double lhs = 0.0, scale = 0.0, rhs = 0.0;
  for (std::size_t k = 0; k < f.size(); ++k)
    for (int d = 0; d < 3; ++d) {
      lhs += bar[k].force[d] * f[k].force[d] + bar[k].moment[d] * f[k].moment[d];
      scale += std::abs(bar[k].force[d] * f[k].force[d]) + std::abs(bar[k].moment[d] * f[k].moment[d]);
    }
  for (std::size_t i = 0; i < dp.size(); ++i) {
    rhs += dp_bar[i] * dp[i];
    for (int j = 0; j < 9; ++j) rhs += tau_bar[i][j] * tau[i][j];
  }
  EXPECT_NEAR(lhs, rhs, 1e-12 * scale);
}

}  // namespace
