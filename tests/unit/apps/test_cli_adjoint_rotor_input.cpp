// `rotormdo adjoint` on a rotating-frame hover case (apps/cmd_adjoint_rotor.cpp): the input it
// refuses with exit 2, naming the file and key, before any flow is solved — a force coefficient
// among the rotor functions (before the grid is read), a [shape] patch the grid does not have.
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "unit/apps/cli_runner.hpp"

using rmdo::test::fresh_dir;
using rmdo::test::run_rotormdo;

namespace {

const std::string adjoint_case = std::string(RMDO_SOURCE_DIR) + "/cases/caradonna-tung/theta08-mtip0.439-adjoint.toml";
const std::string shape_case =
    std::string(RMDO_SOURCE_DIR) + "/cases/caradonna-tung/theta08-mtip0.439-shape-adjoint.toml";

}  // namespace

TEST(CliAdjointRotor, RefusesForceCoefficientsAndAnUnknownShapePatch) {
  const auto dir = fresh_dir("cli_adjoint_rotor_bad");
  // A force coefficient is not a rotor function: exit 2 naming the file and line (before any
  // grid is read).
  const auto bad = dir / "cl.toml";
  {
    std::ifstream src(adjoint_case);
    std::ofstream out(bad);
    for (std::string line; std::getline(src, line);)
      out << (line == "coefficient = \"ct\"" ? std::string("coefficient = \"cl\"") : line) << "\n";
  }
  auto r = run_rotormdo("adjoint " + bad.string() + " --set grid.file=/nonexistent.lb8.ugrid --output " +
                        (dir / "a").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown rotor coefficient 'cl'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cl.toml:"), std::string::npos) << r.output;
  // A [shape] patch the grid does not have: exit 2 naming [shape] and the patch, before the
  // primal runs (the blade parameterisation is set up first).
  const auto grid = dir / "grid";
  const auto g = run_rotormdo("grid rotor " + std::string(RMDO_SOURCE_DIR) +
                              "/cases/caradonna-tung/rotor.toml --preset tiny --output " + grid.string());
  ASSERT_EQ(g.exit_code, 0) << g.output;
  r = run_rotormdo("adjoint " + shape_case + " --set grid.file=" + (grid / "caradonna-tung.lb8.ugrid").string() +
                   " --set shape.patch=blade7 --output " + (dir / "b").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("[shape]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("blade7"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("primal:"), std::string::npos) << r.output;
}
