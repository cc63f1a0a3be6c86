// Verification of the steady Euler adjoint (docs/verification.md, "Flow adjoint"): on a small
// NACA0012 O-grid converged to machine level, the adjoint gradients of CL, CD, CM and a
// composite with respect to α and M∞ against the complex step of the whole solver (≤ 1e-8
// relative, DESIGN.md §4), the tangent against the adjoint (dual consistency, ≤ 1e-10), and
// the adjoint converging ≥ 10 orders by defect correction and by GMRES.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "flow/adjoint/complex_solve.hpp"
#include "flow/adjoint/newton_polish.hpp"
#include "flow/adjoint/sensitivities.hpp"
#include "flow/steady_solver.hpp"
#include "grids/generators/airfoil_ogrid.hpp"

namespace rmdo::flow {
namespace {

using namespace adjoint;

struct Converged {
  grids::Mesh mesh;
  FlowGeometry geom;
  OutputContext ctx;
  std::vector<double> q;
  double orders = 0.0;
  bool stagnated = false;
};

std::vector<OutputFunction> functions() {
  return {OutputFunction::coefficient(Coefficient::cl), OutputFunction::coefficient(Coefficient::cd),
          OutputFunction::coefficient(Coefficient::cmy),
          {"inverse", {{Coefficient::cl, 1.0, 0.25, 2.0}, {Coefficient::cd, 10.0, 0.0, 1.0}}}};
}

class AdjointNaca0012 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    c_ = std::make_unique<Converged>();
    grids::AirfoilOgridParams p;
    p.n_around = 32;
    p.n_layers = 12;
    p.first_spacing = 4e-3;
    p.trailing_edge = grids::TrailingEdgeShape::sharp;
    p.wall_bc = 3000;
    c_->mesh = grids::generate_airfoil_ogrid(grids::naca_section("0012", true), p);
    c_->geom = build_flow_geometry(c_->mesh);
    c_->ctx.geometry = &c_->geom;
    c_->ctx.residual.freestream = {0.5, 1.25, 0.0};
    // Point-implicit iterations to 4 orders, then Newton with the exact Jacobian to machine
    // level (the point-implicit iteration alone needs ~6000 iterations for 11 orders here).
    SolverParams sp;
    sp.max_iterations = 3000;
    sp.residual_drop_orders = 4.0;
    const auto comm = Communicator::serial();
    SteadySolver solver(c_->geom, c_->ctx.residual, sp, c_->ctx.forces, comm);
    solver.initialise_freestream();
    const auto res = solver.solve();
    c_->q = solver.state();
    const double r0 = res.last.residual_l2 * std::pow(10.0, res.orders_dropped);
    const auto nr = newton_polish(c_->geom, c_->ctx.residual, c_->q);
    c_->orders = std::log10(r0 / nr.residual_l2.back());
    c_->stagnated = nr.steps < NewtonPolishParams{}.max_steps;
    std::printf("primal: %d point-implicit iterations (%.2f orders), %d Newton steps (%d GMRES iterations): %.2f orders\n",
                res.iterations, res.orders_dropped, nr.steps, nr.linear_iterations, c_->orders);
    for (const double x : nr.residual_l2) std::printf("  |R| %.3e\n", x);
  }
  static void TearDownTestSuite() { c_.reset(); }
  static std::unique_ptr<Converged> c_;
};
std::unique_ptr<Converged> AdjointNaca0012::c_;

void expect_rel(double got, double ref, double tol, const std::string& what) {
  const double rel = std::abs(got - ref) / std::abs(ref);
  std::printf("%-24s %+.12e %+.12e  rel %.2e\n", what.c_str(), got, ref, rel);
  EXPECT_LE(rel, tol) << what << ": " << got << " vs " << ref;
}

TEST_F(AdjointNaca0012, GradientsMatchComplexStepAndTangent) {
  // Machine level: Newton stagnates where the flux sums round off (|R| ~ 6e-13 here, faces up
  // to |S| ~ 10 on the far field), ~11 orders below the free-stream residual.
  ASSERT_GE(c_->orders, 10.5);
  ASSERT_TRUE(c_->stagnated);
  const auto fns = functions();
  const std::vector<FreestreamVariable> vars = {FreestreamVariable::alpha_deg, FreestreamVariable::mach};
  FlowLinearSolver solver(c_->geom, c_->ctx.residual, c_->q, {});
  const auto adj = adjoint_gradients(solver, c_->ctx, c_->q, fns, vars);
  ASSERT_TRUE(adj.solve.converged);
  for (const double o : adj.solve.orders_dropped) EXPECT_GE(o, 10.0);
  std::printf("adjoint: %d iterations, %.2f s\n", adj.solve.iterations, adj.solve.wall_seconds);
  std::printf("%-24s %-20s %-20s\n", "of/wrt", "J_rev", "J_cs / J_fwd");
  for (std::size_t v = 0; v < vars.size(); ++v) {
    ComplexStepParams cp;
    const auto cs = complex_step_derivatives(c_->ctx, c_->q, fns, vars[v], cp);
    EXPECT_TRUE(cs.converged) << cs.imaginary_orders << " orders";
    const auto tan = tangent_derivatives(solver, c_->ctx, c_->q, fns, vars[v]);
    EXPECT_TRUE(tan.solve.converged);
    for (std::size_t k = 0; k < fns.size(); ++k) {
      const std::string name = fns[k].name + "/" + freestream_variable_name(vars[v]);
      // Complex step of the whole solver vs adjoint: both exact; what separates them is the
      // convergence of the two linear(ised) solves (≥ 10 and 12 orders) times conditioning.
      expect_rel(adj.functions[k].gradient[v], cs.derivative[k], 1e-8, name + " adj-cs");
      // Dual consistency: the same linear problem solved transposed and forward.
      expect_rel(tan.derivative[k], adj.functions[k].gradient[v], 1e-10, name + " tan-adj");
    }
  }
  // Physics: lift slope per radian of a thin airfoil with Prandtl–Glauert, 2π/√(1−M²) = 7.26
  // at M = 0.5; the coarse O-grid is within ~15 % (docs/verification.md).
  const double slope_rad = adj.functions[0].gradient[0] * 180.0 / 3.14159265358979323846;
  EXPECT_NEAR(slope_rad, 7.26, 0.15 * 7.26);
}

// Probe output functions ([[adjoint.function]] coefficient = 'probe'): the cp at the wall node
// of the suction peak, the Mach number at an off-body node, and a composite of a probe and CL,
// adjoint against the complex step of the whole solver (the same 1e-8 as the coefficients).
TEST_F(AdjointNaca0012, ProbeGradientsMatchComplexStep) {
  const auto& g = c_->geom;
  const auto w = primitives(g, c_->q, c_->ctx.residual.gas);
  Index peak = -1;
  for (const auto& b : g.boundary)
    if (is_wall(g.patches[static_cast<std::size_t>(b.patch)].kind) && (peak < 0 || w[b.node].p < w[peak].p))
      peak = b.node;
  const Index off_body = g.n_nodes / 2;
  const auto probe = [](ProbeQuantity q, Index node, double weight, double target, double power) {
    OutputTerm t;
    t.weight = weight;
    t.target = target;
    t.power = power;
    t.probe = ProbeTarget{"p", q, node};
    return t;
  };
  const std::vector<OutputFunction> fns = {
      {"cp_peak", {probe(ProbeQuantity::cp, peak, 1.0, 0.0, 1.0)}},
      {"mach_field", {probe(ProbeQuantity::mach, off_body, 1.0, 0.0, 1.0)}},
      {"cp_target", {probe(ProbeQuantity::cp, peak, 2.0, -1.0, 2.0), {Coefficient::cl, 1.0, 0.0, 1.0}}}};
  std::printf("probe nodes: suction peak %ld (cp %.6f), off-body %ld\n", static_cast<long>(peak),
              evaluate_output(fns[0], c_->ctx, c_->q), static_cast<long>(off_body));
  const std::vector<FreestreamVariable> vars = {FreestreamVariable::alpha_deg, FreestreamVariable::mach};
  LinearSolverParams lp;
  lp.method = LinearMethod::gmres;
  FlowLinearSolver solver(g, c_->ctx.residual, c_->q, lp);
  const auto adj = adjoint_gradients(solver, c_->ctx, c_->q, fns, vars);
  ASSERT_TRUE(adj.solve.converged);
  for (std::size_t v = 0; v < vars.size(); ++v) {
    const auto cs = complex_step_derivatives(c_->ctx, c_->q, fns, vars[v], ComplexStepParams{});
    EXPECT_TRUE(cs.converged) << cs.imaginary_orders << " orders";
    for (std::size_t k = 0; k < fns.size(); ++k) {
      EXPECT_NEAR(cs.values[k], adj.functions[k].value, 1e-12 * std::abs(adj.functions[k].value));
      EXPECT_GT(std::abs(cs.derivative[k]), 1e-4);
      expect_rel(adj.functions[k].gradient[v], cs.derivative[k], 1e-8,
                 fns[k].name + "/" + freestream_variable_name(vars[v]) + " adj-cs");
    }
  }
}

TEST_F(AdjointNaca0012, GmresAndDefectCorrectionAgree) {
  const auto fns = functions();
  const std::vector<FreestreamVariable> vars = {FreestreamVariable::alpha_deg};
  LinearSolverParams dc;
  FlowLinearSolver s1(c_->geom, c_->ctx.residual, c_->q, dc);
  const auto a1 = adjoint_gradients(s1, c_->ctx, c_->q, fns, vars);
  LinearSolverParams gm;
  gm.method = LinearMethod::gmres;
  FlowLinearSolver s2(c_->geom, c_->ctx.residual, c_->q, gm);
  const auto a2 = adjoint_gradients(s2, c_->ctx, c_->q, fns, vars);
  ASSERT_TRUE(a2.solve.converged);
  std::printf("defect correction %d iterations %.2f s; GMRES %d inner iterations %.2f s\n", a1.solve.iterations,
              a1.solve.wall_seconds, a2.solve.iterations, a2.solve.wall_seconds);
  for (std::size_t k = 0; k < fns.size(); ++k)
    expect_rel(a2.functions[k].gradient[0], a1.functions[k].gradient[0], 1e-9, fns[k].name + " gmres-dc");
}

}  // namespace
}  // namespace rmdo::flow
