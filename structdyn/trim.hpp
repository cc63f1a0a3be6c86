#pragma once
/// Rotor trim at a fixed shaft angle: controls (θ₀, θ₁c, θ₁s) such that the revolution-averaged
/// C_T, C_mx, C_my of the periodic response meet their targets (docs/theory.md §S.9, Eqs.
/// S.39–S.41). Two methods:
///   newton     — the Jacobian ∂(C_T, C_mx, C_my)/∂(θ₀, θ₁c, θ₁s) by complex step of the whole
///                periodic response (three complex marches per iteration, never finite
///                differences); the real parts give the residual;
///   autopilot  — a quasi-steady fixed-gain iteration: the Jacobian of the first iteration
///                (complex step) is kept, δθ = −g J₀⁻¹ (C − C*), one real march per iteration.
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "structdyn/rotor.hpp"

namespace rmdo::structdyn {

enum class TrimMethod { newton, autopilot };

/// Targets of the trim.
struct TrimTargets {
  double ct = 0.0, cmx = 0.0, cmy = 0.0;
};

struct TrimOptions {
  TrimMethod method = TrimMethod::newton;
  int max_iterations = 10;
  double tolerance = 1e-6;        ///< on max |C − C*| over the three targets
  double autopilot_gain = 1.0;    ///< g of the autopilot
  double complex_step = 1e-30;    ///< h of the complex-step Jacobian
  PeriodicOptions periodic;
};

/// One trim iteration: the controls tried and what they gave.
struct TrimIteration {
  int iteration = 0;
  Controls<double> controls;
  double ct = 0.0, cq = 0.0, cmx = 0.0, cmy = 0.0;
  double residual = 0.0;  ///< max |C − C*|
  int revolutions = 0;    ///< of the periodic response (the real one, or the first complex one)
};

struct TrimResult {
  bool converged = false;
  Controls<double> controls;
  std::vector<TrimIteration> history;
  Eigen::Matrix3d jacobian = Eigen::Matrix3d::Zero();  ///< rows (C_T, C_mx, C_my), columns (θ₀, θ₁c, θ₁s)
};

/// Trims `rotor` from `start`. on_iteration (if given) sees every iteration as it completes.
/// Throws AnalysisError when a march fails; returns converged = false at the iteration limit.
TrimResult trim_rotor(const RotorDefinition& rotor, const TrimTargets& targets, const Controls<double>& start,
                      const TrimOptions& options, const std::function<void(const TrimIteration&)>& on_iteration = {});

/// Options of the safeguarded trim driver (drive_trim), the CA trim of the loose coupling
/// (coupling/rotor_trimmer.hpp) as CAMRAD/DYMORE trim drivers do it: a quasi-Newton step on
/// the Jacobian in hand (the complex-step one, then rank-one Broyden updates), capped, halved
/// until the residual falls, and the Jacobian computed afresh where that fails or stalls.
struct TrimDriverOptions {
  int max_evaluations = 10;        ///< residual evaluations (real periodic responses) per trim
  double tolerance = 1e-6;         ///< on max |C − C*| (absolute, coefficient units)
  double max_step = 0.0349065850;  ///< cap on max |Δθ| of one step [rad] (2°)
  int max_halvings = 3;            ///< halvings of a step that does not lower ‖C − C*‖₂
  int max_refreshes = 2;           ///< fresh Jacobians per trim (beyond the first, if none was given)
  bool broyden = true;             ///< rank-one (good Broyden) update after every accepted step
  /// An accepted step that lowers ‖C − C*‖₂ by less than this fraction of what the Jacobian
  /// promised for it (‖r‖ − ‖r + J Δθ‖) counts as a stall and refreshes the Jacobian (while
  /// refreshes are left).
  double stall_ratio = 0.25;
};

/// One residual evaluation of the driver.
struct TrimDriverStep {
  Eigen::Vector3d controls = Eigen::Vector3d::Zero();  ///< [rad]
  Eigen::Vector3d residual = Eigen::Vector3d::Zero();  ///< C − C* (NaN: the march failed)
  bool accepted = false;
};

struct TrimDriverResult {
  bool converged = false;
  Eigen::Vector3d controls = Eigen::Vector3d::Zero();  ///< the best point met (the last accepted one)
  Eigen::Vector3d residual = Eigen::Vector3d::Zero();  ///< C − C* there
  double residual_max = 0.0;                           ///< max |C − C*| there
  int evaluations = 0;                                 ///< residual evaluations
  int refreshes = 0;                                   ///< Jacobians computed (the first one included)
  Eigen::Matrix3d jacobian = Eigen::Matrix3d::Zero();  ///< the last one (updated), for the next trim
  std::string reason;                                  ///< why it stopped when not converged
  std::vector<TrimDriverStep> history;
};

/// Drives C(θ) − C* to within `options.tolerance` from θ₀ = `start` [rad]. `residual(θ)` is
/// one real periodic response (NaN entries when the march fails there: the step is halved);
/// `jacobian(θ)` computes ∂C/∂θ afresh (complex step, Eq. S.40). `j0`: the Jacobian to start
/// with (all zero: computed at the start). Each step: s = −J⁻¹ r, scaled to max |s| ≤
/// max_step; θ + t s with t = 1, 1/2, … (max_halvings) until ‖r‖₂ falls by (1 − 1e-4 t);
/// then the Broyden update J += (Δr − J Δθ) Δθᵀ / (ΔθᵀΔθ); no decrease, or a stall, brings a
/// fresh Jacobian. Stops at max_evaluations, or when a fresh Jacobian's step still gives no
/// decrease (no trim within reach from there: reason says so). Never throws for a failed
/// march; InputError for options out of range.
TrimDriverResult drive_trim(const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& residual,
                            const std::function<Eigen::Matrix3d(const Eigen::Vector3d&)>& jacobian,
                            const Eigen::Vector3d& start, const Eigen::Matrix3d& j0, const TrimDriverOptions& options);

/// The complex-step Jacobian of the revolution-averaged (C_T, C_mx, C_my) with respect to the
/// controls, and the real parts of the first complex run as the value (Eq. S.40).
Eigen::Matrix3d trim_jacobian(const RotorDefinition& rotor, const Controls<double>& controls,
                              const PeriodicOptions& options, double h, PeriodicResult<double>* value = nullptr);

}  // namespace rmdo::structdyn
