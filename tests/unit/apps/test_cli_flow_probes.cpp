// `rotormdo flow` skin-friction probes ([[output.probe]] quantity cf_x|cf_y|cf_z): the TMR flat
// plate case file (cases/flatplate-sa/tmr-137x97.toml, probe cf_x097 at x = 0.97) on a small
// grid for a few iterations: the probe is the surface table's cf_x at the plate node nearest
// to its location; an Euler case with such a probe is refused before the run, naming the case
// file's line (exit 2).
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "unit/apps/cli_runner.hpp"

using rmdo::test::fresh_dir;
using rmdo::test::run_rotormdo;

namespace {

const std::string plate_case = std::string(RMDO_SOURCE_DIR) + "/cases/flatplate-sa/tmr-137x97.toml";

std::filesystem::path make_plate(const std::filesystem::path& dir) {
  const auto r = run_rotormdo("grid flat-plate --upstream 4 --plate 16 --normal 12 --wall-spacing 1e-4 --le-spacing 1e-2 "
                              "--name p --output " + dir.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return dir / "p.ugrid";
}

}  // namespace

TEST(CliFlowProbes, SkinFrictionProbeIsTheNearestPlateNodesSurfaceValue) {
  const auto dir = fresh_dir("cli_flow_probes");
  const auto grid = make_plate(dir);
  const auto r = run_rotormdo("flow " + plate_case + " --set grid.file=" + grid.string() +
                              " --set solver.iterations=8 --output " + (dir / "run").string());
  ASSERT_EQ(r.exit_code, 1) << r.output;  // the iteration limit
  std::ifstream in(dir / "run" / "summary.json");
  const auto s = nlohmann::json::parse(in);
  ASSERT_TRUE(s["probes"].contains("cf_x097")) << s.dump();
  const double probe = s["probes"]["cf_x097"].get<double>();

  // The surface table's row nearest to (0.97, 0, 0).
  std::ifstream csv(dir / "run" / "surface_plate.csv");
  std::string row;
  std::getline(csv, row);
  ASSERT_EQ(row, "node,x,y,z,cp,cf_x,cf_y,cf_z,y_plus");
  double best = std::numeric_limits<double>::infinity(), cf_best = 0.0, cfz_best = 0.0;
  int rows = 0;
  while (std::getline(csv, row)) {
    std::stringstream ss(row);
    std::string cell;
    double v[9];
    for (double& x : v) {
      std::getline(ss, cell, ',');
      x = std::stod(cell);
    }
    const double d = std::hypot(v[1] - 0.97, v[2], v[3]);
    if (d < best) {
      best = d;
      cf_best = v[5];
      cfz_best = v[7];
    }
    ++rows;
  }
  EXPECT_EQ(rows, 2 * 17);  // plate nodes on both y planes
  // The table prints 12 significant digits of the same double.
  EXPECT_NEAR(probe, cf_best, 1e-11 * std::abs(cf_best));
  // After 8 iterations the boundary layer has started: downstream shear, cf_x > 0 and ≫ |cf_z|.
  EXPECT_GT(probe, 0.0);
  EXPECT_GT(probe, 10.0 * std::abs(cfz_best));
}

TEST(CliFlowProbes, SkinFrictionProbeOfAnInviscidRunIsRefusedNamingTheLine) {
  const auto dir = fresh_dir("cli_flow_probes_bad");
  const auto grid = make_plate(dir);
  const auto file = dir / "euler.toml";
  std::ofstream(file) << "[grid]\nfile = \"" << grid.string() << "\"\n"  // 1-2
                      << "[freestream]\nmach = 0.2\n"                      // 3-4
                      << "[equations]\ntype = \"euler\"\n"                 // 5-6
                      << "[[output.probe]]\n"                              // 7
                      << "name = \"cf1\"\nquantity = \"cf_x\"\nlocation = [0.97, 0.0, 0.0]\n";
  const auto r = run_rotormdo("flow " + file.string() + " --output " + (dir / "run").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("euler.toml:7: [[output.probe]] quantity 'cf_x' (skin friction) needs a steady viscous run"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "run" / "summary.json"));
}
