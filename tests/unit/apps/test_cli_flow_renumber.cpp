// `rotormdo flow` with [grid] renumber = "rcm" (reverse Cuthill–McKee node order, grids/reorder.hpp,
// applied by flow::read_flow_grid): the same converged coefficients and the same surface Cp as the
// file's numbering, and a refusal of an unknown numbering (exit 2, naming the key).
#include <algorithm>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "unit/apps/cli_runner.hpp"

using rmdo::test::fresh_dir;
using rmdo::test::run_rotormdo;

namespace {

const std::string case_file = std::string(RMDO_SOURCE_DIR) + "/cases/naca0012-euler/m0.50-a1.25.toml";
const std::string solver = " --set solver.method=newton-krylov --set solver.preconditioner=ilu0"
                           " --set solver.linear_iterations=10 --set solver.cfl_max=1000"
                           " --set solver.ramp_iterations=20 --set solver.residual_drop_orders=10"
                           " --set solver.iterations=200";

nlohmann::json summary(const std::filesystem::path& run) {
  std::ifstream in(run / "summary.json");
  return nlohmann::json::parse(in);
}

// The surface table's rows without their node column (x, y, z, cp), sorted: the renumbered grid
// numbers (and lists) its wall nodes otherwise.
std::vector<std::vector<double>> surface_rows(const std::filesystem::path& run) {
  std::ifstream in(run / "surface_airfoil.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) row.push_back(std::stod(cell));
    row.erase(row.begin());
    rows.push_back(row);
  }
  std::sort(rows.begin(), rows.end());
  return rows;
}

}  // namespace

TEST(CliFlowRenumber, ReverseCuthillMcKeeGivesTheSameSolution) {
  const auto dir = fresh_dir("cli_flow_renumber");
  auto r = run_rotormdo("grid airfoil --naca 0012 --trailing-edge sharp --wall slip --first-spacing 2e-3 "
                        "--around 32 --layers 12 --name g --output " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string base = "flow " + case_file + " --set grid.file=" + (dir / "g.ugrid").string() + solver;
  r = run_rotormdo(base + " --output " + (dir / "file").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_rotormdo(base + " --set grid.renumber=rcm --output " + (dir / "rcm").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto a = summary(dir / "file"), b = summary(dir / "rcm");
  EXPECT_EQ(a["status"], "converged");
  EXPECT_EQ(b["status"], "converged");
  EXPECT_EQ(a["grid"]["nodes"].get<long>(), b["grid"]["nodes"].get<long>());
  // The same discrete problem 10 orders down; only the ILU(0) preconditioner (its ordering) and
  // the summation order differ, so the coefficients (O(0.1)) agree to the convergence level.
  for (const char* k : {"CL", "CD", "CM"})
    EXPECT_NEAR(b["forces"][k].get<double>(), a["forces"][k].get<double>(), 1e-9) << k;
  const auto sa = surface_rows(dir / "file"), sb = surface_rows(dir / "rcm");
  ASSERT_EQ(sa.size(), sb.size());
  ASSERT_FALSE(sa.empty());
  for (std::size_t i = 0; i < sa.size(); ++i) {
    ASSERT_EQ(sa[i].size(), sb[i].size());
    for (std::size_t c = 0; c < sa[i].size(); ++c) EXPECT_NEAR(sb[i][c], sa[i][c], 1e-8) << "row " << i << " col " << c;
  }
}

TEST(CliFlowRenumber, UnknownNumberingIsRefused) {
  const auto dir = fresh_dir("cli_flow_renumber_bad");
  const auto r = run_rotormdo("flow " + case_file + " --set grid.renumber=metis --output " + dir.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("renumber"), std::string::npos) << r.output;
}
