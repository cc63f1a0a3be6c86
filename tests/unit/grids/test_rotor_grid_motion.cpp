// Rotor grid motion (grids/deformation/rotor_grid_motion.hpp): blade-angle harmonics and
// tables, the sign conventions of pitch, flap and lag, and the volume grid of the tiny
// Caradonna-Tung rotor under azimuthal rotation plus per-blade articulation: blades exactly at
// their articulated positions, the farfield exactly rigidly rotated, no inverted cell.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>
#include <numbers>
#include <string>

#include "core/mpi_comm.hpp"
#include "grids/deformation/mesh_motion.hpp"
#include "grids/deformation/nearest_point.hpp"
#include "grids/deformation/rotor_grid_motion.hpp"
#include "grids/rotor/rotor_grid.hpp"
#include "grids/edges.hpp"
#include "grids/validate.hpp"
#include "grids/rotor/rotor_spec.hpp"

namespace gd = rmdo::grids::deformation;
namespace rr = rmdo::grids::rotor;
using rmdo::grids::Index;
using rmdo::grids::Mesh;
using rmdo::grids::Point;

namespace {

constexpr double deg = std::numbers::pi / 180.0;

const Mesh& tiny_rotor() {
  static const Mesh m =
      rr::generate_rotor_grid(rr::read_rotor_spec(std::string(RMDO_SOURCE_DIR) + "/cases/caradonna-tung/rotor.toml"),
                              rr::Preset::tiny)
          .mesh;
  return m;
}

double distance(const Point& a, const Point& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

TEST(BladeAngle, HarmonicsAndPeriodicTable) {
  gd::BladeAngle a;
  a.harmonics = {0.1, 0.02, -0.03, 0.005};  // a0, a1c, a1s, a2c
  const double psi = 0.7;
  EXPECT_NEAR(a(psi), 0.1 + 0.02 * std::cos(psi) - 0.03 * std::sin(psi) + 0.005 * std::cos(2 * psi), 1e-15);
  gd::BladeAngle t;
  t.table_psi = {0.0, 90 * deg, 180 * deg};
  t.table_value = {1.0, 2.0, 0.0};
  EXPECT_NEAR(t(45 * deg), 1.5, 1e-14);
  EXPECT_NEAR(t(270 * deg), 0.5, 1e-14);            // between 180 deg (0) and 360 deg (wraps to 1)
  EXPECT_NEAR(t(45 * deg + 4 * std::numbers::pi), 1.5, 1e-13);  // periodic
  EXPECT_NEAR(t(-90 * deg), 0.5, 1e-13);
  EXPECT_TRUE(gd::BladeAngle{}.is_zero());
  EXPECT_FALSE(a.is_zero());
}

TEST(ArticulatedPosition, SignConventionsCcwAndCw) {
  gd::BladeArticulation a;
  a.flap_hinge = 0.1;
  a.lag_hinge = 0.2;
  const Point e_r{1.0, 0.0, 0.0};
  gd::RotorFrame ccw;
  // ccw: the leading edge faces +y; nose up lifts it.
  const Point le{0.8, 0.05, 0.0};
  Point p = gd::articulated_position(ccw, e_r, a, 10 * deg, 0.0, 0.0, le);
  EXPECT_NEAR(p[2], 0.05 * std::sin(10 * deg), 1e-15);
  EXPECT_NEAR(p[0], 0.8, 1e-15);  // pitch about the radial line
  // Flap up about the hinge at r = 0.1: the tip rises by (r − e) sin β.
  const Point tip{1.0, 0.0, 0.0};
  p = gd::articulated_position(ccw, e_r, a, 0.0, 5 * deg, 0.0, tip);
  EXPECT_NEAR(p[2], 0.9 * std::sin(5 * deg), 1e-15);
  EXPECT_NEAR(p[0], 0.1 + 0.9 * std::cos(5 * deg), 1e-15);
  // Lag: the tip moves against the rotation (−y for ccw) about the hinge at r = 0.2.
  p = gd::articulated_position(ccw, e_r, a, 0.0, 0.0, 4 * deg, tip);
  EXPECT_NEAR(p[1], -0.8 * std::sin(4 * deg), 1e-15);
  gd::RotorFrame cw;
  cw.sense = -1.0;
  const Point le_cw{0.8, -0.05, 0.0};  // cw mirrors the blade in y
  p = gd::articulated_position(cw, e_r, a, 10 * deg, 0.0, 0.0, le_cw);
  EXPECT_NEAR(p[2], 0.05 * std::sin(10 * deg), 1e-15);
  p = gd::articulated_position(cw, e_r, a, 0.0, 0.0, 4 * deg, tip);
  EXPECT_NEAR(p[1], 0.8 * std::sin(4 * deg), 1e-15);
  p = gd::articulated_position(cw, e_r, a, 0.0, 5 * deg, 0.0, tip);
  EXPECT_NEAR(p[2], 0.9 * std::sin(5 * deg), 1e-15);
  // Hinge sequence flap → lag → pitch: pitching a flapped blade keeps the pitch axis on the
  // flapped span line (the tip of the axis is unaffected by θ).
  const Point on_axis{1.0, 0.0, 0.0};
  const Point q1 = gd::articulated_position(ccw, e_r, a, 0.0, 5 * deg, 3 * deg, on_axis);
  const Point q2 = gd::articulated_position(ccw, e_r, a, 20 * deg, 5 * deg, 3 * deg, on_axis);
  EXPECT_LE(distance(q1, q2), 1e-15);
}

TEST(RotorGridMotion, RigidRotationWithoutArticulationIsExact) {
  const Mesh& mesh = tiny_rotor();
  gd::RotorGridMotion motion(mesh, {}, {"blade1", "blade2"});
  ASSERT_EQ(motion.n_blades(), 2);
  EXPECT_NEAR(motion.blade_azimuth(1), std::numbers::pi, 1e-15);
  EXPECT_NEAR(motion.span_axis(1)[0], -1.0, 1e-15);
  std::vector<Point> x;
  const auto report = motion.coordinates(30 * deg, gd::BladeArticulation{}, x);
  EXPECT_EQ(report.iterations, 0);  // nothing moved relative to the rotating frame: no solve
  ASSERT_EQ(x.size(), mesh.coords.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Point& r = mesh.coords[i];
    const Point exact{r[0] * std::cos(30 * deg) - r[1] * std::sin(30 * deg),
                      r[0] * std::sin(30 * deg) + r[1] * std::cos(30 * deg), r[2]};
    worst = std::max(worst, distance(x[i], exact));
  }
  EXPECT_LE(worst, 1e-13);  // Rodrigues vs the explicit rotation, coordinates O(10)
}

TEST(RotorGridMotion, ArticulatedBladesAndFixedFarfield) {
  const Mesh& mesh = tiny_rotor();
  gd::RotorGridMotion motion(mesh, {}, {"blade1", "blade2"});
  gd::BladeArticulation a;
  a.pitch.harmonics = {3 * deg, 2 * deg, -1.5 * deg};  // θ0, θ1c, θ1s
  a.flap.harmonics = {2 * deg, 0.0, 1 * deg};
  a.lag.harmonics = {1 * deg};
  a.flap_hinge = 0.05;
  a.lag_hinge = 0.05;
  const double phi = 40 * deg;
  std::vector<Point> x;
  const auto report = motion.coordinates(phi, a, x);
  EXPECT_TRUE(report.converged);
  EXPECT_GT(report.iterations, 0);
  const gd::RotorFrame f;
  for (int b = 0; b < 2; ++b) {
    const auto surface = motion.articulated_surface(b, a, phi);
    const auto nodes = motion.blade_nodes(b);
    ASSERT_EQ(surface.size(), nodes.size());
    ASSERT_GT(nodes.size(), 50u);
    const double psi = motion.blade_azimuth(b) + phi;
    const double theta = 3 * deg + 2 * deg * std::cos(psi) - 1.5 * deg * std::sin(psi);
    double worst = 0.0;
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      const Point& r = mesh.coords[static_cast<std::size_t>(nodes[k])];
      const Point expect = gd::rotate_azimuth(
          f, gd::articulated_position(f, motion.span_axis(b), a, theta, a.flap(psi), a.lag(psi), r), phi);
      worst = std::max(worst, distance(x[static_cast<std::size_t>(nodes[k])], expect));
    }
    EXPECT_LE(worst, 1e-14) << "blade " << b + 1;  // Dirichlet nodes set exactly
  }
  // Farfield nodes: the reference rotated by φ, exactly.
  const std::vector<std::string> far{"farfield"};
  const auto mask = gd::patch_node_mask(mesh, far);
  double worst = 0.0;
  for (std::size_t i = 0; i < mask.size(); ++i)
    if (mask[i]) worst = std::max(worst, distance(x[i], gd::rotate_azimuth(f, mesh.coords[i], phi)));
  EXPECT_LE(worst, 1e-13);
  gd::DeformationResult q;
  std::vector<Point> unrotated(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) unrotated[i] = gd::rotate_azimuth(f, x[i], -phi);
  gd::measure_quality(rmdo::Communicator::serial(), mesh, unrotated, mesh.n_nodes(), q);
  EXPECT_EQ(q.n_inverted_cells, 0);
  EXPECT_GT(q.min_volume_ratio, 0.5);
  // The same surfaces given explicitly (the CA path) give the same grid, bit for bit.
  std::vector<std::vector<Point>> surfaces = {motion.articulated_surface(0, a, phi), motion.articulated_surface(1, a, phi)};
  std::vector<Point> y;
  motion.coordinates(phi, surfaces, y);
  EXPECT_EQ(x, y);
}

// Rigid blade regions (RigidBladeRegion, Eqs. U.17–U.19): a rigid articulation of every blade
// is reproduced exactly — blades and the nodes of their rigid regions at T_r x̂, the volume
// ratio 1 in every cell of a region — and large pitch and flap leave better cells than the
// elasticity alone.
std::pair<double, double> volume_ratios(const Mesh& mesh, const std::vector<Point>& x, double phi,
                                        const gd::RotorGridMotion& regions) {
  // (min over all cells, max |V/V̂ − 1| over the cells with every node in one rigid region of
  // `regions`); the first is 0 when a cell is inverted.
  const gd::RotorFrame f;
  std::vector<Point> unrotated(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) unrotated[i] = gd::rotate_azimuth(f, x[i], -phi);
  double all = 1e300, rigid = 0.0;
  rmdo::grids::detail::for_each_cell(mesh, [&](rmdo::grids::CellType t, const Index* c) {
    const int n = rmdo::grids::nodes_per_cell[static_cast<int>(t)];
    std::array<rmdo::grids::Vec3<double>, 8> x0, x1;
    bool in_region = true;
    for (int k = 0; k < n; ++k) {
      x0[static_cast<std::size_t>(k)] = mesh.coords[static_cast<std::size_t>(c[k])];
      x1[static_cast<std::size_t>(k)] = unrotated[static_cast<std::size_t>(c[k])];
      in_region = in_region && regions.rigid_region_of(c[k]) >= 0 && regions.rigid_region_of(c[k]) == regions.rigid_region_of(c[0]);
    }
    const double q = rmdo::grids::cell_volume(t, x1.data()) / rmdo::grids::cell_volume(t, x0.data());
    all = std::min(all, q);
    if (in_region) rigid = std::max(rigid, std::abs(q - 1.0));
  });
  return {std::max(all, 0.0), rigid};
}

gd::BladeArticulation large_articulation(double pitch, double flap, double lag) {
  gd::BladeArticulation a;
  a.pitch.harmonics = {pitch};
  a.flap.harmonics = {flap};
  a.lag.harmonics = {lag};
  a.flap_hinge = 0.05;
  a.lag_hinge = 0.05;
  return a;
}

gd::RigidBladeRegion region_on() {
  gd::RigidBladeRegion r;
  r.enabled = true;
  return r;
}

TEST(RotorGridMotion, RigidRegionReproducesRigidArticulation) {
  const Mesh& mesh = tiny_rotor();
  gd::RotorGridMotion motion(mesh, {}, {"blade1", "blade2"}, {}, {}, region_on());
  const double inner = motion.rigid_region().inner;
  // 0.2 × the root-to-root distance (the roots at r = 0.2 R, R = 1.143, on opposite sides;
  // the nearest nodes lie slightly off the pitch axis).
  EXPECT_GT(inner, 0.2 * 2 * 0.2 * 1.143 * 0.9);
  EXPECT_LT(inner, 0.2 * 2 * 0.2 * 1.143 * 1.1);
  const auto a = large_articulation(8 * deg, 4 * deg, 2 * deg);
  const double phi = 25 * deg;
  std::vector<Point> x;
  const auto report = motion.coordinates(phi, a, x);
  EXPECT_TRUE(report.converged);
  const gd::RotorFrame f;
  // The rigid part fitted is the articulation: every node of blade b's region at T_b x̂.
  std::size_t n_region = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const int b = motion.rigid_region_of(static_cast<Index>(i));
    if (b < 0) continue;
    ++n_region;
    const double psi = motion.blade_azimuth(b) + phi;
    const Point expect = gd::rotate_azimuth(
        f, gd::articulated_position(f, motion.span_axis(b), a, a.pitch(psi), a.flap(psi), a.lag(psi), mesh.coords[i]),
        phi);
    worst = std::max(worst, distance(x[i], expect));
  }
  EXPECT_GT(n_region, 2 * motion.blade_nodes(0).size());  // more than the blade surfaces
  EXPECT_LE(worst, 1e-13);  // the SVD fit's round-off on coordinates O(1)
  const auto [all, rigid] = volume_ratios(mesh, x, phi, motion);
  EXPECT_LE(rigid, 1e-12);  // cells inside a region move rigidly
  EXPECT_GT(all, 0.0);
  // The fitted rotation of blade 1 turns its span axis as the articulation does.
  const auto& R = motion.rigid_rotation(0);
  EXPECT_NEAR(R[0] * R[4] * R[8] + R[1] * R[5] * R[6] + R[2] * R[3] * R[7] - R[2] * R[4] * R[6] - R[1] * R[3] * R[8] -
                  R[0] * R[5] * R[7],
              1.0, 1e-14);
  // No articulation: the regions stay put and no solve runs; off: the elasticity-only path.
  std::vector<Point> y, z;
  EXPECT_EQ(motion.coordinates(phi, gd::BladeArticulation{}, y).iterations, 0);
  gd::RotorGridMotion plain(mesh, {}, {"blade1", "blade2"});
  EXPECT_EQ(plain.rigid_region_of(0), -1);
  plain.coordinates(phi, gd::BladeArticulation{}, z);
  EXPECT_EQ(y, z);
}

TEST(RotorGridMotion, RigidRegionKeepsNearWallCellsUnderLargePitchAndFlap) {
  // ±20° pitch and ±10° flap of both blades: the cells of the rigid regions keep their volume
  // exactly (the elasticity alone changes them); with a flexible remainder on top (a bending
  // of 1 % of the radius at the tip) the whole grid stays valid. The global minima of both are
  // printed for docs/verification.md.
  const Mesh& mesh = tiny_rotor();
  gd::RotorGridMotion elastic(mesh, {}, {"blade1", "blade2"});
  gd::RotorGridMotion rigid(mesh, {}, {"blade1", "blade2"}, {}, {}, region_on());
  const double phi = 10 * deg;
  for (const auto& [pitch, flap] : {std::pair{20 * deg, 10 * deg}, std::pair{-20 * deg, -10 * deg}}) {
    const auto a = large_articulation(pitch, flap, 0.0);
    std::vector<Point> xe, xr;
    EXPECT_TRUE(elastic.coordinates(phi, a, xe).converged);
    EXPECT_TRUE(rigid.coordinates(phi, a, xr).converged);
    const auto [qe, de] = volume_ratios(mesh, xe, phi, rigid);  // the same cells measured
    const auto [qr, dr] = volume_ratios(mesh, xr, phi, rigid);
    EXPECT_LE(dr, 1e-12);
    EXPECT_GT(de, 1e-3);
    std::vector<std::vector<Point>> surfaces;
    for (int b = 0; b < 2; ++b) {
      auto s = elastic.articulated_surface(b, a, phi);
      for (auto& p : s) p[2] += 0.01 * p[0] * p[0];
      surfaces.push_back(std::move(s));
    }
    std::vector<Point> ye, yr;
    EXPECT_TRUE(elastic.coordinates(phi, surfaces, ye).converged);
    EXPECT_TRUE(rigid.coordinates(phi, surfaces, yr).converged);
    const double be = volume_ratios(mesh, ye, phi, rigid).first, br = volume_ratios(mesh, yr, phi, rigid).first;
    std::printf("pitch %+.0f deg, flap %+.0f deg: rigid: min volume ratio elasticity alone %.4f, rigid regions %.4f, "
                "max |V/V0-1| in the regions %.2e, %.2e; with bending: %.4f, %.4f\n",
                pitch / deg, flap / deg, qe, qr, de, dr, be, br);
    EXPECT_GT(br, 0.7);  // no cell near inversion (measured 0.79)
  }
}

TEST(RotorGridMotion, BadInputNamesWhat) {
  const Mesh& mesh = tiny_rotor();
  EXPECT_THROW(gd::RotorGridMotion(mesh, {}, {"blade1", "rotor9"}), rmdo::InputError);
  gd::RotorGridMotion motion(mesh, {}, {"blade1", "blade2"});
  std::vector<Point> x;
  EXPECT_THROW(motion.coordinates(0.0, std::vector<std::vector<Point>>(1), x), rmdo::InputError);
  gd::RigidBladeRegion bad;
  bad.enabled = true;
  bad.inner = -0.1;
  EXPECT_THROW(gd::RotorGridMotion(mesh, {}, {"blade1", "blade2"}, {}, {}, bad), rmdo::InputError);
}

}  // namespace
