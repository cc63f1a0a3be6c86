#include "grids/deformation/rotor_grid_motion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Dense>

#include "core/errors.hpp"
#include "grids/deformation/nearest_point.hpp"
#include "grids/deformation/mesh_motion.hpp"

namespace rmdo::grids::deformation {

namespace {

Point unit(const Point& a, const char* what) {
  const double m = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  RMDO_CHECK(m > 0.0, InputError, "rotor grid motion: " << what << " has zero length");
  return {a[0] / m, a[1] / m, a[2] / m};
}

Point cross(const Point& a, const Point& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

double dot(const Point& a, const Point& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Point shaft_axis(const RotorFrame& f) { return unit(f.shaft, "the shaft axis"); }

/// ψ = 0 direction projected on the rotor plane.
Point psi_zero_axis(const RotorFrame& f) {
  const Point k = shaft_axis(f);
  const double d = dot(f.psi_zero, k);
  return unit({f.psi_zero[0] - d * k[0], f.psi_zero[1] - d * k[1], f.psi_zero[2] - d * k[2]},
              "psi_zero projected on the rotor plane");
}

Point point_on_span(const RotorFrame& f, const Point& e_r, double r) {
  return {f.hub[0] + r * e_r[0], f.hub[1] + r * e_r[1], f.hub[2] + r * e_r[2]};
}

}  // namespace

double BladeAngle::operator()(double psi) const {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  if (!table_psi.empty()) {
    RMDO_CHECK(table_psi.size() == table_value.size() && table_psi.size() >= 2, InputError,
               "blade angle table: need >= 2 (psi, value) pairs of equal length, got " << table_psi.size() << " and "
                                                                                       << table_value.size());
    const double p0 = table_psi.front();
    double p = std::fmod(psi - p0, two_pi);
    if (p < 0.0) p += two_pi;
    p += p0;
    // Periodic: the interval after the last entry wraps to the first one.
    const auto it = std::upper_bound(table_psi.begin(), table_psi.end(), p);
    const std::size_t hi = static_cast<std::size_t>(it - table_psi.begin());
    const std::size_t lo = hi - 1;
    const double pa = table_psi[lo], va = table_value[lo];
    const double pb = hi < table_psi.size() ? table_psi[hi] : table_psi.front() + two_pi;
    const double vb = hi < table_psi.size() ? table_value[hi] : table_value.front();
    return va + (vb - va) * (p - pa) / (pb - pa);
  }
  double v = harmonics.empty() ? 0.0 : harmonics[0];
  for (std::size_t j = 1; j < harmonics.size(); j += 2) {
    const double k = static_cast<double>((j + 1) / 2);
    v += harmonics[j] * std::cos(k * psi);
    if (j + 1 < harmonics.size()) v += harmonics[j + 1] * std::sin(k * psi);
  }
  return v;
}

bool BladeAngle::is_zero() const {
  if (!table_psi.empty()) return std::all_of(table_value.begin(), table_value.end(), [](double v) { return v == 0.0; });
  return std::all_of(harmonics.begin(), harmonics.end(), [](double v) { return v == 0.0; });
}

Point rotate_azimuth(const RotorFrame& f, const Point& x, double angle) {
  if (angle == 0.0) return x;
  const Point k = shaft_axis(f);
  return rotate_about_axis(x, f.hub, {f.sense * k[0], f.sense * k[1], f.sense * k[2]}, angle);
}

Point articulated_position(const RotorFrame& f, const Point& e_r, const BladeArticulation& a, double theta,
                           double beta, double zeta, const Point& x) {
  const Point e_z = shaft_axis(f);
  // Direction of motion of the blade: e_t = sense (e_z × e_r).
  const Point zr = cross(e_z, e_r);
  const Point e_t = {f.sense * zr[0], f.sense * zr[1], f.sense * zr[2]};
  // Axes chosen so that a positive angle is nose up (LE, along e_t, moves to +e_z), tip up, and
  // tip back (towards −e_t): for a rotation about a by α, a × e_r (or a × e_t) is the motion.
  const Point pitch_axis = cross(e_t, e_z);           // (e_t × e_z) × e_t = e_z
  const Point flap_axis = cross(e_r, e_z);            // (e_r × e_z) × e_r = e_z
  const Point rt = cross(e_r, e_t);
  const Point lag_axis = {-rt[0], -rt[1], -rt[2]};    // −(e_r × e_t) × e_r = −e_t
  Point p = x;
  // Innermost first, each about its hinge in the reference configuration: the outer hinges
  // then carry the inner ones (hub → flap → lag → pitch).
  if (theta != 0.0) p = rotate_about_axis(p, f.hub, pitch_axis, theta);
  if (zeta != 0.0) p = rotate_about_axis(p, point_on_span(f, e_r, a.lag_hinge), lag_axis, zeta);
  if (beta != 0.0) p = rotate_about_axis(p, point_on_span(f, e_r, a.flap_hinge), flap_axis, beta);
  return p;
}

RotorGridMotion::RotorGridMotion(const Mesh& mesh, RotorFrame frame, std::vector<std::string> blade_patches,
                                 std::vector<double> blade_azimuths, DeformationSolverParams params,
                                 RigidBladeRegion rigid)
    : comm_(Communicator::serial()), frame_(frame) {
  setup(mesh, mesh.n_nodes(), std::move(blade_patches), std::move(blade_azimuths));
  const DeformationBoundary boundary = rigid_regions(mesh, rigid);
  system_ = std::make_unique<ElasticitySystem>(mesh, boundary, params);
}

RotorGridMotion::RotorGridMotion(const Communicator& comm, const DistributedMesh& mesh, RotorFrame frame,
                                 std::vector<std::string> blade_patches, std::vector<double> blade_azimuths,
                                 DeformationSolverParams params, RigidBladeRegion rigid)
    : comm_(comm), frame_(frame) {
  setup(mesh.local, mesh.n_owned, std::move(blade_patches), std::move(blade_azimuths));
  const DeformationBoundary boundary = rigid_regions(mesh.local, rigid);
  system_ = std::make_unique<ElasticitySystem>(comm, mesh, boundary, params);
}

void RotorGridMotion::setup(const Mesh& local, Index n_owned, std::vector<std::string> patches,
                            std::vector<double> azimuths) {
  RMDO_CHECK(!patches.empty(), InputError, "rotor grid motion: no blade patches given");
  RMDO_CHECK(azimuths.empty() || azimuths.size() == patches.size(), InputError,
             "rotor grid motion: " << azimuths.size() << " blade azimuths for " << patches.size() << " blades");
  shaft_axis(frame_);
  psi_zero_axis(frame_);
  RMDO_CHECK(frame_.sense == 1.0 || frame_.sense == -1.0, InputError,
             "rotor grid motion: sense of rotation must be +1 or -1, got " << frame_.sense);
  reference_ = local.coords;
  n_owned_ = n_owned;
  const auto n_b = patches.size();
  for (std::size_t b = 0; b < n_b; ++b) {
    const std::string name = patches[b];
    const auto mask = patch_node_mask(local, std::span<const std::string>(&name, 1));
    std::vector<Index> nodes;
    for (std::size_t i = 0; i < mask.size(); ++i)
      if (mask[i]) nodes.push_back(static_cast<Index>(i));
    blade_nodes_.push_back(std::move(nodes));
    azimuths_.push_back(azimuths.empty() ? 2.0 * std::numbers::pi * static_cast<double>(b) / static_cast<double>(n_b)
                                         : azimuths[b]);
  }
  fit_rotation_.assign(n_b, {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0});
  fit_shift_.assign(n_b, Point{0.0, 0.0, 0.0});
}

DeformationBoundary RotorGridMotion::rigid_regions(const Mesh& local, RigidBladeRegion rigid) {
  DeformationBoundary boundary;
  boundary.dirichlet = boundary_node_mask(local);
  boundary.wall.assign(boundary.dirichlet.size(), 0);
  for (const auto& nodes : blade_nodes_)
    for (Index i : nodes) boundary.wall[static_cast<std::size_t>(i)] = 1;
  rigid_ = rigid;
  if (!rigid_.enabled) return boundary;
  RMDO_CHECK(rigid_.inner >= 0.0, InputError,
             "rotor grid motion: the rigid blade region distance must be >= 0, got " << rigid_.inner);
  const std::size_t n = reference_.size(), n_b = blade_nodes_.size();
  // Every rank needs the whole reference surface of every blade (owned nodes gathered), and of
  // the other boundaries, for the distances; ghosts then agree with their owners.
  auto gather = [&](auto&& take) {
    std::vector<double> mine;
    for (std::size_t i = 0; i < static_cast<std::size_t>(n_owned_); ++i)
      if (take(i)) mine.insert(mine.end(), reference_[i].begin(), reference_[i].end());
    const auto all = comm_.all_gather_v(mine);
    std::vector<Point> pts(all.size() / 3);
    for (std::size_t k = 0; k < pts.size(); ++k) pts[k] = {all[3 * k], all[3 * k + 1], all[3 * k + 2]};
    return pts;
  };
  std::vector<NearestPoint> blade_sets;
  std::vector<std::vector<Point>> blade_points(n_b);
  for (std::size_t b = 0; b < n_b; ++b) {
    blade_points[b] = gather([&](std::size_t i) {
      return std::binary_search(blade_nodes_[b].begin(), blade_nodes_[b].end(), static_cast<Index>(i));
    });
    blade_sets.emplace_back(blade_points[b]);
  }
  if (rigid_.inner == 0.0) {
    const NearestPoint others(
        gather([&](std::size_t i) { return boundary.dirichlet[i] != 0 && boundary.wall[i] == 0; }));
    double d_bb = std::numeric_limits<double>::infinity(), d_bf = d_bb;
    for (std::size_t b = 0; b < n_b; ++b)
      for (const Point& x : blade_points[b]) {
        d_bf = std::min(d_bf, others.distance(x));
        for (std::size_t c = 0; c < n_b; ++c)
          if (c != b) d_bb = std::min(d_bb, blade_sets[c].distance(x));
      }
    rigid_.inner = std::min(0.2 * d_bb, 0.5 * d_bf);
    RMDO_CHECK(std::isfinite(rigid_.inner), InputError,
               "rotor grid motion: a single blade and no other boundary: give the rigid blade region distance");
  }
  // Ω_b (Eq. U.18): the nodes within `inner` of blade b, the nearest blade where two qualify;
  // boundary nodes of other patches stay fixed.
  std::vector<double> root(n_b, std::numeric_limits<double>::infinity());
  auto span_coordinate = [&](std::size_t b, const Point& x) {
    return dot({x[0] - frame_.hub[0], x[1] - frame_.hub[1], x[2] - frame_.hub[2]}, span_axis(static_cast<int>(b)));
  };
  for (std::size_t b = 0; b < n_b; ++b)
    for (const Point& x : blade_points[b]) root[b] = std::min(root[b], span_coordinate(b, x));
  region_.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (boundary.dirichlet[i] && !boundary.wall[i]) continue;
    double best = rigid_.inner;
    for (std::size_t b = 0; b < n_b; ++b) {
      // Outboard of the root section only: the hub between the roots, where neighbouring
      // blades pitch in different senses, is left to the elasticity.
      if (span_coordinate(b, reference_[i]) < root[b]) continue;
      const double d = blade_sets[b].distance(reference_[i]);
      if (d <= best) {
        best = d;
        region_[i] = static_cast<int>(b);
      }
    }
    if (region_[i] >= 0) boundary.dirichlet[i] = boundary.wall[i] = 1;
  }
  return boundary;
}

void RotorGridMotion::fit_rigid_parts(const std::vector<std::vector<Point>>& surfaces) const {
  // Least-squares rigid motion of each blade surface (Kabsch; Eq. U.17): centroids, then the
  // cross-covariance about them, both summed over the owned nodes of every rank.
  const std::size_t n_b = blade_nodes_.size();
  std::vector<double> c(7 * n_b, 0.0);
  for (std::size_t b = 0; b < n_b; ++b)
    for (std::size_t k = 0; k < blade_nodes_[b].size(); ++k) {
      const auto i = static_cast<std::size_t>(blade_nodes_[b][k]);
      if (i >= static_cast<std::size_t>(n_owned_)) continue;
      for (int d = 0; d < 3; ++d) {
        c[7 * b + d] += reference_[i][d];
        c[7 * b + 3 + d] += surfaces[b][k][d];
      }
      c[7 * b + 6] += 1.0;
    }
  comm_.all_reduce_sum(c);
  std::vector<double> h(9 * n_b, 0.0);
  for (std::size_t b = 0; b < n_b; ++b)
    for (std::size_t k = 0; k < blade_nodes_[b].size(); ++k) {
      const auto i = static_cast<std::size_t>(blade_nodes_[b][k]);
      if (i >= static_cast<std::size_t>(n_owned_)) continue;
      const double m = c[7 * b + 6];
      for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q)
          h[9 * b + 3 * p + q] += (reference_[i][p] - c[7 * b + p] / m) * (surfaces[b][k][q] - c[7 * b + 3 + q] / m);
    }
  comm_.all_reduce_sum(h);
  for (std::size_t b = 0; b < n_b; ++b) {
    const double m = c[7 * b + 6];
    RMDO_CHECK(m >= 3.0, InputError, "rotor grid motion: blade " << b + 1 << " has fewer than 3 surface nodes");
    Eigen::Matrix3d H;
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q) H(p, q) = h[9 * b + 3 * p + q];
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d fix = Eigen::Matrix3d::Identity();
    fix(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
    const Eigen::Matrix3d R = svd.matrixV() * fix * svd.matrixU().transpose();
    const Eigen::Vector3d xr(c[7 * b] / m, c[7 * b + 1] / m, c[7 * b + 2] / m);
    const Eigen::Vector3d xs(c[7 * b + 3] / m, c[7 * b + 4] / m, c[7 * b + 5] / m);
    const Eigen::Vector3d t = xs - R * xr;
    for (int p = 0; p < 3; ++p) {
      for (int q = 0; q < 3; ++q) fit_rotation_[b][static_cast<std::size_t>(3 * p + q)] = R(p, q);
      fit_shift_[b][static_cast<std::size_t>(p)] = t(p);
    }
  }
}

std::vector<Point> RotorGridMotion::reference_surface(int b) const {
  std::vector<Point> s;
  for (Index i : blade_nodes(b)) s.push_back(reference_[static_cast<std::size_t>(i)]);
  return s;
}

Point RotorGridMotion::span_axis(int b) const {
  const Point k = shaft_axis(frame_);
  return rotate_about_axis(psi_zero_axis(frame_), Point{0.0, 0.0, 0.0}, {frame_.sense * k[0], frame_.sense * k[1], frame_.sense * k[2]},
                           blade_azimuth(b));
}

std::vector<Point> RotorGridMotion::articulated_surface(int b, const BladeArticulation& a, double phi) const {
  const double psi = blade_azimuth(b) + phi;
  const double theta = a.pitch(psi), beta = a.flap(psi), zeta = a.lag(psi);
  const Point e_r = span_axis(b);
  std::vector<Point> s;
  for (Index i : blade_nodes(b))
    s.push_back(articulated_position(frame_, e_r, a, theta, beta, zeta, reference_[static_cast<std::size_t>(i)]));
  return s;
}

SolveReport RotorGridMotion::coordinates(double phi, const std::vector<std::vector<Point>>& surfaces,
                                         std::vector<Point>& coords) const {
  RMDO_CHECK(surfaces.size() == blade_nodes_.size(), InputError,
             "rotor grid motion: " << surfaces.size() << " blade surfaces for " << blade_nodes_.size() << " blades");
  const std::size_t n = reference_.size();
  std::vector<double> d(3 * n, 0.0);
  double moved = 0.0;
  for (std::size_t b = 0; b < surfaces.size(); ++b) {
    const auto& nodes = blade_nodes_[b];
    RMDO_CHECK(surfaces[b].size() == nodes.size(), InputError,
               "rotor grid motion: blade " << b + 1 << " surface has " << surfaces[b].size() << " points, its patch "
                                           << nodes.size() << " nodes");
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      const auto i = static_cast<std::size_t>(nodes[k]);
      for (int c = 0; c < 3; ++c) {
        d[3 * i + c] = surfaces[b][k][c] - reference_[i][c];
        moved = std::max(moved, std::abs(d[3 * i + c]));
      }
    }
  }
  SolveReport report;
  report.converged = true;
  std::vector<double> u(3 * n, 0.0);
  if (rigid_.enabled && comm_.all_reduce_max(moved) > 0.0) {
    // The rigid regions move with their blade's rigid part (Eq. U.19); the blade nodes keep
    // their own positions (T_r X̂_s plus the remainder), so K carries both outwards.
    fit_rigid_parts(surfaces);
    std::vector<std::uint8_t> on_blade(n, 0);
    for (const auto& nodes : blade_nodes_)
      for (Index i : nodes) on_blade[static_cast<std::size_t>(i)] = 1;
    for (std::size_t i = 0; i < n; ++i) {
      const int b = region_[i];
      if (b < 0 || on_blade[i]) continue;
      const auto& R = fit_rotation_[static_cast<std::size_t>(b)];
      const auto& t = fit_shift_[static_cast<std::size_t>(b)];
      const Point& x = reference_[i];
      for (int p = 0; p < 3; ++p) {
        d[3 * i + p] = R[3 * p] * x[0] + R[3 * p + 1] * x[1] + R[3 * p + 2] * x[2] + t[p] - x[p];
        moved = std::max(moved, std::abs(d[3 * i + p]));
      }
    }
  }
  // Collective decision: every rank solves when any blade moved anywhere.
  if (comm_.all_reduce_max(moved) > 0.0) report = system_->solve(d, u);
  coords.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Point x = {reference_[i][0] + u[3 * i], reference_[i][1] + u[3 * i + 1], reference_[i][2] + u[3 * i + 2]};
    coords[i] = rotate_azimuth(frame_, x, phi);
  }
  // The rigid regions and the blades sit exactly where they were asked to be (the solve
  // reproduces Dirichlet values only to round-off of b − A x on those rows).
  if (rigid_.enabled)
    for (std::size_t i = 0; i < n; ++i)
      if (region_[i] >= 0) {
        const Point x = {reference_[i][0] + d[3 * i], reference_[i][1] + d[3 * i + 1], reference_[i][2] + d[3 * i + 2]};
        coords[i] = rotate_azimuth(frame_, x, phi);
      }
  for (std::size_t b = 0; b < surfaces.size(); ++b)
    for (std::size_t k = 0; k < blade_nodes_[b].size(); ++k)
      coords[static_cast<std::size_t>(blade_nodes_[b][k])] = rotate_azimuth(frame_, surfaces[b][k], phi);
  return report;
}

SolveReport RotorGridMotion::coordinates(double phi, const BladeArticulation& a, std::vector<Point>& coords) const {
  std::vector<std::vector<Point>> surfaces;
  for (int b = 0; b < n_blades(); ++b) surfaces.push_back(articulated_surface(b, a, phi));
  return coordinates(phi, surfaces, coords);
}

}  // namespace rmdo::grids::deformation
