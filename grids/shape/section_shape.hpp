#pragma once
/// Blade and airfoil section parameters in the spirit of MASSOUD (Samareh 2004; docs/theory.md,
/// "Shape parameterisation", Eqs. SH.1–SH.4): twist θ_k at K span stations (rotation about the
/// pitch axis, interpolated linearly along the span), and thickness and camber at the same K
/// stations × M Hicks–Henne bumps along the chord (zero at the leading and trailing edges).
///
///   X_s(D) = p + R(θ(s)) (X̂_s + c(s) [σ Σ_m t_m(s) b_m(ξ) + Σ_m κ_m(s) b_m(ξ)] n̂_t − p)   (SH.1)
///
/// with s the span coordinate of the reference node, ξ its chord fraction in its own section,
/// σ = ±1 its side (upper/lower), c(s) the local chord, t_m(s), κ_m(s), θ(s) the station values
/// interpolated linearly in s, and n̂_t = ĉ × â the thickness direction. Optional chord and
/// sweep variables (Eqs. SH.11–SH.12), interpolated along the span in the same way:
///
///   y ← y + ε(s) (y − (â·y) â)   (chord scale ε_k: the section, thickness and bumps alike,
///                                  scaled by 1 + ε about the pitch axis; t/c and ξ are kept)
///   X ← X + Δ(s) ĉ               (sweep Δ_k, grid units: a shift along the reference chord
///                                  direction, in the plane normal to â, after the twist)
///
/// with y the point relative to the pitch-axis point, so the full order is bumps, chord scale,
/// twist about the (unshifted) pitch axis, sweep shift. An airfoil O-grid (the
/// NACA 0012 cases: chord +x, thickness +z, extruded along y) is the K = 1 case: one station,
/// the same section change on both symmetry planes.
///
/// Templated on Scalar (double, std::complex<double>, Dual<N>): exact derivatives dX_s/dD by
/// Dual, complex step as the check.
#include <array>
#include <span>
#include <string>
#include <vector>

#include "core/scalar.hpp"
#include "grids/mesh.hpp"

namespace rmdo::grids::shape {

template <class Scalar>
using Vec3 = std::array<Scalar, 3>;

struct SectionShapeParams {
  Point origin{0.25, 0.0, 0.0};          ///< a point of the pitch axis
  Point span_direction{0.0, 1.0, 0.0};   ///< pitch axis; twist is right-handed about it
  Point chord_direction{1.0, 0.0, 0.0};  ///< leading edge → trailing edge
  /// Span coordinates s_k = (x − origin)·â of the K stations, increasing; one station: the
  /// parameters are constant along the span (airfoil grids).
  std::vector<double> stations{0.0};
  int n_bumps = 4;           ///< M bumps per station, peaks at h_m = m/(M+1)
  double bump_width = 3.0;   ///< exponent w of Eq. SH.2
  bool twist = true;         ///< θ_k (degrees) are design variables
  bool thickness = true;     ///< t_{k,m} (fraction of the local chord) are design variables
  bool camber = true;        ///< κ_{k,m} (fraction of the local chord) are design variables
  bool chord = false;        ///< ε_k (chord scale, fraction: c ← (1 + ε) c) are design variables
  bool sweep = false;        ///< Δ_k (chordwise shift, grid units) are design variables
};

/// The section parameterisation of a set of reference surface nodes.
class SectionShape {
 public:
  /// `reference`: the surface nodes' reference positions. Sections are found by grouping the
  /// nodes of equal span coordinate (to 1e-9 of the span extent); a section's leading and
  /// trailing edges are its extreme chordwise nodes. InputError for bad parameters.
  /// `sections_from` (optional): the whole surface the sections are found on, when
  /// `reference` is only part of it (one rank's nodes of a partitioned grid); every reference
  /// node must lie in one of its sections. Empty: the sections of `reference` itself.
  SectionShape(std::span<const Point> reference, SectionShapeParams params,
               std::span<const Point> sections_from = {});

  int n_variables() const {
    return n_twist() + (params_.thickness ? n_bump_variables() : 0) + (params_.camber ? n_bump_variables() : 0) +
           n_chord() + n_sweep();
  }
  int n_twist() const { return params_.twist ? n_stations() : 0; }
  int n_chord() const { return params_.chord ? n_stations() : 0; }
  int n_sweep() const { return params_.sweep ? n_stations() : 0; }
  int n_stations() const { return static_cast<int>(params_.stations.size()); }
  /// Variables per bump family (thickness or camber): K·M, or 0 when the family is off.
  int n_bump_variables() const { return n_stations() * params_.n_bumps; }
  /// Case-file names in design-vector order: shape:twist:k, shape:thickness:k:m,
  /// shape:camber:k:m, shape:chord:k, shape:sweep:k (1-based; twist in degrees, bumps in
  /// chords, chord as a fraction of the local chord, sweep in grid units).
  std::vector<std::string> names() const;
  const SectionShapeParams& params() const { return params_; }

  /// Positions of the surface nodes for the design vector `d` (n_variables() entries; zero is
  /// the reference shape, reproduced exactly).
  template <class Scalar>
  void positions(std::span<const Scalar> d, std::span<Vec3<Scalar>> out) const;

  /// Per reference node: span coordinate, chord fraction, side (+1 upper, −1 lower), chord.
  struct NodeFrame {
    double s = 0.0, xi = 0.0, side = 1.0, chord = 0.0;
    int k0 = 0, k1 = 0;      ///< the two stations that bracket s
    double w0 = 1.0, w1 = 0.0;
  };
  const std::vector<NodeFrame>& frames() const { return frames_; }

 private:
  SectionShapeParams params_;
  std::vector<Point> reference_;
  std::vector<NodeFrame> frames_;
  std::vector<double> bumps_;  ///< M per node: b_m(ξ)
  Point a_{}, c_{}, t_{};      ///< unit span, chord and thickness directions
};

template <class Scalar>
void SectionShape::positions(std::span<const Scalar> d, std::span<Vec3<Scalar>> out) const {
  using rmdo::cos;
  using rmdo::sin;
  const int nm = params_.n_bumps;
  const int tw = n_twist();
  const int thk0 = tw, cam0 = tw + (params_.thickness ? n_bump_variables() : 0);
  const int chd0 = cam0 + (params_.camber ? n_bump_variables() : 0), swp0 = chd0 + n_chord();
  const double deg = 3.14159265358979323846 / 180.0;
  for (std::size_t n = 0; n < reference_.size(); ++n) {
    const NodeFrame& f = frames_[n];
    const double* b = &bumps_[n * static_cast<std::size_t>(nm)];
    Scalar amp(0.0);
    for (int m = 0; m < nm; ++m) {
      Scalar a(0.0);
      if (params_.thickness)
        a += f.side * (f.w0 * d[thk0 + f.k0 * nm + m] + f.w1 * d[thk0 + f.k1 * nm + m]);
      if (params_.camber) a += f.w0 * d[cam0 + f.k0 * nm + m] + f.w1 * d[cam0 + f.k1 * nm + m];
      amp += a * b[m];
    }
    // Written as X̂ + increments so that D = 0 reproduces the reference bit for bit.
    Vec3<Scalar> y;  // bumped point relative to the pitch-axis point
    for (int k = 0; k < 3; ++k) y[k] = (reference_[n][k] - params_.origin[k]) + f.chord * amp * t_[k];
    for (int k = 0; k < 3; ++k) out[n][k] = reference_[n][k] + f.chord * amp * t_[k];
    if (params_.chord) {
      // Chord scale (Eq. SH.11): the in-section part of y, y − (â·y) â, grows by ε(s).
      const Scalar eps = f.w0 * d[chd0 + f.k0] + f.w1 * d[chd0 + f.k1];
      const Scalar ay = a_[0] * y[0] + a_[1] * y[1] + a_[2] * y[2];
      for (int k = 0; k < 3; ++k) {
        const Scalar inc = eps * (y[k] - ay * a_[k]);
        y[k] += inc;
        out[n][k] += inc;
      }
    }
    if (tw > 0) {
      // Rodrigues' rotation about â by θ(s) (Eq. SH.3), as the increment R y − y.
      const Scalar theta = (f.w0 * d[f.k0] + f.w1 * d[f.k1]) * deg;
      const Scalar ct = cos(theta), st = sin(theta);
      const Vec3<Scalar> axy = {a_[1] * y[2] - a_[2] * y[1], a_[2] * y[0] - a_[0] * y[2],
                                a_[0] * y[1] - a_[1] * y[0]};
      const Scalar ay = a_[0] * y[0] + a_[1] * y[1] + a_[2] * y[2];
      for (int k = 0; k < 3; ++k) out[n][k] += y[k] * (ct - 1.0) + axy[k] * st + a_[k] * ay * (1.0 - ct);
    }
    if (params_.sweep) {
      // Sweep (Eq. SH.12): a shift Δ(s) along the reference chord direction ĉ.
      const Scalar shift = f.w0 * d[swp0 + f.k0] + f.w1 * d[swp0 + f.k1];
      for (int k = 0; k < 3; ++k) out[n][k] += shift * c_[k];
    }
  }
}

}  // namespace rmdo::grids::shape
