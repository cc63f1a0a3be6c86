// grids/shape: the optional chord-scale and sweep section variables (issue 4 item 2; docs/theory.md
// Eqs. SH.11–SH.12): D = 0 reproduces the surface bit for bit; a chord scale ε at a station
// scales the section about the pitch axis by 1 + ε(s) (chord and thickness alike, so the chord
// grows by ε c and t/c is kept), linear in the span between stations like twist; a sweep Δ
// shifts the section by Δ(s) along the chord direction after the twist; dX_s/dD by Dual
// (tangent and transpose) against complex step ≤ 1e-12 for every variable, on a tapered swept
// blade, on rotor blade copies, and through the elasticity chain on an airfoil O-grid.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>

#include "core/errors.hpp"
#include "grids/generators/airfoil_ogrid.hpp"
#include "grids/generators/airfoil_section.hpp"
#include "grids/shape/shape_parameterisation.hpp"
#include "grids/shape/surface_to_volume.hpp"

namespace rmdo::grids::shape {
namespace {

using C = std::complex<double>;
constexpr double h = 1e-30;
constexpr double pi = 3.14159265358979323846;

// NACA 0012 sections at 5 span stations (span along y), chord 1 − 0.3 s, leading edge swept
// back by 0.1 s; shifted by r0 along the span.
std::vector<Point> blade_points(double r0 = 0.0) {
  const NacaProfile naca("0012", true);
  std::vector<Point> pts;
  for (int k = 0; k < 5; ++k) {
    const double s = 0.25 * k, chord = 1.0 - 0.3 * s, le = 0.1 * s;
    for (int i = 0; i <= 10; ++i) {
      const double x = 0.5 * (1.0 - std::cos(pi * i / 10.0));
      const auto u = naca.upper(x), l = naca.lower(x);
      pts.push_back({le + chord * u[0], s + r0, chord * u[1]});
      if (i > 0 && i < 10) pts.push_back({le + chord * l[0], s + r0, chord * l[1]});
    }
  }
  return pts;
}

// A mesh of `n_blades` copies of the blade (rotated by 2πk/n about z, patches blade1..), each
// a triangle fan touching every node.
Mesh blades_mesh(int n_blades, double r0) {
  Mesh m;
  const auto b = blade_points(r0);
  for (int k = 0; k < n_blades; ++k) {
    const double psi = 2.0 * pi * k / n_blades, c = std::cos(psi), sn = std::sin(psi);
    const Index off = static_cast<Index>(m.coords.size());
    for (const auto& p : b) m.coords.push_back({c * p[0] - sn * p[1], sn * p[0] + c * p[1], p[2]});
    m.patches.push_back({k + 1, 3000, "blade" + std::to_string(k + 1)});
    for (std::size_t n = 0; n + 2 < b.size(); n += 3) {
      m.tris.push_back({off + static_cast<Index>(n), off + static_cast<Index>(n + 1), off + static_cast<Index>(n + 2)});
      m.tri_tags.push_back(k + 1);
    }
    const Index last = off + static_cast<Index>(b.size()) - 1;
    m.tris.push_back({last - 2, last - 1, last});
    m.tri_tags.push_back(k + 1);
  }
  return m;
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// Every variable: Dual tangent vs complex step (1e-12 of the largest component) and the
// transpose's dot-product test.
void check_derivatives(const ShapeParameterisation& shape, const std::vector<double>& d) {
  const int nv = shape.n_variables();
  std::vector<double> xbar(3 * shape.surface_nodes().size());
  for (std::size_t k = 0; k < xbar.size(); ++k) xbar[k] = std::sin(0.37 * k + 0.1);
  const auto dbar = shape.transpose(d, xbar);
  for (int v = 0; v < nv; ++v) {
    std::vector<C> dc(d.begin(), d.end());
    dc[v] += C(0.0, h);
    const auto xc = shape.surface<C>(dc);
    std::vector<double> cs(3 * xc.size());
    for (std::size_t n = 0; n < xc.size(); ++n)
      for (int c = 0; c < 3; ++c) cs[3 * n + c] = xc[n][c].imag() / h;
    std::vector<double> e(nv, 0.0);
    e[v] = 1.0;
    const auto t = shape.tangent(d, e);
    const double scale = max_abs(cs);
    EXPECT_GT(scale, 1e-6) << shape.names()[v];  // every variable moves the surface
    double err = 0.0, dotp = 0.0;
    for (std::size_t k = 0; k < cs.size(); ++k) {
      err = std::max(err, std::abs(t[k] - cs[k]));
      dotp += cs[k] * xbar[k];
    }
    EXPECT_LE(err, 1e-12 * scale) << shape.names()[v];
    EXPECT_NEAR(dbar[v], dotp, 1e-12 * std::max(1.0, std::abs(dotp))) << shape.names()[v];
  }
}

SectionShapeParams blade_params() {
  SectionShapeParams p;
  p.origin = {0.25, 0.0, 0.0};
  p.stations = {0.0, 0.5, 1.0};
  p.n_bumps = 2;
  p.chord = true;
  p.sweep = true;
  return p;
}

// Hat function of station k ∈ {0, 1, 2} at span s (stations 0, 0.5, 1; clamped outside).
double hat(int k, double s) {
  const double st[3] = {0.0, 0.5, 1.0};
  s = std::clamp(s, 0.0, 1.0);
  if (k > 0 && s <= st[k] && s >= st[k - 1]) return (s - st[k - 1]) / (st[k] - st[k - 1]);
  if (k < 2 && s >= st[k] && s <= st[k + 1]) return (st[k + 1] - s) / (st[k + 1] - st[k]);
  return s == st[k] ? 1.0 : 0.0;
}

TEST(ShapeChordSweep, BladeChordScaleAndSweepAreExact) {
  const auto pts = blade_points();
  const SectionShape s(pts, blade_params());
  ASSERT_EQ(s.n_variables(), 3 + 6 + 6 + 3 + 3);
  const auto names = s.names();
  EXPECT_EQ(names[15], "shape:chord:1");
  EXPECT_EQ(names[17], "shape:chord:3");
  EXPECT_EQ(names[18], "shape:sweep:1");
  EXPECT_EQ(names[20], "shape:sweep:3");
  std::vector<Vec3<double>> out(pts.size());
  // D = 0: the reference surface bit for bit.
  std::vector<double> d(21, 0.0);
  s.positions<double>(d, out);
  for (std::size_t n = 0; n < pts.size(); ++n)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(out[n][c], pts[n][c]);
  // Chord scale ε at station 2: every section scaled by 1 + ε hat(s) about the pitch axis
  // (x = 0.25, z = 0), in chord and thickness alike; the span coordinate is untouched.
  const double eps = 1e-3;
  d[16] = eps;
  s.positions<double>(d, out);
  for (std::size_t n = 0; n < pts.size(); ++n) {
    const double e = eps * hat(1, pts[n][1]);
    EXPECT_NEAR(out[n][0], 0.25 + (1.0 + e) * (pts[n][0] - 0.25), 1e-15);
    EXPECT_NEAR(out[n][2], (1.0 + e) * pts[n][2], 1e-15);
    EXPECT_EQ(out[n][1], pts[n][1]);
  }
  // The chord (extreme chordwise nodes) and thickness (extreme z) of each section grow by
  // ε hat(s) c and ε hat(s) t: t/c kept.
  for (int k = 0; k < 5; ++k) {
    const double span = 0.25 * k;
    double xmin = 1e9, xmax = -1e9, zmin = 1e9, zmax = -1e9, x0min = 1e9, x0max = -1e9, z0min = 1e9, z0max = -1e9;
    for (std::size_t n = 0; n < pts.size(); ++n) {
      if (pts[n][1] != span) continue;
      xmin = std::min(xmin, out[n][0]), xmax = std::max(xmax, out[n][0]);
      zmin = std::min(zmin, out[n][2]), zmax = std::max(zmax, out[n][2]);
      x0min = std::min(x0min, pts[n][0]), x0max = std::max(x0max, pts[n][0]);
      z0min = std::min(z0min, pts[n][2]), z0max = std::max(z0max, pts[n][2]);
    }
    const double c0 = x0max - x0min, t0 = z0max - z0min, e = eps * hat(1, span);
    EXPECT_NEAR(c0, 1.0 - 0.3 * span, 1e-12);
    EXPECT_NEAR((xmax - xmin) - c0, e * c0, 1e-15) << "section " << k;
    EXPECT_NEAR((zmax - zmin) / (xmax - xmin), t0 / c0, 1e-14) << "section " << k;
  }
  // Sweep Δ at the tip station: a chordwise shift Δ hat(s), the root section fixed exactly.
  d.assign(21, 0.0);
  d[20] = 0.04;
  s.positions<double>(d, out);
  for (std::size_t n = 0; n < pts.size(); ++n) {
    EXPECT_NEAR(out[n][0], pts[n][0] + 0.04 * hat(2, pts[n][1]), 1e-15);
    EXPECT_EQ(out[n][1], pts[n][1]);
    EXPECT_EQ(out[n][2], pts[n][2]);
    if (pts[n][1] == 0.0) {
      EXPECT_EQ(out[n][0], pts[n][0]);
    }
  }
  // Together with twist: X = p + Δ ĉ + R(θ) (1 + ε)(X̂ − p) (scale, twist about the unshifted
  // pitch axis, then the shift).
  d.assign(21, 0.0);
  d[0] = 3.0, d[2] = -2.0;       // twist at the root and tip
  d[15] = 0.05, d[17] = -0.1;    // chord
  d[18] = 0.02, d[19] = -0.03;   // sweep
  s.positions<double>(d, out);
  for (std::size_t n = 0; n < pts.size(); ++n) {
    const double y = pts[n][1];
    const double th = (3.0 * hat(0, y) - 2.0 * hat(2, y)) * pi / 180.0;
    const double e = 0.05 * hat(0, y) - 0.1 * hat(2, y), sh = 0.02 * hat(0, y) - 0.03 * hat(1, y);
    const double dx = (1.0 + e) * (pts[n][0] - 0.25), dz = (1.0 + e) * pts[n][2];
    EXPECT_NEAR(out[n][0], 0.25 + sh + dx * std::cos(th) + dz * std::sin(th), 1e-15);
    EXPECT_NEAR(out[n][2], -dx * std::sin(th) + dz * std::cos(th), 1e-15);
    EXPECT_EQ(out[n][1], y);
  }
  // dX_s/dD of all 21 variables (bumps included) against complex step, away from D = 0.
  const Mesh m = blades_mesh(1, 0.0);
  ShapeSpec spec;
  spec.patches = {"blade1"};
  spec.section = blade_params();
  const ShapeParameterisation shape(m, spec);
  ASSERT_EQ(shape.n_variables(), 21);
  EXPECT_EQ(shape.index_of("shape:sweep:2"), 19);
  std::vector<double> dd(21);
  for (int k = 0; k < 21; ++k) dd[k] = k < 3 ? 1.0 + k : k < 15 ? 0.002 * (k - 7) : 0.01 * (k - 17);
  check_derivatives(shape, dd);
}

// Rotor blade copies (ShapeSpec::copies): blades 2 and 3 move by R_c times blade 1's
// displacement for chord and sweep too (the sweep shift is along each blade's own chord), and
// their derivatives pass the same checks.
TEST(ShapeChordSweep, RotorBladeCopiesScaleAndSweepAlike) {
  const Mesh m = blades_mesh(3, 0.3);
  ShapeSpec spec;
  spec.patches = {"blade1"};
  spec.section = blade_params();
  spec.section.stations = {0.3, 0.8, 1.3};
  spec.copies = rotor_blade_copies(m, "blade1", {0.0, 0.0, 0.0}, {0.0, 0.0, 1.0});
  ASSERT_EQ(spec.copies.size(), 2u);
  const ShapeParameterisation shape(m, spec);
  const Index nb = static_cast<Index>(blade_points().size());
  ASSERT_EQ(shape.surface_nodes().size(), static_cast<std::size_t>(3 * nb));
  std::vector<double> d(21, 0.0);
  d[15] = 0.1, d[16] = -0.05;  // chord
  d[19] = 0.03, d[20] = 0.06;  // sweep
  const auto x0 = shape.surface<double>(reference_design(shape));
  const auto x = shape.surface<double>(d);
  double moved = 0.0, worst = 0.0;
  for (Index n = 0; n < nb; ++n) {
    const Point u1 = {x[n][0] - x0[n][0], x[n][1] - x0[n][1], x[n][2] - x0[n][2]};
    moved = std::max(moved, std::hypot(u1[0], u1[1], u1[2]));
    for (int k = 0; k < 3; ++k) {
      const std::size_t i = static_cast<std::size_t>(k * nb + n);
      for (int c = 0; c < 3; ++c) EXPECT_EQ(x0[i][c], m.coords[i][c]);
      const double psi = 2.0 * pi * k / 3.0, cs = std::cos(psi), sn = std::sin(psi);
      const Point want = {cs * u1[0] - sn * u1[1], sn * u1[0] + cs * u1[1], u1[2]};
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(x[i][c] - x0[i][c] - want[c]));
    }
  }
  EXPECT_GT(moved, 1e-2);
  EXPECT_LE(worst, 1e-14);
  check_derivatives(shape, d);
}

// Through the elasticity chain on the NACA 0012 O-grid (one station): complex step of the
// chain, tangent and adjoint agree to 1e-10 for the chord and sweep variables (elasticity
// solved to 1e-14, as unit.grids.ShapeSurfaceToVolume for the other kinds).
TEST(ShapeChordSweep, AirfoilChainComplexStepEqualsTangentAndAdjoint) {
  AirfoilOgridParams gp;
  gp.n_around = 24;
  gp.n_layers = 8;
  gp.first_spacing = 0.01;
  gp.farfield_radius = 50.0;
  gp.wall_bc = 3000;
  const Mesh m = generate_airfoil_ogrid(naca_section("0012"), gp);
  ShapeSpec spec;
  spec.patches = {"airfoil"};
  spec.section.n_bumps = 1;
  spec.section.chord = true;
  spec.section.sweep = true;
  const ShapeParameterisation shape(m, spec);
  ASSERT_EQ(shape.n_variables(), 5);
  EXPECT_EQ(shape.index_of("shape:chord:1"), 3);
  EXPECT_EQ(shape.index_of("shape:sweep:1"), 4);
  deformation::DeformationSolverParams sp;
  sp.gmres.relative_tolerance = 1e-14;
  sp.gmres.max_iterations = 20000;
  const SurfaceToVolume chain(m, shape, sp);
  const std::vector<double> d = {1.0, 0.01, 0.005, 0.02, -0.01};
  check_derivatives(shape, d);
  const auto x = chain.coordinates(d);
  for (Index i = 0; i < m.n_nodes(); ++i) EXPECT_EQ(x[i][1], m.coords[i][1]);  // stays planar
  std::vector<double> xbar(3 * m.coords.size());
  for (std::size_t k = 0; k < xbar.size(); ++k) xbar[k] = std::cos(0.11 * k);
  const auto grad = chain.gradient(d, xbar);
  for (const int v : {3, 4}) {
    std::vector<C> dc(d.begin(), d.end());
    dc[v] += C(0.0, h);
    const auto xc = chain.coordinates(std::span<const C>(dc));
    std::vector<double> e(d.size(), 0.0);
    e[v] = 1.0;
    const auto t = chain.tangent(d, e);
    std::vector<double> cs(3 * xc.size());
    double cs_dot = 0.0, dot_size = 0.0;
    for (std::size_t i = 0; i < xc.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        cs[3 * i + c] = xc[i][c].imag() / h;
        cs_dot += cs[3 * i + c] * xbar[3 * i + c];
        dot_size += std::abs(cs[3 * i + c] * xbar[3 * i + c]);
      }
    const double moved = max_abs(cs);
    EXPECT_GT(moved, 0.2);  // the LE moves by ~0.25 per unit chord scale, every wall node by 1 per unit sweep
    // Chord and sweep move the whole grid by O(1) (not only near the wall as a bump does), so the
    // solves' error (1e-14 relative residual times the conditioning) is O(1e-13) of the largest
    // displacement everywhere: the tangent is compared at 1e-12 of it, and the adjoint's dot
    // product at 1e-10 of the sum of its terms' sizes (its value cancels: measured 3.5 of 80
    // for chord, 0.047 of 240 for sweep; the adjoint differs by 6e-10 and 2.4e-9, ~1e-11 of it).
    for (std::size_t k = 0; k < cs.size(); ++k)
      EXPECT_NEAR(t[k], cs[k], 1e-12 * moved + 1e-10 * std::abs(cs[k])) << shape.names()[v] << " " << k;
    std::printf("%s: moved %.3f, dot %.6e of term sizes %.3e, adjoint - complex step %.2e\n",
                shape.names()[v].c_str(), moved, cs_dot, dot_size, grad[v] - cs_dot);
    EXPECT_NEAR(grad[v], cs_dot, 1e-10 * dot_size) << shape.names()[v];
  }
}

}  // namespace
}  // namespace rmdo::grids::shape
