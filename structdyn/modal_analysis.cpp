#include "structdyn/modal_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

namespace rmdo::structdyn {

std::string to_string(ModeKind kind) {
  switch (kind) {
    case ModeKind::flap: return "flap";
    case ModeKind::lag: return "lag";
    case ModeKind::torsion: return "torsion";
    case ModeKind::axial: return "axial";
  }
  return "unknown";
}

std::vector<Mode> modal_analysis(const BeamModel& model, const BeamState& equilibrium, const FrameMotion& frame,
                                 const std::vector<int>& locked_joints) {
  const BeamJacobians full = model.jacobians(equilibrium, frame, {true, true, true});
  const int n_full = model.n_dofs();
  // Locked joints leave the system: keep[i] is the full dof of reduced dof i.
  std::vector<int> keep;
  for (int d = 0; d < n_full; ++d)
    if (std::find(locked_joints.begin(), locked_joints.end(), d) == locked_joints.end() || d >= model.n_hinges())
      keep.push_back(d);
  const int n = static_cast<int>(keep.size());
  BeamJacobians jac;
  jac.stiffness = full.stiffness(keep, keep);
  jac.damping = full.damping(keep, keep);
  jac.mass = full.mass(keep, keep);
  // Shift-invert form: the eigenvalues μ = 1/λ of A⁻¹ = [−K⁻¹G, −K⁻¹M; I, 0] (A the state
  // matrix [0, I; −M⁻¹K, −M⁻¹G]). A itself holds K/M ratios up to (stiff axis)/(tiny rotary
  // inertia) ~ 1e18, which would bury the low modes in round-off; A⁻¹ is O(1/ω₁) and its
  // largest eigenvalues are exactly the modes wanted (Eq. S.23).
  //
  // A hinged blade at rest has K singular (zero-frequency hinge modes): then the pencil is
  // shifted, B = (A − σI)⁻¹ with P = K + σG + σ²M, λ = σ + 1/μ (Eq. S.29), σ < 0 below the
  // element frequency scale, and the zero-frequency roots are dropped.
  Eigen::PartialPivLU<Eigen::MatrixXd> klu = jac.stiffness.partialPivLu();
  double sigma = 0.0;
  if (klu.rcond() < 1e-15) {
    double scale = std::numeric_limits<double>::infinity();
    for (int d = 0; d < n; ++d)
      if (jac.stiffness(d, d) > 0.0 && jac.mass(d, d) > 0.0) scale = std::min(scale, std::sqrt(jac.stiffness(d, d) / jac.mass(d, d)));
    sigma = -(std::isfinite(scale) ? 0.1 * scale : 1.0);
    klu = Eigen::MatrixXd(jac.stiffness + sigma * jac.damping + sigma * sigma * jac.mass).partialPivLu();
  }
  const Eigen::MatrixXd gs = jac.damping + sigma * jac.mass;
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  b.topLeftCorner(n, n) = -klu.solve(gs);
  b.topRightCorner(n, n) = -klu.solve(jac.mass);
  b.bottomLeftCorner(n, n) = Eigen::MatrixXd::Identity(n, n) + sigma * b.topLeftCorner(n, n);
  b.bottomRightCorner(n, n) = sigma * b.topRightCorner(n, n);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(b, true);
  // EigenSolver::eigenvectors() assembles the whole complex matrix from the real Schur vectors
  // on every call: form it once (calling it per entry made this O(n⁴)).
  const Eigen::MatrixXcd vectors = es.eigenvectors();
  const Vec3<double> axis = model.definition().root_frame.col(0);
  const double omega_hub = frame.omega.norm();
  const Vec3<double> flap_dir = omega_hub > 0.0 ? Vec3<double>(frame.omega / omega_hub)
                                                : Vec3<double>(model.definition().root_frame.col(2));
  const Vec3<double> lag_dir = flap_dir.cross(axis).normalized();

  std::vector<Mode> modes;
  for (int k = 0; k < 2 * n; ++k) {
    const std::complex<double> mu = es.eigenvalues()(k);
    if (std::abs(mu) == 0.0) continue;
    const std::complex<double> lam = sigma + 1.0 / mu;
    if (lam.imag() <= 0.0) continue;  // one of each conjugate pair; drops real (overdamped) roots
    if (sigma != 0.0 && std::abs(lam) < 1e-6 * std::abs(sigma)) continue;  // zero-frequency (rigid) root
    // Eigenvectors of A⁻¹ are those of A, [x; λx]: the displacement part is the upper half.
    Eigen::VectorXcd phi = Eigen::VectorXcd::Zero(n_full);
    for (int i = 0; i < n; ++i) phi(keep[static_cast<std::size_t>(i)]) = vectors(i, k);
    const Eigen::VectorXcd mphi = full.mass.cast<std::complex<double>>() * phi;
    double e[4] = {0.0, 0.0, 0.0, 0.0};  // flap, lag, torsion, axial
    // A joint's share goes to its own kind (flap hinge: flap, lag hinge: lag, pitch: torsion).
    for (int k = 0; k < model.n_hinges(); ++k) {
      const double kin = std::real(std::conj(phi(k)) * mphi(k));
      const HingeKind hk = model.definition().hinges[static_cast<std::size_t>(k)].kind;
      e[hk == HingeKind::flap ? 0 : hk == HingeKind::lag ? 1 : 2] += kin;
    }
    for (int g = 1; g < model.n_nodes(); ++g) {
      const int d = model.node_dof(g);
      // Kinetic energy per dof, φ̄_d (M φ)_d, projected onto the three directions.
      for (int c = 0; c < 3; ++c) {
        const double kin = std::real(std::conj(phi(d + c)) * mphi(d + c));
        e[0] += kin * flap_dir(c) * flap_dir(c);
        e[1] += kin * lag_dir(c) * lag_dir(c);
        e[3] += kin * axis(c) * axis(c);
        const double kr = std::real(std::conj(phi(d + 3 + c)) * mphi(d + 3 + c));
        e[2] += kr * axis(c) * axis(c);
      }
    }
    Mode m;
    m.omega_rad_s = lam.imag();
    m.damping_ratio = -lam.real() / std::abs(lam);
    m.per_rev = omega_hub > 0.0 ? m.omega_rad_s / omega_hub : 0.0;
    const double total = std::max(e[0] + e[1] + e[2] + e[3], 1e-300);
    for (int c = 0; c < 4; ++c) m.fraction[c] = std::max(e[c], 0.0) / total;
    const int best = static_cast<int>(std::max_element(m.fraction, m.fraction + 4) - m.fraction);
    m.kind = static_cast<ModeKind>(best);
    modes.push_back(m);
  }
  std::sort(modes.begin(), modes.end(), [](const Mode& x, const Mode& y) { return x.omega_rad_s < y.omega_rad_s; });
  return modes;
}

}  // namespace rmdo::structdyn
