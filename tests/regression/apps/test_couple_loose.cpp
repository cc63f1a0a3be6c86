// `rotormdo couple CASE.toml --mode loose` on the tiny UH-60A-like hover case C9605 (issue 8):
// CFD/CA delta-airloads iterations with the CA trim (C_T/sigma = 0.07, C_mx = C_my = 0) and
// the CA blade twisted like the grid blade (apps/couple_case.cpp, set_grid_pretwist). Before
// structdyn's static start converged under lift (commit "structdyn: static start ...") the
// first CA trim stopped in the rotor's start ("static Newton did not converge at load factor
// 0.25") and the command exited 3.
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
constexpr double sigma = 0.0826;   // 4 c / (pi R), cases/uh60a/README.md
constexpr double target = 0.07;    // C_T/sigma of C9605

using History = rmdo::test::NumericCsv;  // history.csv as rows of numbers under its header
using rmdo::test::read_numeric_csv;

const fs::path& tiny_grid() {
  static const fs::path grid = rmdo::test::generate_tiny_uh60a_grid("couple_loose_grid");
  return grid;
}

std::string loose_args(const fs::path& out, const std::string& extra = "") {
  return "couple " + tiny_case + " --mode loose --output " + out.string() + " --set grid.file=" +
         tiny_grid().string() + " " + extra;
}

// The test: the loop converges with C_T/sigma within 1 % of 0.07 and the hub moments
// trimmed, to the stop rule (the case's own: controls < 0.001 deg, CFD thrust < 0.01 %
// between exchanges). Before session 6 the tiny grid's flow stalled near 10^-3.8 (van Albada,
// point-implicit) and its C_T moved ~0.2 % between exchanges, so the test asked for 0.02 deg and
// 0.5 %; the case now runs Newton-Krylov on a frozen limiter held from the third solve on
// ([coupling] cfd_limiter_solves = 3), each solve 8 orders below the free-stream residual, and
// the run converged after 8 exchanges (coupling/README.md). With the trim at 1e-8 in C_T, SER
// continued across solves and the Newton stall back-off (hovnewton) every solve reaches 8 orders
// and the run converges after 6 exchanges, Δθ 3.2e-4°: ~3 min of CPU.
TEST(CoupleLoose, SlowTinyHoverTrimConvergesToTheTargetThrust) {
  const auto out = fresh_dir("couple_loose");
  const auto r = run_rotormdo(loose_args(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("loose coupling converged"), std::string::npos) << r.output;
  const auto s = rmdo::read_summary(out / "summary.json");
  EXPECT_EQ(s.status, rmdo::RunStatus::converged);
  const History h = read_numeric_csv(out / "history.csv");
  ASSERT_GE(h.rows.size(), 3u);  // k = 0 and at least two exchanges (the thrust test needs two)
  const std::size_t last = h.rows.size() - 1;
  EXPECT_LT(h.at(last, "dtheta_deg"), 0.001);
  EXPECT_LT(h.at(last, "dCT_rel"), 1e-4);
  // The loop contracts: the first exchange moves the controls by degrees (the CFD's airloads
  // replace the lifting line's), the last by < 0.1 % of that.
  EXPECT_GT(h.at(1, "dtheta_deg"), 1.0);
  EXPECT_LT(h.at(last, "dtheta_deg"), 1e-3 * h.at(1, "dtheta_deg"));
  // Every solve reached the case's 8 orders below the free-stream residual in fewer than the
  // case's 150 (later) flow iterations: before SER was continued across solves and stalled Newton
  // phases cut their CFL (coupling/hover_cfd.cpp), solves 3 and 5 stopped at 3.6 and 5.3 orders.
  // And every trim met the case's 1e-8 in C_T, so dtheta_deg is the loop's change, not the
  // trim's tolerance (with 1e-6 the trim took no step from exchange 5 on).
  for (std::size_t k = 1; k <= last; ++k) {
    EXPECT_GT(h.at(k, "CFD_drop"), 8.0) << "exchange " << k;
    EXPECT_LT(h.at(k, "CFD_iters"), k == 1 ? 300.0 : 150.0) << "exchange " << k;
    // (both within 1e-8 of the target: k = 0 is the CA-alone trim)
    EXPECT_LT(std::abs(h.at(k, "CA_CT") - h.at(0, "CA_CT")), 2e-8) << "exchange " << k;
  }
  EXPECT_NEAR(s.forces.at("CT_over_sigma"), target, 0.01 * target);
  EXPECT_NEAR(s.forces.at("CT") / sigma, target, 0.01 * target);
  // The CA trims its hub moments to the trim tolerance (1e-6 of the case); the CFD's are those
  // of the same Δf on every blade plus the tiny grid's blade-to-blade differences (measured
  // 3.7e-5 and 1.6e-5, < 1 % of C_T).
  EXPECT_LT(std::abs(s.forces.at("CA_CMX")), 1e-6);
  EXPECT_LT(std::abs(s.forces.at("CA_CMY")), 1e-6);
  EXPECT_LT(std::abs(s.forces.at("CMX")), 0.01 * s.forces.at("CT"));
  EXPECT_LT(std::abs(s.forces.at("CMY")), 0.01 * s.forces.at("CT"));
  for (const char* f : {"airloads.png", "coupling.png", "airloads.csv", "airloads_radial.csv", "tip_deflections.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
}

}  // namespace
