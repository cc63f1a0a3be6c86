// Grid sensitivities of the rotating-frame residual and of the rotor outputs (docs/theory.md,
// Eqs. AR.9–AR.14; flow/adjoint/rotor_shape_gradients.hpp), kernel level on perturbed 4³ boxes
// (farfield x, symmetry y, slip walls z; Ω = 0.45 about a tilted, off-origin axis):
//  - the active face speeds at the mesh coordinates are rotating_frame_face_speeds bitwise;
//  - their Dual<1> tangent against the complex step, their adjoint (∂s/∂X)ᵀ s̄ by the
//    dot-product test;
//  - dR/dX δX (held face speeds + ∂R/∂s ∂s/∂X δX + the source's volume change) and ∂f/∂X δX
//    against central differences of the primal's own pieces on the moved grid
//    (build_flow_geometry, rotating_frame_face_speeds, compute_residual,
//    add_rotating_frame_source, rotor_output_coefficients);
//  - ⟨x̄_f, δX⟩ (rotor_coordinate_sensitivity) = ψᵀ dR/dX δX + ∂f/∂X δX;
//  - the same with a van Albada limiter frozen at values other than those of the state.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <complex>
#include <random>

#include "core/dual.hpp"
#include "flow/adjoint/linearised_residual.hpp"
#include "flow/adjoint/rotor_shape_gradients.hpp"
#include "flow/rotating_frame.hpp"
#include "flow_test_support.hpp"

namespace rmdo::flow {
namespace {

using namespace adjoint;
using grids::BoxElements;
using C = std::complex<double>;

grids::Mesh rotor_box(BoxElements elements) {
  grids::BoxParams p;
  p.cells = {4, 4, 4};
  p.elements = elements;
  p.perturbation = 0.2;
  p.bc_codes = {5000, 5000, 6662, 6662, 3000, 3000};
  return grids::generate_box(p);
}

RotatingFrame frame() {
  RotatingFrame f;
  f.origin = {0.1, -0.2, 0.05};
  f.axis = {0.2, -0.1, 1.0};
  f.omega = 0.45;
  return f;
}

std::vector<double> random_vector(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(n);
  for (auto& x : v) x = u(rng);
  return v;
}

double dot(std::span<const double> a, std::span<const double> b) {
  double s = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) s += a[k] * b[k];
  return s;
}

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

TEST(RotorGridSensitivity, ActiveFaceSpeedsAreTheFramesBitwise) {
  for (const auto el : {BoxElements::hexa, BoxElements::tetra, BoxElements::prism, BoxElements::mixed}) {
    const auto mesh = rotor_box(el);
    const auto geom = build_flow_geometry(mesh);
    const auto ref = rotating_frame_face_speeds(mesh, geom, frame());
    const auto got = rotating_frame_face_speeds_at<double>(mesh, geom, frame(), mesh.coords);
    ASSERT_EQ(got.edge.size(), ref.edge_face_speeds.size());
    ASSERT_EQ(got.boundary.size(), ref.boundary_face_speeds.size());
    for (std::size_t k = 0; k < got.edge.size(); ++k) EXPECT_EQ(got.edge[k], ref.edge_face_speeds[k]);
    for (std::size_t k = 0; k < got.boundary.size(); ++k) EXPECT_EQ(got.boundary[k], ref.boundary_face_speeds[k]);
  }
}

TEST(RotorGridSensitivity, FaceSpeedTangentMatchesComplexStepAndItsAdjointIsTheTranspose) {
  for (const auto el : {BoxElements::mixed, BoxElements::tetra}) {
    const auto mesh = rotor_box(el);
    const auto geom = build_flow_geometry(mesh);
    const auto dx = random_vector(3 * mesh.coords.size(), 11);
    const double h = 1e-30;
    std::vector<grids::Vector3<Dual<1>>> xd(mesh.coords.size());
    std::vector<grids::Vector3<C>> xc(mesh.coords.size());
    for (std::size_t i = 0; i < xd.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        xd[i][c] = Dual<1>(mesh.coords[i][c], {dx[3 * i + c]});
        xc[i][c] = C(mesh.coords[i][c], h * dx[3 * i + c]);
      }
    const auto sd = rotating_frame_face_speeds_at<Dual<1>>(mesh, geom, frame(), xd);
    const auto sc = rotating_frame_face_speeds_at<C>(mesh, geom, frame(), xc);
    double worst = 0.0, scale = 0.0;
    for (std::size_t k = 0; k < sd.edge.size(); ++k) {
      worst = std::max(worst, std::abs(sd.edge[k].deriv(0) - sc.edge[k].imag() / h));
      scale = std::max(scale, std::abs(sd.edge[k].deriv(0)));
    }
    for (std::size_t k = 0; k < sd.boundary.size(); ++k)
      worst = std::max(worst, std::abs(sd.boundary[k].deriv(0) - sc.boundary[k].imag() / h));
    std::printf("face speeds: Dual<1> vs complex step %.2e of %.2e\n", worst, scale);
    EXPECT_LE(worst, 1e-13 * scale);  // both exact: round-off only
    // ⟨s̄, ∂s/∂X δX⟩ = ⟨(∂s/∂X)ᵀ s̄, δX⟩
    const auto eb = random_vector(sd.edge.size(), 12);
    const auto bb = random_vector(sd.boundary.size(), 13);
    std::vector<double> xbar(dx.size(), 0.0);
    add_face_speed_coordinate_adjoint(mesh, geom, frame(), eb, bb, xbar);
    double lhs = 0.0;
    for (std::size_t k = 0; k < sd.edge.size(); ++k) lhs += eb[k] * sd.edge[k].deriv(0);
    for (std::size_t k = 0; k < sd.boundary.size(); ++k) lhs += bb[k] * sd.boundary[k].deriv(0);
    std::printf("face-speed dot product: rel %.2e\n", rel(dot(xbar, dx), lhs));
    EXPECT_LE(rel(dot(xbar, dx), lhs), 1e-13) << dot(xbar, dx) << " vs " << lhs;
  }
}

struct Setup {
  grids::Mesh mesh;
  FlowGeometry geom;
  AleTerms speeds;
  RotorAdjointContext ctx;
  std::vector<double> q;
};

std::unique_ptr<Setup> setup(BoxElements el, int order) {
  auto s = std::make_unique<Setup>();
  s->mesh = rotor_box(el);
  s->geom = build_flow_geometry(s->mesh);
  const auto f = frame();
  s->speeds = rotating_frame_face_speeds(s->mesh, s->geom, f);
  ResidualParams p;
  p.freestream = {0.0, 0.0, 0.0};
  p.gradient = GradientMethod::least_squares;
  p.reconstruction.order = order;
  p.ale = &s->speeds;
  s->q = testing::smooth_state(s->mesh, Freestream{0.4, 3.0, 1.0}, p.gas, 0.08);
  ForceParams fp;
  fp.moment_point = {0.3, -0.1, 0.2};
  s->ctx.outputs.flow = {&s->geom, p, fp, nullptr};
  s->ctx.outputs.rotor.radius = 1.3;
  s->ctx.outputs.rotor.tip_mach = std::abs(f.omega) * 1.3;
  s->ctx.outputs.rotor.hub = {0.1, -0.2, 0.05};
  s->ctx.outputs.rotor.axis = {0.2, -0.1, 1.0};
  s->ctx.frame = f;
  return s;
}

/// The rotating-frame residual (+ source) and the coefficients of the primal at X + t δX.
void primal_at(const Setup& s, std::span<const double> dx, double t, std::vector<double>& r,
               std::array<double, n_rotor_coefficients>& c, const std::vector<double>* limiter) {
  grids::Mesh m = s.mesh;
  for (std::size_t i = 0; i < m.coords.size(); ++i)
    for (int d = 0; d < 3; ++d) m.coords[i][d] += t * dx[3 * i + d];
  const auto g = build_flow_geometry(m);
  const auto speeds = rotating_frame_face_speeds(m, g, s.ctx.frame);
  ResidualParams p = s.ctx.outputs.flow.residual;
  p.ale = &speeds;
  ResidualWorkspace<double> ws;
  if (limiter) ws.limiter = *limiter;
  r.assign(s.q.size(), 0.0);
  compute_residual<double>(g, p, s.q, r, ws);
  add_rotating_frame_source<double>(g, s.ctx.frame.omega_vector(), s.q, r);
  RotorOutputContext oc = s.ctx.outputs;
  oc.flow.geometry = &g;
  c = rotor_output_coefficients(oc, s.q);
}

std::vector<RotorOutputFunction> functions() {
  return {RotorOutputFunction::coefficient(RotorCoefficient::ct), RotorOutputFunction::coefficient(RotorCoefficient::cq),
          RotorOutputFunction::coefficient(RotorCoefficient::fm), RotorOutputFunction::coefficient(RotorCoefficient::cmx),
          RotorOutputFunction::coefficient(RotorCoefficient::cmy),
          {"composite", {{RotorCoefficient::ct, 3.0, 0.01, 2.0}, {RotorCoefficient::cq, -2.0, 0.0, 1.0}}}};
}

/// With `frozen`: van Albada, its values frozen at 0.9× those of q (so that a limiter
/// re-evaluated at q would differ), as a primal that froze its limiter earlier leaves them.
void check_residual_and_outputs(BoxElements el, int order, bool frozen = false) {
  const auto s = setup(el, order);
  const auto dx = random_vector(3 * s->mesh.coords.size(), 21);
  ResidualWorkspace<double> ws;
  std::vector<double> limiter;
  const std::vector<double>* lim = nullptr;
  if (frozen) {
    auto& rp = s->ctx.outputs.flow.residual;
    rp.reconstruction.limiter = Limiter::van_albada;
    std::vector<double> r(s->q.size());
    compute_residual<double>(s->geom, rp, s->q, r, ws);
    for (auto& x : ws.limiter) x *= 0.9;
    limiter = ws.limiter;
    lim = &limiter;
    rp.freeze_limiter = true;
  }
  const LinearisedResidual lin(s->geom, s->ctx.outputs.flow.residual, s->q, ws, true, {},
                               s->ctx.frame.omega_vector());
  std::vector<double> drdx(s->q.size());
  rotor_residual_coordinate_tangent(s->mesh, lin, s->ctx, s->q, dx, drdx, lim);
  const auto fns = functions();
  const auto dfdx = rotor_output_coordinate_tangent(s->mesh, s->ctx, s->q, fns, dx);
  // Central differences of the primal pieces, h = 1e-6: truncation ~h² ≈ 1e-12, round-off
  // ~1e-16/h ≈ 1e-10 relative (measured ≤ 2e-9 on C_MX): tolerance 2e-8.
  const double h = 1e-6;
  std::vector<double> rp, rm;
  std::array<double, n_rotor_coefficients> cp, cm;
  primal_at(*s, dx, h, rp, cp, lim);
  primal_at(*s, dx, -h, rm, cm, lim);
  double worst = 0.0, scale = 0.0;
  for (std::size_t k = 0; k < drdx.size(); ++k) {
    const double fd = (rp[k] - rm[k]) / (2.0 * h);
    worst = std::max(worst, std::abs(drdx[k] - fd));
    scale = std::max(scale, std::abs(fd));
  }
  std::printf("dR/dX dX vs central difference: max error %.2e of max %.2e\n", worst, scale);
  EXPECT_LE(worst, 2e-8 * scale) << "dR/dX dX vs central difference";
  for (std::size_t k = 0; k < fns.size(); ++k) {
    const double fp = evaluate_rotor_output(fns[k], cp), fm = evaluate_rotor_output(fns[k], cm);
    std::printf("%s: df/dX dX %+.10e, central difference rel %.2e\n", fns[k].name.c_str(), dfdx[k],
                rel(dfdx[k], (fp - fm) / (2.0 * h)));
    EXPECT_LE(rel(dfdx[k], (fp - fm) / (2.0 * h)), 2e-8) << fns[k].name << ": " << dfdx[k];
  }
  // The adjoint: ⟨x̄_f, δX⟩ = ψᵀ dR/dX δX + ∂f/∂X δX for a random ψ.
  const auto psi = random_vector(s->q.size(), 22);
  const double psir = dot(psi, drdx);
  for (std::size_t k = 0; k < fns.size(); ++k) {
    const auto xbar = rotor_coordinate_sensitivity(s->mesh, lin, s->ctx, fns[k], s->q, psi, lim);
    const double lhs = dot(xbar, dx), rhs = psir + dfdx[k];
    std::printf("%s: <xbar, dX> %+.14e, psi dR/dX dX + df/dX dX rel %.2e\n", fns[k].name.c_str(), lhs, rel(lhs, rhs));
    EXPECT_LE(rel(lhs, rhs), 1e-12) << fns[k].name << ": " << lhs << " vs " << rhs;
  }
}

TEST(RotorGridSensitivity, SecondOrderMixedBoxResidualOutputsAndAdjoint) {
  check_residual_and_outputs(BoxElements::mixed, 2);
}

TEST(RotorGridSensitivity, FirstOrderTetBoxResidualOutputsAndAdjoint) {
  check_residual_and_outputs(BoxElements::tetra, 1);
}

TEST(RotorGridSensitivity, FrozenVanAlbadaMixedBoxResidualOutputsAndAdjoint) {
  check_residual_and_outputs(BoxElements::mixed, 2, true);
}

TEST(RotorGridSensitivity, AFrozenLimiterNeedsItsValues) {
  auto s = setup(BoxElements::hexa, 2);
  s->ctx.outputs.flow.residual.reconstruction.limiter = Limiter::van_albada;
  ResidualWorkspace<double> ws;
  const LinearisedResidual lin(s->geom, s->ctx.outputs.flow.residual, s->q, ws, true, {}, s->ctx.frame.omega_vector());
  s->ctx.outputs.flow.residual.freeze_limiter = true;
  const auto psi = random_vector(s->q.size(), 3);
  EXPECT_THROW(rotor_coordinate_sensitivity(s->mesh, lin, s->ctx, functions()[0], s->q, psi), InputError);
}

}  // namespace
}  // namespace rmdo::flow
