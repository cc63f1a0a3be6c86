// The loose-coupling iteration (Eqs. C.18–C.20) on linear disciplines whose fixed point is
// known in closed form: a "lifting line" f_LL = A θ + b and a "CFD" f_CFD = A' θ + b' that
// differ, and hub coefficients C = W f. The delta-airloads iteration must land on the θ* that
// trims the CFD loads, W (A' θ* + b') = C*, although the CA only ever uses A.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "coupling/loose_coupling.hpp"

namespace rc = rmdo::coupling;

namespace {

struct LinearRotor {
  Eigen::Matrix3d a, a_cfd, w;
  Eigen::Vector3d b, b_cfd, target;

  static LinearRotor make() {
    LinearRotor r;
    r.a << 2.0, 0.3, -0.1, 1.5, 0.2, 0.4, 1.0, -0.5, 0.1;
    // The CFD loads are 15 % lower and coupled differently (what Δf must make up for).
    r.a_cfd = 0.85 * r.a;
    r.a_cfd(0, 1) += 0.05;
    r.a_cfd(2, 2) -= 0.03;
    r.b << 0.1, 0.2, 0.05;
    r.b_cfd << 0.02, 0.25, -0.01;
    r.w << 0.3, 0.4, 0.3, 0.0, 0.5, -0.5, 0.6, -0.2, -0.4;
    r.target << 0.4, 0.0, 0.0;
    return r;
  }
  static rc::AirloadTable table(const Eigen::Vector3d& f) {
    auto t = rc::AirloadTable::zeros(1, 3);
    for (int k = 0; k < 3; ++k) t.at(0, k)[2] = f(k);  // normal force per station
    return t;
  }
  static Eigen::Vector3d normal(const rc::AirloadTable& t) {
    return Eigen::Vector3d(t.at(0, 0)[2], t.at(0, 1)[2], t.at(0, 2)[2]);
  }
  static Eigen::Vector3d theta(const rc::ControlsDeg& c) { return Eigen::Vector3d(c[0], c[1], c[2]); }
};

class LinearCa : public rc::CaTrimmer {
 public:
  explicit LinearCa(const LinearRotor& r) : r_(r) {}
  rc::CaTrim trim(const rc::AirloadTable& delta, const rc::ControlsDeg&) override {
    const Eigen::Vector3d d = delta.values.empty() ? Eigen::Vector3d::Zero() : LinearRotor::normal(delta);
    const Eigen::Vector3d th = (r_.w * r_.a).lu().solve(r_.target - r_.w * (r_.b + d));
    const Eigen::Vector3d c = r_.w * (r_.a * th + r_.b + d);
    theta_ = th;
    rc::CaTrim t;
    t.converged = true;
    t.controls = {th(0), th(1), th(2)};
    t.coefficients.ct = c(0);
    t.coefficients.cmx = c(1);
    t.coefficients.cmy = c(2);
    t.lifting_line = LinearRotor::table(r_.a * th + r_.b);
    t.iterations = 1;
    ++trims;
    if (trims == fail_at) {  // a trim that stops short of its target (forward C8534, exchange 2)
      t.converged = false;
      t.residual = 4.0e-3;
      t.iterations = 7;
      t.stop_reason = "no trim within reach";
    }
    return t;
  }
  Eigen::Vector3d theta_ = Eigen::Vector3d::Zero();
  int trims = 0;
  int fail_at = -1;  ///< the trim (1 = the CA alone) that does not converge

 private:
  LinearRotor r_;
};

class LinearCfd : public rc::CfdAirloads {
 public:
  LinearCfd(const LinearRotor& r, const LinearCa& ca) : r_(r), ca_(ca) {}
  rc::CfdLoads solve(int) override {
    const Eigen::Vector3d f = r_.a_cfd * ca_.theta_ + r_.b_cfd;
    const Eigen::Vector3d c = r_.w * f;
    rc::CfdLoads out;
    out.airloads = LinearRotor::table(f);
    out.coefficients.ct = c(0);
    out.coefficients.cmx = c(1);
    out.coefficients.cmy = c(2);
    ++solves;
    return out;
  }
  int solves = 0;

 private:
  LinearRotor r_;
  const LinearCa& ca_;
};

}  // namespace

TEST(LooseCoupling, DeltaAirloadsConvergeToTheTrimOfTheCfdLoads) {
  const auto r = LinearRotor::make();
  LinearCa ca(r);
  LinearCfd cfd(r, ca);
  rc::LooseCouplingParams p;
  p.max_iterations = 40;
  std::vector<rc::CouplingIteration> seen;
  const auto res = rc::run_loose_coupling(cfd, ca, {0.0, 0.0, 0.0}, p, [&](const auto& it) { seen.push_back(it); });
  ASSERT_TRUE(res.converged);
  const Eigen::Vector3d exact = (r.w * r.a_cfd).lu().solve(r.target - r.w * r.b_cfd);
  const Eigen::Vector3d got = LinearRotor::theta(res.last_trim.controls);
  // The iteration contracts by ρ(I − (WA)⁻¹ W A') ≈ 0.15 per step: once a step changes θ by
  // less than 1e-3 the remaining error is below 1e-3·ρ/(1 − ρ) < 2e-4.
  EXPECT_LT((got - exact).lpNorm<Eigen::Infinity>(), 2e-4);
  // The CFD loads at the last motion meet the targets to the same order, and at the fixed
  // point the CA sees the CFD loads: f_LL(θ) + Δf = f_CFD(θ) (C.20).
  EXPECT_NEAR(res.last_cfd.coefficients.ct, r.target(0), 1e-3);
  const Eigen::Vector3d seen_by_ca = LinearRotor::normal(res.last_trim.lifting_line) + LinearRotor::normal(res.delta);
  EXPECT_LT((seen_by_ca - (r.a_cfd * got + r.b_cfd)).lpNorm<Eigen::Infinity>(), 1e-3);
  // History: iteration 0 is the CA alone, then one row per CFD solve; one CA trim each.
  ASSERT_EQ(seen.size(), res.history.size());
  EXPECT_EQ(res.history.front().iteration, 0);
  EXPECT_TRUE(std::isnan(res.history.front().cfd.ct));
  EXPECT_EQ(cfd.solves, static_cast<int>(res.history.size()) - 1);
  EXPECT_EQ(ca.trims, static_cast<int>(res.history.size()));
  EXPECT_GE(cfd.solves, 3);
  const auto& last = res.history.back();
  EXPECT_LT(last.control_change_deg, p.control_tolerance_deg);
  EXPECT_LT(last.thrust_change, p.thrust_tolerance);
  // Controls change geometrically (the contraction of the comment above).
  for (std::size_t k = 3; k < res.history.size(); ++k)
    EXPECT_LT(res.history[k].control_change_deg, 0.5 * res.history[k - 1].control_change_deg);
  EXPECT_EQ(rc::coupling_history_row(last).size(), rc::coupling_history_columns().size());
  EXPECT_EQ(res.failed_trim_iteration, -1);
  for (const auto& it : res.history) EXPECT_TRUE(it.trim_converged);
}

TEST(LooseCoupling, ATrimThatFailsStopsTheLoopAndSaysWhere) {
  const auto r = LinearRotor::make();
  for (const int fail_at : {1, 3}) {  // the CA alone; the trim of coupling iteration 2
    LinearCa ca(r);
    ca.fail_at = fail_at;
    LinearCfd cfd(r, ca);
    rc::LooseCouplingParams p;
    p.max_iterations = 10;
    const auto res = rc::run_loose_coupling(cfd, ca, {0.0, 0.0, 0.0}, p);
    EXPECT_FALSE(res.converged);
    EXPECT_EQ(res.failed_trim_iteration, fail_at - 1);
    EXPECT_EQ(cfd.solves, fail_at - 1);  // no CFD solve after the failed trim
    ASSERT_EQ(res.history.size(), static_cast<std::size_t>(fail_at));
    const auto& last = res.history.back();
    EXPECT_FALSE(last.trim_converged);
    EXPECT_EQ(last.trim_residual, 4.0e-3);
    EXPECT_EQ(last.trim_stop_reason, "no trim within reach");
    EXPECT_EQ(res.last_trim.stop_reason, "no trim within reach");
    const auto cols = rc::coupling_history_columns();
    const auto row = rc::coupling_history_row(last);
    const auto at = std::find(cols.begin(), cols.end(), "trim_residual");
    ASSERT_NE(at, cols.end());
    EXPECT_EQ(row[static_cast<std::size_t>(at - cols.begin())], 4.0e-3);
  }
}

TEST(LooseCoupling, StopsAtTheIterationLimitAndChecksItsInput) {
  const auto r = LinearRotor::make();
  LinearCa ca(r);
  LinearCfd cfd(r, ca);
  rc::LooseCouplingParams p;
  p.max_iterations = 2;
  const auto res = rc::run_loose_coupling(cfd, ca, {0.0, 0.0, 0.0}, p);
  EXPECT_FALSE(res.converged);
  EXPECT_EQ(cfd.solves, 2);
  EXPECT_EQ(res.history.size(), 3u);
  p.max_iterations = 0;
  EXPECT_THROW(rc::run_loose_coupling(cfd, ca, {0.0, 0.0, 0.0}, p), rmdo::InputError);
  p.max_iterations = 3;
  p.thrust_tolerance = 0.0;
  EXPECT_THROW(rc::run_loose_coupling(cfd, ca, {0.0, 0.0, 0.0}, p), rmdo::InputError);
  EXPECT_THROW(rc::AirloadTable::zeros(1, 3) - rc::AirloadTable::zeros(2, 3), rmdo::InputError);
}
