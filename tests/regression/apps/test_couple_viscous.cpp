// Viscous equations in `rotormdo couple --mode loose` in hover (issue 8 item 2): the hover CFD
// role is the steady rotating-frame solve, which has no moving no-slip walls (flow/flow_case.cpp
// refuses [motion] type = 'rotating-frame' with viscous equations for the same reason). Session
// 7 ran a laminar hover exchange before this refusal: the sliced and the flow's wall force
// agreed to 6.3e-16, but the friction part was zero to all printed digits (the walls held still
// in the absolute frame). The command now refuses viscous hover loose coupling with exit code 2
// naming [equations] type and --mode tight. ~2 s CPU (the refusal comes before any solve).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "unit/apps/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using rmdo::test::fresh_dir;
using rmdo::test::run_rotormdo;

const std::string src = RMDO_SOURCE_DIR;
const std::string tiny_case = src + "/cases/uh60a/hover-c9605-tiny.toml";

TEST(CoupleViscous, HoverLooseCouplingRefusesViscousEquations) {
  const auto grid_dir = fresh_dir("couple_viscous_grid");
  auto r = run_rotormdo("grid rotor " + src + "/cases/uh60a/rotor.toml --preset tiny --no-vtu --output " +
                        grid_dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_rotormdo("couple " + tiny_case + " --mode loose --output " + fresh_dir("couple_viscous").string() +
                   " --set grid.file=" + (grid_dir / "uh60a.lb8.ugrid").string() +
                   " --set equations.type=laminar --set freestream.reynolds=4.6e6 --set solver.method=point-implicit"
                   " --set coupling.cfd_limiter_solves=0");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("'euler' only"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--mode tight"), std::string::npos) << r.output;
}

}  // namespace
