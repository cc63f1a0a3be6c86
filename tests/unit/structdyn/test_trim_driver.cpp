// The safeguarded trim driver (structdyn/trim.hpp drive_trim) on closed-form "rotors": a
// linear map whose cyclic block turns the flapping response 37° away from the Jacobian in
// hand (the frozen CA-alone Jacobian of the loose coupling, rotor_trimmer.cpp, under a Δf that
// changes the blade's phase lag), a thrust that saturates below the target (stall: no trim),
// and a march that fails at a full step. Each evaluation stands for one periodic response.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "core/errors.hpp"
#include "structdyn/trim.hpp"

namespace sd = rmdo::structdyn;

namespace {

// C = M θ + C₀ with the thrust row 0.05/rad and the moment block (a + i b) rotated by
// atan(b/a) = 36.9°; the frozen Jacobian has the rotation the other way: the fixed-gain
// iteration θ ← θ − J₀⁻¹ r has |1 − e^{2iφ}| = 2 sin 36.9° = 1.2 on the cyclic block.
const Eigen::Matrix3d kM = (Eigen::Matrix3d() << 0.05, 0.0, 0.01, 0.0, 0.004, -0.003, 0.0, 0.003, 0.004).finished();
const Eigen::Matrix3d kFrozen =
    (Eigen::Matrix3d() << 0.05, 0.0, -0.01, 0.0, 0.004, 0.003, 0.0, -0.003, 0.004).finished();
const Eigen::Vector3d kSolution(0.10, 0.05, -0.08);  // [rad]: 5.7°, 2.9°, −4.6° from the start

Eigen::Vector3d linear_residual(const Eigen::Vector3d& x) {
  // A mild nonlinearity in the collective keeps the Jacobian from being constant.
  const Eigen::Vector3d c = kM * x + Eigen::Vector3d(0.02 * x(0) * x(0), 0.0, 0.0);
  const Eigen::Vector3d cs = kM * kSolution + Eigen::Vector3d(0.02 * kSolution(0) * kSolution(0), 0.0, 0.0);
  return c - cs;
}

Eigen::Matrix3d linear_jacobian(const Eigen::Vector3d& x) {
  Eigen::Matrix3d j = kM;
  j(0, 0) += 0.04 * x(0);
  return j;
}

}  // namespace

TEST(TrimDriver, ReachesTheTrimThatTheFrozenJacobianWalksAwayFrom) {
  // The loose coupling's old trim: a fixed Jacobian, no cap, no line search.
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  const Eigen::PartialPivLU<Eigen::Matrix3d> lu(kFrozen);
  double r_frozen = 0.0;
  for (int it = 0; it < 30; ++it) {
    x -= lu.solve(linear_residual(x));
    r_frozen = linear_residual(x).lpNorm<Eigen::Infinity>();
  }
  EXPECT_GT(r_frozen, 1e-3);  // grows by ~1.2 per iteration (measured ~0.1 after 30)

  sd::TrimDriverOptions o;
  o.max_evaluations = 20;
  o.tolerance = 1e-9;
  int jacobians = 0;
  const auto res = sd::drive_trim(linear_residual,
                                  [&](const Eigen::Vector3d& c) {
                                    ++jacobians;
                                    return linear_jacobian(c);
                                  },
                                  Eigen::Vector3d::Zero(), kFrozen, o);
  ASSERT_TRUE(res.converged) << res.reason << " after " << res.evaluations;
  EXPECT_LE(res.residual_max, o.tolerance);
  EXPECT_NEAR((res.controls - kSolution).lpNorm<Eigen::Infinity>(), 0.0, 1e-6);  // |r| 1e-9 / 0.003 per rad
  EXPECT_GE(res.refreshes, 1);  // the frozen step does not lower |r|: a fresh Jacobian is taken
  EXPECT_EQ(res.refreshes, jacobians);
  // Every accepted step is within the 2° cap.
  for (std::size_t i = 1; i < res.history.size(); ++i)
    EXPECT_LE((res.history[i].controls - res.history[i - 1].controls).lpNorm<Eigen::Infinity>(),
              2.0 * o.max_step + 1e-15);
  EXPECT_LE(res.evaluations, o.max_evaluations);

  // The same driver without refresh nor Broyden update (the frozen Jacobian, capped and
  // halved): it stops where the step gives no decrease, and says why.
  sd::TrimDriverOptions frozen = o;
  frozen.max_refreshes = 0;
  frozen.broyden = false;
  const auto stuck = sd::drive_trim(linear_residual, linear_jacobian, Eigen::Vector3d::Zero(), kFrozen, frozen);
  EXPECT_FALSE(stuck.converged);
  EXPECT_NE(stuck.reason.find("no Jacobian refresh left"), std::string::npos) << stuck.reason;
}

TEST(TrimDriver, StopsAtTheBestPointWhenTheThrustCannotReachItsTarget) {
  // Thrust saturates at 0.0047 (the stall of the forward C8534 CA under the exchange-2 Δf
  // peaked at 4.69e-3), target 0.0067: no trim. The driver must not walk the collective off
  // (the old trim went to θ₀ 61°) and returns the best point with a reason.
  auto residual = [](const Eigen::Vector3d& x) -> Eigen::Vector3d {
    const double ct = 0.0047 * std::sin(x(0) / 0.5 * M_PI / 2.0);  // peak at θ₀ = 0.5 rad, falls beyond
    return Eigen::Vector3d(ct - 0.0067, 0.004 * x(1), 0.004 * x(2));
  };
  auto jacobian = [&](const Eigen::Vector3d& x) -> Eigen::Matrix3d {
    Eigen::Matrix3d j = Eigen::Matrix3d::Zero();
    const double h = 1e-7;
    for (int c = 0; c < 3; ++c) {
      Eigen::Vector3d xp = x;
      xp(c) += h;
      j.col(c) = (residual(xp) - residual(x)) / h;
    }
    return j;
  };
  sd::TrimDriverOptions o;
  o.max_evaluations = 60;
  o.max_step = 0.1;  // the sin's peak within a few steps
  const auto res = sd::drive_trim(residual, jacobian, Eigen::Vector3d(0.1, 0.01, -0.01), Eigen::Matrix3d::Zero(), o);
  EXPECT_FALSE(res.converged);
  EXPECT_NE(res.reason.find("no trim within reach"), std::string::npos) << res.reason;
  EXPECT_LT(res.evaluations, o.max_evaluations);  // it stops itself, not at the limit
  // The best point: the residual returned is the smallest of every evaluation, and near the peak.
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : res.history)
    if (s.residual.allFinite()) best = std::min(best, s.residual.norm());
  EXPECT_EQ(res.residual.norm(), best);
  EXPECT_NEAR(res.residual(0), 0.0047 - 0.0067, 1e-4);
  EXPECT_NEAR(res.controls(0), 0.5, 0.1);
  EXPECT_GE(res.refreshes, 2);  // the start and the stall
}

TEST(TrimDriver, HalvesAStepWhoseMarchFails) {
  // The march fails beyond θ₀ = 0.06 rad (NaN residual): the first capped step (0.0349) is
  // fine, the next full one is not and is halved.
  int failures = 0;
  auto residual = [&](const Eigen::Vector3d& x) -> Eigen::Vector3d {
    if (x(0) > 0.06) {
      ++failures;
      return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    }
    return Eigen::Vector3d(0.05 * (x(0) - 0.055), 0.004 * x(1), 0.004 * x(2));
  };
  auto jacobian = [](const Eigen::Vector3d&) -> Eigen::Matrix3d {
    return Eigen::Vector3d(0.05, 0.004, 0.004).asDiagonal().toDenseMatrix();
  };
  sd::TrimDriverOptions o;
  o.tolerance = 1e-10;
  o.max_evaluations = 12;
  // A Jacobian with half the true thrust slope: the unit step overshoots to θ₀ = 0.0698 + ...
  Eigen::Matrix3d j0 = jacobian(Eigen::Vector3d::Zero());
  j0(0, 0) *= 0.5;
  o.broyden = false;
  o.max_refreshes = 0;
  o.max_step = 0.1;
  const auto res = sd::drive_trim(residual, jacobian, Eigen::Vector3d::Zero(), j0, o);
  EXPECT_GE(failures, 1);
  EXPECT_LT(res.controls(0), 0.06);
  EXPECT_LT(std::abs(res.residual(0)), 0.05 * 0.055);  // progress past the failed march
  EXPECT_TRUE(res.residual.allFinite());
}

TEST(TrimDriver, RefusesOptionsOutOfRange) {
  sd::TrimDriverOptions o;
  o.max_step = 0.0;
  EXPECT_THROW(sd::drive_trim(linear_residual, linear_jacobian, Eigen::Vector3d::Zero(), kFrozen, o), rmdo::InputError);
  o = {};
  o.max_evaluations = 0;
  EXPECT_THROW(sd::drive_trim(linear_residual, linear_jacobian, Eigen::Vector3d::Zero(), kFrozen, o), rmdo::InputError);
}
