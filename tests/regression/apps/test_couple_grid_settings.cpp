// `[motion] stiffness` and `deformation_tolerance` (the grid deformation's elasticity settings)
// reach the grid motion of every `rotormdo couple` role (apps/couple_case.cpp,
// CouplingCase::deformation; issue 8). Before, only a `[motion] type = "rotor"` flow case read
// them, so the hover CFD role and the tight role's own RotorGridMotion of a case without [motion]
// deformed the grid with the defaults (volume stiffness, 1e-6) whatever the case said.
// The tight runs are 1 step of 30 deg with 2 sub-iterations (~1 s CPU each); the hover loose run
// is one exchange with 2 flow iterations (~10 s CPU, mostly the CA-alone trim).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/run_summary.hpp"
#include "regression/apps/couple_cli_support.hpp"
#include "unit/apps/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using rmdo::test::fresh_dir;
using rmdo::test::run_rotormdo;

const std::string src = RMDO_SOURCE_DIR;
const std::string tiny_case = src + "/cases/uh60a/hover-c9605-tiny.toml";

using Csv = rmdo::test::NumericCsv;
using rmdo::test::read_numeric_csv;

const fs::path& tiny_grid() {
  static const fs::path grid = rmdo::test::generate_tiny_uh60a_grid("couple_grid_settings_grid");
  return grid;
}

// One tight step; returns history.csv.
Csv tight_step(const std::string& name, const std::string& extra) {
  const auto out = fresh_dir(name);
  const auto r = run_rotormdo("couple " + tiny_case + " --mode tight --output " + out.string() + " --set grid.file=" +
                              tiny_grid().string() +
                              " --set time.steps=1 --set time.step_deg=30 --set time.subiterations=2 " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return read_numeric_csv(out / "history.csv");
}

TEST(CoupleGridSettings, TightRoleDeformsWithTheCasesToleranceAndStiffness) {
  const auto loose = tight_step("couple_grid_tight_tol_loose", "--set motion.deformation_tolerance=1e-2");
  const auto tight = tight_step("couple_grid_tight_tol_tight", "--set motion.deformation_tolerance=1e-10");
  const auto uniform = tight_step("couple_grid_tight_uniform",
                                  "--set motion.deformation_tolerance=1e-10 --set motion.stiffness=uniform");
  ASSERT_EQ(loose.rows.size(), 2u);  // levels 0, 1
  ASSERT_EQ(tight.rows.size(), 2u);
  ASSERT_EQ(uniform.rows.size(), 2u);
  // Measured 6 against 79 GMRES iterations (ILU(0)); 8 orders more of the elasticity residual
  // cannot come for free, so a tolerance that did not reach the solve would give equal counts.
  EXPECT_LT(loose.at(1, "DeformIt"), 0.5 * tight.at(1, "DeformIt"));
  EXPECT_GT(loose.at(1, "DeformIt"), 0.0);
  // Another modulus is another operator: another iteration count, and another grid near the
  // blades (the loads change, by little).
  EXPECT_NE(uniform.at(1, "DeformIt"), tight.at(1, "DeformIt"));
  EXPECT_NE(uniform.at(1, "CT"), tight.at(1, "CT"));
  EXPECT_NEAR(uniform.at(1, "CT"), tight.at(1, "CT"), 0.05 * std::abs(tight.at(1, "CT")));
}

TEST(CoupleGridSettings, HoverRoleDeformsWithTheCasesTolerance) {
  // One exchange, two flow iterations: the point is the grid of that exchange, not the flow.
  const auto out = fresh_dir("couple_grid_hover_tol");
  const auto r = run_rotormdo("couple " + tiny_case + " --mode loose --output " + out.string() + " --set grid.file=" +
                              tiny_grid().string() +
                              " --set coupling.max_iterations=1 --set coupling.cfd_iterations_first=2"
                              " --set motion.deformation_tolerance=1e-2");
  ASSERT_NE(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("exchange 1: grid deformation"), std::string::npos) << r.output;
  const auto g = read_numeric_csv(out / "grid_history.csv");
  ASSERT_EQ(g.rows.size(), 1u) << "one row per exchange";
  EXPECT_EQ(g.at(0, "CoupIt"), 1.0);
  // With the default 1e-6 the solve would go on below 1e-6; with the case's 1e-2 it stops
  // between the two (measured 9.4e-3 after 6 iterations).
  EXPECT_LE(g.at(0, "Deform_rel_residual"), 1e-2);
  EXPECT_GT(g.at(0, "Deform_rel_residual"), 1e-4);
  EXPECT_GT(g.at(0, "Deform_iters"), 0.0);
  // The CA-alone motion (theta0 8.7 deg, the blade's elastic flap and twist) deforms the cells
  // near the blades, none inverted (measured 0.880).
  EXPECT_GT(g.at(0, "min_volume_ratio"), 0.5);
  EXPECT_LT(g.at(0, "min_volume_ratio"), 1.0);
  const auto s = rmdo::read_summary(out / "summary.json");
  EXPECT_EQ(s.probes.at("deformation_iterations"), g.at(0, "Deform_iters"));
  EXPECT_NEAR(s.probes.at("min_volume_ratio"), g.at(0, "min_volume_ratio"), 1e-9);  // CSV and JSON print digits
}

// A CA-alone trim that misses its tolerance (one trim iteration allowed) stops the run before any
// CFD solve: exit 1, summary status failed with the trim's probes, no airloads and no CFD forces,
// and the terminal says that the trim failed. Before, the airloads output threw on the empty CFD
// table ("CFD table 1x0") and the run ended with exit 2 as if the input were bad.
TEST(CoupleGridSettings, FailedCaAloneTrimReportsTheTrimWithoutAirloads) {
  const auto out = fresh_dir("couple_failed_trim0");
  const auto r = run_rotormdo("couple " + tiny_case + " --mode loose --output " + out.string() + " --set grid.file=" +
                              tiny_grid().string() + " --set coupling.trim_iterations=1");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("the CA TRIM of iteration 0 failed"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no CFD solve ran"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "airloads.csv"));
  const auto s = rmdo::read_summary(out / "summary.json");
  EXPECT_EQ(s.status, rmdo::RunStatus::failed);
  EXPECT_EQ(s.probes.at("trim_failed_iteration"), 0.0);
  EXPECT_GT(s.probes.at("trim_residual"), 0.0);
  EXPECT_EQ(s.forces.count("CT"), 0u);
  EXPECT_EQ(s.forces.count("CA_CT"), 1u);
}

}  // namespace
