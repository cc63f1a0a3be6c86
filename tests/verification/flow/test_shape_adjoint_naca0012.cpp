// Verification of the shape gradients (docs/verification.md, "Shape gradients"): on a small
// NACA 0012 O-grid converged to machine level, dCL/dD, dCD/dD and dCM/dD for the twist and
// three thickness and three camber Hicks–Henne bumps, the chord scale and the sweep, and three
// FFD control-point displacements, by the adjoint (ψᵀ ∂R/∂X kernel by kernel, then the elasticity transpose)
// against the complex step of the whole solver (complex shape → complex elasticity solve →
// complex residual driven to convergence), ≤ 1e-8 relative, and against the tangent
// (dual consistency), ≤ 1e-10. About 70 s on a loaded 2-core machine (the complex solves), so
// `Slow`; the default suite checks the same chain in unit.flow.GridSensitivity and
// unit.grids.ShapeSurfaceToVolume.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "flow/adjoint/complex_solve.hpp"
#include "flow/adjoint/newton_polish.hpp"
#include "flow/adjoint/sensitivities.hpp"
#include "flow/adjoint/shape_gradients.hpp"
#include "flow/steady_solver.hpp"
#include "grids/generators/airfoil_ogrid.hpp"

namespace rmdo::flow {
namespace {

using namespace adjoint;
namespace gs = grids::shape;
using C = std::complex<double>;

struct Converged {
  grids::Mesh mesh;
  FlowGeometry geom;
  OutputContext ctx;
  std::vector<double> q;
  double orders = 0.0;
};

std::vector<OutputFunction> functions() {
  return {OutputFunction::coefficient(Coefficient::cl), OutputFunction::coefficient(Coefficient::cd),
          OutputFunction::coefficient(Coefficient::cmy)};
}

class ShapeAdjointNaca0012 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    c_ = std::make_unique<Converged>();
    grids::AirfoilOgridParams p;
    p.n_around = 24;
    p.n_layers = 8;
    p.first_spacing = 6e-3;
    p.farfield_radius = 50.0;
    p.trailing_edge = grids::TrailingEdgeShape::sharp;
    p.wall_bc = 3000;
    c_->mesh = grids::generate_airfoil_ogrid(grids::naca_section("0012", true), p);
    c_->geom = build_flow_geometry(c_->mesh);
    c_->ctx.geometry = &c_->geom;
    c_->ctx.residual.freestream = {0.5, 1.25, 0.0};
    c_->ctx.forces.moment_point = {0.25, 0.0, 0.0};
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
    std::printf("primal: %d iterations + %d Newton steps: %.2f orders\n", res.iterations, nr.steps, c_->orders);
  }
  static void TearDownTestSuite() { c_.reset(); }
  static std::unique_ptr<Converged> c_;

  // `floor`: a derivative is compared relative to max(|its value|, floor × the largest of the
  // functions' derivatives w.r.t. the same variable) (0: plainly relative); `cs_orders`: the
  // drop of the complex solve's imaginary residual that counts as converged.
  void run(const gs::ShapeSpec& spec, const std::vector<std::string>& names, double floor = 0.0,
           double cs_orders = 12.0) {
    ASSERT_GE(c_->orders, 10.0);
    const gs::ShapeParameterisation shape(c_->mesh, spec);
    grids::deformation::DeformationSolverParams dp;
    dp.gmres.relative_tolerance = 1e-14;
    dp.gmres.max_iterations = 20000;
    const gs::SurfaceToVolume chain(c_->mesh, shape, dp);
    const auto d = gs::reference_design(shape);
    const auto fns = functions();
    FlowLinearSolver solver(c_->geom, c_->ctx.residual, c_->q, {});
    const auto adj = adjoint_gradients(solver, c_->ctx, c_->q, fns, {});
    ASSERT_TRUE(adj.solve.converged);
    const auto sg = shape_gradients(c_->mesh, c_->ctx, c_->q, fns, adj.adjoints, chain, d);
    for (const auto& name : names) {
      const int v = shape.index_of(name);
      std::vector<C> dc(d.begin(), d.end());
      ComplexStepParams cp;
      cp.imaginary_drop_orders = cs_orders;
      dc[static_cast<std::size_t>(v)] += C(0.0, cp.step);
      const auto xc = chain.coordinates(std::span<const C>(dc));
      const auto cs = complex_step_coordinate_derivatives(c_->ctx, c_->mesh, xc, c_->q, fns, cp);
      EXPECT_TRUE(cs.converged) << cs.imaginary_orders;
      LinearSolveResult ts;
      const auto tan = shape_tangent(solver, c_->mesh, c_->ctx, c_->q, fns, chain, d, v, &ts);
      EXPECT_TRUE(ts.converged);
      double largest = 0.0;
      for (std::size_t k = 0; k < fns.size(); ++k) largest = std::max(largest, std::abs(cs.derivative[k]));
      for (std::size_t k = 0; k < fns.size(); ++k) {
        const double a = sg.gradient[k][static_cast<std::size_t>(v)];
        const double rel_cs = std::abs(a - cs.derivative[k]) / std::max(std::abs(cs.derivative[k]), floor * largest);
        const double rel_tan = std::abs(a - tan[k]) / std::max(std::abs(tan[k]), floor * largest);
        std::printf("d%s/d%-22s adjoint %+.12e  cs %+.12e (%.1e)  tangent %+.12e (%.1e)\n", fns[k].name.c_str(),
                    name.c_str(), a, cs.derivative[k], rel_cs, tan[k], rel_tan);
        // Both exact; they differ by the convergence of the linear solves (flow ≥ 10 orders,
        // elasticity 1e-14) times the conditioning.
        EXPECT_LE(rel_cs, 1e-8) << name << " " << fns[k].name;
        EXPECT_LE(rel_tan, 1e-10) << name << " " << fns[k].name;
      }
    }
  }
};
std::unique_ptr<Converged> ShapeAdjointNaca0012::c_;

TEST_F(ShapeAdjointNaca0012, SlowTwistThicknessAndCamberBumps) {
  gs::ShapeSpec spec;
  spec.patches = {"airfoil"};
  spec.section.n_bumps = 3;
  run(spec, {"shape:twist:1", "shape:thickness:1:1", "shape:thickness:1:2", "shape:thickness:1:3",
             "shape:camber:1:1", "shape:camber:1:2", "shape:camber:1:3"});
}

// The optional chord scale and sweep (docs/theory.md SH.11–SH.12) through the same chain: the
// airfoil scaled about its quarter chord, and shifted along the chord. The shift leaves CL and
// CD all but unchanged (dCL/dΔ, dCD/dΔ are 1.1e-3 and 5e-5 of dCM/dΔ = −0.116) while the solves'
// errors are absolute (~1e-14), so each derivative is compared relative to at least 1 % of the
// largest one of the same variable; the complex solve of the sweep, whose imaginary part moves
// the whole grid, stalls at 11.6 orders of its imaginary residual (measured), so 11 count.
TEST_F(ShapeAdjointNaca0012, SlowChordScaleAndSweep) {
  gs::ShapeSpec spec;
  spec.patches = {"airfoil"};
  spec.section.n_bumps = 1;
  spec.section.chord = true;
  spec.section.sweep = true;
  run(spec, {"shape:chord:1", "shape:sweep:1"}, 1e-2, 11.0);
}

TEST_F(ShapeAdjointNaca0012, SlowFfdControlPoints) {
  gs::ShapeSpec spec;
  spec.kind = gs::ShapeKind::ffd;
  spec.patches = {"airfoil"};
  spec.ffd.origin = {-0.05, -0.5, -0.1};
  spec.ffd.extent = {1.1, 2.0, 0.2};
  spec.ffd.degree = {3, 0, 1};
  spec.ffd.components = {false, false, true};
  run(spec, {"shape:ffd:1:0:1:z", "shape:ffd:2:0:0:z", "shape:ffd:3:0:1:z"});
}

}  // namespace
}  // namespace rmdo::flow
