// `rotormdo adjoint cases/naca0012-euler/m0.50-a0.00.toml` as the issue names it: the case file
// declares CL, CD and CM, whose gradients w.r.t. alpha_deg and mach come back in summary.json
// under their case-file names, and the run writes the adjoint residual history
// (adjoint_history.csv). On a mirror-symmetric O-grid (`grid airfoil --mirrored-split`) at
// alpha = 0 the symmetry fixes what the derivatives must be: CL = CM = 0 and dCL/dM = dCM/dM = 0
// (the flow is symmetric at every Mach), dCD/dalpha = 0 (CD is even in alpha), to the solves'
// round-off; dCL/dalpha near thin-airfoil theory with Prandtl-Glauert, 2 pi / sqrt(1 - M^2) =
// 0.1267 per degree.
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "unit/apps/cli_runner.hpp"

using rmdo::test::fresh_dir;
using rmdo::test::run_rotormdo;

TEST(CliAdjointCaseFile, NacaAlphaZeroCaseGivesSymmetricGradientsAndTheAdjointHistory) {
  const auto dir = fresh_dir("cli_adjoint_case_file");
  const auto g = run_rotormdo("grid airfoil --naca 0012 --trailing-edge sharp --wall slip --first-spacing 4e-3 "
                              "--around 32 --layers 12 --mirrored-split --name g --output " + dir.string());
  ASSERT_EQ(g.exit_code, 0) << g.output;
  const std::string case_file = std::string(RMDO_SOURCE_DIR) + "/cases/naca0012-euler/m0.50-a0.00.toml";
  const auto r = run_rotormdo("adjoint " + case_file + " --set grid.file=" + (dir / "g.ugrid").string() +
                              " --set solver.method=newton-krylov --output " + (dir / "adj").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(dir / "adj" / "summary.json");
  const auto j = nlohmann::json::parse(in);
  const auto& grad = j["gradient"];
  for (const char* f : {"cl", "cd", "cm"})
    for (const char* v : {"alpha_deg", "mach"}) {
      ASSERT_TRUE(grad.contains(f) && grad[f].contains(v)) << f << "/" << v << " missing: " << grad.dump();
      EXPECT_TRUE(std::isfinite(grad[f][v].get<double>())) << f << "/" << v;
    }
  const double dcl_da = grad["cl"]["alpha_deg"].get<double>();
  std::printf("dCL/dalpha %.10e /deg, dCL/dM %.3e, dCD/dalpha %.3e, dCD/dM %.6e, dCM/dalpha %.6e, dCM/dM %.3e\n",
              dcl_da, grad["cl"]["mach"].get<double>(), grad["cd"]["alpha_deg"].get<double>(),
              grad["cd"]["mach"].get<double>(), grad["cm"]["alpha_deg"].get<double>(), grad["cm"]["mach"].get<double>());
  // The coarse grid's slope: within 20 % of the linear theory (the 64x24 and 128x48 grids give
  // 7.97 and 8.0 per radian against 7.26, docs/verification.md "Flow adjoint").
  EXPECT_NEAR(dcl_da, 0.1267, 0.2 * 0.1267);
  // Symmetry: the 10-order adjoint and the round-off state leave ~1e-12 of the slope.
  EXPECT_LT(std::abs(j["forces"]["CL"].get<double>()), 1e-10);
  EXPECT_LT(std::abs(grad["cl"]["mach"].get<double>()), 1e-8 * dcl_da);
  EXPECT_LT(std::abs(grad["cm"]["mach"].get<double>()), 1e-8 * dcl_da);
  EXPECT_LT(std::abs(grad["cd"]["alpha_deg"].get<double>()), 1e-8 * dcl_da);
  EXPECT_LT(grad["cm"]["alpha_deg"].get<double>(), 0.0);  // about the quarter chord: nose down, small
  EXPECT_GT(grad["cd"]["mach"].get<double>(), -1e-2);

  // The adjoint residual history: every function's residual falls from its first iteration's
  // by most of the 10 orders the solve reaches ([adjoint] residual_drop_orders default; the
  // history starts after iteration 1, whose drop is not in it).
  EXPECT_EQ(j["adjoint"]["history_file"], "adjoint_history.csv");
  std::ifstream h(dir / "adj" / "adjoint_history.csv");
  ASSERT_TRUE(h.good());
  std::string line;
  std::getline(h, line);
  EXPECT_EQ(line, "function,iteration,residual_l2,orders");
  std::map<std::string, int> rows;
  std::map<std::string, double> last_orders;
  while (std::getline(h, line)) {
    std::stringstream ss(line);
    std::string name, it, res, orders;
    std::getline(ss, name, ',');
    std::getline(ss, it, ',');
    std::getline(ss, res, ',');
    std::getline(ss, orders, ',');
    ++rows[name];
    last_orders[name] = std::stod(orders);
  }
  for (const char* f : {"cl", "cd", "cm"}) {
    EXPECT_GT(rows[f], 10) << f;
    EXPECT_GE(j["adjoint"]["functions"][f]["orders_dropped"].get<double>(), 10.0 - 1e-6) << f;
    EXPECT_GE(last_orders[f], 8.0) << f;
    EXPECT_LE(last_orders[f], j["adjoint"]["functions"][f]["orders_dropped"].get<double>() + 0.5) << f;
  }
}
