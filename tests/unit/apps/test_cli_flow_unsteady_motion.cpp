// `rotormdo flow` unsteady runs with prescribed motion, run as a user runs them: the AGARD CT5
// pitching case on a coarse grid and few steps (loops.csv, lift/moment loop PNGs, the Pitch
// column, window averages, VTK snapshots with their .pvd series, subiterations.csv), restart
// continuation through the command line (bit-identical summary), the rotor motion on the tiny
// Caradonna-Tung grid, and bad [motion] input refused with exit 2 naming the key.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "unit/apps/cli_runner.hpp"

using rmdo::test::fresh_dir;
using rmdo::test::run_rotormdo;

namespace {

const std::string ct5 = std::string(RMDO_SOURCE_DIR) + "/cases/agard-ct5/ct5.toml";

std::filesystem::path coarse_airfoil(const std::filesystem::path& dir) {
  const auto r = run_rotormdo("grid airfoil --naca 0012 --trailing-edge sharp --wall slip --first-spacing 2e-3 "
                              "--around 48 --layers 16 --name g --output " + dir.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return dir / "g.ugrid";
}

std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

nlohmann::json summary(const std::filesystem::path& run) {
  std::ifstream in(run / "summary.json");
  return nlohmann::json::parse(in);
}

// 12 steps of a 24-step cycle, 6 sub-iterations: the first half cycle of CT5 (seconds).
std::string ct5_args(const std::filesystem::path& grid) {
  return "flow " + ct5 + " --set grid.file=" + grid.string() +
         " --set time.steps=12 --set time.step_nondimensional=2.12993955 --set time.subiterations=6"
         " --set time.window_first=7 --set time.window_last=0 --set restart.every=0";
}

}  // namespace

TEST(CliFlowUnsteadyMotion, Ct5PitchingWritesLoopsWindowAndSnapshots) {
  const auto dir = fresh_dir("cli_unsteady_ct5");
  const auto grid = coarse_airfoil(dir);
  const auto run = dir / "run";
  const auto r = run_rotormdo(ct5_args(grid) + " --set output.vtk=true --set output.vtk_every=6"
                              " --set time.subiteration_history=true --output " + run.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("pitch-plunge"), std::string::npos) << r.output;

  const auto rows = read_csv(run / "history.csv");
  ASSERT_EQ(rows.size(), 13u);
  ASSERT_EQ(rows[0].at(2), "Pitch[deg]");
  // α(t) = 2.51° sin(ω t), ω* = 2 k M = 0.122914: a quarter cycle after 6 steps (t* = 12.78).
  const double omega = 2.0 * 0.0814 * 0.755;
  for (std::size_t n = 1; n < rows.size(); ++n) {
    const double t = std::stod(rows[n].at(1));
    EXPECT_NEAR(std::stod(rows[n].at(2)), 2.51 * std::sin(omega * t), 1e-9) << "step " << n;
  }
  EXPECT_NEAR(std::stod(rows[6].at(2)), 2.51, 1e-6);  // the quarter-cycle peak
  // Lift follows the pitch: positive and near its peak when α is largest (quasi-steady slope
  // 2π/β ≈ 9.6 /rad gives ~0.4 at 2.5°; the unsteady lag and the shock make it smaller, never
  // negative).
  const std::size_t cl = 7;
  ASSERT_EQ(rows[0].at(cl), "CL");
  EXPECT_GT(std::stod(rows[6].at(cl)), 0.1);
  EXPECT_LT(std::stod(rows[6].at(cl)), 0.6);
  EXPECT_LT(std::stod(rows[12].at(cl)), std::stod(rows[6].at(cl)));  // α back to 0 at step 12

  // Window averages over steps 7..12 equal the mean of the history's CL column.
  const auto j = summary(run);
  EXPECT_EQ(j["window"]["first_step"].get<int>(), 7);
  EXPECT_EQ(j["window"]["last_step"].get<int>(), 12);
  EXPECT_EQ(j["window"]["steps"].get<int>(), 6);
  double mean = 0.0;
  for (std::size_t n = 7; n <= 12; ++n) mean += std::stod(rows[n].at(cl)) / 6.0;
  EXPECT_NEAR(j["window"]["averages"]["CL"].get<double>(), mean, 1e-9);

  // Loops over the window, and their plots.
  const auto loops = read_csv(run / "loops.csv");
  ASSERT_EQ(loops.size(), 7u);
  EXPECT_EQ(loops[0].at(2), "alpha_deg");
  EXPECT_NEAR(std::stod(loops[1].at(2)), 0.016 + std::stod(rows[7].at(2)), 1e-9);
  EXPECT_TRUE(rmdo::test::is_png_file(run / "lift_loop.png"));
  EXPECT_TRUE(rmdo::test::is_png_file(run / "moment_loop.png"));

  // Snapshots at steps 6 and 12 and the series that lists them.
  EXPECT_TRUE(std::filesystem::exists(run / "fields" / "step_000006" / "fields.vtu"));
  EXPECT_TRUE(std::filesystem::exists(run / "fields" / "step_000012" / "fields.vtu"));
  std::ifstream pvd(run / "fields.pvd");
  const std::string series((std::istreambuf_iterator<char>(pvd)), std::istreambuf_iterator<char>());
  EXPECT_NE(series.find("fields/step_000006/fields.vtu"), std::string::npos) << series;
  EXPECT_NE(series.find("fields/step_000012/fields.vtu"), std::string::npos) << series;

  // One sub-iteration row each, numbered within its step.
  const auto sub = read_csv(run / "subiterations.csv");
  long total = 0;
  for (std::size_t n = 1; n < rows.size(); ++n) total += std::stol(rows[n].at(3));
  EXPECT_EQ(static_cast<long>(sub.size()) - 1, total);
  EXPECT_EQ(sub[1].at(1), "1");
}

TEST(CliFlowUnsteadyMotion, RestartContinuationGivesTheUninterruptedSummary) {
  const auto dir = fresh_dir("cli_unsteady_restart");
  const auto grid = coarse_airfoil(dir);
  const auto whole = dir / "whole", first = dir / "first", second = dir / "second";
  ASSERT_EQ(run_rotormdo(ct5_args(grid) + " --output " + whole.string()).exit_code, 0);
  auto r = run_rotormdo(ct5_args(grid) + " --set time.steps=5 --output " + first.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(std::filesystem::exists(first / "restart.h5"));
  r = run_rotormdo(ct5_args(grid) + " --set restart.read=" + (first / "restart.h5").string() + " --output " +
                   second.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("continuing from"), std::string::npos) << r.output;
  const auto a = summary(whole), b = summary(second);
  EXPECT_EQ(b["time_steps"].get<int>(), 12);
  for (const char* k : {"CL", "CD", "CM"}) {
    EXPECT_EQ(a["forces"][k].get<double>(), b["forces"][k].get<double>()) << k;  // bitwise
    EXPECT_EQ(a["window"]["averages"][k].get<double>(), b["window"]["averages"][k].get<double>()) << k;
  }
  EXPECT_EQ(read_csv(second / "history.csv").size(), 8u);  // steps 6..12 only
}

TEST(CliFlowUnsteadyMotion, RotorArticulationOnTheTinyRotorGrid) {
  const auto dir = fresh_dir("cli_unsteady_rotor");
  auto r = run_rotormdo("grid rotor " + std::string(RMDO_SOURCE_DIR) +
                        "/cases/caradonna-tung/rotor.toml --preset tiny --output " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::filesystem::path grid;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".ugrid") grid = e.path();
  ASSERT_FALSE(grid.empty());
  const std::string base = "flow " + std::string(RMDO_SOURCE_DIR) + "/cases/naca0012-euler/m0.50-a1.25.toml" +
                           " --set grid.file=" + grid.string() +
                           " --set freestream.mach=0.1 --set rotor.tip_mach=0.439 --set rotor.n_blades=2"
                           " --set rotor.radius=1.143 --set time.steps=2 --set time.step_deg=2 --set time.subiterations=2"
                           // the blunt trailing-edge base of the tiny grid needs the limiter (as the hover case)
                           " --set solver.cfl_start=2 --set solver.limiter=van-albada";
  r = run_rotormdo(base + " --set motion.type=rotor --set motion.pitch_deg=[1.0,2.0,-1.0]"
                          " --set motion.flap_deg=[0.5,0.0,1.0] --output " + (dir / "run").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = read_csv(dir / "run" / "history.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].at(2), "Psi[deg]");
  EXPECT_NEAR(std::stod(rows[2].at(2)), 4.0, 1e-9);
  // [rotor] tip_mach makes every step report the rotor coefficients, in the history and in
  // summary.json (last step and window average).
  const auto& header = rows[0];
  const auto ct_col = std::find(header.begin(), header.end(), "CT");
  ASSERT_NE(ct_col, header.end());
  const double ct_last = std::stod(rows[2].at(static_cast<std::size_t>(ct_col - header.begin())));
  EXPECT_TRUE(std::isfinite(ct_last));
  EXPECT_NE(ct_last, 0.0);
  const auto summary = nlohmann::json::parse(std::ifstream(dir / "run" / "summary.json"));
  EXPECT_NEAR(summary.at("forces").at("CT").get<double>(), ct_last, 1e-9 * std::abs(ct_last));  // CSV digits
  EXPECT_TRUE(summary.at("window").at("averages").contains("CT"));
  // The rigid blade regions (U.17–U.19): the same blade surfaces, the grid around them moved
  // with each blade's rigid part; the loads change only through the volume grid (measured
  // 2.2e-4 relative in CT here), a negative region size is refused naming the key.
  r = run_rotormdo(base + " --set motion.type=rotor --set motion.pitch_deg=[1.0,2.0,-1.0]"
                          " --set motion.flap_deg=[0.5,0.0,1.0] --set motion.rigid_blade_region=true --output " +
                   (dir / "rigid").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rigid = nlohmann::json::parse(std::ifstream(dir / "rigid" / "summary.json"));
  const double ct_rigid = rigid.at("forces").at("CT").get<double>();
  std::printf("CT elasticity alone %.8e, rigid blade regions %.8e\n", ct_last, ct_rigid);
  EXPECT_NE(ct_rigid, ct_last);  // the option reaches the grid motion
  EXPECT_NEAR(ct_rigid, ct_last, 1e-2 * std::abs(ct_last));
  r = run_rotormdo(base + " --set motion.type=rotor --set motion.rigid_blade_region=true"
                          " --set motion.rigid_blade_distance=-1 --output " + (dir / "bad").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("rigid_blade_distance"), std::string::npos) << r.output;
}

TEST(CliFlowUnsteadyMotion, BadMotionInputExitsTwoNamingTheKey) {
  const auto dir = fresh_dir("cli_unsteady_motion_bad");
  const std::string base = "flow " + ct5 + " --output " + dir.string();
  auto r = run_rotormdo(base + " --set motion.reduced_frequency=0");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("reduced_frequency"), std::string::npos) << r.output;
  r = run_rotormdo(base + " --set motion.type=table");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("table_file"), std::string::npos) << r.output;
  r = run_rotormdo(base + " --set motion.type=table --set motion.table_file=missing.csv");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("missing.csv"), std::string::npos) << r.output;
  r = run_rotormdo(base + " --set motion.type=rotor");  // no [rotor] tip_mach
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("tip_mach"), std::string::npos) << r.output;
  r = run_rotormdo(base + " --set time.window_first=10 --set time.window_last=5");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("window_last"), std::string::npos) << r.output;
}
