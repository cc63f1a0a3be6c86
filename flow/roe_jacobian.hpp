#pragma once
/// Exact analytic Jacobian of the first-order Roe flux (flow/roe_flux.hpp, Eqs. F.5–F.8) with
/// respect to the primitive node states w = (ρ, u, v, w, p) on either side of the face
/// (docs/theory.md, Eq. F.31). It is the derivative of the very same function RoeFlux computes,
/// entropy fix and |·| included (the same branches, taken on real parts, with abs'(0) = +1 as
/// Dual's), not an approximation of it: tests/unit/flow/test_roe_jacobian.cpp compares it with
/// RoeFlux<Dual<10>> to 1e-12 of the block norm. It replaces the Dual<10> evaluation in the
/// first-order Jacobian assembly (flow/jacobian.cpp), where that evaluation cost ~38 fluxes.
///
/// Structure: F = ½(F(w_L) + F(w_R)) − ½|S| d with d = |Ã| Δw, where d is a function of the
/// Roe state R = (ρ̃, ũ, h̃) and, linearly, of the jumps Δ = w_R − w_L. The derivatives of d are
/// formed with respect to R and Δ (5 + 5 directions, every intermediate of the Roe average
/// skipped), then chained with the sparse ∂R/∂w_{L,R} and ∂Δ/∂w_{L,R} = ∓I.
#include <array>

#include "core/scalar.hpp"
#include "flow/gas.hpp"
#include "flow/roe_flux.hpp"

namespace rmdo::flow {

/// A row-major 5×5 block of the active scalar type.
template <class Scalar>
using FluxBlock = std::array<Scalar, 25>;

/// Whether RoeFlux applies Harten's fix to the linearly degenerate wave λ = θ as well as to the
/// acoustic ones (RoeParams::fix_linear_waves where that option exists; all waves otherwise).
template <class P>
constexpr bool roe_fixes_linear_waves(const P& p) {
  if constexpr (requires { p.fix_linear_waves; })
    return p.fix_linear_waves;
  else
    return true;
}

/// ∂F/∂w of the physical flux (Eq. F.3) through the area vector S at face speed v_s, row-major
/// (rows: mass, momenta, energy; columns: ρ, u, v, w, p). `scale` multiplies every entry.
/// Span ≥ 0 (the 2-D mode, see roe_flux_jacobian): u[Span] = S[Span] = 0 exactly, and the
/// terms that are then exact zeros are skipped; the one nonzero span entry, ∂(ρu_s θ)/∂u_s =
/// ρθ, is the generic expression's value.
template <class Scalar, int Span = -1>
void add_physical_flux_jacobian(const Prim<Scalar>& w, const std::array<double, 3>& area, double face_speed,
                                double gamma, double scale, FluxBlock<Scalar>& jac) {
  const double gg = gamma / (gamma - 1.0);
  const Scalar theta = dot3(w.u, area) - face_speed;
  const Scalar mass = w.rho * theta;
  const Scalar h = gg * w.p / w.rho + 0.5 * dot3(w.u, w.u);
  // ∂/∂ρ
  jac[0] += scale * theta;
  for (int k = 0; k < 3; ++k)
    if (k != Span) jac[5 * (1 + k)] += scale * (w.u[k] * theta);
  jac[20] += scale * (theta * h - theta * gg * w.p / w.rho);
  if constexpr (Span >= 0) jac[6 * (1 + Span)] += scale * mass;  // (ρ S_s) u_s + ρθ = ρθ
  // ∂/∂u_m
  for (int m = 0; m < 3; ++m) {
    if (m == Span) continue;
    const Scalar rs = w.rho * area[m];
    jac[1 + m] += scale * rs;
    for (int k = 0; k < 3; ++k)
      if (k != Span) jac[5 * (1 + k) + 1 + m] += scale * (k == m ? rs * w.u[k] + mass : rs * w.u[k]);
    jac[20 + 1 + m] += scale * (rs * h + mass * w.u[m]);
  }
  // ∂/∂p
  for (int k = 0; k < 3; ++k)
    if (k != Span) jac[5 * (1 + k) + 4] += scale * area[k];
  jac[24] += scale * (mass * gg / w.rho + face_speed);
}

/// jac_left = ∂F/∂w_L, jac_right = ∂F/∂w_R of RoeFlux<Scalar>{p}(left, right, area, face_speed)
/// (both overwritten). The area vector and the face speed are constants (the geometry is
/// passive in a first-order Jacobian).
///
/// Span ≥ 0: the 2-D mode's planar edge (flow/two_dimensional.hpp), velocity component Span of
/// both states and area component Span exactly zero (the caller checks). Every derivative along
/// the Roe state's ũ_s is then an exact zero product and is skipped (4 of the 5 directions
/// left), and the span momentum row, whose only nonzero entries are ∂/∂u_s (the shear wave
/// s₄ = |θ|ρ̃ and the diagonal s₁ + s₂ + s₃), is formed directly: the blocks equal the generic
/// ones (Span = −1) entry by entry (tests/unit/flow/test_roe_jacobian.cpp).
template <class Scalar, int Span = -1>
void roe_flux_jacobian(const RoeParams& p, const Prim<Scalar>& left, const Prim<Scalar>& right,
                       const std::array<double, 3>& area, double face_speed, FluxBlock<Scalar>& jac_left,
                       FluxBlock<Scalar>& jac_right) {
  using rmdo::sqrt;
  const double gamma = p.gamma;
  const double g1 = gamma - 1.0;
  const double gg = gamma / g1;
  const double mag = std::sqrt(area[0] * area[0] + area[1] * area[1] + area[2] * area[2]);
  const std::array<double, 3> n = {area[0] / mag, area[1] / mag, area[2] / mag};

  // Roe averages, as RoeFlux forms them.
  const Scalar r = sqrt(right.rho / left.rho);
  const Scalar wl = 1.0 / (1.0 + r);
  const Scalar wr = r * wl;
  const Scalar rho = r * left.rho;
  const Vec<Scalar, 3> u = {wl * left.u[0] + wr * right.u[0], wl * left.u[1] + wr * right.u[1],
                            wl * left.u[2] + wr * right.u[2]};
  const Scalar hl = total_enthalpy(left, GasModel{gamma});
  const Scalar hr = total_enthalpy(right, GasModel{gamma});
  const Scalar h = wl * hl + wr * hr;
  const Scalar q2 = dot3(u, u);
  const Scalar a = sqrt(g1 * (h - 0.5 * q2));
  const Scalar un = dot3(u, n);
  const Scalar theta = un - face_speed / mag;

  const Scalar drho = right.rho - left.rho;
  const Scalar dp = right.p - left.p;
  const Vec<Scalar, 3> du = {right.u[0] - left.u[0], right.u[1] - left.u[1], right.u[2] - left.u[2]};
  const Scalar dun = dot3(du, n);

  // Gradients with respect to R = (ρ̃, ũ₀, ũ₁, ũ₂, h̃), written gR[·]. ∇a: a² = (γ−1)(h̃ − ½|ũ|²).
  using G = std::array<Scalar, 5>;
  G ga{};
  ga[4] = g1 / (2.0 * a);
  for (int k = 0; k < 3; ++k)
    if (k != Span) ga[1 + k] = -g1 * u[k] / (2.0 * a);
  G gtheta{};
  for (int k = 0; k < 3; ++k)
    if (k != Span) gtheta[1 + k] = Scalar(n[k]);
  constexpr int cs = Span >= 0 ? 1 + Span : -1;  // the Roe-state direction ũ_s skipped below

  // Eigenvalues |θ − a|, |θ|, |θ + a| with Harten's fix; abs'(0) = +1 (Dual's convention).
  Scalar lam[3] = {theta - a, theta, theta + a};
  G gl[3];
  if constexpr (Span >= 0) gl[0] = gl[1] = gl[2] = G{};  // the skipped direction stays zero
  for (int c = 0; c < 5; ++c) {
    if (c == cs) continue;
    gl[0][c] = gtheta[c] - ga[c];
    gl[1][c] = gtheta[c];
    gl[2][c] = gtheta[c] + ga[c];
  }
  for (int w = 0; w < 3; ++w)
    if (rmdo::real(lam[w]) < 0.0) {
      lam[w] = -lam[w];
      for (int c = 0; c < 5; ++c)
        if (c != cs) gl[w][c] = -gl[w][c];
    }
  if (p.entropy_fix > 0.0) {
    const Scalar delta = p.entropy_fix * a;
    const bool fix_linear = roe_fixes_linear_waves(p);
    for (int w = 0; w < 3; ++w)
      if ((w != 1 || fix_linear) && rmdo::real(lam[w]) < rmdo::real(delta)) {
        // l ← (l² + δ²)/(2δ): ∇ = (l/δ)∇l + (½ − l²/(2δ²)) ε ∇a.
        const Scalar l = lam[w];
        const Scalar cl = l / delta;
        const Scalar cd = (0.5 - 0.5 * cl * cl) * p.entropy_fix;
        for (int c = 0; c < 5; ++c)
          if (c != cs) gl[w][c] = cl * gl[w][c] + cd * ga[c];
        lam[w] = (l * l + delta * delta) / (2.0 * delta);
      }
  }
  const Scalar l1 = lam[0], l2 = lam[1], l3 = lam[2];

  // Wave strengths and their gradients with respect to R (gR) and to Δ = (Δρ, Δu, Δp) (gD).
  const Scalar inv_a2 = 1.0 / (a * a);
  G gia2;
  if constexpr (Span >= 0) gia2 = G{};
  for (int c = 0; c < 5; ++c)
    if (c != cs) gia2[c] = -2.0 * inv_a2 / a * ga[c];
  const Scalar ra = rho * a;
  const Scalar A1 = dp - ra * dun, A3 = dp + ra * dun;
  const Scalar s1 = l1 * A1 * 0.5 * inv_a2;
  const Scalar s3 = l3 * A3 * 0.5 * inv_a2;
  const Scalar b2 = drho - dp * inv_a2;
  const Scalar s2 = l2 * b2;
  const Scalar s4 = l2 * rho;
  G s1R, s2R, s3R, s4R;
  if constexpr (Span >= 0) s1R = s2R = s3R = s4R = G{};
  for (int c = 0; c < 5; ++c) {
    if (c == cs) continue;
    const Scalar gra = (c == 0 ? a : Scalar(0.0)) + rho * ga[c];  // ∇(ρ̃ã)
    s1R[c] = 0.5 * (gl[0][c] * A1 * inv_a2 - l1 * dun * gra * inv_a2 + l1 * A1 * gia2[c]);
    s3R[c] = 0.5 * (gl[2][c] * A3 * inv_a2 + l3 * dun * gra * inv_a2 + l3 * A3 * gia2[c]);
    s2R[c] = gl[1][c] * b2 - l2 * dp * gia2[c];
    s4R[c] = gl[1][c] * rho + (c == 0 ? l2 : Scalar(0.0));
  }
  G s1D{}, s2D{}, s3D{};  // s4 does not depend on Δ
  s1D[4] = 0.5 * l1 * inv_a2;
  s3D[4] = 0.5 * l3 * inv_a2;
  for (int m = 0; m < 3; ++m) {
    if (m == Span) continue;
    s1D[1 + m] = -0.5 * l1 * inv_a2 * ra * n[m];
    s3D[1 + m] = 0.5 * l3 * inv_a2 * ra * n[m];
  }
  s2D[0] = l2;
  s2D[4] = -l2 * inv_a2;

  const Vec<Scalar, 3> dut = {du[0] - dun * n[0], du[1] - dun * n[1], du[2] - dun * n[2]};
  const Scalar udut = dot3(u, dut);

  // dR[row][c] = ∂d_row/∂R_c, dD[row][c] = ∂d_row/∂Δ_c of |Ã|Δw (Eq. F.8).
  std::array<G, 5> dR, dD;
  if constexpr (Span >= 0) dR = dD = std::array<G, 5>{};
  for (int c = 0; c < 5; ++c) {
    if (c == cs) continue;
    dR[0][c] = s1R[c] + s2R[c] + s3R[c];
    dD[0][c] = s1D[c] + s2D[c] + s3D[c];
  }
  for (int k = 0; k < 3; ++k) {
    if (Span >= 0 && k == Span) {
      // The span momentum row: ũ_s = n_s = Δu_s = 0 leave s₁ + s₂ + s₃ along ũ_s (the
      // generic sum with its zero terms dropped, same order) and s₄ along Δu_s.
      dR[1 + k][1 + k] = s1 + s2 + s3;
      dD[1 + k][1 + k] = s4;
      continue;
    }
    const Scalar em = u[k] - a * n[k], ep = u[k] + a * n[k];
    for (int c = 0; c < 5; ++c) {
      if (c == cs) continue;
      const Scalar guk = c == 1 + k ? Scalar(1.0) : Scalar(0.0);
      dR[1 + k][c] = s1R[c] * em + s1 * (guk - n[k] * ga[c]) + s2R[c] * u[k] + s2 * guk + s4R[c] * dut[k] +
                     s3R[c] * ep + s3 * (guk + n[k] * ga[c]);
      dD[1 + k][c] = s1D[c] * em + s2D[c] * u[k] + s3D[c] * ep;
    }
    for (int m = 0; m < 3; ++m)
      if (m != Span) dD[1 + k][1 + m] += s4 * ((k == m ? 1.0 : 0.0) - n[k] * n[m]);
  }
  {
    const Scalar em = h - a * un, ep = h + a * un;
    for (int c = 0; c < 5; ++c) {
      if (c == cs) continue;
      const Scalar gun = c >= 1 && c <= 3 ? Scalar(n[c - 1]) : Scalar(0.0);
      const Scalar gq2h = c >= 1 && c <= 3 ? u[c - 1] : Scalar(0.0);  // ∇(½|ũ|²)
      const Scalar gh = c == 4 ? Scalar(1.0) : Scalar(0.0);
      const Scalar gudut = c >= 1 && c <= 3 ? dut[c - 1] : Scalar(0.0);
      const Scalar gaun = ga[c] * un + a * gun;
      dR[4][c] = s1R[c] * em + s1 * (gh - gaun) + s2R[c] * (0.5 * q2) + s2 * gq2h + s4R[c] * udut + s4 * gudut +
                 s3R[c] * ep + s3 * (gh + gaun);
      dD[4][c] = s1D[c] * em + s2D[c] * (0.5 * q2) + s3D[c] * ep;
    }
    for (int m = 0; m < 3; ++m)
      if (m != Span) dD[4][1 + m] += s4 * (u[m] - un * n[m]);
  }

  // ∂R/∂w_L and ∂R/∂w_R: r = sqrt(ρ_R/ρ_L), ∂w_l/∂r = −w_l², ∂w_r/∂r = w_l².
  const Scalar wl2 = wl * wl;
  const Scalar r_rl = -0.5 * r / left.rho, r_rr = 0.5 * r / right.rho;
  G dr{};  // ∂R/∂r
  for (int k = 0; k < 3; ++k) dr[1 + k] = wl2 * du[k];
  dr[4] = wl2 * (hr - hl);
  const Scalar hl_rho = -gg * left.p / (left.rho * left.rho), hr_rho = -gg * right.p / (right.rho * right.rho);
  const Scalar hl_p = gg / left.rho, hr_p = gg / right.rho;

  jac_left.fill(Scalar(0.0));
  jac_right.fill(Scalar(0.0));
  const double half_mag = -0.5 * mag;
  for (int row = 0; row < 5; ++row) {
    const G& R = dR[row];
    const G& D = dD[row];
    Scalar* jl = &jac_left[5 * row];
    Scalar* jr = &jac_right[5 * row];
    if constexpr (Span >= 0)
      if (row == cs) {  // only ∂/∂u_s: R and D along ũ_s and Δu_s, dr_s = w_l² Δu_s = 0
        jl[cs] = half_mag * (R[cs] * wl - D[cs]);
        jr[cs] = half_mag * (R[cs] * wr + D[cs]);
        continue;
      }
    Scalar dd_dr = 0.0;
    for (int c = 1; c < 5; ++c)
      if (c != cs) dd_dr += R[c] * dr[c];
    jl[0] = half_mag * (R[0] * (0.5 * r) + dd_dr * r_rl + R[4] * wl * hl_rho - D[0]);
    jr[0] = half_mag * (R[0] * (0.5 * rho / right.rho) + dd_dr * r_rr + R[4] * wr * hr_rho + D[0]);
    for (int m = 0; m < 3; ++m) {
      if (m == Span) continue;
      jl[1 + m] = half_mag * (R[1 + m] * wl + R[4] * wl * left.u[m] - D[1 + m]);
      jr[1 + m] = half_mag * (R[1 + m] * wr + R[4] * wr * right.u[m] + D[1 + m]);
    }
    jl[4] = half_mag * (R[4] * wl * hl_p - D[4]);
    jr[4] = half_mag * (R[4] * wr * hr_p + D[4]);
  }
  add_physical_flux_jacobian<Scalar, Span>(left, area, face_speed, gamma, 0.5, jac_left);
  add_physical_flux_jacobian<Scalar, Span>(right, area, face_speed, gamma, 0.5, jac_right);
}

}  // namespace rmdo::flow
