// Verification of the rotating-frame shape gradients (docs/verification.md, "Flow adjoint:
// rotating frame"; docs/theory.md Eqs. AR.9–AR.14): Caradonna–Tung rotor, tiny preset
// (generated here from cases/caradonna-tung/rotor.toml), collective 8°, M_tip 0.439, steady
// Euler in the rotating frame, first-order reconstruction (as verification.flow.RotorAdjoint).
// Blade 1 carries the section parameterisation of grids/shape (twist at three radial stations
// about the pitch axis, thickness and camber bumps) and blade 2 follows as its rigid copy
// (rotated 180° about the shaft: every blade changes alike, as `rotormdo adjoint` sets it up);
// the reference-grid elasticity carries the surface change into the volume. dC_T, dC_Q, dFM, dC_MX, dC_MY w.r.t. the three twist
// stations, one thickness, one camber, one chord-scale and one sweep variable by the adjoint against the complex step of the whole pipeline
// (complex design → complex elasticity solve → complex metrics, face speeds, source volumes and
// loads → complex rotating-frame solve) (≤ 1e-8) and the tangent (≤ 1e-10).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "flow/adjoint/newton_polish.hpp"
#include "flow/adjoint/rotor_shape_gradients.hpp"
#include "flow/rotating_frame_solver.hpp"
#include "grids/rotor/rotor_grid.hpp"
#include "grids/rotor/rotor_spec.hpp"
#include "grids/shape/shape_parameterisation.hpp"
#include "grids/shape/surface_to_volume.hpp"

namespace rmdo::flow {
namespace {

using namespace adjoint;

struct Hover {
  grids::Mesh mesh;
  FlowGeometry geom;
  RotatingFrame frame;
  AleTerms speeds;
  RotorAdjointContext ctx;
  std::vector<double> q;
  double orders = 0.0;
};

std::vector<RotorOutputFunction> functions() {
  return {RotorOutputFunction::coefficient(RotorCoefficient::ct), RotorOutputFunction::coefficient(RotorCoefficient::cq),
          RotorOutputFunction::coefficient(RotorCoefficient::fm), RotorOutputFunction::coefficient(RotorCoefficient::cmx),
          RotorOutputFunction::coefficient(RotorCoefficient::cmy)};
}

std::unique_ptr<Hover> converge() {
  auto h = std::make_unique<Hover>();
  const auto spec = grids::rotor::read_rotor_spec(std::string(RMDO_SOURCE_DIR) + "/cases/caradonna-tung/rotor.toml");
  h->mesh = grids::rotor::generate_rotor_grid(spec, grids::rotor::Preset::tiny).mesh;
  h->geom = build_flow_geometry(h->mesh);
  const double radius = 1.143, tip_mach = 0.439;
  h->frame.omega = tip_mach / radius;
  ResidualParams rp;
  rp.freestream = {0.0, 0.0, 0.0};
  rp.reconstruction.order = 1;
  ForceParams fp;
  fp.moment_point = {0.0, 0.0, 0.0};
  fp.reference_mach = tip_mach;
  SolverParams sp;
  sp.max_iterations = 400;
  sp.residual_drop_orders = 5.0;
  sp.cfl_start = 5.0;
  sp.cfl_end = 200.0;
  sp.cfl_ramp_iterations = 50;
  const Communicator comm = Communicator::serial();
  RotatingFrameSolver hover(h->geom, h->mesh, rp, sp, fp, h->frame, comm);
  hover.solver().initialise_freestream();
  const auto res = hover.solver().solve();
  h->q = hover.solver().state();
  h->speeds = hover.face_speeds();
  rp.ale = &h->speeds;
  h->ctx.outputs.flow = {&h->geom, rp, fp, nullptr};
  h->ctx.outputs.rotor.radius = radius;
  h->ctx.outputs.rotor.tip_mach = tip_mach;
  h->ctx.outputs.rotor.n_blades = 2;
  h->ctx.frame = h->frame;
  NewtonPolishParams np;
  np.linear.frame_rotation = h->frame.omega_vector();
  const double r0 = res.last.residual_l2 * std::pow(10.0, res.orders_dropped);
  const auto nr = newton_polish(h->geom, rp, h->q, np);
  h->orders = std::log10(r0 / nr.residual_l2.back());
  std::printf("primal: %d point-implicit iterations, %d Newton steps: %.2f orders (|R| %.3e)\n", res.iterations,
              nr.steps, h->orders, nr.residual_l2.back());
  return h;
}

grids::shape::ShapeSpec blade_shape(const grids::Mesh& mesh, bool all_blades) {
  grids::shape::ShapeSpec s;
  if (all_blades) s.copies = grids::shape::rotor_blade_copies(mesh, "blade1", {0.0, 0.0, 0.0}, {0.0, 0.0, 1.0});
  s.kind = grids::shape::ShapeKind::section;
  s.patches = {"blade1"};
  s.section.origin = {0.0, 0.0, 0.0};            // the pitch axis: the x axis (blade 1 along +x)
  s.section.span_direction = {1.0, 0.0, 0.0};    // twist nose-up-positive about +x
  s.section.chord_direction = {0.0, -1.0, 0.0};  // ccw: the leading edge faces +y
  s.section.stations = {0.2286, 0.6858, 1.143};  // r/R 0.2, 0.6, 1.0
  s.section.n_bumps = 2;
  s.section.chord = true;  // chord scale and sweep at the same stations (SH.11–SH.12)
  s.section.sweep = true;
  return s;
}

// |got − ref| relative to max(|ref|, floor): `floor` is one blade's share of a derivative whose
// two blade shares nearly cancel (the hub moments).
void expect_rel(double got, double ref, double tol, const std::string& what, double floor = 0.0) {
  const double rel = std::abs(got - ref) / std::max(std::abs(ref), floor);
  std::printf("%-28s %+.12e %+.12e  rel %.2e\n", what.c_str(), got, ref, rel);
  EXPECT_LE(rel, tol) << what << ": " << got << " vs " << ref;
}

TEST(RotorShapeAdjoint, SlowBladeShapeGradientsMatchComplexStepAndTangent) {
  const auto h = converge();
  ASSERT_GE(h->orders, 9.0);
  const auto& c = h->ctx;
  const auto fns = functions();
  const grids::shape::ShapeParameterisation shape(h->mesh, blade_shape(h->mesh, true));
  ASSERT_EQ(shape.spec().copies.size(), 1u);
  EXPECT_NEAR(std::abs(shape.spec().copies[0].angle_rad), 3.14159265358979323846, 1e-9);
  grids::deformation::DeformationSolverParams dp;
  // Elasticity, its transpose and the complex solve alike: at 1e-13 the transposed solve's error
  // separated adjoint and tangent by 2.8e-10 (the tangent then matched the complex step to 4e-12).
  dp.gmres.relative_tolerance = 1e-15;
  dp.gmres.max_iterations = 40000;
  const grids::shape::SurfaceToVolume chain(h->mesh, shape, dp);
  const auto design = grids::shape::reference_design(shape);

  LinearSolverParams lp;
  lp.method = LinearMethod::gmres;
  lp.frame_rotation = c.frame.omega_vector();
  lp.residual_drop_orders = 12.0;  // adjoint and tangent
  lp.max_iterations = 8000;
  FlowLinearSolver solver(h->geom, c.outputs.flow.residual, h->q, lp);
  const auto adj = rotor_adjoint_gradients(solver, c, h->q, fns, {RotorVariable::omega});
  ASSERT_TRUE(adj.solve.converged);
  const auto sg = rotor_shape_gradients(h->mesh, solver.linearisation(), c, h->q, fns, adj.adjoints, chain, design);
  std::printf("adjoint: %d GMRES iterations; %d shape variables\n", adj.solve.iterations, shape.n_variables());
  // Blade 1 alone (its own elasticity transpose from the same adjoint): the scale of each
  // blade's share. The two blades' hub-moment shares nearly cancel (a 2-fold hover), so the
  // complex-step check below measures errors against the larger of |cs| and one blade's share.
  const grids::shape::ShapeParameterisation one(h->mesh, blade_shape(h->mesh, false));
  const grids::shape::SurfaceToVolume chain1(h->mesh, one, dp);
  const auto sg1 = rotor_shape_gradients(h->mesh, solver.linearisation(), c, h->q, fns, adj.adjoints, chain1, design);
  for (std::size_t k = 0; k < fns.size(); ++k)
    for (int v = 0; v < 3; ++v)
      std::printf("%-4s d/dtwist:%d  both blades %+.10e  blade 1 %+.10e  ratio %.4f\n", fns[k].name.c_str(), v + 1,
                  sg.gradient[k][static_cast<std::size_t>(v)], sg1.gradient[k][static_cast<std::size_t>(v)],
                  sg.gradient[k][static_cast<std::size_t>(v)] / sg1.gradient[k][static_cast<std::size_t>(v)]);

  // Tangents first (one linear solve each), then the complex steps (~5000 iterations each).
  // All three twist stations (issue 4: three shape variables of each kind), then one of each other kind.
  const std::vector<std::string> names = {"shape:twist:1",       "shape:twist:2",    "shape:twist:3", "shape:thickness:2:1",
                                          "shape:camber:3:2", "shape:chord:2", "shape:sweep:3"};
  for (const auto& name : names) {
    const int v = shape.index_of(name);
    LinearSolveResult ts;
    const auto tan = rotor_shape_tangent(solver, h->mesh, c, h->q, fns, chain, design, v, &ts);
    EXPECT_TRUE(ts.converged);
    for (std::size_t k = 0; k < fns.size(); ++k)
      expect_rel(tan[k], sg.gradient[k][static_cast<std::size_t>(v)], 1e-10, fns[k].name + "/" + name + " tan-adj",
                 std::abs(sg1.gradient[k][static_cast<std::size_t>(v)]));
  }
  ComplexStepParams cp;
  cp.max_iterations = 8000;
  cp.imaginary_drop_orders = 10.0;
  for (const auto& name : names) {
    const int v = shape.index_of(name);
    std::vector<std::complex<double>> dc(design.size(), 0.0);
    dc[static_cast<std::size_t>(v)] = std::complex<double>(0.0, cp.step);
    const auto xc = chain.coordinates(dc);
    const auto cs = rotor_complex_step_coordinate_derivatives(c, h->mesh, xc, h->q, fns, cp);
    std::printf("%s: complex step %d iterations, %.2f orders\n", name.c_str(), cs.iterations, cs.imaginary_orders);
    EXPECT_TRUE(cs.converged);
    for (std::size_t k = 0; k < fns.size(); ++k) {
      EXPECT_NEAR(cs.values[k], adj.functions[k].value, 1e-12 * std::abs(adj.functions[k].value));
      expect_rel(sg.gradient[k][static_cast<std::size_t>(v)], cs.derivative[k], 1e-8, fns[k].name + "/" + name + " adj-cs",
                 std::abs(sg1.gradient[k][static_cast<std::size_t>(v)]));
    }
  }
  for (std::size_t k = 0; k < fns.size(); ++k) {
    std::printf("%s = %.8e: d/dtwist(1..3) %+.6e %+.6e %+.6e per degree\n", fns[k].name.c_str(),
                adj.functions[k].value, sg.gradient[k][0], sg.gradient[k][1], sg.gradient[k][2]);
  }
}

}  // namespace
}  // namespace rmdo::flow
