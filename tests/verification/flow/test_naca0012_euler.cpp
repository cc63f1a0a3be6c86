// Verification: NACA0012 Euler, M = 0.5, α = 1.25° on the coarse 64×24 O-grid (default suite;
// the 128×48 grid to 10 orders is tests/regression/flow, labelled slow). The reference is the
// grid-converged Euler CL of Vassberg & Jameson (2010), 0.1798 (OVERFLOW, CFL3D) – 0.1803 (FLO82)
// on their section (docs/verification.md, "NACA 0012 Euler against Vassberg & Jameson"); this
// coarse grid is not compared with it: the test holds our own converged value (a regression
// value, not a reference).
#include <gtest/gtest.h>

#include <cmath>

#include "verification/flow/naca0012_run.hpp"

namespace rmdo::flow {
namespace {

TEST(Naca0012Euler, M050A125CoarseGridConvergesTenOrders) {
  const auto run = testing::run_naca(64, 24, 3000);
  EXPECT_EQ(run.result.status, SolveStatus::converged);
  EXPECT_GE(run.result.orders_dropped, 10.0);
  // Regression value: our 10-order CL on this grid, 0.161739 (the Newton–Krylov test below
  // converges to the same to 2e-6). 64×24 is coarse (0.1759 on 128×48, 0.1732 on the mirrored
  // split, V&J's continuum 0.1798–0.1803 on their own section, ~0.9 % more lift than ours), so
  // the value measures nothing against V&J; 2e-4 (0.12 %) allows for the 1e-10 residual left and
  // for changes that leave the discretisation alone (ordering, linear solvers), not for a
  // changed scheme. Physical sanity: between the Prandtl–Glauert thin-airfoil 0.158 and the
  // continuum value, the family converges from below. CD is the spurious entropy drag of the
  // grid, small and positive.
  EXPECT_NEAR(run.forces.cl, 0.161739, 2e-4);
  EXPECT_GT(run.forces.cl, 0.158);
  EXPECT_LT(run.forces.cl, 0.1798);
  EXPECT_GT(run.forces.cd, 0.0);
  EXPECT_LT(run.forces.cd, 0.01);
}

}  // namespace
}  // namespace rmdo::flow

namespace rmdo::flow {
namespace {

TEST(Naca0012Euler, M050A125NewtonKrylovReachesMachineLevelInFewIterations) {
  SolverParams sp;
  sp.newton.enabled = true;
  // Machine level on this grid is ~11 orders below the free-stream start (‖R‖_rms of ρ from
  // 2e-4 to ~2e-15, a residual of round-off size): 10.5 orders is within half an order of it.
  sp.residual_drop_orders = 10.5;
  const auto run = testing::run_naca(64, 24, 400, sp, 10);
  EXPECT_EQ(run.result.status, SolveStatus::converged);
  EXPECT_GE(run.result.orders_dropped, 10.5);
  // The point-implicit solver needs ~1,800 iterations for 10 orders on this grid; NK switches
  // after one order (~115 iterations of the CFL ramp) and converges in ~50 Newton steps.
  EXPECT_LT(run.result.iterations, 250);
  // The same discrete solution as the point-implicit run (CL 0.161739 there, 10 orders; on the
  // mirror-symmetric grid, AirfoilOgridParams::mirrored_split, both give 0.173162).
  EXPECT_NEAR(run.forces.cl, 0.161739, 2e-6);
}

}  // namespace
}  // namespace rmdo::flow

namespace rmdo::flow {
namespace {

TEST(Naca0012Euler, M050A000MirroredGridGivesZeroLiftAndMomentToRoundOff) {
  // α = 0 on the mirror-symmetric O-grid (the prism split mirrored about the chord line,
  // AirfoilOgridParams::mirrored_split): the discrete problem is symmetric, so CL = CM = 0 up
  // to the round-off of the converged state. On the pre-session-5 grid (one diagonal
  // direction, the default) the family's 64×24 grid gave CL −0.01432, CM 0.00290
  // (docs/verification.md, "Flow").
  SolverParams sp;
  sp.newton.enabled = true;
  sp.residual_drop_orders = 10.0;
  const auto run = testing::run_naca(64, 24, 400, sp, 10, 0.0, true);
  EXPECT_EQ(run.result.status, SolveStatus::converged);
  // Round-off: pressures O(1) summed over 64 faces with a residual at 1e-10 of its start; an
  // asymmetric discrete operator gives |CL| ≥ 1e-3 here.
  EXPECT_LT(std::abs(run.forces.cl), 1e-10);
  EXPECT_LT(std::abs(run.forces.cmy), 1e-10);
  EXPECT_GT(run.forces.cd, 0.0);  // the grid's entropy drag, not zero
}

}  // namespace
}  // namespace rmdo::flow
