// `rotormdo adjoint` with a [shape] section: gradients w.r.t. shape variables named as in the
// case file, the surface sensitivity field in sensitivity.vtu, and bad [shape] input refused
// with exit 2. The exactness of the shape gradients is checked against the complex step of the
// whole solver in verification.flow.ShapeAdjointNaca0012 (Slow) and unit.flow.GridSensitivity;
// here the twist gradient is checked against physics: pitching the airfoil nose up by θ about
// its quarter chord is, up to the discretisation, the same flow as raising α by θ; the sweep
// (a shift along the chord) moves the normal force's arm, the chord scale scales the flow.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "unit/apps/cli_runner.hpp"

using rmdo::test::fresh_dir;
using rmdo::test::run_rotormdo;

namespace {

std::filesystem::path write_case(const std::filesystem::path& dir, const std::string& shape) {
  const auto r = run_rotormdo("grid airfoil --naca 0012 --trailing-edge sharp --wall slip --first-spacing 4e-3 "
                              "--around 24 --layers 8 --name g --output " + dir.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto file = dir / "case.toml";
  std::ofstream out(file);
  out << "[grid]\nfile = \"g.ugrid\"\n[freestream]\nmach = 0.5\nalpha_deg = 1.25\n"
         "[solver]\niterations = 3000\nresidual_drop_orders = 11.0\nmethod = \"newton-krylov\"\n"
         "newton_switch_orders = 2.0\ngradient = \"green-gauss\"\n"
         "[[adjoint.function]]\nname = \"lift\"\ncoefficient = \"cl\"\n"
         "[[adjoint.function]]\nname = \"drag\"\ncoefficient = \"cd\"\n"
      << shape;
  return file;
}

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(CliAdjointShape, GradientsBySurfaceVariableNameAndSensitivityField) {
  const auto dir = fresh_dir("cli_adjoint_shape");
  const auto case_file = write_case(dir, "[[adjoint.function]]\nname = \"moment\"\ncoefficient = \"cm\"\n"
                                         "[shape]\ntype = \"section\"\npatch = \"airfoil\"\nbumps = 3\n"
                                         "chord = true\nsweep = true\n"
                                         "variables = \"shape:twist:1, shape:thickness:1:2, shape:camber:1:3, "
                                         "shape:chord:1, shape:sweep:1\"\n");
  const auto r = run_rotormdo("adjoint " + case_file.string() + " --output " + (dir / "adj").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("lift: d/dshape:twist:1"), std::string::npos) << r.output;
  const auto j = read_json(dir / "adj" / "summary.json");
  EXPECT_EQ(j["status"], "converged");
  EXPECT_EQ(j["adjoint"]["shape_variables"].get<int>(), 9);  // 1 twist, 3 + 3 bumps, chord, sweep
  for (const char* f : {"lift", "drag"})
    for (const char* v : {"shape:twist:1", "shape:thickness:1:2", "shape:camber:1:3", "shape:chord:1", "shape:sweep:1"})
      EXPECT_TRUE(j["gradient"][f].contains(v)) << f << " " << v;
  EXPECT_FALSE(j["gradient"]["lift"].contains("shape:camber:1:1"));  // not requested
  // Twist by θ about the quarter chord ≈ α + θ: the deformed grid differs from the rotated
  // free stream only by the discretisation (2.3 % on this 24×8 grid: measured, the bound has
  // margin), while a lost term (∂f/∂X, ψᵀ∂R/∂X or the elasticity transpose) is O(1).
  const double dtwist = j["gradient"]["lift"]["shape:twist:1"].get<double>();
  const double dalpha = j["gradient"]["lift"]["alpha_deg"].get<double>();
  EXPECT_NEAR(dtwist, dalpha, 0.05 * std::abs(dalpha)) << dtwist << " vs " << dalpha;
  // Sweep Δ (SH.11, a rigid shift along the chord; measured on this grid): the force stays,
  // dCL/dΔ = 5.6e-4 = 0.5 % of CL, and its moment arm about the fixed moment centre grows, so
  // dCM/dΔ = −(CL cos α + CD sin α) (the normal force; −0.113772 against −0.113744, 0.025 %).
  // Chord scale ε about the quarter chord: the Euler flow about the scaled airfoil is the same
  // flow scaled but for the far field and the deformed grid, so with the reference area fixed
  // dCL/dε ≈ CL (0.12424 against 0.11280: the 24×8 grid's 10 %, as the twist's 2.3 % above is).
  // A lost term (∂f/∂X, ψᵀ∂R/∂X or the elasticity transpose) is O(1) in either.
  const auto value = [&](const char* f) { return j["adjoint"]["functions"][f]["value"].get<double>(); };
  const double cl = value("lift"), cd = value("drag"), alpha = 1.25 * 3.14159265358979323846 / 180.0;
  const double cn = cl * std::cos(alpha) + cd * std::sin(alpha);
  EXPECT_LT(std::abs(j["gradient"]["lift"]["shape:sweep:1"].get<double>()), 0.02 * std::abs(cl));
  EXPECT_NEAR(j["gradient"]["moment"]["shape:sweep:1"].get<double>(), -cn, 0.005 * std::abs(cn));
  EXPECT_NEAR(j["gradient"]["lift"]["shape:chord:1"].get<double>(), cl, 0.15 * std::abs(cl));
  // Camber near the trailing edge raises the lift.
  EXPECT_GT(j["gradient"]["lift"]["shape:camber:1:3"].get<double>(), 0.0);
  // The surface sensitivity field.
  std::ifstream vtu(dir / "adj" / "sensitivity.vtu");
  ASSERT_TRUE(vtu.good());
  std::stringstream text;
  text << vtu.rdbuf();
  for (const char* name : {"dlift_dX", "dlift_dn", "ddrag_dX", "ddrag_dn"})
    EXPECT_NE(text.str().find(std::string("Name=\"") + name + "\""), std::string::npos) << name;
}

TEST(CliAdjointShape, BadShapeInputExitsTwoNamingTheKey) {
  const auto dir = fresh_dir("cli_adjoint_shape_bad");
  const auto case_file = write_case(dir, "[shape]\ntype = \"section\"\nvariables = \"shape:bump:9\"\n");
  const auto r = run_rotormdo("adjoint " + case_file.string() + " --output " + (dir / "adj").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("shape:bump:9"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("case.toml"), std::string::npos) << r.output;
  const auto r2 = run_rotormdo("adjoint " + case_file.string() + " --set shape.variables=all --set shape.patch=wing" +
                               " --output " + (dir / "adj2").string());
  EXPECT_EQ(r2.exit_code, 2) << r2.output;
  EXPECT_NE(r2.output.find("wing"), std::string::npos) << r2.output;
}
