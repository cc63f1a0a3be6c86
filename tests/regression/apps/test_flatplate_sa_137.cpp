// Regression (slow): the flat-plate case end to end, `rotormdo flow
// cases/flatplate-sa/tmr-137x97.toml` on our grid of the TMR 137×97 size class (`rotormdo grid
// flat-plate --upstream 24 --plate 112 --normal 96 --wall-spacing 1e-6 --le-spacing 1e-3`,
// 26,578 nodes), from the free stream: converged (11 orders of the mean-flow residual within the
// case's 3,000 iterations), the probe cf_x097 and CD of summary.json against the TMR reference
// codes (../shared/reference/tmr_flatplate, fun3d/cfl3d_gridconv_sa.csv). Finest TMR grid
// (545×385): Cf(0.97) 0.002705 (FUN3D) / 0.002706 (CFL3D), CD 0.002852 / 0.002860; TMR 137×97:
// Cf 0.002702 / 0.002711, CD 0.002840 / 0.002866. Measured (docs/verification.md, "Turbulence"):
// Cf(0.97) +1.2 %, CD +5.5 % of FUN3D's finest values (CD integrates the leading-edge region,
// where our exponential x clustering is coarser than TMR's grids). Tolerances: Cf 3 % (the
// TMR codes spread by 1.2 % on TMR's 69×49), CD 8 % (our 69×49 class is +7.8 %, and CD falls
// with refinement). ~8 min CPU.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "unit/apps/cli_runner.hpp"

namespace {

using rmdo::test::fresh_dir;
using rmdo::test::run_rotormdo;

TEST(FlatPlateSa137, SlowTmrCaseConvergesAndMatchesTheTmrCodes) {
  const auto dir = fresh_dir("flatplate_sa_137");
  auto r = run_rotormdo("grid flat-plate --upstream 24 --plate 112 --normal 96 --wall-spacing 1e-6 --le-spacing 1e-3 "
                        "--name fp137 --output " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_rotormdo("flow " + std::string(RMDO_SOURCE_DIR) + "/cases/flatplate-sa/tmr-137x97.toml --set grid.file=" +
                   (dir / "fp137.ugrid").string() + " --set restart.every=0 --output " + (dir / "run").string());
  EXPECT_EQ(r.exit_code, 0) << r.output.substr(r.output.size() > 4000 ? r.output.size() - 4000 : 0);
  std::ifstream in(dir / "run" / "summary.json");
  const auto s = nlohmann::json::parse(in);
  // converged: ‖R‖₂ of all five equations 11 orders below its first-iteration value (the case's
  // residual_drop_orders). summary.json's residual.orders_dropped is not used: it is taken on
  // the density residual, which is round-off (1e-20) at this case's free-stream start.
  EXPECT_EQ(s["status"], "converged");
  EXPECT_LT(s["iterations"].get<int>(), 3000);
  const double cf = s["probes"]["cf_x097"].get<double>();
  const double cd = s["forces"]["CD"].get<double>();
  std::printf("flat plate 137x97 class: %d iterations, Cf(0.97) %.6f, CD %.6f\n", s["iterations"].get<int>(), cf, cd);
  EXPECT_NEAR(cf, 0.002705, 0.03 * 0.002705);
  EXPECT_NEAR(cd, 0.002852, 0.08 * 0.002852);
}

}  // namespace
