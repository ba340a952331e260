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

#include <cstddef>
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
  [[nodiscard]] double height() const { return zeta1 - zeta0; }
  [[nodiscard]] double area(double t) const { return a + t * (b + t * c); }
  // int_0^tau A(t) dt and int_0^tau t A(t) dt.
  [[nodiscard]] double volume(double tau) const;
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
