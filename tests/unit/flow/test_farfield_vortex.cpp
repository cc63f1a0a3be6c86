// Far-field point-vortex correction (flow/farfield_vortex.hpp, Eq. F.12a): the vortex velocity
// against the Prandtl–Glauert potential it comes from, its circulation, the thermodynamic state,
// and the solver's circulation Γ = ½ U∞ c CL of a converged NACA 0012 run.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "core/mpi_comm.hpp"
#include "flow/farfield_vortex.hpp"
#include "flow/farfield_vortex_update.hpp"
#include "flow/residual.hpp"
#include "flow/steady_solver.hpp"
#include "flow/two_dimensional.hpp"
#include "grids/generators/airfoil_ogrid.hpp"

namespace rmdo::flow {
namespace {

constexpr double pi = std::numbers::pi;

// φ = −Γ/(2π) atan2(β y′, x′) in wind axes (x′ along u∞): the compressible vortex potential,
// written independently of the kernel's closed-form velocity.
double potential(double dx, double dz, double gamma_c, double mach, double alpha) {
  const double beta = std::sqrt(1.0 - mach * mach);
  const double xw = dx * std::cos(alpha) + dz * std::sin(alpha);
  const double yw = dz * std::cos(alpha) - dx * std::sin(alpha);
  return -gamma_c / (2.0 * pi) * std::atan2(beta * yw, xw);
}

TEST(FarfieldVortex, VelocityIsTheGradientOfThePrandtlGlauertPotential) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> radius(2.0, 150.0), angle(-pi, pi);
  for (const double mach : {0.0, 0.5, 0.8, 0.95}) {
    for (const double alpha_deg : {0.0, 1.25, -7.0, 30.0}) {
      const double alpha = alpha_deg * pi / 180.0, gamma_c = 0.37;
      for (int k = 0; k < 40; ++k) {
        const double r = radius(rng), t = angle(rng);
        const double dx = r * std::cos(t), dz = r * std::sin(t);
        const auto u = point_vortex_velocity(dx, dz, gamma_c, mach, alpha);
        // Central differences, h = 1e-4 r: truncation O(h²/r²) ~ 1e-8 of |u|; the atan2 cut
        // (x′ < 0, y′ = 0) is avoided by differencing the unwrapped difference of angles.
        const double h = 1e-4 * r;
        const auto diff = [&](double a, double b) {
          double d = a - b;
          if (d > 0.5 * gamma_c) d -= gamma_c;  // φ jumps by Γ across the cut
          if (d < -0.5 * gamma_c) d += gamma_c;
          return d;
        };
        const double ux = diff(potential(dx + h, dz, gamma_c, mach, alpha), potential(dx - h, dz, gamma_c, mach, alpha)) /
                          (2.0 * h);
        const double uz = diff(potential(dx, dz + h, gamma_c, mach, alpha), potential(dx, dz - h, gamma_c, mach, alpha)) /
                          (2.0 * h);
        const double scale = gamma_c / (2.0 * pi * r) / std::sqrt(1.0 - mach * mach);  // the largest |u|
        EXPECT_NEAR(u[0], ux, 1e-7 * scale) << "M " << mach << " alpha " << alpha_deg << " r " << r << " t " << t;
        EXPECT_NEAR(u[1], uz, 1e-7 * scale) << "M " << mach << " alpha " << alpha_deg << " r " << r << " t " << t;
      }
    }
  }
}

TEST(FarfieldVortex, IncompressibleLimitIsThePlainClockwiseVortex) {
  // M → 0: u = Γ/(2πr) (sin θ, −cos θ), whatever α (the Kutta–Joukowski sign: Γ > 0, lift up).
  for (const double t : {0.3, 1.2, 2.9, -2.0}) {
    const double r = 7.0, gamma_c = 0.2;
    const auto u = point_vortex_velocity(r * std::cos(t), r * std::sin(t), gamma_c, 0.0, 0.4);
    EXPECT_NEAR(u[0], gamma_c / (2.0 * pi * r) * std::sin(t), 1e-16);
    EXPECT_NEAR(u[1], -gamma_c / (2.0 * pi * r) * std::cos(t), 1e-16);
  }
}

// ∮ u·dl counter-clockwise along a smooth closed curve x(s), trapezoid rule (spectral for a
// periodic integrand).
template <class Curve>
double circulation(const Curve& curve, double mach, double alpha, double gamma_c, int n = 4000) {
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double s = 2.0 * pi * k / n, h = 1e-6;
    const auto [x, z] = curve(s);
    const auto [xp, zp] = curve(s + h);
    const auto [xm, zm] = curve(s - h);
    const auto u = point_vortex_velocity(x, z, gamma_c, mach, alpha);
    sum += u[0] * (xp - xm) / (2.0 * h) + u[1] * (zp - zm) / (2.0 * h);
  }
  return sum * 2.0 * pi / n;
}

TEST(FarfieldVortex, CirculationAboutAnyLoopAroundTheCentreIsMinusGamma) {
  const double gamma_c = 0.18, alpha = 1.25 * pi / 180.0;
  for (const double mach : {0.5, 0.8}) {
    const auto circle = [](double s) { return std::pair{20.0 * std::cos(s), 20.0 * std::sin(s)}; };
    const auto ellipse = [](double s) { return std::pair{3.0 + 40.0 * std::cos(s), -1.0 + 9.0 * std::sin(s)}; };
    const auto aside = [](double s) { return std::pair{30.0 + 5.0 * std::cos(s), 2.0 + 5.0 * std::sin(s)}; };
    // Clockwise vortex: −Γ counter-clockwise; zero about a loop that leaves the centre outside
    // (the field is irrotational there). The central difference of the tangent costs ~1e-10.
    EXPECT_NEAR(circulation(circle, mach, alpha, gamma_c), -gamma_c, 1e-9);
    EXPECT_NEAR(circulation(ellipse, mach, alpha, gamma_c), -gamma_c, 1e-9);
    EXPECT_NEAR(circulation(aside, mach, alpha, gamma_c), 0.0, 1e-9);
  }
}

TEST(FarfieldVortex, StateHasTheFreeStreamsEntropyAndTotalEnthalpy) {
  const GasModel gas;
  const Freestream fs{0.8, 1.25, 0.0};
  FarfieldVortex v;
  v.enabled = true;
  v.circulation = 0.5 * 0.8 * 0.35;  // ½ U∞ c CL
  const double g = gas.gamma;
  const Prim<double> winf = fs.primitive(gas);
  const double h_inf = g / (g - 1.0) * winf.p / winf.rho + 0.5 * fs.mach * fs.mach;
  for (const double t : {0.0, 1.0, 2.0, 3.0, 4.0, 5.0}) {
    const double r = 20.0;
    const auto w = vortex_farfield_state<double>(v, fs, gas, 0.25 + r * std::cos(t), r * std::sin(t));
    const double q2 = w.u[0] * w.u[0] + w.u[1] * w.u[1] + w.u[2] * w.u[2];
    EXPECT_NEAR(w.p / std::pow(w.rho, g), winf.p / std::pow(winf.rho, g), 1e-15);
    EXPECT_NEAR(g / (g - 1.0) * w.p / w.rho + 0.5 * q2, h_inf, 1e-15);
    EXPECT_EQ(w.u[1], 0.0);
    // The velocity is the free stream's plus the vortex's.
    const auto uv = point_vortex_velocity(r * std::cos(t), r * std::sin(t), v.circulation, fs.mach, 1.25 * pi / 180.0);
    EXPECT_NEAR(w.u[0], winf.u[0] + uv[0], 1e-15);
    EXPECT_NEAR(w.u[2], winf.u[2] + uv[1], 1e-15);
  }
  // Γ = 0 is the free stream (to round-off of a² = 1 + (γ−1)/2 (M² − |u∞|²)).
  v.circulation = 0.0;
  const auto w = vortex_farfield_state<double>(v, fs, gas, 3.0, 40.0);
  EXPECT_NEAR(w.rho, 1.0, 1e-15);
  EXPECT_NEAR(w.p, winf.p, 1e-15);
}

TEST(FarfieldVortex, OnlyFarfieldNodesSeeTheCorrection) {
  ResidualParams rp;
  rp.freestream = {0.5, 1.25, 0.0};
  const Prim<double> winf = rp.freestream.primitive(rp.gas);
  rp.farfield_vortex.circulation = 0.1;
  // Disabled: the free stream, bit for bit.
  auto w = farfield_outside_state(rp, BcKind::farfield, 10.0, 5.0, winf);
  EXPECT_EQ(w.rho, winf.rho);
  EXPECT_EQ(w.u, winf.u);
  rp.farfield_vortex.enabled = true;
  w = farfield_outside_state(rp, BcKind::subsonic_outflow, 10.0, 5.0, winf);
  EXPECT_EQ(w.p, winf.p);
  w = farfield_outside_state(rp, BcKind::farfield, 10.0, 5.0, winf);
  EXPECT_GT(std::abs(w.u[0] - winf.u[0]), 1e-4);
}

TEST(FarfieldVortex, ConvergedSolveHoldsTheCirculationOfItsOwnLift) {
  // NACA 0012, M 0.5, α 1.25°, a 48×16 O-grid to 20 chords, Newton–Krylov to 10 orders with the
  // correction: the residual converges with Γ updated every iteration, and Γ = ½ U∞ c CL
  // (S_ref = c × span = 1) of the final state.
  grids::AirfoilOgridParams p;
  p.n_around = 48;
  p.n_layers = 16;
  p.first_spacing = 4e-3;
  p.farfield_radius = 20.0;
  p.trailing_edge = grids::TrailingEdgeShape::sharp;
  p.wall_bc = 3000;
  const auto mesh = grids::generate_airfoil_ogrid(grids::naca_section("0012", true), p);
  const auto geom = build_flow_geometry(mesh);
  ResidualParams rp;
  rp.freestream = {0.5, 1.25, 0.0};
  rp.farfield_vortex.enabled = true;
  SolverParams sp;
  sp.max_iterations = 200;
  sp.preconditioner = SolverParams::Preconditioner::ilu0;
  sp.linear_iterations = 10;
  sp.cfl_end = 1000.0;
  sp.cfl_ramp_iterations = 20;
  sp.newton.enabled = true;
  const auto comm = Communicator::serial();
  SteadySolver solver(geom, rp, sp, ForceParams{}, comm);
  solver.initialise_freestream();
  const auto result = solver.solve();
  EXPECT_EQ(result.status, SolveStatus::converged);
  EXPECT_GE(result.orders_dropped, 10.0);
  const double cl = solver.forces().cl;
  EXPECT_GT(cl, 0.1);
  rp.farfield_vortex.span = 1.0;
  EXPECT_NEAR(farfield_vortex_circulation(geom, solver.state(), rp, ForceParams{}, comm), 0.5 * 0.5 * cl, 1e-12);
  // A grid that is no one-layer extrusion along y is refused by the solver.
  grids::AirfoilOgridParams two = p;
  two.span = 2.0;
  auto tall = grids::generate_airfoil_ogrid(grids::naca_section("0012", true), two);
  tall.coords[0][1] = 0.5;  // one node off both planes
  const auto bad = build_flow_geometry(tall);
  EXPECT_THROW(SteadySolver(bad, rp, sp, ForceParams{}, comm), InputError);
}

// The classic check: NACA 0012, M 0.5, α 1.25°, 64-point O-grids to 20 and 100 chords with the
// same wall spacing and growth ratio (24 and 29 layers: q = 1.367), so the inner layers agree;
// NK to 10 orders in the 2-D mode, with and without the correction.
TEST(FarfieldVortex, ShortFarfieldWithTheCorrectionGivesTheLiftOfALongOne) {
  double cl[2][2];
  const auto comm = Communicator::serial();
  for (int g = 0; g < 2; ++g) {
    grids::AirfoilOgridParams p;
    p.n_around = 64;
    p.n_layers = g ? 29 : 24;
    p.first_spacing = 4e-3;
    p.farfield_radius = g ? 100.0 : 20.0;
    p.trailing_edge = grids::TrailingEdgeShape::sharp;
    p.wall_bc = 3000;
    const auto mesh = grids::generate_airfoil_ogrid(grids::naca_section("0012", true), p);
    const auto planar = fold_two_dimensional(build_flow_geometry(mesh));
    for (int v = 0; v < 2; ++v) {
      ResidualParams rp;
      rp.freestream = {0.5, 1.25, 0.0};
      rp.farfield_vortex.enabled = v == 1;
      rp.farfield_vortex.span = planar.span;
      SolverParams sp;
      sp.max_iterations = 200;
      sp.preconditioner = SolverParams::Preconditioner::ilu0;
      sp.linear_iterations = 10;
      sp.cfl_end = 1000.0;
      sp.cfl_ramp_iterations = 20;
      sp.newton.enabled = true;
      SteadySolver solver(planar.geometry, rp, sp, ForceParams{}, comm);
      solver.initialise_freestream();
      const auto result = solver.solve();
      EXPECT_EQ(result.status, SolveStatus::converged);
      cl[g][v] = solver.forces().cl;
      std::printf("R %3.0f vortex %d: %d iterations, %.2f orders, CL %.6f\n", p.farfield_radius, v,
                  result.iterations, result.orders_dropped, cl[g][v]);
    }
  }
  const double plain = std::abs(cl[0][0] - cl[1][0]), corrected = std::abs(cl[0][1] - cl[1][1]);
  // Measured (docs/verification.md): the correction adds 2.3 % of the lift at 20 chords and 0.46 %
  // at 100; the uncorrected lifts differ by 1.5 %, the corrected ones by 0.24 %, which is the two
  // grids' own difference (their outer layers and the marching blend differ). Limits with a
  // margin of 1.5 or more.
  EXPECT_GT(plain, 0.01 * cl[1][1]);
  EXPECT_LT(corrected, 0.25 * plain);
  // The correction raises the lift (the uniform far field's missing upwash) by O(c/R): the
  // 20-chord change is 100/20 = 5 times the 100-chord one (measured 4.88).
  const double ratio = (cl[0][1] - cl[0][0]) / (cl[1][1] - cl[1][0]);
  EXPECT_GT(cl[1][1], cl[1][0]);
  EXPECT_GT(ratio, 4.0);
  EXPECT_LT(ratio, 6.0);
}

}  // namespace
}  // namespace rmdo::flow
