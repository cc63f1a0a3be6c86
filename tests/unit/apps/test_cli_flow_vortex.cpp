// `rotormdo flow` / `rotormdo adjoint` with the far-field point-vortex correction ([boundary]
// farfield_vortex, flow/farfield_vortex.hpp): the refusals
// (exit 2, naming the key or the grid). The classic 20- against 100-chord check is
// unit.flow.FarfieldVortex.ShortFarfieldWithTheCorrectionGivesTheLiftOfALongOne.
#include <gtest/gtest.h>

#include "unit/apps/cli_runner.hpp"

using rmdo::test::fresh_dir;
using rmdo::test::run_rotormdo;

namespace {

const std::string case_file = std::string(RMDO_SOURCE_DIR) + "/cases/naca0012-euler/m0.50-a1.25.toml";
}  // namespace

TEST(CliFlowVortex, RefusesWhatItDoesNotCoverNamingTheKey) {
  const auto dir = fresh_dir("cli_flow_vortex_bad");
  auto r = run_rotormdo("grid airfoil --naca 0012 --around 16 --layers 4 --name g --output " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string base = case_file + " --set grid.file=" + (dir / "g.ugrid").string() +
                           " --set boundary.farfield_vortex=true --output " + (dir / "run").string();
  // The adjoint would linearise with Γ held fixed: refused.
  r = run_rotormdo("adjoint " + base);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("boundary.farfield_vortex"), std::string::npos) << r.output;
  // Sideslip, a supersonic free stream: no 2-D subsonic vortex.
  r = run_rotormdo("flow " + base + " --set freestream.beta_deg=2");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("boundary.farfield_vortex"), std::string::npos) << r.output;
  r = run_rotormdo("flow " + base + " --set freestream.mach=1.2");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("subsonic"), std::string::npos) << r.output;
  // A 3-D grid is no one-layer extrusion.
  r = run_rotormdo("grid box --cells 3 3 3 --elements prism --name b --output " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_rotormdo("flow " + case_file + " --set grid.file=" + (dir / "b.ugrid").string() +
                   " --set boundary.farfield_vortex=true --output " + (dir / "box").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("one-layer extrusion"), std::string::npos) << r.output;
}
