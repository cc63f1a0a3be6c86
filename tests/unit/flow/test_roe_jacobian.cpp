// The analytic first-order Roe flux Jacobian (flow/roe_jacobian.hpp) against forward mode
// through the same flux, RoeFlux<Dual<10>> seeded on the primitive states: equal to 1e-12 of
// the block's largest entry (both are exact derivatives of one function, evaluated in a
// different order: a few hundred operations on O(1) numbers, round-off ~1e-15 per operation,
// so 1e-12 leaves room for the cancellations of the wave sums and still fails any wrong
// term). Every branch is taken: both signs of each eigenvalue, Harten's fix on the acoustic
// and the convective waves, the fix off, a moving face, a supersonic face. Then the assembled
// first-order Jacobian (Euler and viscous thin-layer) of both methods on a perturbed grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/dual.hpp"
#include "flow/jacobian.hpp"
#include "flow/roe_jacobian.hpp"
#include "flow_test_support.hpp"

namespace rmdo::flow {
namespace {

using D10 = Dual<10>;

Prim<D10> seed(const Prim<double>& w, int first) {
  Prim<D10> d;
  d.rho = D10::variable(w.rho, first);
  for (int k = 0; k < 3; ++k) d.u[k] = D10::variable(w.u[k], first + 1 + k);
  d.p = D10::variable(w.p, first + 4);
  return d;
}

// Largest |analytic − Dual| over both blocks, relative to the largest Dual entry.
double relative_difference(const RoeParams& p, const Prim<double>& l, const Prim<double>& r,
                           const std::array<double, 3>& area, double vs) {
  const auto f = RoeFlux<D10>{p}(seed(l, 0), seed(r, 5), area, D10(vs));
  FluxBlock<double> jl, jr;
  roe_flux_jacobian(p, l, r, area, vs, jl, jr);
  double diff = 0.0, scale = 0.0;
  for (int row = 0; row < 5; ++row)
    for (int c = 0; c < 5; ++c) {
      diff = std::max({diff, std::abs(jl[5 * row + c] - f[row].deriv(c)),
                       std::abs(jr[5 * row + c] - f[row].deriv(5 + c))});
      scale = std::max({scale, std::abs(f[row].deriv(c)), std::abs(f[row].deriv(5 + c))});
    }
  return diff / scale;
}

// Which branches RoeFlux takes for (l, r): eigenvalue signs and active entropy fixes.
struct Branches {
  bool negative[3] = {false, false, false};
  bool fixed[3] = {false, false, false};
};

Branches branches(const RoeParams& p, const Prim<double>& l, const Prim<double>& r,
                  const std::array<double, 3>& area, double vs) {
  const double g1 = p.gamma - 1.0;
  const double mag = std::sqrt(dot3(area, area));
  const double rr = std::sqrt(r.rho / l.rho), wl = 1.0 / (1.0 + rr), wr = rr * wl;
  const GasModel gas{p.gamma};
  std::array<double, 3> u{};
  for (int k = 0; k < 3; ++k) u[k] = wl * l.u[k] + wr * r.u[k];
  const double h = wl * total_enthalpy(l, gas) + wr * total_enthalpy(r, gas);
  const double a = std::sqrt(g1 * (h - 0.5 * dot3(u, u)));
  const double theta = dot3(u, area) / mag - vs / mag;
  const double lam[3] = {theta - a, theta, theta + a};
  Branches b;
  for (int w = 0; w < 3; ++w) {
    b.negative[w] = lam[w] < 0.0;
    b.fixed[w] = p.entropy_fix > 0.0 && std::abs(lam[w]) < p.entropy_fix * a;
  }
  return b;
}

constexpr double tolerance = 1e-12;

// The fix on the acoustic waves only (RoeParams::fix_linear_waves = false), where the option
// exists (a template, so that the check compiles away without it).
template <class P>
void expect_acoustic_only_fix_matches(P p, const Prim<double>& l, const Prim<double>& r) {
  if constexpr (requires { p.fix_linear_waves; }) {
    p.fix_linear_waves = false;
    EXPECT_LT(relative_difference(p, l, r, {1.0, 0.0, 0.0}, 0.0), tolerance);
  }
}

TEST(RoeJacobian, EqualsDualOnHandPickedStates) {
  const Prim<double> wl{1.1, {0.5, -0.1, 0.2}, 0.8};
  const Prim<double> wr{0.9, {0.4, 0.1, 0.25}, 0.65};
  const std::array<double, 3> area{0.3, -0.2, 0.5};
  const RoeParams p{};
  EXPECT_LT(relative_difference(p, wl, wr, area, 0.0), tolerance);
  // Reversed face: negative convective speed.
  EXPECT_LT(relative_difference(p, wl, wr, {-0.3, 0.2, -0.5}, 0.0), tolerance);
  // Near-sonic: the fix on the θ − a wave (and fix off: plain |·|).
  const Prim<double> sl{1.0, {1.0, 0.0, 0.0}, 1.0 / 1.4};
  const Prim<double> sr{1.01, {1.01, 0.0, 0.0}, 0.72};
  ASSERT_TRUE(branches(RoeParams{1.4, 0.2}, sl, sr, {1.0, 0.0, 0.0}, 0.0).fixed[0]);
  EXPECT_LT(relative_difference(RoeParams{1.4, 0.2}, sl, sr, {1.0, 0.0, 0.0}, 0.0), tolerance);
  EXPECT_LT(relative_difference(RoeParams{1.4, 0.0}, sl, sr, {1.0, 0.0, 0.0}, 0.0), tolerance);
  // Tangential flow (θ ≈ 0): the fix on the convective and shear waves.
  const Prim<double> tl{1.0, {0.01, 0.6, 0.0}, 0.7};
  const Prim<double> tr{0.97, {-0.005, 0.62, 0.01}, 0.69};
  ASSERT_TRUE(branches(p, tl, tr, {1.0, 0.0, 0.0}, 0.0).fixed[1]);
  EXPECT_LT(relative_difference(p, tl, tr, {1.0, 0.0, 0.0}, 0.0), tolerance);
  // The fix on the acoustic waves only (RoeParams::fix_linear_waves = false, viscous runs),
  // where the option exists.
  expect_acoustic_only_fix_matches(p, tl, tr);
  expect_acoustic_only_fix_matches(p, sl, sr);
  // Supersonic (all waves one way) and a moving face (ALE: θ = u·n − ẋ·S/|S|).
  const Prim<double> ul{1.0, {3.0, 0.2, 0.0}, 1.0 / 1.4};
  const Prim<double> ur{1.05, {3.1, 0.1, 0.05}, 0.75};
  EXPECT_LT(relative_difference(p, ul, ur, {0.7, 0.1, 0.0}, 0.0), tolerance);
  EXPECT_LT(relative_difference(p, wl, wr, area, 0.9), tolerance);
  EXPECT_LT(relative_difference(p, wl, wr, area, -0.4), tolerance);
}

TEST(RoeJacobian, EqualsDualOnRandomStatesCoveringEveryBranch) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const RoeParams p{1.4, 0.1};
  int counts[3][2] = {{0, 0}, {0, 0}, {0, 0}};  // [wave][negative, fixed]
  double worst = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    const auto state = [&] {
      Prim<double> w;
      w.rho = 1.0 + 0.4 * unit(rng);
      for (int k = 0; k < 3; ++k) w.u[k] = 1.2 * unit(rng);
      w.p = (1.0 + 0.4 * unit(rng)) / 1.4;
      return w;
    };
    const Prim<double> l = state();
    Prim<double> r = l;  // neighbours differ by a few per cent, as on a grid
    r.rho *= 1.0 + 0.05 * unit(rng);
    for (int k = 0; k < 3; ++k) r.u[k] += 0.05 * unit(rng);
    r.p *= 1.0 + 0.05 * unit(rng);
    const std::array<double, 3> area{unit(rng), unit(rng), unit(rng)};
    const double vs = trial % 4 == 0 ? 0.5 * unit(rng) : 0.0;
    const auto b = branches(p, l, r, area, vs);
    for (int w = 0; w < 3; ++w) {
      counts[w][0] += b.negative[w];
      counts[w][1] += b.fixed[w];
    }
    worst = std::max(worst, relative_difference(p, l, r, area, vs));
  }
  EXPECT_LT(worst, tolerance);
  for (int w = 0; w < 3; ++w) {
    EXPECT_GT(counts[w][0], 0) << "wave " << w << " never negative";
    EXPECT_GT(counts[w][1], 0) << "wave " << w << " never entropy-fixed";
  }
}

// The 2-D mode's planar variant (Span = s: u_s = S_s = 0 exactly) skips the exact zero
// products of the span derivatives and forms the span momentum row directly; its blocks are
// the generic ones entry by entry (== : the same operations on the nonzero terms, in the same
// order), on random planar states and faces covering every branch, for each span axis.
template <int Span>
void expect_planar_equals_generic() {
  std::mt19937 rng(777 + Span);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int negative[3] = {0, 0, 0}, fixed[3] = {0, 0, 0};
  const RoeParams p{1.4, 0.1};
  for (int trial = 0; trial < 2000; ++trial) {
    Prim<double> l;
    l.rho = 1.0 + 0.4 * unit(rng);
    for (int k = 0; k < 3; ++k) l.u[k] = k == Span ? 0.0 : 1.2 * unit(rng);
    l.p = (1.0 + 0.4 * unit(rng)) / 1.4;
    Prim<double> r = l;
    r.rho *= 1.0 + 0.05 * unit(rng);
    for (int k = 0; k < 3; ++k)
      if (k != Span) r.u[k] += 0.05 * unit(rng);
    r.p *= 1.0 + 0.05 * unit(rng);
    std::array<double, 3> area{unit(rng), unit(rng), unit(rng)};
    area[Span] = 0.0;
    const double vs = trial % 4 == 0 ? 0.5 * unit(rng) : 0.0;
    const auto b = branches(p, l, r, area, vs);
    for (int w = 0; w < 3; ++w) {
      negative[w] += b.negative[w];
      fixed[w] += b.fixed[w];
    }
    FluxBlock<double> gl, gr, pl, pr;
    roe_flux_jacobian(p, l, r, area, vs, gl, gr);
    roe_flux_jacobian<double, Span>(p, l, r, area, vs, pl, pr);
    for (int k = 0; k < 25; ++k) {
      ASSERT_EQ(pl[k], gl[k]) << "span " << Span << " trial " << trial << " entry " << k;
      ASSERT_EQ(pr[k], gr[k]) << "span " << Span << " trial " << trial << " entry " << k;
    }
  }
  for (int w = 0; w < 3; ++w) {
    EXPECT_GT(negative[w], 0) << "wave " << w;
    EXPECT_GT(fixed[w], 0) << "wave " << w;
  }
}

TEST(RoeJacobian, PlanarVariantEqualsTheGenericBlocks) {
  expect_planar_equals_generic<0>();
  expect_planar_equals_generic<1>();
  expect_planar_equals_generic<2>();
}

// Largest block difference of two assembled Jacobians, relative to the largest entry.
double assembled_difference(const BlockJacobian& a, const BlockJacobian& b) {
  double diff = 0.0, scale = 0.0;
  const auto cmp = [&](const std::vector<Block>& x, const std::vector<Block>& y) {
    EXPECT_EQ(x.size(), y.size());
    for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i)
      for (int k = 0; k < 25; ++k) {
        diff = std::max(diff, std::abs(x[i][k] - y[i][k]));
        scale = std::max(scale, std::abs(y[i][k]));
      }
  };
  cmp(a.diagonal, b.diagonal);
  cmp(a.edge_left, b.edge_left);
  cmp(a.edge_right, b.edge_right);
  return diff / scale;
}

TEST(RoeJacobian, AssembledFirstOrderJacobianEqualsDualAssembly) {
  const auto mesh = testing::perturbed_box(grids::BoxElements::mixed, 4, 0.2);
  const auto geom = build_flow_geometry(mesh);
  ResidualParams rp;
  rp.freestream = {0.7, 2.0, 1.0};
  const auto q = testing::smooth_state(mesh, rp.freestream, rp.gas, 0.1);
  BlockJacobian analytic, dual;
  assemble_first_order_jacobian(geom, rp, q, analytic, {}, FluxJacobian::analytic);
  assemble_first_order_jacobian(geom, rp, q, dual, {}, FluxJacobian::dual);
  EXPECT_LT(assembled_difference(analytic, dual), tolerance);
  // Viscous: the thin-layer blocks (still Dual<10>) are added to the analytic Roe blocks.
  rp.viscous.enabled = true;
  rp.viscous.reynolds = 1e3;
  const std::vector<double> mu_t(static_cast<std::size_t>(geom.n_nodes), 0.3);
  assemble_first_order_jacobian(geom, rp, q, analytic, mu_t, FluxJacobian::analytic);
  assemble_first_order_jacobian(geom, rp, q, dual, mu_t, FluxJacobian::dual);
  EXPECT_LT(assembled_difference(analytic, dual), tolerance);
}

}  // namespace
}  // namespace rmdo::flow
