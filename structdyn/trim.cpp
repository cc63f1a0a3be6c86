#include "structdyn/trim.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>

#include <Eigen/LU>

#include "core/errors.hpp"

namespace rmdo::structdyn {

namespace {
using C = std::complex<double>;

Eigen::Vector3d residual_of(double ct, double cmx, double cmy, const TrimTargets& t) {
  return Eigen::Vector3d(ct - t.ct, cmx - t.cmx, cmy - t.cmy);
}
}  // namespace

Eigen::Matrix3d trim_jacobian(const RotorDefinition& rotor, const Controls<double>& controls,
                              const PeriodicOptions& options, double h, PeriodicResult<double>* value) {
  Eigen::Matrix3d j;
  for (int col = 0; col < 3; ++col) {
    Controls<C> cc{C(controls.theta0), C(controls.theta1c), C(controls.theta1s)};
    C* entry = col == 0 ? &cc.theta0 : col == 1 ? &cc.theta1c : &cc.theta1s;
    *entry += C(0.0, h);
    const PeriodicResult<C> r = periodic_response<C>(rotor, cc, options);
    j(0, col) = r.ct.imag() / h;
    j(1, col) = r.cmx.imag() / h;
    j(2, col) = r.cmy.imag() / h;
    if (col == 0 && value) {
      value->ct = r.ct.real();
      value->cq = r.cq.real();
      value->cmx = r.cmx.real();
      value->cmy = r.cmy.real();
      value->revolutions = r.revolutions;
      value->change = r.change;
    }
  }
  return j;
}

TrimDriverResult drive_trim(const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& residual,
                            const std::function<Eigen::Matrix3d(const Eigen::Vector3d&)>& jacobian,
                            const Eigen::Vector3d& start, const Eigen::Matrix3d& j0, const TrimDriverOptions& options) {
  RMDO_CHECK(options.max_evaluations >= 1 && options.tolerance > 0.0 && options.max_step > 0.0 &&
                 options.max_halvings >= 0 && options.max_refreshes >= 0 && options.stall_ratio > 0.0,
             InputError,
             "trim: max_evaluations >= 1, tolerance > 0, max_step > 0, max_halvings >= 0, max_refreshes >= 0 and "
             "stall_ratio > 0 expected, got "
                 << options.max_evaluations << ", " << options.tolerance << ", " << options.max_step << ", "
                 << options.max_halvings << ", " << options.max_refreshes << ", " << options.stall_ratio);
  TrimDriverResult out;
  auto evaluate = [&](const Eigen::Vector3d& x) {
    TrimDriverStep s;
    s.controls = x;
    s.residual = residual(x);
    ++out.evaluations;
    out.history.push_back(s);
    return s.residual;
  };
  auto norm = [](const Eigen::Vector3d& r) {
    return r.allFinite() ? r.norm() : std::numeric_limits<double>::infinity();
  };
  Eigen::Vector3d x = start;
  Eigen::Vector3d r = evaluate(x);
  out.history.back().accepted = true;
  out.controls = x;
  out.residual = r;
  Eigen::Matrix3d j = j0;
  int refreshes_left = options.max_refreshes;
  if (!r.allFinite()) {
    out.reason = "the periodic response at the start failed";
    out.residual_max = std::numeric_limits<double>::infinity();
    return out;
  }
  if (j.isZero(0.0) && r.lpNorm<Eigen::Infinity>() > options.tolerance) {
    j = jacobian(x);
    ++out.refreshes;
  }
  bool fresh = out.refreshes > 0;  // the Jacobian was computed at x
  while (true) {
    if (r.lpNorm<Eigen::Infinity>() <= options.tolerance) {
      out.converged = true;
      break;
    }
    if (out.evaluations >= options.max_evaluations) {
      out.reason = "evaluation limit (" + std::to_string(options.max_evaluations) + " periodic responses)";
      break;
    }
    Eigen::Vector3d s = Eigen::PartialPivLU<Eigen::Matrix3d>(j).solve(-r);
    bool accepted = false;
    Eigen::Vector3d xt = x, rt = r;
    if (s.allFinite()) {
      const double big = s.lpNorm<Eigen::Infinity>();
      if (big > options.max_step) s *= options.max_step / big;
      double t = 1.0;
      for (int h = 0; h <= options.max_halvings && out.evaluations < options.max_evaluations; ++h, t *= 0.5) {
        xt = x + t * s;
        rt = evaluate(xt);
        if (norm(rt) <= (1.0 - 1e-4 * t) * norm(r)) {
          accepted = true;
          out.history.back().accepted = true;
          break;
        }
      }
    }
    if (!accepted) {
      if (out.evaluations >= options.max_evaluations) {
        out.reason = "evaluation limit (" + std::to_string(options.max_evaluations) + " periodic responses)";
        break;
      }
      if (fresh || refreshes_left == 0) {
        out.reason = !s.allFinite() ? "singular Jacobian (no trim within reach)"
                     : fresh        ? "no decrease of the residual along the step of a fresh Jacobian (no trim within reach)"
                                    : "no decrease of the residual and no Jacobian refresh left (likely no trim within reach)";
        break;
      }
      j = jacobian(x);
      ++out.refreshes;
      --refreshes_left;
      fresh = true;
      continue;
    }
    const Eigen::Vector3d dx = xt - x;
    // A stall: the step bought less than stall_ratio of the decrease the Jacobian promised
    // (a capped or halved step promises only its share, so it does not count as one).
    const double promised = norm(r) - (r + j * dx).norm();
    const bool stalled = promised > 0.0 && norm(r) - norm(rt) < options.stall_ratio * promised;
    if (options.broyden) j += ((rt - r) - j * dx) * dx.transpose() / dx.squaredNorm();
    x = xt;
    r = rt;
    out.controls = x;
    out.residual = r;
    fresh = false;
    if (stalled && refreshes_left > 0 && r.lpNorm<Eigen::Infinity>() > options.tolerance &&
        out.evaluations < options.max_evaluations) {
      j = jacobian(x);
      ++out.refreshes;
      --refreshes_left;
      fresh = true;
    }
  }
  out.residual_max = out.residual.lpNorm<Eigen::Infinity>();
  out.jacobian = j;
  return out;
}

TrimResult trim_rotor(const RotorDefinition& rotor, const TrimTargets& targets, const Controls<double>& start,
                      const TrimOptions& options, const std::function<void(const TrimIteration&)>& on_iteration) {
  TrimResult res;
  res.controls = start;
  Eigen::Vector3d theta(start.theta0, start.theta1c, start.theta1s);
  Eigen::PartialPivLU<Eigen::Matrix3d> gain;
  for (int it = 0; it <= options.max_iterations; ++it) {
    const Controls<double> c{theta(0), theta(1), theta(2)};
    PeriodicResult<double> pr;
    const bool need_jacobian = options.method == TrimMethod::newton || it == 0;
    if (need_jacobian) {
      res.jacobian = trim_jacobian(rotor, c, options.periodic, options.complex_step, &pr);
      gain.compute(res.jacobian);
    } else {
      pr = periodic_response<double>(rotor, c, options.periodic);
    }
    TrimIteration ti;
    ti.iteration = it;
    ti.controls = c;
    ti.ct = pr.ct;
    ti.cq = pr.cq;
    ti.cmx = pr.cmx;
    ti.cmy = pr.cmy;
    ti.revolutions = pr.revolutions;
    const Eigen::Vector3d r = residual_of(pr.ct, pr.cmx, pr.cmy, targets);
    ti.residual = r.lpNorm<Eigen::Infinity>();
    res.history.push_back(ti);
    res.controls = c;
    if (on_iteration) on_iteration(ti);
    if (ti.residual <= options.tolerance) {
      res.converged = true;
      break;
    }
    if (it == options.max_iterations) break;
    Eigen::Vector3d d = gain.solve(r);
    RMDO_CHECK(d.allFinite(), AnalysisError, "trim: singular control Jacobian at iteration " << it);
    if (options.method == TrimMethod::autopilot) d *= options.autopilot_gain;
    // Keep a control step within 5 degrees: the periodic response is far from linear beyond.
    const double cap = 5.0 * std::acos(-1.0) / 180.0;
    const double big = d.lpNorm<Eigen::Infinity>();
    if (big > cap) d *= cap / big;
    theta -= d;
  }
  return res;
}

}  // namespace rmdo::structdyn
