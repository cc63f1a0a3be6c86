#pragma once
/// Loose (delta-airloads) CFD/CA coupling, as FUN3D/CAMRAD and FUN3D/DYMORE5 do it
/// (seed 003 §V; docs/theory.md, Eqs. C.18–C.21):
///
///   k = 0:  the CA trims with its own lifting line alone          → controls θ⁰, motion u⁰
///   k ≥ 1:  CFD with the blades at u^{k−1}                         → f_CFD^k (sliced)
///           Δf^k = f_CFD^k − f_LL^{k−1}                            (C.18)
///           the CA trims with f_LL(u) + Δf^k                       → θ^k, u^k, f_LL^k
///           stop when max|θ^k − θ^{k−1}| < tol_θ and |C_T^k − C_T^{k−1}| < tol_T |C_T^k|   (C.19)
///
/// f_LL^{k−1} is the CA's own lifting-line load at the motion the CFD was given, so at the
/// fixed point the CA sees exactly the CFD airloads: f_LL(u*) + Δf* = f_CFD(u*) (C.20).
///
/// The driver sees the disciplines through two small role interfaces, so the same loop runs
/// the rotating-frame hover CFD, the time-accurate CFD of forward flight, or a cheaper model
/// in a test. Airloads are tables over azimuth samples × airstations, per unit span, in each
/// station's deformed section frame (axis, chord toward the leading edge, normal), SI units:
/// the frame that coupling/boundary_slicing.hpp and structdyn's lifting line share.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace rmdo::coupling {

/// Sectional airloads of one blade over azimuth: `at(p, k)` is station k at azimuth sample p
/// (ψ_p = 2π p / n_psi; one sample in hover). Force [N/m] (axis, chord, normal), moment
/// [N m/m] (about the same axes, at the quarter chord).
struct AirloadTable {
  int n_psi = 1;
  int n_stations = 0;
  std::vector<std::array<double, 6>> values;  ///< row-major (p, k): force 0..2, moment 3..5

  static AirloadTable zeros(int n_psi, int n_stations);
  std::array<double, 6>& at(int p, int k) { return values[static_cast<std::size_t>(p * n_stations + k)]; }
  const std::array<double, 6>& at(int p, int k) const { return values[static_cast<std::size_t>(p * n_stations + k)]; }
  /// a − b; InputError when the shapes differ.
  friend AirloadTable operator-(const AirloadTable& a, const AirloadTable& b);
  /// Root-mean-square of the force components (the |f| of the progress table).
  double force_rms() const;
};

/// Controls in degrees (θ₀, θ₁c, θ₁s).
using ControlsDeg = std::array<double, 3>;

/// Rotor coefficients (DESIGN §5): C_T, C_P (= C_Q), FM, C_mx, C_my.
struct RotorCoefficients {
  double ct = 0.0, cp = 0.0, fm = 0.0, cmx = 0.0, cmy = 0.0;
};

/// What the CA returns from one trim.
struct CaTrim {
  bool converged = false;
  ControlsDeg controls{};
  RotorCoefficients coefficients;  ///< of the CA (lifting line + Δf)
  AirloadTable lifting_line;       ///< f_LL of the trimmed motion alone (without Δf)
  int iterations = 0;              ///< trim iterations (periodic responses)
  double residual = 0.0;           ///< max |C − C*| at the returned controls
  int jacobians = 0;               ///< Jacobians computed in this trim
  std::string stop_reason;         ///< why a trim that did not converge stopped ("" when converged)
};

/// The CA role: trims with its lifting line plus Δf (empty table: none), from the previous
/// controls, and keeps the trimmed motion for the CFD to read.
class CaTrimmer {
 public:
  virtual ~CaTrimmer() = default;
  virtual CaTrim trim(const AirloadTable& delta, const ControlsDeg& start) = 0;
};

/// What the CFD returns for one motion.
struct CfdLoads {
  AirloadTable airloads;           ///< f_CFD, same shape as the CA's table
  RotorCoefficients coefficients;  ///< integrated over the blade surfaces
  double residual_drop = 0.0;      ///< orders of magnitude of the flow solve (log10)
  int iterations = 0;              ///< flow iterations or sub-iterations
};

/// The CFD role: flows with the blades at the CA's current motion (the trimmer's last trim).
class CfdAirloads {
 public:
  virtual ~CfdAirloads() = default;
  /// `iteration` is the coupling iteration k ≥ 1 (a first solve may be run longer).
  virtual CfdLoads solve(int iteration) = 0;
};

/// Stopping rule and limits (case file section [coupling]).
struct LooseCouplingParams {
  int max_iterations = 10;          ///< CFD/CA exchanges
  double control_tolerance_deg = 0.001;
  double thrust_tolerance = 1e-4;   ///< relative change of the CFD C_T (0.01 %)
};

/// One coupling iteration (history.csv row).
struct CouplingIteration {
  int iteration = 0;
  ControlsDeg controls{};
  RotorCoefficients cfd;            ///< NaN-free only for k ≥ 1
  RotorCoefficients ca;
  double control_change_deg = 0.0;  ///< max |θ^k − θ^{k−1}| (k ≥ 1)
  double thrust_change = 0.0;       ///< |C_T^k − C_T^{k−1}| / |C_T^k| of the CFD (k ≥ 2)
  double delta_rms = 0.0;           ///< |Δf^k| rms [N/m]
  double delta_change = 0.0;        ///< |Δf^k − Δf^{k−1}| / |Δf^k| (k ≥ 2)
  double cfd_residual_drop = 0.0;
  int cfd_iterations = 0;
  int trim_iterations = 0;
  bool trim_converged = true;       ///< the CA trim of this iteration met its tolerance
  double trim_residual = 0.0;       ///< its max |C − C*|
  std::string trim_stop_reason;     ///< why it stopped, when it did not converge
  double wall_s = 0.0;              ///< since the start of the coupling
};

struct LooseCouplingResult {
  bool converged = false;
  std::vector<CouplingIteration> history;
  AirloadTable delta;               ///< the last Δf
  CfdLoads last_cfd;                ///< the last CFD solve
  CaTrim last_trim;
  /// The coupling iteration whose CA trim did not converge (the run stops there), −1 when none.
  int failed_trim_iteration = -1;
};

/// Runs the iterations of Eq. C.18 until Eq. C.19 holds or max_iterations CFD solves are
/// spent. AnalysisError from either discipline passes through; a CA trim that does not
/// converge ends the run with converged = false (failed_trim_iteration and the history say where).
/// `on_airloads(k, f_CFD^k, f_LL^{k−1})` sees the two tables of every exchange before the trim
/// (Δf^k is their difference): airloads_iterations.csv, and the diagnosis of a Δf that the CA
/// cannot take.
LooseCouplingResult run_loose_coupling(
    CfdAirloads& cfd, CaTrimmer& ca, const ControlsDeg& start, const LooseCouplingParams& params,
    const std::function<void(const CouplingIteration&)>& on_iteration = {},
    const std::function<void(int, const AirloadTable&, const AirloadTable&)>& on_airloads = {});

/// The column names of history.csv for coupling runs, and one row of it.
std::vector<std::string> coupling_history_columns();
std::vector<double> coupling_history_row(const CouplingIteration& it);

}  // namespace rmdo::coupling
