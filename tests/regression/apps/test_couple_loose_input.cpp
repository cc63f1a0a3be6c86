// `rotormdo couple hover-c9605-tiny.toml --mode loose` refuses, with exit code 2 and before the
// grid is read, a limiter held across the hover solves ([coupling] cfd_limiter_solves,
// coupling/hover_cfd.hpp) without the Newton-Krylov phase that freezes it: a point-implicit
// update of a frozen limiter diverges on the hover grid (coupling/README.md). Fast: the case
// is read, no grid is needed. (The end-to-end run: test_couple_loose.cpp, label slow.)
#include <gtest/gtest.h>

#include <string>

#include "unit/apps/cli_runner.hpp"

namespace {

using rmdo::test::fresh_dir;
using rmdo::test::run_rotormdo;

const std::string tiny_case = std::string(RMDO_SOURCE_DIR) + "/cases/uh60a/hover-c9605-tiny.toml";

std::string refusal(const std::string& sets) {
  const auto out = fresh_dir("couple_loose_input");
  const auto r = run_rotormdo("couple " + tiny_case + " --mode loose --output " + out.string() +
                              " --set grid.file=" + out.string() + "/no-such.ugrid " + sets);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  return r.output;
}

TEST(CoupleLooseInput, HeldLimiterWithoutNewtonKrylovIsInputError) {
  const auto out = refusal("--set solver.method=point-implicit");
  EXPECT_NE(out.find("[coupling] cfd_limiter_solves = 3 needs"), std::string::npos) << out;
  EXPECT_NE(out.find("hover-c9605-tiny.toml"), std::string::npos) << out;
}

TEST(CoupleLooseInput, HeldLimiterThatNewtonDoesNotFreezeIsInputError) {
  const auto out = refusal("--set solver.newton_freeze_limiter=false");
  EXPECT_NE(out.find("newton_freeze_limiter = true"), std::string::npos) << out;
}

TEST(CoupleLooseInput, HeldLimiterWithoutALimiterIsInputError) {
  const auto out = refusal("--set solver.limiter=none");
  EXPECT_NE(out.find("cfd_limiter_solves"), std::string::npos) << out;
}

// The same case without the held limiter passes the check and stops at the missing grid
// (also exit 2, but naming the grid): the check refuses only what it should.
TEST(CoupleLooseInput, PointImplicitWithoutHeldLimiterPassesTheCheck) {
  const auto out = refusal("--set solver.method=point-implicit --set coupling.cfd_limiter_solves=0");
  EXPECT_EQ(out.find("cfd_limiter_solves"), std::string::npos) << out;
  EXPECT_NE(out.find("no-such.ugrid"), std::string::npos) << out;
}

}  // namespace
