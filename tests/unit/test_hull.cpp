// Unit tests of the axisymmetric hulls (docs/model.md §18): profile validation, closed-form
// hydrostatics against the frustum formulas, the sphere through the general per-segment path
// against hydro.hpp's closed forms (1e-9), the equilibrium and the natural period, and the
// Froude-Krylov force (on the axis and ring-averaged, deep and finite depth) against the linear
// theory of a flat-bottomed cylinder and against an independent brute-force pressure integral.
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "wavebuoy/model/hull.hpp"
#include "wavebuoy/model/hydro.hpp"

namespace wavebuoy {
namespace {

using hull::FkComponent;
using hull::FkPressure;
using hull::Hull;
using hull::Profile;

constexpr double kPi = std::numbers::pi;
constexpr double kRho = 997.0;
constexpr double kG = 9.81;

std::string error_of(const Profile& p) {
  try {
    hull::validate(p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(HullProfile, ValidationNamesThePoint) {
  EXPECT_NE(error_of(Profile{{{0.0, 1.0, 0.0}}}).find("at least 2 points"), std::string::npos);
  EXPECT_NE(error_of(Profile{{{0.0, 1.0, 0.0}, {-1.0, 1.0, 0.0}}})
                .find("profile point 2: z = -1 is below the previous point's z = 0"),
            std::string::npos);
  EXPECT_NE(error_of(Profile{{{0.0, 1.0, 0.0}, {1.0, 1.0, 2.0}}})
                .find("profile point 2: r_inner = 2 exceeds r_outer = 1"),
            std::string::npos);
  EXPECT_NE(error_of(Profile{{{0.0, 1.0, -0.1}, {1.0, 1.0, 0.0}}}).find("point 1: r_inner"),
            std::string::npos);
  EXPECT_NE(error_of(Profile{{{0.0, NAN, 0.0}, {1.0, 1.0, 0.0}}}).find("finite"),
            std::string::npos);
  EXPECT_NE(error_of(Profile{{{0.0, 1.0, 0.0}, {0.0, 2.0, 0.0}}}).find("no height"),
            std::string::npos);
  EXPECT_NE(error_of(Profile{{{0.0, 1.0, 1.0}, {1.0, 1.0, 1.0}}}).find("no volume"),
            std::string::npos);
  EXPECT_EQ(error_of(Profile{{{0.0, 1.0, 0.0}, {0.0, 2.0, 0.0}, {1.0, 2.0, 0.5}}}), "");
  EXPECT_THROW((void)Hull::cylinder(0.0, 1.0), std::invalid_argument);
  EXPECT_THROW((void)Hull::cylinder(1.0, -1.0), std::invalid_argument);
  EXPECT_THROW((void)Hull::sphere(-1.0), std::invalid_argument);
}

// A frustum with a step and an annulus: volumes against pi h (r0^2 + r0 r1 + r1^2) / 3.
TEST(HullHydrostatics, FrustumStepAnnulusClosedForms) {
  // keel at -2: cone r 0.5 -> 1.5 up to -1, step out to 2, wall to +1 with a hole of 0.3 above -1.
  const Hull h = Hull::profile(
      Profile{{{-2.0, 0.5, 0.0}, {-1.0, 1.5, 0.0}, {-1.0, 2.0, 0.3}, {1.0, 2.0, 0.3}}});
  EXPECT_EQ(h.segments().size(), 2u);
  EXPECT_DOUBLE_EQ(h.keel(), -2.0);
  EXPECT_DOUBLE_EQ(h.top(), 1.0);
  EXPECT_DOUBLE_EQ(h.max_radius(), 2.0);
  auto frustum = [](double hh, double r0, double r1) {
    return kPi * hh * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0;
  };
  const double v_cone = frustum(1.0, 0.5, 1.5);
  const double a_wall = kPi * (4.0 - 0.09);
  EXPECT_NEAR(h.submerged_volume(-1.5), frustum(0.5, 0.5, 1.0), 1e-13);
  EXPECT_NEAR(h.submerged_volume(-1.0), v_cone, 1e-13);
  EXPECT_NEAR(h.submerged_volume(0.25), v_cone + 1.25 * a_wall, 1e-12);
  EXPECT_NEAR(h.total_volume(), v_cone + 2.0 * a_wall, 1e-12);
  EXPECT_DOUBLE_EQ(h.submerged_volume(-3.0), 0.0);
  EXPECT_DOUBLE_EQ(h.submerged_volume(5.0), h.total_volume());
  EXPECT_NEAR(h.waterplane_area(-1.5), kPi, 1e-13);
  EXPECT_NEAR(h.waterplane_area(0.0), a_wall, 1e-13);
  EXPECT_DOUBLE_EQ(h.waterplane_area(2.0), 0.0);
  EXPECT_NEAR(h.projected_area(-1.5), kPi, 1e-13);
  EXPECT_NEAR(h.projected_area(0.5), a_wall, 1e-13);  // the largest submerged cross-section
  // Centre of buoyancy of the cone part: int z A dz / V by a fine midpoint rule.
  double m = 0.0, v = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double z = -2.0 + (i + 0.5) / n * 1.0;
    const double a = h.cross_section(z);
    m += z * a / n;
    v += a / n;
  }
  EXPECT_NEAR(h.buoyancy_centre(-1.0), m / v, 1e-9);
  // dV/ds = A(s).
  const double ds = 1e-6;
  EXPECT_NEAR((h.submerged_volume(-0.5 + ds) - h.submerged_volume(-0.5 - ds)) / (2 * ds),
              h.waterplane_area(-0.5), 1e-6);
}

TEST(HullHydrostatics, CylinderEquilibriumAndPeriod) {
  const double R = 0.5, H = 1.0;
  const Hull h = Hull::cylinder(R, H);
  EXPECT_EQ(h.shape(), hull::Shape::cylinder);
  EXPECT_FALSE(h.is_sphere());
  const double A = kPi * R * R;
  EXPECT_NEAR(h.submerged_volume(0.1), A * 0.6, 1e-14);
  const double m = 200.0, T0 = 100.0;
  const double z = h.equilibrium_height(kRho, kG, m, T0);
  EXPECT_NEAR(kRho * kG * h.submerged_volume(-z), m * kG + T0, 1e-9);
  EXPECT_NEAR(h.draft(z), (m + T0 / kG) / (kRho * A), 1e-12);
  EXPECT_NEAR(h.equilibrium_mass(kRho, 0.3), kRho * A * 0.3, 1e-9);
  EXPECT_THROW((void)h.equilibrium_mass(kRho, 1.5), std::domain_error);
  EXPECT_NEAR(h.natural_period(kRho, kG, m, 50.0), 2 * kPi * std::sqrt(250.0 / (kRho * kG * A)),
              1e-12);
  EXPECT_THROW((void)h.equilibrium_height(kRho, kG, 1e6, 0.0), std::domain_error);
}

// The sphere as one spherical-zone segment through the general machinery = hydro.hpp's closed
// forms to 1e-9 relative.
TEST(HullSphere, GeneralPathEqualsClosedForm) {
  const double R = 0.5;
  const Hull closed = Hull::sphere(R);
  const Hull general = Hull::sphere(R, false);
  EXPECT_TRUE(closed.is_sphere());
  EXPECT_FALSE(general.is_sphere());
  auto rel = [](double a, double b) { return std::abs(a - b) / std::max(1e-300, std::abs(b)); };
  EXPECT_LT(rel(general.total_volume(), hydro::sphere_volume(R)), 1e-12);
  for (double s = -0.49; s < 0.5; s += 0.07) {
    EXPECT_LT(rel(general.submerged_volume(s), hydro::submerged_volume(R, s)), 1e-9) << s;
    EXPECT_LT(rel(general.projected_area(s), hydro::projected_area(R, s)), 1e-9) << s;
    EXPECT_LT(rel(general.waterplane_area(s), closed.waterplane_area(s)), 1e-9) << s;
    EXPECT_NEAR(general.buoyancy_centre(s), closed.buoyancy_centre(s), 1e-12);
  }
  EXPECT_LT(rel(general.equilibrium_height(kRho, kG, 200.0, 100.0),
                hydro::equilibrium_height(kRho, kG, R, 200.0, 100.0)),
            1e-9);
  // Spherical cap centroid: the half sphere's is -3R/8.
  EXPECT_NEAR(general.buoyancy_centre(0.0), -3.0 * R / 8.0, 1e-14);

  auto hc = std::make_shared<const Hull>(closed);
  auto hg = std::make_shared<const Hull>(general);
  for (double k : {0.0161, 0.16, 1.3, 6.0}) {
    for (double depth : {0.0, 3.0}) {
      const FkComponent fc(hc, k, depth, FkPressure::axis);
      const FkComponent fg(hg, k, depth, FkPressure::axis);
      for (double z : {-0.7, -0.2, 0.0, 0.3, 0.45}) {
        for (double eta : {-0.3, 0.0, 0.4}) {
          const double a = fc.force(kRho, kG, z, 0.7, eta);
          const double b = fg.force(kRho, kG, z, 0.7, eta);
          if (a == 0.0) {
            EXPECT_EQ(b, 0.0);
            continue;
          }
          EXPECT_LT(rel(b, a), 1e-9) << "k " << k << " h " << depth << " z " << z << " eta " << eta;
        }
      }
    }
  }
}

// Flat-bottomed cylinder, bottom at depth d, linear (eta = 0 in the stretching): buoyancy's
// dynamic part rho g a A plus F_FK = rho g a f(-d) 2 pi R J1(kR)/k with the ring average, and
// with J1 -> kR/2 on the axis. f = e^{-kd} in deep water, cosh(k(h - d))/cosh(kh) at depth h.
TEST(HullFroudeKrylov, LinearFlatCylinder) {
  const double R = 0.35, H = 1.0, d = 0.63, a = 1e-3;
  auto h = std::make_shared<const Hull>(Hull::cylinder(R, H));
  const double z = -d + 0.5 * H;  // bottom at -d
  const double A = kPi * R * R;
  for (double k : {0.05, 0.5, 2.0, 8.0}) {
    for (double depth : {0.0, 3.0, 50.0}) {
      const double f =
          depth > 0.0 ? std::cosh(k * (depth - d)) / std::cosh(k * depth) : std::exp(-k * d);
      const double ring = kRho * kG * a * f * 2 * kPi * R * std::cyl_bessel_j(1.0, k * R) / k;
      const double axis = kRho * kG * a * f * A;
      const FkComponent fr(h, k, depth, FkPressure::ring);
      const FkComponent fa(h, k, depth, FkPressure::axis);
      const double lin_buoy = kRho * kG * a * A;
      EXPECT_NEAR((fr.force(kRho, kG, z, a, 0.0) + lin_buoy) / ring, 1.0, 1e-6)
          << k << " " << depth;
      EXPECT_NEAR((fa.force(kRho, kG, z, a, 0.0) + lin_buoy) / axis, 1.0, 1e-6)
          << k << " " << depth;
    }
  }
}

// Brute force: the dynamic pressure f(u) J0(k r) - 1 integrated directly over the wetted walls
// (composite Simpson in z, n panels) and faces (Simpson in r), no integration by parts.
double brute_force(const Hull& h, double k, double depth, bool ring, double z, double eta) {
  const double s = eta - z;
  const double q = depth > 0.0 ? std::exp(-2.0 * k * depth) : 0.0;
  auto p = [&](double zeta, double r) {
    const double u = zeta - s;
    const double f = (std::exp(k * u) + q * std::exp(-k * u)) / (1.0 + q);
    return f * (ring ? std::cyl_bessel_j(0.0, k * r) : 1.0) - 1.0;
  };
  const int n = 4000;
  auto simpson = [&](double lo, double hi, const std::function<double(double)>& g) {
    if (hi <= lo) return 0.0;
    const double dx = (hi - lo) / n;
    double sum = g(lo) + g(hi);
    for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * g(lo + i * dx);
    return sum * dx / 3.0;
  };
  double total = 0.0;
  for (const auto& seg : h.segments()) {
    const double hi = std::min(seg.zeta1, s) - seg.zeta0;
    total += simpson(0.0, hi, [&](double t) {
      const double zeta = seg.zeta0 + t;
      const double ro = std::sqrt(std::max(0.0, seg.outer2(t)));
      const double ri = std::sqrt(std::max(0.0, seg.inner2(t)));
      return kPi * (p(zeta, ro) * seg.outer2.slope(t) - p(zeta, ri) * seg.inner2.slope(t));
    });
  }
  for (const auto& f : h.faces()) {
    if (f.zeta > s || (f.zeta == h.top() && s <= h.top())) continue;
    auto ann = [&](double r0, double r1) {
      const double sign = r1 >= r0 ? 1.0 : -1.0;
      return sign * simpson(std::min(r0, r1), std::max(r0, r1),
                            [&](double r) { return p(f.zeta, r) * 2.0 * kPi * r; });
    };
    total += ann(f.outer_from, f.outer_to) - ann(f.inner_from, f.inner_to);
  }
  return total;
}

TEST(HullFroudeKrylov, AgainstBruteForcePressureIntegral) {
  // The WaveBot (cylinder on a frustum) and an annular cone-bottomed float with a step.
  const std::vector<Hull> hulls = {
      Hull::profile(Profile{{{-0.53, 0.35, 0.0}, {-0.16, 0.88, 0.0}, {0.3, 0.88, 0.0}}}),
      Hull::profile(Profile{{{-3.0, 5.0, 3.0},
                             {-2.0, 10.0, 3.0},
                             {-1.0, 10.0, 3.0},
                             {-1.0, 9.0, 2.0},
                             {2.0, 9.0, 2.0}}}),
      Hull::sphere(0.5, false)};
  for (const Hull& hh : hulls) {
    auto h = std::make_shared<const Hull>(hh);
    const double L = h->max_radius();
    for (double kL : {0.08, 1.3, 4.0}) {
      const double k = kL / L;
      for (double depth : {0.0, 4.0 * L}) {
        for (bool ring : {false, true}) {
          const FkComponent fk(h, k, depth, ring ? FkPressure::ring : FkPressure::axis);
          for (double frac : {0.2, 0.5, 0.93, 1.2}) {  // water level as a fraction of the height
            const double s = h->keel() + frac * h->height();
            const double eta = 0.1 * L;
            const double z = eta - s;
            const double ref = kRho * kG * 0.5 * brute_force(*h, k, depth, ring, z, eta);
            const double got = fk.force(kRho, kG, z, 0.5, eta);
            EXPECT_NEAR(got, ref, 1e-9 * std::abs(ref) + 1e-12 * kRho * kG * h->total_volume())
                << "L " << L << " kL " << kL << " h " << depth << " ring " << ring << " frac "
                << frac;
          }
        }
      }
    }
  }
}

TEST(HullFroudeKrylov, AirborneIsZeroAndRingTendsToAxis) {
  auto h = std::make_shared<const Hull>(
      Hull::profile(Profile{{{-0.53, 0.35, 0.0}, {-0.16, 0.88, 0.0}, {0.3, 0.88, 0.0}}}));
  const FkComponent fa(h, 0.2, 0.0, FkPressure::axis);
  const FkComponent fr(h, 0.2, 0.0, FkPressure::ring);
  EXPECT_EQ(fa.force(kRho, kG, 1.0, 0.3, 0.2), 0.0);
  EXPECT_EQ(fr.force(kRho, kG, 1.0, 0.3, 0.2), 0.0);
  // Small kR: the axis force is O(k), the ring average's difference from it O(k^2): halving k
  // divides the difference by 4.
  auto diff = [&](double k) {
    const FkComponent sa(h, k, 0.0, FkPressure::axis);
    const FkComponent sr(h, k, 0.0, FkPressure::ring);
    return sr.force(kRho, kG, 0.0, 0.3, 0.05) - sa.force(kRho, kG, 0.0, 0.3, 0.05);
  };
  EXPECT_NEAR(diff(0.002) / diff(0.001), 4.0, 0.01);
  EXPECT_EQ(hull::ring_panels(0.5, 1.0), 1);
  EXPECT_EQ(hull::ring_panels(3.0, 1.5), 5);
}

}  // namespace
}  // namespace wavebuoy
