#include "coupling/loose_coupling.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/errors.hpp"

namespace rmdo::coupling {

AirloadTable AirloadTable::zeros(int n_psi, int n_stations) {
  RMDO_CHECK(n_psi >= 1 && n_stations >= 1, InputError,
             "airload table: need n_psi >= 1 and n_stations >= 1, got " << n_psi << ", " << n_stations);
  AirloadTable t;
  t.n_psi = n_psi;
  t.n_stations = n_stations;
  t.values.assign(static_cast<std::size_t>(n_psi * n_stations), std::array<double, 6>{});
  return t;
}

AirloadTable operator-(const AirloadTable& a, const AirloadTable& b) {
  RMDO_CHECK(a.n_psi == b.n_psi && a.n_stations == b.n_stations && a.values.size() == b.values.size(), InputError,
             "airload tables of different shapes: " << a.n_psi << "x" << a.n_stations << " and " << b.n_psi << "x"
                                                     << b.n_stations << " (azimuth samples x airstations)");
  AirloadTable c = a;
  for (std::size_t i = 0; i < c.values.size(); ++i)
    for (int d = 0; d < 6; ++d) c.values[i][static_cast<std::size_t>(d)] -= b.values[i][static_cast<std::size_t>(d)];
  return c;
}

double AirloadTable::force_rms() const {
  if (values.empty()) return 0.0;
  double s = 0.0;
  for (const auto& v : values) s += v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  return std::sqrt(s / static_cast<double>(values.size()));
}

namespace {

double max_control_change(const ControlsDeg& a, const ControlsDeg& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < 3; ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

}  // namespace

LooseCouplingResult run_loose_coupling(CfdAirloads& cfd, CaTrimmer& ca, const ControlsDeg& start,
                                       const LooseCouplingParams& params,
                                       const std::function<void(const CouplingIteration&)>& on_iteration,
                                       const std::function<void(int, const AirloadTable&, const AirloadTable&)>& on_airloads) {
  RMDO_CHECK(params.max_iterations >= 1, InputError,
             "[coupling] max_iterations must be >= 1, got " << params.max_iterations);
  RMDO_CHECK(params.control_tolerance_deg > 0.0 && params.thrust_tolerance > 0.0, InputError,
             "[coupling] control_tolerance_deg and thrust_tolerance must be > 0, got "
                 << params.control_tolerance_deg << ", " << params.thrust_tolerance);
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };

  LooseCouplingResult out;
  // k = 0: the CA alone (an empty Δf).
  CaTrim trim = ca.trim(AirloadTable{}, start);
  {
    CouplingIteration it;
    it.controls = trim.controls;
    it.ca = trim.coefficients;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    it.cfd = {nan, nan, nan, nan, nan};
    it.control_change_deg = max_control_change(trim.controls, start);
    it.thrust_change = nan;
    it.delta_change = nan;
    it.cfd_residual_drop = nan;
    it.trim_iterations = trim.iterations;
    it.trim_converged = trim.converged;
    it.trim_residual = trim.residual;
    it.trim_stop_reason = trim.stop_reason;
    it.wall_s = seconds();
    out.history.push_back(it);
    if (on_iteration) on_iteration(it);
  }
  out.last_trim = trim;
  if (!trim.converged) {
    out.failed_trim_iteration = 0;
    return out;
  }

  AirloadTable previous_delta;
  double previous_ct = std::numeric_limits<double>::quiet_NaN();
  for (int k = 1; k <= params.max_iterations; ++k) {
    CfdLoads loads = cfd.solve(k);
    if (on_airloads) on_airloads(k, loads.airloads, trim.lifting_line);
    AirloadTable delta = loads.airloads - trim.lifting_line;  // Eq. C.18
    const ControlsDeg before = trim.controls;
    trim = ca.trim(delta, before);

    CouplingIteration it;
    it.iteration = k;
    it.controls = trim.controls;
    it.cfd = loads.coefficients;
    it.ca = trim.coefficients;
    it.control_change_deg = max_control_change(trim.controls, before);
    it.thrust_change = k >= 2 ? std::abs(loads.coefficients.ct - previous_ct) / std::abs(loads.coefficients.ct)
                              : std::numeric_limits<double>::quiet_NaN();
    it.delta_rms = delta.force_rms();
    it.delta_change = k >= 2 && it.delta_rms > 0.0 ? (delta - previous_delta).force_rms() / it.delta_rms
                                                   : std::numeric_limits<double>::quiet_NaN();
    it.cfd_residual_drop = loads.residual_drop;
    it.cfd_iterations = loads.iterations;
    it.trim_iterations = trim.iterations;
    it.trim_converged = trim.converged;
    it.trim_residual = trim.residual;
    it.trim_stop_reason = trim.stop_reason;
    it.wall_s = seconds();
    out.history.push_back(it);
    if (on_iteration) on_iteration(it);

    previous_ct = loads.coefficients.ct;
    previous_delta = delta;
    out.delta = std::move(delta);
    out.last_cfd = std::move(loads);
    out.last_trim = trim;
    if (!trim.converged) {
      out.failed_trim_iteration = k;
      return out;
    }
    // Eq. C.19: the thrust test needs two CFD solves.
    if (k >= 2 && it.control_change_deg < params.control_tolerance_deg && it.thrust_change < params.thrust_tolerance) {
      out.converged = true;
      return out;
    }
  }
  return out;
}

std::vector<std::string> coupling_history_columns() {
  return {"CoupIt",  "theta0_deg", "theta1c_deg", "theta1s_deg", "CT",       "CP",          "FM",
          "CMX",     "CMY",        "CA_CT",       "CA_CMX",      "CA_CMY",   "dtheta_deg",  "dCT_rel",
          "df_rms",  "ddf_rel",    "CFD_drop",    "CFD_iters",   "trim_iters", "trim_residual", "Wall_s"};
}

std::vector<double> coupling_history_row(const CouplingIteration& it) {
  return {static_cast<double>(it.iteration),
          it.controls[0],
          it.controls[1],
          it.controls[2],
          it.cfd.ct,
          it.cfd.cp,
          it.cfd.fm,
          it.cfd.cmx,
          it.cfd.cmy,
          it.ca.ct,
          it.ca.cmx,
          it.ca.cmy,
          it.control_change_deg,
          it.thrust_change,
          it.delta_rms,
          it.delta_change,
          it.cfd_residual_drop,
          static_cast<double>(it.cfd_iterations),
          static_cast<double>(it.trim_iterations),
          it.trim_residual,
          it.wall_s};
}

}  // namespace rmdo::coupling
