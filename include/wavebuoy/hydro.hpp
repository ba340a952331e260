// Hydrodynamic forces on the heaving sphere (MODEL.md §3). Pure functions of the sphere's centre
// height z above still water and the local free surface; s = eta - z is the surface above the
// centre, clamped to [-R, R].
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

namespace wavebuoy::hydro {

inline constexpr double pi = std::numbers::pi;

// Whole-sphere volume 4/3 pi R^3.
inline double sphere_volume(double R) { return 4.0 / 3.0 * pi * R * R * R; }

// MODEL.md §3, eq. (4): submerged volume with the water a height s above the centre.
inline double submerged_volume(double R, double s) {
  if (s <= -R) return 0.0;
  if (s >= R) return sphere_volume(R);
  return pi * (2.0 * R * R * R / 3.0 + R * R * s - s * s * s / 3.0);
}

// MODEL.md §3: buoyancy with the instantaneous free surface as the water level.
inline double buoyancy(double rho, double g, double R, double s) {
  return rho * g * submerged_volume(R, s);
}

// MODEL.md §3: area of the submerged part projected on the horizontal plane.
inline double projected_area(double R, double s) {
  if (s <= -R) return 0.0;
  if (s >= 0.0) return pi * R * R;
  return pi * (R * R - s * s);
}

// MODEL.md §3, eq. (5) with the sign corrected: always opposes the (relative) velocity u.
inline double drag(double rho, double Cd, double area, double u) {
  return -0.5 * rho * Cd * area * std::abs(u) * u;
}

// phi(x) = (e^x - 1 - x) / x^2, accurate for all x (series near 0).
inline double phi2(double x) {
  if (std::abs(x) < 1e-2) {
    return 0.5 + x * (1.0 / 6.0 + x * (1.0 / 24.0 + x * (1.0 / 120.0 + x * (1.0 / 720.0 +
                                                                               x / 5040.0))));
  }
  return (std::expm1(x) - x) / (x * x);
}

// Antiderivative (up to a constant that cancels) of (e^{k(z'-eta)} - 1)(z' - z) in z',
// written without the 1/k^2 cancellation of MODEL.md's G(z'): H = uw + k u^2 w phi - u^2 phi - w^2/2,
// u = z' - eta, w = z' - z.
inline double fk_antiderivative(double zp, double z, double eta, double k) {
  const double u = zp - eta;
  const double w = zp - z;
  if (u == 0.0) return -0.5 * w * w;  // the limit at the free surface
  const double p = phi2(k * u);
  return u * w + k * u * u * w * p - u * u * p - 0.5 * w * w;
}

// MODEL.md §3, eq. (9): Froude-Krylov residual force of one deep-water component of elevation
// eta_i (Wheeler-stretched about the total elevation eta, wavenumber k), on a sphere of radius R
// centred at z:  F = -2 pi rho g eta_i  int_{z-R}^{min(eta, z+R)} (e^{k(z'-eta)} - 1)(z'-z) dz'.
inline double froude_krylov_deep(double rho, double g, double R, double z, double eta_i,
                                 double eta, double k) {
  const double zb = z - R;
  const double zt = std::min(eta, z + R);
  if (zt <= zb) return 0.0;  // airborne
  return -2.0 * pi * rho * g * eta_i *
         (fk_antiderivative(zt, z, eta, k) - fk_antiderivative(zb, z, eta, k));
}

// MODEL.md §2/§3, finite depth h: the same integral with the pressure profile
// cosh(k(z' - eta + h)) / cosh(k h), by 16-point Gauss-Legendre quadrature.
double froude_krylov_finite(double rho, double g, double R, double z, double eta_i, double eta,
                            double k, double depth);

// MODEL.md §5: centre height of the static equilibrium, rho g V(-z) = m g + T0.
// Throws std::domain_error if the buoy cannot float.
double equilibrium_height(double rho, double g, double R, double m, double T0);

}  // namespace wavebuoy::hydro
