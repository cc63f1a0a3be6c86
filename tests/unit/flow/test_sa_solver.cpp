// Loosely coupled SA solver (flow/turbulence/sa_solver.hpp) with the mean flow frozen: a
// boundary-layer-like shear flow over a no-slip floor; the point-implicit updates drive R_ν̃
// to machine level, keep ν̃ = 0 on the wall and ν̃∞ in the inflow, for SA and SA-neg.
#include <gtest/gtest.h>

#include <cmath>

#include "flow/turbulence/sa_solver.hpp"
#include "grids/generators/box.hpp"
#include "grids/wall_distance.hpp"

namespace rmdo::flow {
namespace {

struct Case {
  grids::Mesh mesh;
  FlowGeometry geom;
  ResidualParams mean;
  std::vector<double> q;
};

Case shear_case(grids::BoxElements e) {
  Case c;
  grids::BoxParams bp;
  bp.cells = {6, 3, 8};
  bp.upper = {1.0, 0.5, 0.5};
  bp.stretching = {1.0, 1.0, 1.3};
  bp.elements = e;
  bp.bc_codes = {5000, 5000, 6662, 6662, 4000, 5000};
  c.mesh = grids::generate_box(bp);
  c.geom = build_flow_geometry(c.mesh);
  c.mean.freestream = {0.3, 0.0, 0.0};
  const GasModel gas;
  for (const auto& x : c.mesh.coords) {
    Prim<double> w = c.mean.freestream.primitive(gas);
    w.u = {0.3 * std::tanh(x[2] / 0.1), 0.0, 0.0};  // u = 0 on the wall, shear layer δ ≈ 0.1
    const auto qi = to_conservative(w, gas);
    c.q.insert(c.q.end(), qi.begin(), qi.end());
  }
  return c;
}

void converge(grids::BoxElements e, bool negative, int convection_order) {
  const auto c = shear_case(e);
  SaParams sa;
  sa.negative = negative;
  sa.convection_order = convection_order;
  sa.viscous_scale = 0.3 / 2.0e4;  // Re = 2e4 per unit length
  const Communicator comm = Communicator::serial();  // the solver keeps a reference: outlives it
  SaSolver solver(c.geom, c.mean, sa, SaSolverParams{}, grids::compute_wall_distance(c.mesh), comm);
  solver.initialise_freestream();
  double r0 = 0.0, r = 0.0;
  int it = 0;
  for (; it < 400; ++it) {
    const auto rec = solver.iterate(c.q, 1e3);
    if (it == 0) r0 = rec.residual_l2;
    r = rec.residual_l2;
    if (r < 1e-12 * r0) break;
  }
  EXPECT_LT(r, 1e-12 * r0) << "after " << it << " updates";
  const auto& nt = solver.nu_tilde();
  const auto& d = solver.wall_distance();
  double nt_max = 0.0;
  for (std::size_t i = 0; i < nt.size(); ++i) {
    if (d[i] == 0.0) {
      EXPECT_EQ(nt[i], 0.0);
    }
    if (!negative) {
      EXPECT_GE(nt[i], 0.0);
    }
    nt_max = std::max(nt_max, nt[i]);
  }
  // The shear layer produces eddy viscosity: ν̃ grows well above the free-stream 3 (to ≈ 9 at
  // this Reynolds number on these grids).
  EXPECT_GT(nt_max, 6.0);
  std::vector<double> mu_t;
  solver.eddy_viscosity(c.q, mu_t);
  for (std::size_t i = 0; i < nt.size(); ++i)
    if (nt[i] <= 0.0) {
      EXPECT_EQ(mu_t[i], 0.0);
    }
}

TEST(SaSolver, ConvergesOnFrozenShearFlowTetra) { converge(grids::BoxElements::tetra, false, 1); }
TEST(SaSolver, ConvergesOnFrozenShearFlowMixedSaNeg) { converge(grids::BoxElements::mixed, true, 1); }
TEST(SaSolver, ConvergesOnFrozenShearFlowPrismSecondOrder) { converge(grids::BoxElements::prism, false, 2); }

// SaSolverParams::cfl_max caps the turbulence CFL; max_update bounds every node's Δν̃ by a
// fraction of max(|ν̃|, ν̃∞). Neither changes the fixed point: both runs converge to the state
// of the unrelaxed one (to 1e-10 relative, round-off of 12-order-converged states).
TEST(SaSolver, CflCapAndUnderRelaxationKeepTheFixedPoint) {
  const auto c = shear_case(grids::BoxElements::hexa);
  SaParams sa;
  sa.viscous_scale = 0.3 / 2.0e4;
  const Communicator comm = Communicator::serial();  // the solver keeps a reference: outlives it
  const auto run = [&](SaSolverParams sp, int updates, std::vector<SaIterationRecord>& recs) {
    SaSolver solver(c.geom, c.mean, sa, sp, grids::compute_wall_distance(c.mesh), comm);
    solver.initialise_freestream();
    for (int it = 0; it < updates; ++it) {
      const std::vector<double> before = solver.nu_tilde();
      recs.push_back(solver.iterate(c.q, 1e6));
      if (sp.max_update > 0.0)
        for (std::size_t i = 0; i < before.size(); ++i) {
          const double limit = sp.max_update * std::max(std::abs(before[i]), sa.freestream_nu_tilde);
          EXPECT_LE(std::abs(solver.nu_tilde()[i] - before[i]), limit * (1.0 + 1e-12)) << "node " << i;
        }
      if (recs.back().residual_l2 < 1e-12 * recs.front().residual_l2) break;
    }
    return solver.nu_tilde();
  };
  std::vector<SaIterationRecord> plain_recs, relaxed_recs;
  SaSolverParams plain;
  plain.cfl_max = 1e3;
  const auto reference = run(plain, 400, plain_recs);
  EXPECT_EQ(plain_recs.front().cfl, 1e3);  // 1e6 asked, capped
  EXPECT_EQ(plain_recs.front().n_limited, 0);
  ASSERT_LT(plain_recs.back().residual_l2, 1e-12 * plain_recs.front().residual_l2);
  SaSolverParams relaxed = plain;
  relaxed.max_update = 0.05;
  const auto limited = run(relaxed, 800, relaxed_recs);
  EXPECT_GT(relaxed_recs.front().n_limited, 0);  // the first updates are limited ...
  EXPECT_EQ(relaxed_recs.back().n_limited, 0);   // ... the converging ones no longer
  ASSERT_LT(relaxed_recs.back().residual_l2, 1e-12 * relaxed_recs.front().residual_l2);
  EXPECT_GT(relaxed_recs.size(), plain_recs.size());  // relaxed: more, smaller updates
  double worst = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    worst = std::max(worst, std::abs(limited[i] - reference[i]));
    scale = std::max(scale, std::abs(reference[i]));
  }
  EXPECT_LT(worst, 1e-10 * scale);
}

TEST(SaSolver, RejectsWrongWallDistanceSize) {
  const auto c = shear_case(grids::BoxElements::hexa);
  EXPECT_THROW(SaSolver(c.geom, c.mean, SaParams{}, SaSolverParams{}, std::vector<double>(3, 1.0),
                        Communicator::serial()),
               InputError);
}

}  // namespace
}  // namespace rmdo::flow
