// grids/shape: section (twist, thickness, camber) and FFD parameterisations, their exact
// derivatives against complex step, and the surface-to-volume chain through the elasticity
// solve (tangent and adjoint against complex step of the whole chain).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "core/errors.hpp"
#include "grids/generators/airfoil_ogrid.hpp"
#include "grids/generators/airfoil_section.hpp"
#include "grids/shape/hicks_henne.hpp"
#include "grids/shape/shape_parameterisation.hpp"
#include "grids/shape/surface_to_volume.hpp"

namespace rmdo::grids::shape {
namespace {

using C = std::complex<double>;
constexpr double h = 1e-30;

Mesh small_ogrid() {
  AirfoilOgridParams p;
  p.n_around = 24;
  p.n_layers = 8;
  p.first_spacing = 0.01;
  p.farfield_radius = 50.0;
  p.wall_bc = 3000;
  return generate_airfoil_ogrid(naca_section("0012"), p);
}

ShapeSpec airfoil_spec() {
  ShapeSpec s;
  s.patches = {"airfoil"};
  s.section.n_bumps = 3;
  return s;
}

// A blade surface: NACA 0012 sections at 5 span stations (span along y), chord 1 − 0.3 s,
// leading edge swept back by 0.1 s.
std::vector<Point> blade_points() {
  const NacaProfile naca("0012", true);
  std::vector<Point> pts;
  for (int k = 0; k < 5; ++k) {
    const double s = 0.25 * k, chord = 1.0 - 0.3 * s, le = 0.1 * s;
    for (int i = 0; i <= 10; ++i) {
      const double x = 0.5 * (1.0 - std::cos(3.14159265358979 * i / 10.0));
      const auto u = naca.upper(x), l = naca.lower(x);
      pts.push_back({le + chord * u[0], s, chord * u[1]});
      if (i > 0 && i < 10) pts.push_back({le + chord * l[0], s, chord * l[1]});
    }
  }
  return pts;
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

TEST(ShapeBasis, HicksHenneAndBernstein) {
  for (double peak : {0.2, 0.5, 0.8}) {
    EXPECT_EQ(hicks_henne(0.0, peak, 3.0), 0.0);
    EXPECT_EQ(hicks_henne(1.0, peak, 3.0), 0.0);
    EXPECT_NEAR(hicks_henne(peak, peak, 3.0), 1.0, 1e-15);
  }
  for (int n = 0; n <= 4; ++n)
    for (double s : {0.0, 0.3, 1.0}) {
      double sum = 0.0;
      for (int k = 0; k <= n; ++k) sum += bernstein(k, n, s);
      EXPECT_NEAR(sum, 1.0, 1e-15);  // partition of unity
    }
}

TEST(ShapeSection, AirfoilReferenceIsExactAndEdgesStayPut) {
  const Mesh m = small_ogrid();
  const ShapeParameterisation shape(m, airfoil_spec());
  ASSERT_EQ(shape.n_variables(), 1 + 3 + 3);
  EXPECT_EQ(shape.names().front(), "shape:twist:1");
  EXPECT_EQ(shape.names()[1], "shape:thickness:1:1");
  EXPECT_EQ(shape.names().back(), "shape:camber:1:3");
  const auto d0 = reference_design(shape);
  const auto x0 = shape.surface<double>(d0);
  for (std::size_t n = 0; n < x0.size(); ++n)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(x0[n][c], m.coords[shape.surface_nodes()[n]][c]);
  // Bumps only: the leading edge (x = 0) and trailing edge (x = 1) nodes do not move; the
  // upper and lower surfaces move apart for thickness and together for camber.
  std::vector<double> d(d0.size(), 0.0);
  d[2] = 0.01;  // thickness bump 2 (mid-chord)
  const auto xt = shape.surface<double>(d);
  d[2] = 0.0;
  d[5] = 0.01;  // camber bump 2
  const auto xc = shape.surface<double>(d);
  for (std::size_t n = 0; n < x0.size(); ++n) {
    const double x = x0[n][0], z = x0[n][2];
    if (x < 1e-12 || x > 1.0 - 1e-12) {
      EXPECT_EQ(xt[n][2], z);
      EXPECT_EQ(xc[n][2], z);
    }
    EXPECT_EQ(xt[n][0], x0[n][0]);
    EXPECT_EQ(xt[n][1], x0[n][1]);
    if (std::abs(x - 0.5) < 0.1) {
      EXPECT_GT((xt[n][2] - z) * z, 0.0);  // thicker
      EXPECT_GT(xc[n][2] - z, 0.0);        // camber up on both sides
    }
  }
  // Twist: a rigid nose-up rotation about the quarter chord.
  d.assign(d0.size(), 0.0);
  d[0] = 2.0;
  const auto xr = shape.surface<double>(d);
  const double th = 2.0 * 3.14159265358979323846 / 180.0;
  for (std::size_t n = 0; n < x0.size(); ++n) {
    const double dx = x0[n][0] - 0.25, dz = x0[n][2];
    EXPECT_NEAR(xr[n][0], 0.25 + dx * std::cos(th) + dz * std::sin(th), 1e-15);
    EXPECT_NEAR(xr[n][2], -dx * std::sin(th) + dz * std::cos(th), 1e-15);
  }
}

// dX_s/dD by Dual (tangent and transpose) against complex step, every variable, 1e-12;
// the transpose passes the dot-product test.
void check_derivatives(const ShapeParameterisation& shape, std::vector<double> d) {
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
    const double scale = std::max(max_abs(cs), 1e-300);
    double err = 0.0, dotp = 0.0;
    for (std::size_t k = 0; k < cs.size(); ++k) {
      err = std::max(err, std::abs(t[k] - cs[k]));
      dotp += cs[k] * xbar[k];
    }
    EXPECT_LE(err, 1e-12 * scale) << shape.names()[v];
    EXPECT_NEAR(dbar[v], dotp, 1e-12 * std::max(1.0, std::abs(dotp))) << shape.names()[v];
  }
}

TEST(ShapeSection, AirfoilDualDerivativesMatchComplexStep) {
  const Mesh m = small_ogrid();
  const ShapeParameterisation shape(m, airfoil_spec());
  std::vector<double> d = {1.5, 0.01, -0.02, 0.005, 0.003, 0.0, -0.004};  // away from zero twist
  check_derivatives(shape, d);
}

TEST(ShapeSection, BladeStationsInterpolateAlongTheSpan) {
  Mesh m;
  m.coords = blade_points();
  // One boundary "patch" holding every point as degenerate triangles is not needed: build the
  // parameterisation on the points through SectionShape directly and through the class on a
  // mesh of a single patch below.
  SectionShapeParams p;
  p.origin = {0.25, 0.0, 0.0};
  p.stations = {0.0, 0.5, 1.0};
  p.n_bumps = 2;
  const SectionShape s(m.coords, p);
  ASSERT_EQ(s.n_variables(), 3 + 6 + 6);
  // Chord and chord fraction per section.
  for (std::size_t n = 0; n < m.coords.size(); ++n) {
    const auto& f = s.frames()[n];
    EXPECT_NEAR(f.chord, 1.0 - 0.3 * m.coords[n][1], 1e-12);
    EXPECT_GE(f.xi, 0.0);
    EXPECT_LE(f.xi, 1.0);
  }
  // Twist 4° at the middle station only: 0 at the root, 2° at s = 0.25, 4° at 0.5.
  std::vector<double> d(15, 0.0);
  d[1] = 4.0;
  std::vector<Vec3<double>> out(m.coords.size());
  s.positions<double>(d, out);
  for (std::size_t n = 0; n < m.coords.size(); ++n) {
    const double y = m.coords[n][1];
    const double theta = (y <= 0.5 ? 8.0 * y : 8.0 * (1.0 - y)) * 3.14159265358979323846 / 180.0;
    const double dx = m.coords[n][0] - 0.25, dz = m.coords[n][2];
    EXPECT_NEAR(out[n][0], 0.25 + dx * std::cos(theta) + dz * std::sin(theta), 1e-14);
    EXPECT_NEAR(out[n][2], -dx * std::sin(theta) + dz * std::cos(theta), 1e-14);
    EXPECT_EQ(out[n][1], y);
  }
  // Derivatives through the class on a mesh: one triangle fan patch over the points.
  m.patches = {{1, 3000, "blade"}};
  for (std::size_t n = 0; n + 2 < m.coords.size(); n += 3) {
    m.tris.push_back({static_cast<Index>(n), static_cast<Index>(n + 1), static_cast<Index>(n + 2)});
    m.tri_tags.push_back(1);
  }
  ShapeSpec spec;
  spec.patches = {"blade"};
  spec.section = p;
  const ShapeParameterisation shape(m, spec);
  std::vector<double> dd(15);
  for (int k = 0; k < 15; ++k) dd[k] = k < 3 ? 1.0 + k : 0.002 * (k - 7);
  check_derivatives(shape, dd);
}

// A partitioned grid's rank holds part of the surface: with the sections found on the whole
// surface (`sections_from`), each of its nodes gets the frame, hence the position for any
// design, it has in the whole surface's parameterisation, bit for bit; on its own part the
// leading and trailing edges would be wrong.
TEST(ShapeSection, PartOfTheSurfaceTakesTheWholeSurfacesSections) {
  const auto whole = blade_points();
  SectionShapeParams p;
  p.origin = {0.25, 0.0, 0.0};
  p.stations = {0.0, 0.5, 1.0};
  p.n_bumps = 2;
  const SectionShape all(whole, p);
  std::vector<Point> part;  // the aft 60 % of every section (no leading edge) and one section whole
  std::vector<std::size_t> index;
  for (std::size_t n = 0; n < whole.size(); ++n)
    if (whole[n][0] - 0.1 * whole[n][1] > 0.4 * (1.0 - 0.3 * whole[n][1]) || whole[n][1] == 0.5) {
      part.push_back(whole[n]);
      index.push_back(n);
    }
  ASSERT_GT(part.size(), 10u);
  ASSERT_LT(part.size(), whole.size() - 10);
  const SectionShape piece(part, p, whole);
  const SectionShape alone(part, p);
  std::vector<double> d(15);
  for (int k = 0; k < 15; ++k) d[k] = k < 3 ? 1.5 - k : 0.003 * (k - 6);
  std::vector<Vec3<double>> xa(whole.size()), xp(part.size()), xl(part.size());
  all.positions<double>(d, xa);
  piece.positions<double>(d, xp);
  alone.positions<double>(d, xl);
  double alone_diff = 0.0;
  for (std::size_t k = 0; k < part.size(); ++k) {
    const auto& fa = all.frames()[index[k]];
    const auto& fp = piece.frames()[k];
    EXPECT_EQ(fp.chord, fa.chord);
    EXPECT_EQ(fp.xi, fa.xi);
    EXPECT_EQ(fp.side, fa.side);
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(xp[k][c], xa[index[k]][c]) << k << " " << c;
      alone_diff = std::max(alone_diff, std::abs(xl[k][c] - xa[index[k]][c]));
    }
  }
  EXPECT_GT(alone_diff, 1e-4);  // the part's own sections are other sections
  // A node in no section of the whole surface is refused.
  std::vector<Point> stray = {{0.5, 0.1, 0.0}};
  EXPECT_THROW(SectionShape(stray, p, whole), InputError);
}

// A rotor's blades change alike: three copies of the 5-section blade (span along y from
// r = 0.3, rotated by 0, 120° and 240° about the z axis), blade1 parameterised, blade2 and
// blade3 its rigid copies (rotor_blade_copies finds their angles from the patch centroids).
// D = 0 reproduces every blade bit for bit; each copy node moves by R_c times its blade-1
// twin's displacement (sections, and an FFD lattice about blade 1); the derivatives of the
// whole three-blade surface pass the complex-step and dot-product checks; a patch that is not
// a rotated copy (shifted 0.05 along its span) is refused.
Mesh three_blades(double blade3_shift) {
  Mesh m;
  const auto b = blade_points();
  const double pi = 3.14159265358979323846;
  for (int k = 0; k < 3; ++k) {
    const double psi = 2.0 * pi * k / 3.0, c = std::cos(psi), sn = std::sin(psi);
    const Index off = static_cast<Index>(m.coords.size());
    for (const auto& p : b) {
      const double x = p[0], y = p[1] + 0.3 + (k == 2 ? blade3_shift : 0.0);
      m.coords.push_back({c * x - sn * y, sn * x + c * y, p[2]});
    }
    m.patches.push_back({k + 1, 3000, "blade" + std::to_string(k + 1)});
    for (std::size_t n = 0; n + 2 < b.size(); n += 3) {
      m.tris.push_back({off + static_cast<Index>(n), off + static_cast<Index>(n + 1), off + static_cast<Index>(n + 2)});
      m.tri_tags.push_back(k + 1);
    }
    if (b.size() % 3 != 0) {  // the last nodes: one more triangle ending at the last node
      const Index last = off + static_cast<Index>(b.size()) - 1;
      m.tris.push_back({last - 2, last - 1, last});
      m.tri_tags.push_back(k + 1);
    }
  }
  return m;
}

ShapeSpec blade1_spec(const Mesh& m, ShapeKind kind) {
  ShapeSpec spec;
  spec.kind = kind;
  spec.patches = {"blade1"};
  spec.section.origin = {0.25, 0.0, 0.0};
  spec.section.span_direction = {0.0, 1.0, 0.0};
  spec.section.stations = {0.3, 0.8, 1.3};
  spec.section.n_bumps = 2;
  spec.ffd.origin = {-0.1, 0.2, -0.2};
  spec.ffd.extent = {1.3, 1.2, 0.4};
  spec.ffd.degree = {2, 1, 1};
  spec.ffd.components = {true, false, true};
  spec.copies = rotor_blade_copies(m, "blade1", {0.0, 0.0, 0.0}, {0.0, 0.0, 2.0});
  spec.copy_axis = {0.0, 0.0, 2.0};
  return spec;
}

TEST(ShapeSection, RotorBladeCopiesChangeEveryBladeAlike) {
  const Mesh m = three_blades(0.0);
  const double pi = 3.14159265358979323846;
  const auto copies = rotor_blade_copies(m, "blade1", {0.0, 0.0, 0.0}, {0.0, 0.0, 1.0});
  ASSERT_EQ(copies.size(), 2u);
  EXPECT_EQ(copies[0].patch, "blade2");
  EXPECT_NEAR(copies[0].angle_rad, 2.0 * pi / 3.0, 1e-12);
  EXPECT_NEAR(copies[1].angle_rad, -2.0 * pi / 3.0, 1e-12);  // 240° = −120°
  EXPECT_THROW(rotor_blade_copies(m, "rotor", {0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}), InputError);
  const Index nb = static_cast<Index>(blade_points().size());
  for (const ShapeKind kind : {ShapeKind::section, ShapeKind::ffd}) {
    const ShapeParameterisation shape(m, blade1_spec(m, kind));
    ASSERT_EQ(shape.surface_nodes().size(), static_cast<std::size_t>(3 * nb));  // every blade moves
    const int nv = shape.n_variables();
    std::vector<double> d(static_cast<std::size_t>(nv));
    for (int k = 0; k < nv; ++k) d[k] = kind == ShapeKind::ffd ? 0.01 * std::sin(1.0 + k) : k < 3 ? 2.0 - k : 0.004 * (k - 8);
    const auto x0 = shape.surface<double>(reference_design(shape));
    const auto x = shape.surface<double>(d);
    double moved = 0.0, worst = 0.0;
    for (Index n = 0; n < nb; ++n) {
      const Point u1 = {x[n][0] - x0[n][0], x[n][1] - x0[n][1], x[n][2] - x0[n][2]};
      moved = std::max(moved, std::hypot(u1[0], u1[1], u1[2]));
      for (int k = 0; k < 3; ++k) {
        const std::size_t i = static_cast<std::size_t>(k * nb + n);
        ASSERT_EQ(shape.surface_nodes()[i], k * nb + n);
        for (int c = 0; c < 3; ++c) EXPECT_EQ(x0[i][c], m.coords[i][c]);  // D = 0: bit for bit
        const double psi = 2.0 * pi * k / 3.0, cs = std::cos(psi), sn = std::sin(psi);
        const Point want = {cs * u1[0] - sn * u1[1], sn * u1[0] + cs * u1[1], u1[2]};
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(x[i][c] - x0[i][c] - want[c]));
      }
    }
    EXPECT_GT(moved, 1e-3);
    EXPECT_LE(worst, 1e-14 * std::max(1.0, moved)) << (kind == ShapeKind::ffd ? "ffd" : "section");
    check_derivatives(shape, d);
  }
  // Not a copy: blade 3 shifted along its span lies in no section of blade 1.
  const Mesh bad = three_blades(0.05);
  EXPECT_THROW(ShapeParameterisation(bad, blade1_spec(bad, ShapeKind::section)), InputError);
  // A patch that is both the surface and a copy.
  auto twice = blade1_spec(m, ShapeKind::section);
  twice.copies.push_back({"blade1", 0.5});
  EXPECT_THROW(ShapeParameterisation(m, twice), InputError);
}

TEST(ShapeFfd, LatticeIsLinearAndReproducesTranslation) {
  const Mesh m = small_ogrid();
  ShapeSpec spec;
  spec.kind = ShapeKind::ffd;
  spec.patches = {"airfoil"};
  spec.ffd.origin = {-0.1, -0.1, -0.2};
  spec.ffd.extent = {1.2, 1.2, 0.4};
  spec.ffd.degree = {3, 1, 1};
  spec.ffd.components = {true, false, true};
  const ShapeParameterisation shape(m, spec);
  ASSERT_EQ(shape.n_variables(), 4 * 2 * 2 * 2);
  EXPECT_EQ(shape.names()[1], "shape:ffd:0:0:0:z");
  // All control points moved by (0.01, 0, −0.02): every embedded node translates by it.
  std::vector<double> d(shape.n_variables());
  for (int k = 0; k < shape.n_variables(); k += 2) d[k] = 0.01, d[k + 1] = -0.02;
  const auto x = shape.surface<double>(d);
  for (std::size_t n = 0; n < x.size(); ++n) {
    const auto& r = m.coords[shape.surface_nodes()[n]];
    EXPECT_NEAR(x[n][0] - r[0], 0.01, 1e-15);
    EXPECT_NEAR(x[n][2] - r[2], -0.02, 1e-15);
  }
  check_derivatives(shape, d);
}

TEST(ShapeSection, BadInputIsRejected) {
  const Mesh m = small_ogrid();
  ShapeSpec s = airfoil_spec();
  s.patches = {"wing"};
  EXPECT_THROW(ShapeParameterisation(m, s), InputError);
  s = airfoil_spec();
  s.section.stations = {0.0, 0.0};
  EXPECT_THROW(ShapeParameterisation(m, s), InputError);
  s = airfoil_spec();
  s.section.chord_direction = {0.0, 1.0, 0.0};
  EXPECT_THROW(ShapeParameterisation(m, s), InputError);
  const ShapeParameterisation ok(m, airfoil_spec());
  EXPECT_EQ(ok.index_of("shape:camber:1:2"), 5);
  EXPECT_THROW(ok.index_of("shape:bump:9"), InputError);
}

// The whole chain D → X(D) through the elasticity solve: complex step of the chain, the
// tangent (Dual surface + real solve) and the adjoint (transposed solve) agree to 1e-10 for a
// twist, a thickness and a camber variable (solver tolerance 1e-13).
TEST(ShapeSurfaceToVolume, ComplexStepEqualsTangentAndAdjoint) {
  const Mesh m = small_ogrid();
  const ShapeParameterisation shape(m, airfoil_spec());
  deformation::DeformationSolverParams sp;
  sp.gmres.relative_tolerance = 1e-14;
  sp.gmres.max_iterations = 20000;
  const SurfaceToVolume chain(m, shape, sp);
  EXPECT_EQ(chain.planar_axis(), 1);
  std::vector<double> d = {1.0, 0.01, 0.0, 0.0, 0.0, 0.005, 0.0};
  // Deformed grid is valid and stays planar on both symmetry planes.
  const auto x = chain.coordinates(d);
  for (Index i = 0; i < m.n_nodes(); ++i) EXPECT_EQ(x[i][1], m.coords[i][1]);
  std::vector<double> xbar(3 * m.coords.size());
  for (std::size_t k = 0; k < xbar.size(); ++k) xbar[k] = std::cos(0.11 * k);
  const auto grad = chain.gradient(d, xbar);
  for (const int v : {0, 2, 6}) {
    std::vector<C> dc(d.begin(), d.end());
    dc[v] += C(0.0, h);
    const auto xc = chain.coordinates(std::span<const C>(dc));
    std::vector<double> e(d.size(), 0.0);
    e[v] = 1.0;
    const auto t = chain.tangent(d, e);
    double cs_dot = 0.0, moved = 0.0;
    std::size_t interior_moves = 0;
    for (std::size_t i = 0; i < xc.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        const double cs = xc[i][c].imag() / h;
        EXPECT_NEAR(t[3 * i + c], cs, 1e-10 * std::max(1e-3, std::abs(cs)));
        cs_dot += cs * xbar[3 * i + c];
        moved = std::max(moved, std::abs(cs));
        if (std::abs(cs) > 1e-6) ++interior_moves;
      }
    EXPECT_GT(moved, 1e-3);
    EXPECT_GT(interior_moves, 3 * shape.surface_nodes().size() / 2);  // the volume moves too
    EXPECT_NEAR(grad[v], cs_dot, 1e-10 * std::abs(cs_dot)) << shape.names()[v];
  }
}

}  // namespace
}  // namespace rmdo::grids::shape
