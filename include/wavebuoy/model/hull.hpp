// Axisymmetric hulls (docs/model.md §18): the geometry of a heaving body of revolution, its exact
// nonlinear hydrostatics (submerged volume, waterplane, drag area, centre of buoyancy,
// equilibrium) and its Froude-Krylov force on the instantaneous wetted surface, on the axis (the
// long-wave approximation, the paper's) or averaged over each horizontal circle (the J0(k r)
// factor of linear theory). Pure functions of the body's height z (of its reference point above
// still water) and the local free surface; no state.
//
// Body coordinates: zeta, upwards, zero at the reference point (the centre of a sphere or a
// cylinder, z = 0 of a profile). The water level in body coordinates is s = eta - z.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace wavebuoy::hull {

// One node of a profile, from the keel up: height z (body coordinates) and the outer and inner
// radii there (r_inner > 0: an annulus, like RM3's float).
struct Point {
  double z = 0.0;
  double r_outer = 0.0;
  double r_inner = 0.0;
};

// A piecewise-linear axisymmetric hull: the walls are linear in z between consecutive points
// (frustums); a repeated z is a step (a horizontal face). The keel's and the top's faces close the
// body (the first and the last point's annulus from r_inner to r_outer).
struct Profile {
  std::vector<Point> points;
};

// Checks a profile: at least 2 points, finite numbers, z non-decreasing, 0 <= r_inner <= r_outer,
// a positive height and a positive volume. Throws std::invalid_argument naming the point
// (1-based), e.g. "profile point 3: z = -0.5 is below the previous point's z = -0.2".
void validate(const Profile& profile);

enum class Shape { sphere, cylinder, profile };
// The spelling in buoy.shape: "sphere", "cylinder", "profile".
std::string shape_name(Shape shape);

// Incident pressure of the Froude-Krylov force (hydro.fk_pressure): on the axis (the paper's
// long-wave approximation) or the ring average of linear theory (the J0(k r) factor).
enum class FkPressure { axis, ring };
std::string fk_pressure_name(FkPressure p);

// r^2 = c0 + c1 t + c2 t^2 with t = zeta - zeta0 of the segment: a linear wall (frustum,
// r = r0 + m t) or a spherical zone (r^2 = R^2 - (zeta - zeta_c)^2).
struct Quadratic {
  double c0 = 0.0, c1 = 0.0, c2 = 0.0;
  [[nodiscard]] double operator()(double t) const { return c0 + t * (c1 + t * c2); }
  [[nodiscard]] double slope(double t) const { return c1 + 2.0 * c2 * t; }
};

// A segment of positive height between zeta0 and zeta1. Its cross-section
// A(t) = pi (r_outer^2 - r_inner^2) = a + b t + c t^2 is quadratic in t = zeta - zeta0 on a
// frustum and on a spherical zone alike: every closed form below works on these coefficients.
struct Segment {
  double zeta0 = 0.0, zeta1 = 0.0;
  Quadratic outer2, inner2;  // r_outer^2, r_inner^2
  double a = 0.0, b = 0.0, c = 0.0;
  double c3 = 0.0;  // c / 3 (set with the hull: no division per call)
  [[nodiscard]] double height() const { return zeta1 - zeta0; }
  [[nodiscard]] double area(double t) const { return a + t * (b + t * c); }
  // int_0^tau A(t) dt and int_0^tau t A(t) dt.
  [[nodiscard]] double volume(double tau) const { return tau * (a + tau * (0.5 * b + tau * c3)); }
  [[nodiscard]] double moment(double tau) const;
};

// A horizontal face at zeta (the keel, a step, the top): the outer wall's radius goes from
// outer_from to outer_to and the inner wall's from inner_from to inner_to, going up. Its area
// change pi((outer_to^2 - outer_from^2) - (inner_to^2 - inner_from^2)) is the jump of A.
struct Face {
  double zeta = 0.0;
  double outer_from = 0.0, outer_to = 0.0;
  double inner_from = 0.0, inner_to = 0.0;
};

namespace detail {
// The Froude-Krylov force's closed forms per segment (docs/model.md §18.3), inline for the
// hull's fast path (BasicBuoySystem::net_force) and used by FkComponent.
// psi_m(y) = int_0^1 e^{y s} s^{m-1}/(m-1)! ds for m = 1, 2, 3. |y| < 1/4: each by its Taylor
// series sum_n y^n / (n! (m-1)! (n+m)) (14 terms, truncation below 2e-19 relative), by Estrin's
// scheme (short dependency chains) and with no exponential; otherwise from e^y (which the caller
// has from products of precomputed exponentials, or NaN: computed here) by the closed forms
// psi_1 = (e^y - 1)/y, psi_m = (e^y/(m-1)! - psi_{m-1})/y (at most two digits lost, at |y| = 1/4).
struct Psi {
  double p1, p2, p3;
};
inline constexpr double kPsiSeries = 0.25;
template <int m>
constexpr std::array<double, 14> psi_coefficients() {
  std::array<double, 14> out{};
  double fact = 1.0;  // n!
  double fm = 1.0;    // (m-1)!
  for (int i = 2; i < m; ++i) fm *= i;
  for (int n = 0; n < 14; ++n) {
    if (n > 0) fact *= n;
    out[static_cast<std::size_t>(n)] = 1.0 / (fact * fm * (n + m));
  }
  return out;
}
template <int m>
inline double psi_series(double y, double y2, double y4, double y8) {
  static constexpr std::array<double, 14> c = psi_coefficients<m>();
  const double a0 = (c[0] + c[1] * y) + y2 * (c[2] + c[3] * y);
  const double a1 = (c[4] + c[5] * y) + y2 * (c[6] + c[7] * y);
  const double a2 = (c[8] + c[9] * y) + y2 * (c[10] + c[11] * y);
  const double a3 = c[12] + c[13] * y;
  return (a0 + y4 * a1) + y8 * (a2 + y4 * a3);
}
inline Psi psi(double y, double ey) {
  if (std::abs(y) < kPsiSeries) {
    const double y2 = y * y, y4 = y2 * y2, y8 = y4 * y4;
    return {psi_series<1>(y, y2, y4, y8), psi_series<2>(y, y2, y4, y8),
            psi_series<3>(y, y2, y4, y8)};
  }
  if (std::isnan(ey)) ey = std::exp(y);
  const double inv = 1.0 / y;
  const double p1 = (ey - 1.0) * inv;
  const double p2 = (ey - p1) * inv;
  const double p3 = (0.5 * ey - p2) * inv;
  return {p1, p2, p3};
}

// int_0^tau A(tau - sigma) e^{-k sigma} dsigma for A(t) = a + b t + c t^2 (sign = +1), or with
// e^{+k sigma} (sign = -1), given e^{-sign k tau}: expanded about the top of the range,
// A(tau - sigma) = A(tau) - A'(tau) sigma + c sigma^2.
inline double top_weighted(const Segment& seg, double tau, double k, int sign, double e_top) {
  const double y = -sign * k * tau;
  const double at = seg.area(tau);
  if (seg.b == 0.0 && seg.c == 0.0) {  // a vertical wall (a cylinder): psi_1 only
    if (std::abs(y) < kPsiSeries) {
      const double y2 = y * y, y4 = y2 * y2, y8 = y4 * y4;
      return tau * at * psi_series<1>(y, y2, y4, y8);
    }
    if (std::isnan(e_top)) e_top = std::exp(y);
    return tau * at * (e_top - 1.0) / y;
  }
  const Psi p = psi(y, e_top);
  const double dat = seg.b + 2.0 * seg.c * tau;
  return tau * (at * p.p1 - dat * tau * p.p2 + 2.0 * seg.c * tau * tau * p.p3);
}

}  // namespace detail

class Hull {
 public:
  // A sphere of radius R centred on the reference point. closed_form = true (the default): the
  // closed forms of hydro.hpp (docs/model.md §3), bit for bit; false: the same sphere as one
  // spherical-zone segment through the general per-segment machinery (the exact sphere, not a
  // polygon; the tests compare the two).
  static Hull sphere(double R, bool closed_form = true);
  // A flat-bottomed vertical cylinder of radius R and height H, centred on the reference point.
  static Hull cylinder(double R, double H);
  // A piecewise-linear profile (validated; throws std::invalid_argument).
  static Hull profile(const Profile& profile);

  [[nodiscard]] Shape shape() const { return shape_; }
  // True when the sphere's closed forms of hydro.hpp are used.
  [[nodiscard]] bool is_sphere() const { return closed_form_sphere_; }
  [[nodiscard]] double keel() const { return keel_; }  // lowest zeta
  [[nodiscard]] double top() const { return top_; }    // highest zeta
  [[nodiscard]] double height() const { return top_ - keel_; }
  [[nodiscard]] double max_radius() const { return max_radius_; }
  [[nodiscard]] double total_volume() const { return total_volume_; }
  // The profile's nodes (for a sphere: the keel, the centre and the top with the outer radius).
  [[nodiscard]] const Profile& points() const { return profile_; }
  [[nodiscard]] const std::vector<Segment>& segments() const { return segments_; }
  [[nodiscard]] const std::vector<Face>& faces() const { return faces_; }

  // Index of the segment containing zeta (clamped to the first and the last).
  [[nodiscard]] std::size_t segment_at(double zeta) const;
  // segment_at(s), tried first at hint (the last answer: the fast path's successive calls are in
  // the same segment almost always), the binary search only when s has left it.
  [[nodiscard]] std::size_t segment_near(double s, std::size_t hint) const {
    const std::size_t n = zeta0_.size();
    if (hint < n && zeta0_[hint] <= s && (hint + 1 == n || s < zeta0_[hint + 1])) return hint;
    return segment_at(s);
  }
  // With the water at s inside the body (keel < s < top) and j = segment_at(s): the submerged
  // volume and the drag's area, the same numbers as submerged_volume(s) and projected_area(s)
  // (not for the closed-form sphere).
  [[nodiscard]] double submerged_volume_in(double s, std::size_t j) const {
    const Segment& seg = segments_[j];
    return vol_below_[j] + seg.volume(s - seg.zeta0);
  }
  [[nodiscard]] double projected_area_in(double s, std::size_t j) const {
    const Segment& seg = segments_[j];
    const double tau = s - seg.zeta0;
    double m = std::max({amax_below_[j], seg.area(0.0), seg.area(tau)});
    if (seg.c < 0.0) {
      const double tv = -seg.b / (2.0 * seg.c);
      if (tv > 0.0 && tv < tau) m = std::max(m, seg.area(tv));
    }
    return m;
  }
  // Cross-section A at zeta (0 outside the body; at a step, the value above it).
  [[nodiscard]] double cross_section(double zeta) const;
  // Submerged volume with the water at s (body coordinates): closed form, no quadrature.
  [[nodiscard]] double submerged_volume(double s) const;
  // Waterplane area A(s) (0 when airborne or fully submerged).
  [[nodiscard]] double waterplane_area(double s) const;
  // The drag's area: the largest cross-section of the submerged part, max A on [keel, min(s, top)].
  [[nodiscard]] double projected_area(double s) const;
  // Centre of buoyancy (body coordinates) of the part below s; the keel when nothing is wet.
  [[nodiscard]] double buoyancy_centre(double s) const;

  // Height z of the reference point at static equilibrium, rho g V(-z) = m g + T0 (bisection
  // then Newton, as hydro::equilibrium_height). Throws std::domain_error if it cannot float.
  [[nodiscard]] double equilibrium_height(double rho, double g, double m, double T0) const;
  // Keel depth below still water with the reference point at z: -(z + keel).
  [[nodiscard]] double draft(double z) const { return -(z + keel_); }
  // rho V at the draft (WEC-Sim's mass = 'equilibrium'). Throws std::domain_error if the draft is
  // not in (0, height).
  [[nodiscard]] double equilibrium_mass(double rho, double draft) const;
  // Linear heave stiffness rho g A_wp with the water at s.
  [[nodiscard]] double heave_stiffness(double rho, double g, double s) const {
    return rho * g * waterplane_area(s);
  }
  // Undamped heave natural period 2 pi sqrt((m + added_mass) / C33) at the equilibrium of m
  // (added_mass = 0: the dry period). Throws std::domain_error if it cannot float or if the
  // waterplane is empty.
  [[nodiscard]] double natural_period(double rho, double g, double m, double added_mass,
                                      double T0 = 0.0) const;

 private:
  Hull() = default;
  void finish();  // prefix sums, faces, extremes

  Shape shape_ = Shape::profile;
  bool closed_form_sphere_ = false;
  double R_ = 0.0;  // the sphere's radius
  double keel_ = 0.0, top_ = 0.0, max_radius_ = 0.0, total_volume_ = 0.0;
  Profile profile_;
  std::vector<Segment> segments_;
  std::vector<Face> faces_;
  std::vector<double> zeta0_;       // segments_[j].zeta0, for the search
  std::vector<double> vol_below_;   // volume below segment j's bottom
  std::vector<double> mom_below_;   // int zeta A dzeta below segment j's bottom
  std::vector<double> amax_below_;  // max A below segment j's bottom
};

// The Froude-Krylov force of one wave component (wavenumber k) on a hull: the dynamic part of the
// Wheeler-stretched incident pressure p = rho g eta_i (f(z' - eta) - 1), with f = e^{k u} in deep
// water (depth <= 0) and cosh(k(u + h))/cosh(k h) at depth h, integrated over the instantaneous
// wetted surface (docs/model.md §18.3). Built once per run and component: the integrals over the
// whole segments and faces are constant, so one call costs one exp plus a few flops per segment
// (the axis pressure) or a Gauss-Legendre rule on the cut segment (the ring average).
class FkComponent {
 public:
  FkComponent(std::shared_ptr<const Hull> hull, double k, double depth, FkPressure pressure);

  // Force on the hull with its reference point at z, total elevation eta (Wheeler stretching and
  // the wetted limit) and this component's elevation eta_i.
  [[nodiscard]] double force(double rho, double g, double z, double eta_i, double eta) const;

  [[nodiscard]] double wavenumber() const { return k_; }
  // True for the axis pressure in deep water on a hull other than the closed-form sphere: the
  // case of axis_deep_in (the hull's fast path, BasicBuoySystem::net_force).
  [[nodiscard]] bool axis_deep() const {
    return pressure_ == FkPressure::axis && q_ == 0.0 && !hull_->is_sphere();
  }
  // F / (rho g eta_i) with the water at s inside the body (keel < s < top) and
  // j = hull.segment_at(s), when axis_deep(): axis()'s number, inline.
  [[nodiscard]] double axis_deep_in(double s, std::size_t j) const {
    const Segment& seg = hull_->segments()[j];
    const double tau = s - seg.zeta0;
    // The one exp, e^{-k s}: not needed on the first segment with k tau < 1/4 (as axis()).
    if (j == 0 && k_ * tau < detail::kPsiSeries) {
      return -k_ * detail::top_weighted(seg, tau, k_, +1, std::numeric_limits<double>::quiet_NaN());
    }
    const double es = std::exp(-k_ * s);
    double jp = detail::top_weighted(seg, tau, k_, +1, ep_[j] * es);
    if (j > 0) jp += es * prefix_p_[j];
    return -k_ * jp;
  }

 private:
  [[nodiscard]] double axis(double z, double eta) const;  // F / (rho g eta_i)
  [[nodiscard]] double ring(double z, double eta) const;

  std::shared_ptr<const Hull> hull_;
  double k_ = 0.0, depth_ = 0.0, q_ = 0.0;  // q = e^{-2kh} (0: deep)
  FkPressure pressure_ = FkPressure::axis;
  // Axis: per segment j, e^{k zeta0_j}, and the prefix sums over whole
  // segments below j of int A e^{k zeta} and int A e^{-k zeta}.
  std::vector<double> ep_, prefix_p_, prefix_m_;
  // Ring: prefix sums, below segment j, of the walls' and faces' int f J0 dA (f without the
  // e^{-k cut} factor, split into the e^{+k zeta} and e^{-k zeta} parts), and the whole sum.
  std::vector<double> ring_p_, ring_m_;
  double ring_all_p_ = 0.0, ring_all_m_ = 0.0;
};

// Gauss-Legendre panels used on a wall of length ell for the ring average: k ell / panels <= 1
// (docs/model.md §18.3 states the bound); exposed for the tests.
int ring_panels(double k, double ell);

}  // namespace wavebuoy::hull
