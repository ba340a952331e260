// Hydrodynamic forces on the heaving sphere (docs/model.md §3). Pure functions of the sphere's
// centre height z above still water and the local free surface; s = eta - z is the surface above
// the centre, clamped to [-R, R].
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

namespace wavebuoy::hydro {

inline constexpr double pi = std::numbers::pi;

// Whole-sphere volume 4/3 pi R^3.
inline double sphere_volume(double R) {
  return 4.0 / 3.0 * pi * R * R * R;
}

// docs/model.md §3, eq. (4): submerged volume with the water a height s above the centre.
inline double submerged_volume(double R, double s) {
  if (s <= -R) return 0.0;
  if (s >= R) return sphere_volume(R);
  constexpr double third = 1.0 / 3.0;
  return pi * (R * R * (2.0 * third * R + s) - third * s * s * s);
}

// docs/model.md §3: buoyancy with the instantaneous free surface as the water level.
inline double buoyancy(double rho, double g, double R, double s) {
  return rho * g * submerged_volume(R, s);
}

// docs/model.md §3: area of the submerged part projected on the horizontal plane.
inline double projected_area(double R, double s) {
  if (s <= -R) return 0.0;
  if (s >= 0.0) return pi * R * R;
  return pi * (R * R - s * s);
}

// docs/model.md §3, eq. (5) with the sign corrected: always opposes the (relative) velocity u.
inline double drag(double rho, double Cd, double area, double u) {
  return -0.5 * rho * Cd * area * std::abs(u) * u;
}

// docs/model.md §3: e^x - 1 for the large-argument branch of psi_chi (|x| >= 1/4), the project's
// own (sea_simd::expm1, within two ulps): the same bits on every CPU, and the same operations as
// the batch and sea kernels, which evaluate it across lanes (glibc's std::expm1 differs in its
// last bit between its FMA and non-FMA variants).
double expm1_large(double x);

// psi(x) = (e^x - 1 - x) / x^2 and chi(x) = (e^x - 1 - x - x^2/2) / x^3, both without
// cancellation (Taylor series for small |x|).
struct PsiChi {
  double psi, chi;
};
inline PsiChi psi_chi(double x) {
  if (std::abs(x) < 0.25) {
    // chi = sum_{n=0..11} x^n / (n+3)! (truncation below 2e-17 relative for |x| < 1/4: the
    // whole range of the paper's wave, k R = 0.08), by Estrin's scheme (short dependency
    // chains); psi = 1/2 + x chi.
    constexpr double c0 = 1.0 / 6.0, c1 = 1.0 / 24.0, c2 = 1.0 / 120.0, c3 = 1.0 / 720.0,
                     c4 = 1.0 / 5040.0, c5 = 1.0 / 40320.0, c6 = 1.0 / 362880.0,
                     c7 = 1.0 / 3628800.0, c8 = 1.0 / 39916800.0, c9 = 1.0 / 479001600.0,
                     c10 = 1.0 / 6227020800.0, c11 = 1.0 / 87178291200.0;
    const double x2 = x * x;
    const double x4 = x2 * x2;
    const double x8 = x4 * x4;
    const double chi = ((c0 + c1 * x) + x2 * (c2 + c3 * x)) +
                       x4 * ((c4 + c5 * x) + x2 * (c6 + c7 * x)) +
                       x8 * ((c8 + c9 * x) + x2 * (c10 + c11 * x));
    return {0.5 + x * chi, chi};
  }
  const double e = expm1_large(x) - x;  // e^x - 1 - x
  const double inv = 1.0 / x;
  const double psi = e * inv * inv;
  return {psi, (psi - 0.5) * inv};
}

// Antiderivative in z' of (e^{k(z'-eta)} - 1)(z' - z), up to a constant that cancels between the
// limits. docs/model.md's G(z') = e^{ku}(w/k - 1/k^2) - w^2/2 (u = z' - eta, w = z' - z) equals
// x (u w psi(x) - u^2 chi(x)) + (eta - z)/k - 1/k^2 - (eta - z)^2/2 with x = k u; the constant
// is dropped, so that nothing cancels for small k and the surface limit (u = 0) gives exactly 0.
inline double fk_antiderivative(double zp, double z, double eta, double k) {
  const double u = zp - eta;
  if (u == 0.0) return 0.0;
  const double w = zp - z;
  const double x = k * u;
  const PsiChi pc = psi_chi(x);
  return x * u * (w * pc.psi - u * pc.chi);
}

// docs/model.md §3, eq. (9): Froude-Krylov residual force of one deep-water component of elevation
// eta_i (Wheeler-stretched about the total elevation eta, wavenumber k), on a sphere of radius R
// centred at z:  F = -2 pi rho g eta_i  int_{z-R}^{min(eta, z+R)} (e^{k(z'-eta)} - 1)(z'-z) dz'.
inline double froude_krylov_deep(double rho, double g, double R, double z, double eta_i, double eta,
                                 double k) {
  const double zb = z - R;
  const double zt = std::min(eta, z + R);
  if (zt <= zb) return 0.0;  // airborne
  return -2.0 * pi * rho * g * eta_i *
         (fk_antiderivative(zt, z, eta, k) - fk_antiderivative(zb, z, eta, k));
}

// docs/model.md §2/§3, finite depth h: the same integral with the pressure profile
// cosh(k(z' - eta + h)) / cosh(k h), by 16-point Gauss-Legendre quadrature.
double froude_krylov_finite(double rho, double g, double R, double z, double eta_i, double eta,
                            double k, double depth);

// docs/model.md §5: centre height of the static equilibrium, rho g V(-z) = m g + T0.
// Throws std::domain_error if the buoy cannot float.
double equilibrium_height(double rho, double g, double R, double m, double T0);

}  // namespace wavebuoy::hydro
