// Block ILU(0) of the first-order operator (flow/block_ilu.hpp): the product L U of its factors
// equals A on A's pattern (the defining property of ILU(0), Saad §10.3), to 1e-12 relative
// (5×5 products of O(1) blocks, a few hundred operations per entry, then a dense inverse of a
// well-conditioned matrix), and differs from A outside it (the dropped fill). The rows of
// symmetry components are unit rows, as in the point-implicit sweeps. In the 2-D mode the
// factors are 4×4 blocks (the span row left out) and solve like the 5×5 ones. With the factors
// stored in float (`[solver] ilu_precision = "single"`) the solves agree with the double ones to
// single precision, and GMRES preconditioned by them converges to the same solution.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "flow/block_ilu.hpp"
#include "flow/gmres.hpp"
#include "flow/jacobian.hpp"
#include "flow/two_dimensional.hpp"
#include "flow_test_support.hpp"
#include "grids/io/extrude_2d.hpp"

namespace rmdo::flow {
namespace {

// Diagonally dominant diagonal blocks (so ILU(0) exists) and the Jacobian of a real state.
struct Operator {
  FlowGeometry geom;
  BlockJacobian jac;
  std::vector<Block> diag;
};

Operator make_operator(const grids::BoxParams& bp) {
  Operator op;
  const auto mesh = grids::generate_box(bp);
  op.geom = build_flow_geometry(mesh);
  ResidualParams rp;
  rp.freestream = {0.5, 1.25, 0.0};
  const auto q = testing::smooth_state(mesh, rp.freestream, rp.gas, 0.05);
  assemble_first_order_jacobian(op.geom, rp, q, op.jac);
  op.diag.resize(static_cast<std::size_t>(op.geom.n_owned));
  for (Index i = 0; i < op.geom.n_owned; ++i) {
    Block d = op.jac.diagonal[i];
    for (int k = 0; k < 5; ++k) d[6 * k] += 3.0 * op.geom.metrics.dual_volumes[i] + 1.0;
    for (int a = 0; a < 3; ++a)
      if (op.geom.symmetry_mask[i] & (1u << a))
        for (int c = 0; c < 5; ++c) d[5 * (1 + a) + c] = c == 1 + a ? 1.0 : 0.0;
    op.diag[i] = d;
  }
  return op;
}

// Dense A with the solver's conventions (off-diagonal symmetry rows zero).
Eigen::MatrixXd dense(const Operator& op) {
  const auto n = 5 * op.geom.n_owned;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  const auto put = [&](Index r, Index c, const Block& b, double s) {
    for (int i = 0; i < 5; ++i) {
      if (r != c && i >= 1 && i <= 3 && (op.geom.symmetry_mask[r] & (1u << (i - 1)))) continue;
      for (int j = 0; j < 5; ++j) a(5 * r + i, 5 * c + j) += s * b[5 * i + j];
    }
  };
  for (Index i = 0; i < op.geom.n_owned; ++i) put(i, i, op.diag[i], 1.0);
  for (Index e = 0; e < op.geom.edges.n_edges(); ++e) {
    const auto i = op.geom.edges.nodes[e][0], j = op.geom.edges.nodes[e][1];
    put(i, j, op.jac.edge_right[e], 1.0);
    put(j, i, op.jac.edge_left[e], -1.0);
  }
  return a;
}

// M = L U reconstructed column by column from M⁻¹ e_k.
Eigen::MatrixXd factor_product(const Operator& op, const BlockIlu0& ilu) {
  const auto n = 5 * op.geom.n_owned;
  Eigen::MatrixXd minv(n, n);
  std::vector<double> e(static_cast<std::size_t>(n)), z(static_cast<std::size_t>(n));
  for (Index k = 0; k < n; ++k) {
    std::fill(e.begin(), e.end(), 0.0);
    e[static_cast<std::size_t>(k)] = 1.0;
    ilu.solve(e, z);
    for (Index r = 0; r < n; ++r) minv(r, k) = z[static_cast<std::size_t>(r)];
  }
  return minv.inverse();
}

TEST(BlockIlu0, FactorProductEqualsTheOperatorOnItsPattern) {
  grids::BoxParams bp;
  bp.cells = {3, 2, 2};
  bp.elements = grids::BoxElements::tetra;  // many triangles in the node graph: fill dropped
  bp.perturbation = 0.2;
  bp.bc_codes = {5000, 5000, 6662, 6662, 3000, 5000};
  const auto op = make_operator(bp);
  BlockIlu0 ilu(op.geom);
  ilu.factor(op.jac, op.diag);
  const Eigen::MatrixXd a = dense(op);
  const Eigen::MatrixXd m = factor_product(op, ilu);
  const double scale = a.cwiseAbs().maxCoeff();
  int checked = 0;
  for (Index i = 0; i < op.geom.n_owned; ++i)
    for (Index j = 0; j < op.geom.n_owned; ++j) {
      if (i != j && op.geom.edges.find(i, j) < 0) continue;
      for (int r = 0; r < 5; ++r)
        for (int c = 0; c < 5; ++c) {
          EXPECT_NEAR(m(5 * i + r, 5 * j + c), a(5 * i + r, 5 * j + c), 1e-12 * scale) << i << " " << j;
          ++checked;
        }
    }
  EXPECT_GT(checked, 25 * op.geom.n_owned);
  // Not the exact inverse: fill outside the pattern was dropped.
  EXPECT_GT((m - a).cwiseAbs().maxCoeff(), 1e-8 * scale);
}

// The 2-D mode's operator: a perturbed, mixed n×n grid of the unit square (farfield all round)
// extruded to one layer and folded (flow/two_dimensional.hpp), a planar state (v ≡ 0), V/Δt on
// the diagonal and the strong span row ρv = 0 at every node.
struct PlanarOperator {
  TwoDimensionalGeometry folded;
  BlockJacobian jac;
  std::vector<Block> diag;
};

PlanarOperator make_planar_operator(int n) {
  grids::io::Mesh2D g;
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double h = 1.0 / n;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const bool interior = i > 0 && i < n && j > 0 && j < n;
      g.coords.push_back({i * h + (interior ? 0.2 * h * u(rng) : 0.0), j * h + (interior ? 0.2 * h * u(rng) : 0.0)});
    }
  const auto id = [n](int i, int j) { return static_cast<Index>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      if ((i + j) % 2 == 0) {
        g.quads.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        g.tris.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        g.tris.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
  for (int i = 0; i < n; ++i) {
    g.edges.push_back({id(i, 0), id(i + 1, 0)});
    g.edges.push_back({id(n, i), id(n, i + 1)});
    g.edges.push_back({id(i + 1, n), id(i, n)});
    g.edges.push_back({id(0, i + 1), id(0, i)});
  }
  g.edge_tags.assign(g.edges.size(), 1);
  g.patches.push_back({1, 5000, "farfield"});
  PlanarOperator op;
  op.folded = fold_two_dimensional(build_flow_geometry(grids::io::extrude_2d(g, {1.0})));
  const FlowGeometry& geom = op.folded.geometry;
  ResidualParams rp;
  rp.freestream = {0.7, 2.0, 0.0};
  const auto w0 = rp.freestream.primitive(rp.gas);
  std::vector<double> q;
  for (const auto& x : geom.coords) {
    Prim<double> w = w0;
    w.rho *= 1.0 + 0.05 * std::sin(1.3 * x[0] - 0.4 * x[2]);
    w.u[0] += 0.05 * std::cos(0.3 * x[2] + 2.0 * x[0]);
    w.u[1] = 0.0;
    w.u[2] += 0.05 * std::cos(0.8 * x[0] + 1.1 * x[2]);
    w.p *= 1.0 + 0.05 * std::cos(1.9 * x[0] + 1.4 * x[2]);
    const auto c = to_conservative(w, rp.gas);
    q.insert(q.end(), c.begin(), c.end());
  }
  assemble_first_order_jacobian(geom, rp, q, op.jac);
  op.diag.resize(static_cast<std::size_t>(geom.n_owned));
  for (Index i = 0; i < geom.n_owned; ++i) {
    Block d = op.jac.diagonal[i];
    for (int k = 0; k < 5; ++k) d[6 * k] += 2.0 * geom.metrics.dual_volumes[i];
    for (int a = 0; a < 3; ++a)
      if (geom.symmetry_mask[i] & (1u << a))
        for (int c = 0; c < 5; ++c) d[5 * (1 + a) + c] = c == 1 + a ? 1.0 : 0.0;
    op.diag[i] = d;
  }
  return op;
}

double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k] - b[k]));
  return d;
}

TEST(BlockIlu0, TwoDimensionalModeSolvesWithFourByFourBlocksAsWithFiveByFive) {
  const auto op = make_planar_operator(6);
  const FlowGeometry& geom = op.folded.geometry;
  BlockIlu0 reduced(geom), full(geom, false);
  reduced.factor(op.jac, op.diag);
  full.factor(op.jac, op.diag);
  ASSERT_EQ(reduced.reduced_component(), 1 + op.folded.span_axis);  // the span momentum row
  ASSERT_EQ(full.reduced_component(), -1);
  EXPECT_LT(reduced.value_bytes(), full.value_bytes());
  const auto n = static_cast<std::size_t>(5 * geom.n_owned);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> b(n);
  for (double& v : b) v = u(rng);  // the span entries too: z keeps them (unit rows)
  std::vector<double> zr(n), zf(n), tr(n), tf(n);
  reduced.solve(b, zr);
  full.solve(b, zf);
  reduced.solve_transposed(b, tr);
  full.solve_transposed(b, tf);
  double scale = 0.0;
  for (double v : zf) scale = std::max(scale, std::abs(v));
  ASSERT_GT(scale, 1e-3);
  // The 4×4 path performs the 5×5 one's operations less those with an exact zero factor (the
  // span column is zero): the same values; 1e-14 allows a reordered rounding, none expected.
  EXPECT_LE(max_abs_difference(zr, zf), 1e-14 * scale);
  EXPECT_LE(max_abs_difference(tr, tf), 1e-14 * scale);
  for (Index i = 0; i < geom.n_owned; ++i) {
    const auto s = static_cast<std::size_t>(5 * i + 1 + op.folded.span_axis);
    EXPECT_EQ(zr[s], b[s]);
    EXPECT_EQ(tr[s], b[s]);
  }
}

TEST(BlockIlu0, FallsBackToFiveByFiveWhenTheSpanColumnCouples) {
  auto op = make_planar_operator(4);
  const FlowGeometry& geom = op.folded.geometry;
  const int s = 1 + op.folded.span_axis;
  op.jac.edge_right[3][5 * 0 + s] = 0.25;  // the mass row now depends on the span momentum
  BlockIlu0 reduced(geom), full(geom, false);
  reduced.factor(op.jac, op.diag);
  full.factor(op.jac, op.diag);
  EXPECT_EQ(reduced.reduced_component(), -1);
  const auto n = static_cast<std::size_t>(5 * geom.n_owned);
  std::vector<double> b(n, 0.3), zr(n), zf(n);
  for (std::size_t k = 0; k < n; k += 3) b[k] = -0.7;
  reduced.solve(b, zr);
  full.solve(b, zf);
  EXPECT_EQ(max_abs_difference(zr, zf), 0.0);  // the same code path
  // A factorisation without the coupling reduces again (the check is made per factor()).
  op.jac.edge_right[3][5 * 0 + s] = 0.0;
  reduced.factor(op.jac, op.diag);
  EXPECT_EQ(reduced.reduced_component(), s);
}

// Float factors: relative difference to the double solve of the order of float round-off
// (2⁻²⁴ ≈ 6e-8 per stored entry, amplified by the conditioning of the triangular factors of a
// small diagonally dominant operator: 1e-5 allows two orders of that), but not zero (float
// really is stored), and half the bytes.
void expect_single_solves_as_double(const FlowGeometry& geom, const BlockJacobian& jac, const std::vector<Block>& diag,
                                    bool reduce) {
  BlockIlu0 dbl(geom, reduce), sgl(geom, reduce, BlockIlu0::Precision::single);
  dbl.factor(jac, diag);
  sgl.factor(jac, diag);
  ASSERT_TRUE(sgl.single_precision());
  ASSERT_FALSE(dbl.single_precision());
  EXPECT_EQ(sgl.reduced_component(), dbl.reduced_component());
  EXPECT_EQ(2 * sgl.value_bytes(), dbl.value_bytes());
  const auto n = static_cast<std::size_t>(5 * geom.n_owned);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> b(n);
  for (double& v : b) v = u(rng);
  std::vector<double> zd(n), zs(n), td(n), ts(n);
  dbl.solve(b, zd);
  sgl.solve(b, zs);
  dbl.solve_transposed(b, td);
  sgl.solve_transposed(b, ts);
  double scale = 0.0, tscale = 0.0;
  for (double v : zd) scale = std::max(scale, std::abs(v));
  for (double v : td) tscale = std::max(tscale, std::abs(v));
  ASSERT_GT(scale, 1e-3);
  const double dz = max_abs_difference(zs, zd) / scale, dt = max_abs_difference(ts, td) / tscale;
  EXPECT_LE(dz, 1e-5);
  EXPECT_LE(dt, 1e-5);
  EXPECT_GT(dz, 0.0);
  EXPECT_GT(dt, 1e-12);
  // The transposed float solve is still the exact transpose of the float forward solve:
  // ⟨c, M⁻¹ b⟩ = ⟨M⁻ᵀ c, b⟩ to double round-off (both read the same float factors).
  std::vector<double> c(n), mc(n);
  for (double& v : c) v = u(rng);
  sgl.solve_transposed(c, mc);
  double lhs = 0.0, rhs = 0.0, mag = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    lhs += c[k] * zs[k];
    rhs += mc[k] * b[k];
    mag += std::abs(c[k] * zs[k]);
  }
  EXPECT_NEAR(lhs, rhs, 1e-13 * mag);
}

TEST(BlockIlu0, SinglePrecisionFactorsSolveAsTheDoubleOnesToFloatRoundOff) {
  grids::BoxParams bp;
  bp.cells = {3, 2, 2};
  bp.elements = grids::BoxElements::tetra;
  bp.perturbation = 0.2;
  bp.bc_codes = {5000, 5000, 6662, 6662, 3000, 5000};
  const auto op = make_operator(bp);
  expect_single_solves_as_double(op.geom, op.jac, op.diag, true);  // 5×5 blocks
  const auto planar = make_planar_operator(6);
  expect_single_solves_as_double(planar.folded.geometry, planar.jac, planar.diag, true);  // 4×4 blocks
  expect_single_solves_as_double(planar.folded.geometry, planar.jac, planar.diag, false);
}

// The preconditioner is only a preconditioner: GMRES on A x = b to 1e-14 with either factors
// gives the same x to 1e-12 relative (both within 1e-14 ‖b‖ of the residual's zero; A's
// condition number here is O(10), so the two solutions agree to ~1e-13).
TEST(BlockIlu0, GmresWithSinglePrecisionFactorsConvergesToTheSameSolution) {
  grids::BoxParams bp;
  bp.cells = {4, 3, 3};
  bp.elements = grids::BoxElements::tetra;
  bp.perturbation = 0.2;
  bp.bc_codes = {5000, 5000, 6662, 6662, 3000, 5000};
  const auto op = make_operator(bp);
  const Eigen::MatrixXd a = dense(op);
  const auto n = static_cast<std::size_t>(a.rows());
  std::vector<double> b(n);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double& v : b) v = u(rng);
  const LinearMap apply = [&](std::span<const double> x, std::span<double> y) {
    const Eigen::Map<const Eigen::VectorXd> xv(x.data(), static_cast<Eigen::Index>(x.size()));
    Eigen::Map<Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size())) = a * xv;
  };
  const InnerProduct dot = [](std::span<const double> x, std::span<const double> y) {
    double s = 0.0;
    for (std::size_t k = 0; k < x.size(); ++k) s += x[k] * y[k];
    return s;
  };
  GmresParams gp;
  gp.restart = 40;
  gp.max_iterations = 400;
  gp.relative_tolerance = 1e-14;
  std::vector<double> xs[2];
  int iterations[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    BlockIlu0 ilu(op.geom, true, k == 0 ? BlockIlu0::Precision::double_ : BlockIlu0::Precision::single);
    ilu.factor(op.jac, op.diag);
    const LinearMap m = [&](std::span<const double> x, std::span<double> y) { ilu.solve(x, y); };
    xs[k].assign(n, 0.0);
    const auto r = gmres_solve(apply, m, b, xs[k], gp, dot);
    ASSERT_TRUE(r.converged) << k;
    iterations[k] = r.iterations;
  }
  double scale = 0.0;
  for (double v : xs[0]) scale = std::max(scale, std::abs(v));
  EXPECT_LE(max_abs_difference(xs[0], xs[1]), 1e-12 * scale);
  EXPECT_LE(iterations[1], iterations[0] + 2);  // float rounding does not weaken ILU(0) here
}

}  // namespace
}  // namespace rmdo::flow
