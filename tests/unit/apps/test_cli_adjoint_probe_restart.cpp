// `rotormdo adjoint` with probe output functions ([[adjoint.function]] coefficient = 'probe',
// probe = an [[output.probe]] name) and [restart] read = a `rotormdo flow` restart: the probe
// function's value is the flow run's probe value, the restarted adjoint's gradients equal the
// from-scratch ones (1e-10) with fewer primal iterations, and the refusals (exit 2, naming the
// key): a restart of another free stream or another grid, a restart on a rotating-frame case,
// an undeclared probe, a probe quantity
// the adjoint does not differentiate, a probe key without coefficient = 'probe'.
#include <cmath>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "unit/apps/cli_runner.hpp"

using rmdo::test::fresh_dir;
using rmdo::test::run_rotormdo;

namespace {

const char* const grid_options =
    "grid airfoil --naca 0012 --trailing-edge sharp --wall slip --first-spacing 4e-3 --around 24 --layers 8 ";

std::string case_text(const std::string& grid, const std::string& extra) {
  return "[grid]\nfile = \"" + grid + "\"\n[freestream]\nmach = 0.5\nalpha_deg = 1.25\n"
         "[solver]\niterations = 3000\nresidual_drop_orders = 11.0\nmethod = \"newton-krylov\"\n"
         "newton_switch_orders = 2.0\n"
         "[[output.probe]]\nname = \"le\"\nquantity = \"cp\"\nlocation = [0.0, 0.0, 0.0]\n"
         "[[output.probe]]\nname = \"field\"\nquantity = \"mach\"\nlocation = [0.5, 0.0, 0.4]\n"
         "[[output.probe]]\nname = \"temp\"\nquantity = \"temperature\"\nlocation = [1.5, 0.0, 0.0]\n"
         "[[adjoint.function]]\nname = \"cp_le\"\ncoefficient = \"probe\"\nprobe = \"le\"\n"
         "[[adjoint.function]]\nname = \"mix\"\ncoefficient = \"probe\"\nprobe = \"field\"\ntarget = 0.5\n"
         "power = 2\nweight = 3\n"
         "[[adjoint.function]]\nname = \"mix\"\ncoefficient = \"cl\"\n" +
         extra;
}

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

void expect_refused(const std::filesystem::path& dir, const std::string& name, const std::string& text,
                    const std::string& set, const std::vector<std::string>& needles) {
  const auto file = dir / (name + ".toml");
  std::ofstream(file) << text;
  const auto r = run_rotormdo("adjoint " + file.string() + set + " --output " + (dir / name).string());
  EXPECT_EQ(r.exit_code, 2) << name << ": " << r.output;
  for (const auto& n : needles) EXPECT_NE(r.output.find(n), std::string::npos) << name << ": " << n << "\n" << r.output;
}

}  // namespace

TEST(CliAdjointProbeRestart, ProbeFunctionsAndRestartFromAFlowRun) {
  const auto dir = fresh_dir("cli_adjoint_probe_restart");
  const auto g = run_rotormdo(std::string(grid_options) + "--name g --output " + dir.string());
  ASSERT_EQ(g.exit_code, 0) << g.output;
  const auto case_file = dir / "case.toml";
  std::ofstream(case_file) << case_text("g.ugrid", "");

  const auto flow = run_rotormdo("flow " + case_file.string() + " --output " + (dir / "flow").string());
  ASSERT_EQ(flow.exit_code, 0) << flow.output;
  const auto jf = read_json(dir / "flow" / "summary.json");
  ASSERT_TRUE(std::filesystem::exists(dir / "flow" / "restart.h5"));

  const auto scratch = run_rotormdo("adjoint " + case_file.string() + " --output " + (dir / "adj").string());
  ASSERT_EQ(scratch.exit_code, 0) << scratch.output;
  const auto ja = read_json(dir / "adj" / "summary.json");
  // The probe function is the flow run's probe (the same node; both states converged 11 orders).
  const double cp_le = ja["adjoint"]["functions"]["cp_le"]["value"].get<double>();
  EXPECT_NEAR(cp_le, jf["probes"]["le"].get<double>(), 1e-9);
  EXPECT_GT(cp_le, 0.3);  // the node nearest the leading edge of this coarse grid (cp 0.444)
  const double cl = ja["forces"]["CL"].get<double>();
  const double mach = jf["probes"]["field"].get<double>();
  EXPECT_NEAR(ja["adjoint"]["functions"]["mix"]["value"].get<double>(), 3.0 * (mach - 0.5) * (mach - 0.5) + cl, 1e-9);

  const auto restarted = run_rotormdo("adjoint " + case_file.string() + " --set restart.read=" +
                                      (dir / "flow" / "restart.h5").string() + " --output " + (dir / "adj_r").string());
  ASSERT_EQ(restarted.exit_code, 0) << restarted.output;
  EXPECT_NE(restarted.output.find("restart: "), std::string::npos) << restarted.output;
  const auto jr = read_json(dir / "adj_r" / "summary.json");
  const int scratch_iterations = ja["adjoint"]["primal_iterations"].get<int>();
  const int restart_iterations = jr["adjoint"]["restart"]["primal_iterations"].get<int>();
  std::printf("primal iterations: from the free stream %d, from the restart %d (restart at iteration %d)\n",
              scratch_iterations, restart_iterations, jr["adjoint"]["restart"]["iteration"].get<int>());
  EXPECT_EQ(jr["adjoint"]["primal_iterations"].get<int>(), restart_iterations);
  EXPECT_LT(restart_iterations, scratch_iterations);
  EXPECT_LE(restart_iterations, 2);  // the restart is converged: one iteration meets the test
  // Both primals end at machine level (Newton polish), so the gradients agree to round-off of
  // the adjoint solves (10 orders each): 1e-10 relative.
  for (const char* f : {"cp_le", "mix"})
    for (const char* v : {"alpha_deg", "mach"}) {
      const double a = ja["gradient"][f][v].get<double>(), b = jr["gradient"][f][v].get<double>();
      std::printf("d%s/d%s: scratch %.15e restarted %.15e\n", f, v, a, b);
      EXPECT_GT(std::abs(a), 1e-4) << f << " " << v;
      EXPECT_NEAR(b, a, 1e-10 * std::abs(a)) << f << " " << v;
    }

  // Refusals, exit 2 naming the key.
  const std::string restart = " --set restart.read=" + (dir / "flow" / "restart.h5").string();
  expect_refused(dir, "other_mach", case_text("g.ugrid", ""), restart + " --set freestream.mach=0.6",
                 {"--set restart.read=", "does not solve this case's equations"});
  const auto g2 = run_rotormdo(std::string(grid_options).replace(std::string(grid_options).find("24"), 2, "20") +
                               "--name g2 --output " + dir.string());
  ASSERT_EQ(g2.exit_code, 0) << g2.output;
  expect_refused(dir, "other_grid", case_text("g2.ugrid", ""), restart, {"--set restart.read=", "432 rows, the grid has 360 nodes"});
  {  // the rotating-frame path does not read restarts: refused, not ignored
    const auto r = run_rotormdo("adjoint " + std::string(RMDO_SOURCE_DIR) +
                                "/cases/caradonna-tung/theta08-mtip0.439-adjoint.toml" + restart + " --output " +
                                (dir / "rotor").string());
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("a rotating-frame `rotormdo adjoint` runs its primal from the free stream"),
              std::string::npos)
        << r.output;
  }
  expect_refused(dir, "no_probe",
                 case_text("g.ugrid", "[[adjoint.function]]\nname = \"x\"\ncoefficient = \"probe\"\nprobe = \"nope\"\n"),
                 "", {"probe = 'nope'", "no [[output.probe]] of that name"});
  expect_refused(dir, "nut",
                 case_text("g.ugrid", "[[output.probe]]\nname = \"n\"\nquantity = \"nut\"\nlocation = [0.5, 0.0, 0.4]\n"
                                      "[[adjoint.function]]\nname = \"x\"\ncoefficient = \"probe\"\nprobe = \"n\"\n"),
                 "", {"probe = 'n'", "probe quantity 'nut' cannot be an adjoint output function"});
  expect_refused(dir, "key_without_probe",
                 case_text("g.ugrid", "[[adjoint.function]]\nname = \"x\"\ncoefficient = \"cd\"\nprobe = \"le\"\n"), "",
                 {"[[adjoint.function]]", "key 'probe' is given but coefficient is 'cd'"});
  expect_refused(dir, "probe_without_key",
                 case_text("g.ugrid", "[[adjoint.function]]\nname = \"x\"\ncoefficient = \"probe\"\n"), "",
                 {"[[adjoint.function]]", "coefficient = 'probe' needs the key 'probe'"});
}
