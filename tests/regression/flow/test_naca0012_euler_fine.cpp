// Regression (slow): NACA0012 Euler, M = 0.5, α = 1.25°, on the 128×48 O-grid to 10 orders.
// CL held at our own converged value (a regression value); the reference, Vassberg & Jameson's
// (2010) grid-converged Euler CL, is 0.1798 (OVERFLOW, CFL3D) – 0.1803 (FLO82) on their section
// (docs/verification.md, "NACA 0012 Euler against Vassberg & Jameson"); CD tends to 0 with
// refinement.
#include <gtest/gtest.h>

#include "verification/flow/naca0012_run.hpp"

namespace rmdo::flow {
namespace {

TEST(Naca0012Euler, SlowM050A125ConvergesTenOrders) {
  // ~4 min on the 2-core machine: `Slow` puts it in regression_flow_slow, label slow.
  const auto run = testing::run_naca(128, 48, 4000);
  EXPECT_EQ(run.result.status, SolveStatus::converged);
  EXPECT_GE(run.result.orders_dropped, 10.0);
  // Regression value: 0.17592 at 10 orders (docs/verification.md, "Flow"); 2e-4 allows for the
  // residual left and for changes that leave the discretisation alone, not for a changed scheme.
  // Against V&J this grid (one-diagonal split, our −0.1036 closed section of ~0.9 % less lift) is
  // 2.2 % low; the band below says only that it stays under the continuum value, approached
  // from below by this family (64×24: 0.1617).
  EXPECT_NEAR(run.forces.cl, 0.17592, 2e-4);
  EXPECT_LT(run.forces.cl, 0.1798);
  EXPECT_GT(run.forces.cd, 0.0);
  EXPECT_LT(run.forces.cd, 0.002);
}

}  // namespace
}  // namespace rmdo::flow
