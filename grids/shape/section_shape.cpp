#include "grids/shape/section_shape.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/errors.hpp"
#include "grids/shape/hicks_henne.hpp"

namespace rmdo::grids::shape {

namespace {

Point unit(const Point& v, const char* what) {
  const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  RMDO_CHECK(len > 0.0 && std::isfinite(len), InputError, "shape: " << what << " must be a non-zero vector");
  return {v[0] / len, v[1] / len, v[2] / len};
}

double dotp(const Point& a, const Point& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

}  // namespace

SectionShape::SectionShape(std::span<const Point> reference, SectionShapeParams params,
                           std::span<const Point> sections_from)
    : params_(std::move(params)), reference_(reference.begin(), reference.end()) {
  RMDO_CHECK(!params_.stations.empty(), InputError, "shape: at least one span station is needed");
  for (std::size_t k = 1; k < params_.stations.size(); ++k)
    RMDO_CHECK(params_.stations[k] > params_.stations[k - 1], InputError,
               "shape: span stations must increase (station " << k + 1 << ")");
  RMDO_CHECK(params_.n_bumps >= 0, InputError, "shape: bumps must be >= 0, got " << params_.n_bumps);
  RMDO_CHECK(params_.bump_width > 0.0, InputError, "shape: bump_width must be > 0, got " << params_.bump_width);
  a_ = unit(params_.span_direction, "span_direction");
  c_ = unit(params_.chord_direction, "chord_direction");
  RMDO_CHECK(std::abs(dotp(a_, c_)) < 1e-12, InputError, "shape: chord_direction must be normal to span_direction");
  t_ = {c_[1] * a_[2] - c_[2] * a_[1], c_[2] * a_[0] - c_[0] * a_[2], c_[0] * a_[1] - c_[1] * a_[0]};

  // Span, chord and thickness coordinates of a point relative to the pitch-axis point.
  const auto frame_of = [&](const Point& x, double& s, double& xc, double& zt) {
    const Point r = {x[0] - params_.origin[0], x[1] - params_.origin[1], x[2] - params_.origin[2]};
    s = dotp(r, a_);
    xc = dotp(r, c_);
    zt = dotp(r, t_);
  };
  // Sections of the whole surface: nodes of equal span coordinate, each with its leading and
  // trailing edge (the extreme chordwise nodes).
  const std::span<const Point> whole = sections_from.empty() ? std::span<const Point>(reference_) : sections_from;
  const std::size_t nw = whole.size();
  std::vector<double> sw(nw), xw(nw), zw(nw);
  double smin = 0.0, smax = 0.0;
  for (std::size_t i = 0; i < nw; ++i) {
    frame_of(whole[i], sw[i], xw[i], zw[i]);
    smin = i == 0 ? sw[i] : std::min(smin, sw[i]);
    smax = i == 0 ? sw[i] : std::max(smax, sw[i]);
  }
  struct Section {
    double s_first = 0.0, s_last = 0.0;  ///< span coordinates of its first and last node
    double xc_le = 0.0, zt_le = 0.0, zt_te = 0.0, chord = 0.0;
  };
  std::vector<Section> sections;
  std::vector<std::size_t> order(nw);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](auto p, auto q) { return sw[p] < sw[q]; });
  const double tol = 1e-9 * std::max(1.0, smax - smin);
  for (std::size_t begin = 0; begin < nw;) {
    std::size_t end = begin + 1;
    while (end < nw && sw[order[end]] - sw[order[end - 1]] <= tol) ++end;
    std::size_t le = order[begin], te = order[begin];
    for (std::size_t k = begin; k < end; ++k) {
      if (xw[order[k]] < xw[le]) le = order[k];
      if (xw[order[k]] > xw[te]) te = order[k];
    }
    sections.push_back({sw[order[begin]], sw[order[end - 1]], xw[le], zw[le], zw[te], xw[te] - xw[le]});
    begin = end;
  }
  // Each reference node's frame in its section.
  const std::size_t n = reference_.size();
  frames_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    NodeFrame& f = frames_[i];
    double xc = 0.0, zt = 0.0;
    frame_of(reference_[i], f.s, xc, zt);
    const auto it = std::lower_bound(sections.begin(), sections.end(), f.s,
                                     [&](const Section& sec, double s) { return sec.s_last + tol < s; });
    RMDO_CHECK(it != sections.end() && f.s >= it->s_first - tol, InputError,
               "shape: surface node " << i << " (span coordinate " << f.s << ") lies in no section of the surface");
    if (it->chord > 0.0) {
      f.chord = it->chord;
      f.xi = (xc - it->xc_le) / it->chord;
      const double zchord = it->zt_le + f.xi * (it->zt_te - it->zt_le);
      f.side = zt >= zchord ? 1.0 : -1.0;
    }
  }
  // Station brackets (clamped outside [s_0, s_{K-1}]).
  const auto& st = params_.stations;
  const int ns = static_cast<int>(st.size());
  for (auto& f : frames_) {
    if (ns == 1 || f.s <= st.front()) {
      f.k0 = f.k1 = 0;
      f.w0 = 1.0, f.w1 = 0.0;
    } else if (f.s >= st.back()) {
      f.k0 = f.k1 = ns - 1;
      f.w0 = 1.0, f.w1 = 0.0;
    } else {
      const int k = static_cast<int>(std::upper_bound(st.begin(), st.end(), f.s) - st.begin()) - 1;
      f.k0 = k, f.k1 = k + 1;
      f.w1 = (f.s - st[k]) / (st[k + 1] - st[k]);
      f.w0 = 1.0 - f.w1;
    }
  }
  const int nm = params_.n_bumps;
  bumps_.assign(n * static_cast<std::size_t>(nm), 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (int m = 0; m < nm; ++m)
      bumps_[i * nm + m] = hicks_henne(frames_[i].xi, (m + 1.0) / (nm + 1.0), params_.bump_width);
}

std::vector<std::string> SectionShape::names() const {
  std::vector<std::string> out;
  if (params_.twist)
    for (int k = 0; k < n_stations(); ++k) out.push_back("shape:twist:" + std::to_string(k + 1));
  for (const char* family : {"thickness", "camber"}) {
    if (std::string(family) == "thickness" ? !params_.thickness : !params_.camber) continue;
    for (int k = 0; k < n_stations(); ++k)
      for (int m = 0; m < params_.n_bumps; ++m)
        out.push_back("shape:" + std::string(family) + ":" + std::to_string(k + 1) + ":" + std::to_string(m + 1));
  }
  if (params_.chord)
    for (int k = 0; k < n_stations(); ++k) out.push_back("shape:chord:" + std::to_string(k + 1));
  if (params_.sweep)
    for (int k = 0; k < n_stations(); ++k) out.push_back("shape:sweep:" + std::to_string(k + 1));
  return out;
}

}  // namespace rmdo::grids::shape
