// Unit tests of the hydrodynamics and waves (docs/model.md §2, §3, §5): sphere hydrostatics, static
// equilibrium, Froude-Krylov force (deep and finite depth) against an independent quadrature of
// docs/model.md's integral, drag, projected area, dispersion relation, ramp and the regular sea.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "wavebuoy/model/hydro.hpp"
#include "wavebuoy/model/waves.hpp"

namespace wavebuoy {
namespace {

constexpr double kPi = std::numbers::pi;
// Table 1.
constexpr double kRho = 997.0;
constexpr double kG = 9.81;
constexpr double kR = 0.5;
constexpr double kMass = 200.0;
constexpr double kT0 = 100.0;

// ---------------------------------------------------------------------------------------------
// Independent reference computations.

// Volume of a spherical cap of height hc (0 <= hc <= 2R): pi hc^2 (3R - hc) / 3.
double cap_volume(double R, double hc) {
  hc = std::clamp(hc, 0.0, 2.0 * R);
  return kPi * hc * hc * (3.0 * R - hc) / 3.0;
}

// Gauss-Legendre nodes and weights on [-1, 1], computed by Newton on P_n (not the library's table).
struct GaussRule {
  std::vector<double> x, w;
};
GaussRule gauss_legendre(int n) {
  GaussRule r;
  r.x.resize(static_cast<std::size_t>(n));
  r.w.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    double x = std::cos(kPi * (i + 0.75) / (n + 0.5));
    double dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int j = 2; j <= n; ++j) {
        const double p2 = ((2.0 * j - 1.0) * x * p1 - (j - 1.0) * p0) / j;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    double p0 = 1.0, p1 = x;
    for (int j = 2; j <= n; ++j) {
      const double p2 = ((2.0 * j - 1.0) * x * p1 - (j - 1.0) * p0) / j;
      p0 = p1;
      p1 = p2;
    }
    dp = n * (x * p1 - p0) / (x * x - 1.0);
    r.x[static_cast<std::size_t>(i)] = x;
    r.w[static_cast<std::size_t>(i)] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
  return r;
}

// Composite 24-point Gauss-Legendre on `panels` equal panels of [a, b].
double integrate(const std::function<double(double)>& f, double a, double b, int panels = 16) {
  static const GaussRule rule = gauss_legendre(24);
  double sum = 0.0;
  const double h = (b - a) / panels;
  for (int p = 0; p < panels; ++p) {
    const double lo = a + p * h;
    const double mid = lo + 0.5 * h;
    double s = 0.0;
    for (std::size_t i = 0; i < rule.x.size(); ++i) s += rule.w[i] * f(mid + 0.5 * h * rule.x[i]);
    sum += 0.5 * h * s;
  }
  return sum;
}

// The integral over [a, b] split at the points `cuts` that lie inside (kinks of |f|).
double integrate_split(const std::function<double(double)>& f, double a, double b,
                       std::vector<double> cuts) {
  std::vector<double> pts{a};
  std::sort(cuts.begin(), cuts.end());
  for (double c : cuts) {
    if (c > a && c < b) pts.push_back(c);
  }
  pts.push_back(b);
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) sum += integrate(f, pts[i], pts[i + 1]);
  return sum;
}

struct Reference {
  double force = 0.0;  // -2 pi rho g eta_i int f
  double scale = 0.0;  // 2 pi rho g |eta_i| int |f|: the size the error is measured against
};

// docs/model.md §3, eq. (9) by quadrature, with a given "e^{k(z'-eta)} - 1" profile.
Reference fk_reference(double z, double eta_i, double eta, const std::function<double(double)>& d) {
  Reference r;
  const double zb = z - kR;
  const double zt = std::min(eta, z + kR);
  if (zt <= zb) return r;
  auto f = [&](double zp) { return d(zp) * (zp - z); };
  auto fabs = [&](double zp) { return std::abs(f(zp)); };
  const double c = 2.0 * kPi * kRho * kG;
  r.force = -c * eta_i * integrate_split(f, zb, zt, {z});
  r.scale = c * std::abs(eta_i) * integrate_split(fabs, zb, zt, {z});
  return r;
}

Reference fk_deep_reference(double z, double eta_i, double eta, double k) {
  return fk_reference(z, eta_i, eta, [&](double zp) { return std::expm1(k * (zp - eta)); });
}

// cosh(k(u + h)) / cosh(k h) - 1, u = z' - eta, written without overflow or cancellation:
// (expm1(ku) + e^{-2kh} expm1(-ku)) / (1 + e^{-2kh}).
Reference fk_finite_reference(double z, double eta_i, double eta, double k, double h) {
  const double q = std::exp(-2.0 * k * h);
  return fk_reference(z, eta_i, eta, [&](double zp) {
    const double u = zp - eta;
    return (std::expm1(k * u) + q * std::expm1(-k * u)) / (1.0 + q);
  });
}

// Bisection on the cap formula for rho g V(-z) = m g + T0.
double reference_equilibrium(double rho, double g, double R, double m, double T0) {
  const double target = (m * g + T0) / (rho * g);
  double lo = 0.0, hi = 2.0 * R;  // draft (cap height)
  for (int i = 0; i < 300; ++i) {
    const double mid = 0.5 * (lo + hi);
    (cap_volume(R, mid) < target ? lo : hi) = mid;
  }
  return R - 0.5 * (lo + hi);  // centre height above still water
}

// ---------------------------------------------------------------------------------------------
// Sanity of the reference quadrature itself (so that a failure below is the library's).

TEST(HydroReference, GaussLegendreIsExactForPolynomialsAndExponentials) {
  EXPECT_NEAR(integrate([](double x) { return std::pow(x, 11); }, 0.0, 2.0), 4096.0 / 12.0, 1e-10);
  EXPECT_NEAR(integrate([](double x) { return std::exp(5.0 * x); }, -1.0, 0.0),
              (1.0 - std::exp(-5.0)) / 5.0, 1e-15);
  EXPECT_NEAR(cap_volume(1.0, 1.0), 2.0 * kPi / 3.0, 1e-15);
  EXPECT_NEAR(cap_volume(1.0, 2.0), 4.0 * kPi / 3.0, 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Hydrostatics.

TEST(HydroStatics, SphereVolume) {
  EXPECT_NEAR(hydro::sphere_volume(kR), 4.0 / 3.0 * kPi * 0.125, 1e-15);
  EXPECT_NEAR(hydro::sphere_volume(2.0), 32.0 * kPi / 3.0, 1e-13);
  EXPECT_DOUBLE_EQ(hydro::sphere_volume(kR), cap_volume(kR, 2.0 * kR));
}

TEST(HydroStatics, SubmergedVolumeMatchesSphericalCap) {
  EXPECT_EQ(hydro::submerged_volume(kR, -kR), 0.0);
  EXPECT_NEAR(hydro::submerged_volume(kR, 0.0), 0.5 * hydro::sphere_volume(kR), 1e-15);
  EXPECT_NEAR(hydro::submerged_volume(kR, kR), hydro::sphere_volume(kR), 1e-15);
  for (int i = 0; i <= 100; ++i) {
    const double s = -kR + 2.0 * kR * i / 100.0;
    EXPECT_NEAR(hydro::submerged_volume(kR, s), cap_volume(kR, kR + s), 1e-14) << "s = " << s;
  }
  // Radius 1.7: the formula is not tied to Table 1.
  for (double s : {-1.2, -0.3, 0.0, 0.9, 1.6}) {
    EXPECT_NEAR(hydro::submerged_volume(1.7, s), cap_volume(1.7, 1.7 + s), 1e-13) << s;
  }
}

TEST(HydroStatics, SubmergedVolumeClampsBeyondTheSphere) {
  for (double s : {-0.5000001, -0.7, -3.0, -1e6}) {
    EXPECT_EQ(hydro::submerged_volume(kR, s), 0.0) << s;
  }
  for (double s : {0.5000001, 0.9, 4.0, 1e6}) {
    EXPECT_DOUBLE_EQ(hydro::submerged_volume(kR, s), hydro::sphere_volume(kR)) << s;
  }
  // Monotone in s.
  double prev = -1.0;
  for (int i = -60; i <= 60; ++i) {
    const double v = hydro::submerged_volume(kR, i / 100.0);
    EXPECT_GE(v, prev);
    prev = v;
  }
}

TEST(HydroStatics, BuoyancyIsRhoGTimesCapVolume) {
  for (double s : {-0.6, -0.5, -0.2, 0.0, 0.13, 0.5, 0.8}) {
    EXPECT_NEAR(hydro::buoyancy(kRho, kG, kR, s), kRho * kG * cap_volume(kR, kR + s), 1e-9) << s;
  }
  // Fully submerged Table 1 sphere: 997 * 9.81 * 4/3 pi 0.125 = 5121.09 N.
  EXPECT_NEAR(hydro::buoyancy(kRho, kG, kR, kR), 5121.09, 0.01);
}

TEST(HydroStatics, EquilibriumHeightTable1) {
  const double z = hydro::equilibrium_height(kRho, kG, kR, kMass, kT0);
  EXPECT_NEAR(z, 0.0653, 1e-4);  // docs/model.md §5
  EXPECT_NEAR(z, reference_equilibrium(kRho, kG, kR, kMass, kT0), 1e-12);
  // rho g V(-z) = m g + T0, with the cap formula (draft R - z).
  const double weight = kMass * kG + kT0;
  EXPECT_NEAR(kRho * kG * cap_volume(kR, kR - z) / weight, 1.0, 1e-9);
}

TEST(HydroStatics, EquilibriumHeightOtherBuoys) {
  struct Case {
    double rho, g, R, m, T0;
  };
  for (const Case& c :
       {Case{1025.0, 9.81, 0.5, 50.0, 0.0}, Case{997.0, 9.81, 0.5, 400.0, 500.0},
        Case{1000.0, 9.80665, 1.2, 3000.0, 2000.0}, Case{997.0, 9.81, 0.5, 520.0, 0.0}}) {
    const double z = hydro::equilibrium_height(c.rho, c.g, c.R, c.m, c.T0);
    EXPECT_NEAR(z, reference_equilibrium(c.rho, c.g, c.R, c.m, c.T0), 1e-12 * c.R) << c.m;
    EXPECT_NEAR(c.rho * c.g * cap_volume(c.R, c.R - z) / (c.m * c.g + c.T0), 1.0, 1e-9) << c.m;
    EXPECT_GT(z, -c.R);
    EXPECT_LT(z, c.R);
  }
}

TEST(HydroStatics, EquilibriumHeightThrowsWhenTooHeavy) {
  // Fully submerged buoyancy of the Table 1 sphere is 5121.09 N.
  EXPECT_THROW(hydro::equilibrium_height(kRho, kG, kR, 600.0, kT0), std::domain_error);
  EXPECT_THROW(hydro::equilibrium_height(kRho, kG, kR, 200.0, 4000.0), std::domain_error);
  EXPECT_THROW(hydro::equilibrium_height(kRho, kG, kR, 5121.1 / kG, 0.0), std::domain_error);
  EXPECT_NO_THROW(hydro::equilibrium_height(kRho, kG, kR, 5121.0 / kG, 0.0));
}

// ---------------------------------------------------------------------------------------------
// Froude-Krylov, deep water (docs/model.md §3, eq. (9)).

struct FkCase {
  double z, eta_i, eta, k;
};

std::vector<FkCase> fk_cases(const std::vector<double>& ks) {
  std::vector<FkCase> cases;
  for (double k : ks) {
    for (double z : {-0.8, -0.3, 0.0, 0.0653, 0.25, 0.6, 1.2}) {
      for (double eta : {-1.0, -0.45, -0.1, 0.0, 0.2, 0.7, 1.0}) {
        cases.push_back({z, eta, eta, k});               // one component
        cases.push_back({z, 0.6 * eta - 0.15, eta, k});  // one of several components
      }
    }
  }
  return cases;
}

TEST(HydroFroudeKrylovDeep, MatchesQuadratureOfModelIntegral) {
  int partly = 0, fully = 0, airborne = 0;
  for (const FkCase& c : fk_cases({0.01, 0.1, 0.160972, 0.5, 1.0, 2.5, 5.0})) {
    const double F = hydro::froude_krylov_deep(kRho, kG, kR, c.z, c.eta_i, c.eta, c.k);
    const Reference ref = fk_deep_reference(c.z, c.eta_i, c.eta, c.k);
    if (c.eta <= c.z - kR) {
      ++airborne;
      EXPECT_EQ(F, 0.0) << "airborne z=" << c.z << " eta=" << c.eta;
      continue;
    }
    (c.eta >= c.z + kR ? fully : partly)++;
    EXPECT_NEAR(F, ref.force, 1e-10 * ref.scale)
        << "z=" << c.z << " eta_i=" << c.eta_i << " eta=" << c.eta << " k=" << c.k;
  }
  EXPECT_GT(partly, 20);
  EXPECT_GT(fully, 20);
  EXPECT_GT(airborne, 10);
}

TEST(HydroFroudeKrylovDeep, TinyWavenumberKeepsRelativeAccuracy) {
  // k = 1e-6: docs/model.md's closed form G(z') has 1/k^2 terms that cancel; the library's must
  // not.
  for (const FkCase& c : fk_cases({1e-6})) {
    if (c.eta <= c.z - kR || c.eta_i == 0.0) continue;
    const double F = hydro::froude_krylov_deep(kRho, kG, kR, c.z, c.eta_i, c.eta, c.k);
    const Reference ref = fk_deep_reference(c.z, c.eta_i, c.eta, c.k);
    ASSERT_GT(ref.scale, 0.0);
    EXPECT_NEAR(F, ref.force, 1e-9 * ref.scale)
        << "z=" << c.z << " eta_i=" << c.eta_i << " eta=" << c.eta;
  }
}

TEST(HydroFroudeKrylovDeep, TinyWavenumberAsymptote) {
  // As k -> 0: F -> -2 pi rho g eta_i k int (z' - eta)(z' - z) dz' (+ O(k^2)). Fully submerged,
  // centre at depth d below eta: int_{-R}^{R} (w - d) w dw = 2R^3/3, so F ~ -2 pi rho g eta k
  // 2R^3/3.
  const double k = 1e-7;
  const double z = -0.7, eta = 0.3;  // eta - z = 1 > R
  const double F = hydro::froude_krylov_deep(kRho, kG, kR, z, eta, eta, k);
  const double asym = -2.0 * kPi * kRho * kG * eta * k * 2.0 * kR * kR * kR / 3.0;
  EXPECT_NEAR(F / asym, 1.0, 1e-6);
  EXPECT_LT(F, 0.0);  // a crest pushes down on a deep sphere relative to the stretched hydrostatics
}

TEST(HydroFroudeKrylovDeep, ZeroComponentOrAirborneGivesZero) {
  EXPECT_EQ(hydro::froude_krylov_deep(kRho, kG, kR, 0.0, 0.0, 0.3, 0.16), 0.0);
  EXPECT_EQ(hydro::froude_krylov_deep(kRho, kG, kR, 1.0, 0.4, 0.4, 0.16), 0.0);  // eta < z - R
  EXPECT_EQ(hydro::froude_krylov_deep(kRho, kG, kR, 1.0, 0.5, 0.5, 0.16), 0.0);  // touching
  // Linear in eta_i at fixed eta (the per-component form of docs/model.md §3).
  const double f1 = hydro::froude_krylov_deep(kRho, kG, kR, 0.1, 0.2, 0.5, 0.3);
  const double f2 = hydro::froude_krylov_deep(kRho, kG, kR, 0.1, 0.6, 0.5, 0.3);
  EXPECT_NEAR(f2, 3.0 * f1, 1e-12 * std::abs(f2));
}

TEST(HydroFroudeKrylovDeep, ContinuousAtTheSphereTop) {
  // Across eta = z + R the upper limit switches from eta to z + R: the force is continuous.
  const double z = 0.1, k = 0.5;
  const double below = hydro::froude_krylov_deep(kRho, kG, kR, z, 0.6, z + kR - 1e-9, k);
  const double above = hydro::froude_krylov_deep(kRho, kG, kR, z, 0.6, z + kR + 1e-9, k);
  EXPECT_NEAR(below, above, 1e-6 * std::abs(above));
}

// ---------------------------------------------------------------------------------------------
// Froude-Krylov, finite depth (docs/model.md §2/§3).

TEST(HydroFroudeKrylovFinite, MatchesQuadratureOfCoshProfile) {
  int checked = 0;
  for (double h : {2.5, 4.0, 10.0, 40.0}) {
    for (const FkCase& c : fk_cases({0.02, 0.160972, 0.7, 2.0, 5.0})) {
      const double F = hydro::froude_krylov_finite(kRho, kG, kR, c.z, c.eta_i, c.eta, c.k, h);
      if (c.eta <= c.z - kR) {
        EXPECT_EQ(F, 0.0);
        continue;
      }
      const Reference ref = fk_finite_reference(c.z, c.eta_i, c.eta, c.k, h);
      EXPECT_NEAR(F, ref.force, 1e-10 * ref.scale)
          << "h=" << h << " z=" << c.z << " eta_i=" << c.eta_i << " eta=" << c.eta << " k=" << c.k;
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(HydroFroudeKrylovFinite, TendsToDeepResultAsDepthGrows) {
  const double k = wavenumber(2.0 * kPi * 0.2, kG, 0.0);  // Table 1
  for (const FkCase& c : fk_cases({k})) {
    if (c.eta <= c.z - kR || c.eta_i == 0.0) continue;
    const double deep = hydro::froude_krylov_deep(kRho, kG, kR, c.z, c.eta_i, c.eta, k);
    const double scale = fk_deep_reference(c.z, c.eta_i, c.eta, k).scale;
    double prev = std::numeric_limits<double>::infinity();
    for (double h : {3.0, 10.0, 30.0}) {
      const double diff =
          std::abs(hydro::froude_krylov_finite(kRho, kG, kR, c.z, c.eta_i, c.eta, k, h) - deep);
      EXPECT_LT(diff, prev) << "h=" << h;
      prev = diff;
    }
    EXPECT_NEAR(hydro::froude_krylov_finite(kRho, kG, kR, c.z, c.eta_i, c.eta, k, 1000.0), deep,
                1e-10 * scale)
        << "z=" << c.z << " eta=" << c.eta;
  }
}

TEST(HydroFroudeKrylovFinite, DeepOceanDepthDoesNotOverflow) {
  // docs/model.md §2 finite depth h is any positive depth (the configuration accepts wave.depth =
  // 5000 m). With k h > ~710, cosh(k h) overflows; the profile cosh(k(z'-eta+h))/cosh(kh) is still
  // e^{k(z'-eta)} to double precision, so the force must equal the deep-water one.
  const double k_table1 = wavenumber(2.0 * kPi * 0.2, kG, 5000.0);  // k h = 805
  struct Case {
    double k, h;
  };
  for (const Case& c : {Case{k_table1, 5000.0}, Case{1.0, 1000.0}, Case{5.0, 200.0}}) {
    const double F = hydro::froude_krylov_finite(kRho, kG, kR, 0.0, 0.3, 0.3, c.k, c.h);
    const double deep = hydro::froude_krylov_deep(kRho, kG, kR, 0.0, 0.3, 0.3, c.k);
    EXPECT_TRUE(std::isfinite(F)) << "k=" << c.k << " h=" << c.h << " (k h = " << c.k * c.h
                                  << ") gives " << F;
    EXPECT_NEAR(F, deep, 1e-10 * std::abs(deep)) << "k=" << c.k << " h=" << c.h;
  }
}

// ---------------------------------------------------------------------------------------------
// Drag and projected area (docs/model.md §3, eq. (5) sign-corrected).

TEST(HydroDrag, AlwaysOpposesVelocityAndScalesQuadratically) {
  const double area = kPi * kR * kR;
  EXPECT_EQ(hydro::drag(kRho, 0.45, area, 0.0), 0.0);
  for (int i = -50; i <= 50; ++i) {
    const double u = 0.137 * i;
    const double f = hydro::drag(kRho, 0.45, area, u);
    EXPECT_LE(f * u, 0.0) << u;
    if (u != 0.0) {
      EXPECT_LT(f * u, 0.0) << u;
      EXPECT_NEAR(hydro::drag(kRho, 0.45, area, 2.0 * u), 4.0 * f, 1e-12 * std::abs(f)) << u;
      EXPECT_NEAR(hydro::drag(kRho, 0.45, area, -u), -f, 1e-12 * std::abs(f)) << u;
    }
  }
  // -1/2 rho Cd A |u| u with u = 2 m/s: -0.5 * 997 * 0.45 * pi/4 * 4.
  EXPECT_NEAR(hydro::drag(kRho, 0.45, area, 2.0), -0.5 * 997.0 * 0.45 * 0.25 * kPi * 4.0, 1e-9);
  EXPECT_NEAR(hydro::drag(kRho, 0.45, area, -2.0), 0.5 * 997.0 * 0.45 * 0.25 * kPi * 4.0, 1e-9);
  // Linear in Cd and area.
  EXPECT_NEAR(hydro::drag(kRho, 0.9, area, 1.3), 2.0 * hydro::drag(kRho, 0.45, area, 1.3), 1e-9);
  EXPECT_EQ(hydro::drag(kRho, 0.45, 0.0, 1.3), 0.0);
}

TEST(HydroDrag, ProjectedArea) {
  const double full = kPi * kR * kR;
  for (double s : {0.0, 0.05, 0.1, 0.5, 0.9, 10.0}) {
    EXPECT_DOUBLE_EQ(hydro::projected_area(kR, s), full) << s;
  }
  for (double s : {-0.01, -0.2, -0.3, -0.49}) {
    EXPECT_NEAR(hydro::projected_area(kR, s), kPi * (kR * kR - s * s), 1e-15) << s;
    EXPECT_LT(hydro::projected_area(kR, s), full);
  }
  for (double s : {-0.5, -0.51, -3.0}) {
    EXPECT_EQ(hydro::projected_area(kR, s), 0.0) << s;
  }
  // Continuous at s = 0 and s = -R.
  EXPECT_NEAR(hydro::projected_area(kR, -1e-9), full, 1e-15);
  EXPECT_NEAR(hydro::projected_area(kR, -kR + 1e-12), 0.0, 1e-11);
}

// ---------------------------------------------------------------------------------------------
// Waves (docs/model.md §2).

TEST(HydroWaves, DeepWaterWavenumber) {
  const double w = 2.0 * kPi * 0.2;
  EXPECT_DOUBLE_EQ(deep_water_wavenumber(w, kG), w * w / kG);
  EXPECT_NEAR(wavenumber(w, kG, 0.0), 0.160972, 1e-6);
  EXPECT_DOUBLE_EQ(wavenumber(w, kG, 0.0), w * w / kG);
  EXPECT_DOUBLE_EQ(wavenumber(w, kG, -5.0), w * w / kG);
  // Very deep: identical to the deep-water value to double precision.
  EXPECT_NEAR(wavenumber(w, kG, 500.0), w * w / kG, 1e-15);
}

TEST(HydroWaves, FiniteDepthSatisfiesDispersionRelation) {
  for (double w : {0.05, 0.3, 2.0 * kPi * 0.2, 1.0, 2.0, 4.0}) {
    for (double h : {0.2, 1.0, 3.0, 10.0, 30.0, 100.0}) {
      const double k = wavenumber(w, kG, h);
      EXPECT_GT(k, 0.0);
      EXPECT_NEAR(kG * k * std::tanh(k * h), w * w, 1e-12 * w * w) << "w=" << w << " h=" << h;
      // Shoaling shortens the wave: k >= k_deep.
      EXPECT_GE(k, deep_water_wavenumber(w, kG) * (1.0 - 1e-15)) << "w=" << w << " h=" << h;
    }
  }
}

TEST(HydroWaves, ShallowWaterLimit) {
  // k h << 1: tanh x = x - x^3/3 gives k = k0 (1 + (k0 h)^2 / 6 + O((k0 h)^4)), k0 = w / sqrt(g h).
  for (double h : {0.05, 0.5, 2.0}) {
    const double w = 0.002;
    const double k0 = w / std::sqrt(kG * h);
    const double k = wavenumber(w, kG, h);
    EXPECT_NEAR(k / k0, 1.0, 1e-6) << h;
    EXPECT_NEAR(k / k0, 1.0 + (k0 * h) * (k0 * h) / 6.0, 1e-12) << h;
  }
}

TEST(HydroWaves, RampValueAndRate) {
  const Ramp ramp{10.0};
  EXPECT_EQ(ramp.value(0.0), 0.0);
  EXPECT_EQ(ramp.value(-3.0), 0.0);
  EXPECT_EQ(ramp.value(10.0), 1.0);
  EXPECT_EQ(ramp.value(25.0), 1.0);
  EXPECT_NEAR(ramp.value(5.0), 0.5, 1e-15);
  EXPECT_NEAR(ramp.value(2.5), 0.5 * (1.0 - std::sqrt(0.5)), 1e-15);
  EXPECT_EQ(ramp.rate(-1.0), 0.0);
  EXPECT_EQ(ramp.rate(0.0), 0.0);
  EXPECT_EQ(ramp.rate(11.0), 0.0);
  EXPECT_NEAR(ramp.rate(5.0), 0.5 * kPi / 10.0, 1e-15);
  for (int i = 1; i < 100; ++i) {
    const double t = 0.1 * i;
    const double h = 1e-5;
    const double fd = (ramp.value(t + h) - ramp.value(t - h)) / (2.0 * h);
    EXPECT_NEAR(ramp.rate(t), fd, 1e-9) << t;
  }
  // Smooth start and end: the rate tends to 0 at both ends.
  EXPECT_NEAR(ramp.rate(1e-6), 0.0, 1e-6);
  EXPECT_NEAR(ramp.rate(10.0 - 1e-6), 0.0, 1e-6);
  // Off.
  for (double d : {0.0, -1.0}) {
    const Ramp off{d};
    for (double t : {-1.0, 0.0, 0.5, 100.0}) {
      EXPECT_EQ(off.value(t), 1.0);
      EXPECT_EQ(off.rate(t), 0.0);
    }
  }
}

TEST(HydroWaves, RegularSeaIsASine) {
  const double A = 1.3, F = 0.2, phase = 0.4;
  const Sea sea = Sea::regular(A, F, phase, kG, 0.0, 0.0);
  ASSERT_EQ(sea.components.size(), 1u);
  const double w = 2.0 * kPi * F;
  EXPECT_NEAR(sea.components[0].omega, w, 1e-15);
  EXPECT_DOUBLE_EQ(sea.components[0].k, w * w / kG);
  EXPECT_EQ(sea.components[0].amplitude, A);
  EXPECT_EQ(sea.components[0].phase, phase);
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.173 * i;
    const auto kin = sea.at(t);
    EXPECT_NEAR(kin.eta, A * std::sin(w * t + phase), 1e-12) << t;
    EXPECT_NEAR(kin.eta_dot, A * w * std::cos(w * t + phase), 1e-12) << t;
  }
  // Table 1: eta = sin(0.4 pi t), starting calm.
  const Sea table1 = Sea::regular(1.0, 0.2, 0.0, kG, 0.0, 0.0);
  EXPECT_EQ(table1.at(0.0).eta, 0.0);
  EXPECT_NEAR(table1.at(1.25).eta, 1.0, 1e-15);  // quarter period
  // Finite depth uses the finite-depth wavenumber.
  const Sea shallow = Sea::regular(A, F, phase, kG, 8.0, 0.0);
  EXPECT_DOUBLE_EQ(shallow.components[0].k, wavenumber(w, kG, 8.0));
  EXPECT_EQ(shallow.depth, 8.0);
}

TEST(HydroWaves, RampedSeaRateIsTheDerivative) {
  const Sea sea = Sea::regular(0.8, 0.25, 0.3, kG, 0.0, 12.0);
  EXPECT_EQ(sea.at(0.0).eta, 0.0);
  for (int i = 1; i < 150; ++i) {
    const double t = 0.1 * i + 0.0123;
    const double h = 1e-5;
    const double fd = (sea.at(t + h).eta - sea.at(t - h).eta) / (2.0 * h);
    EXPECT_NEAR(sea.at(t).eta_dot, fd, 1e-8) << t;
    const double r = t < 12.0 ? 0.5 * (1.0 - std::cos(kPi * t / 12.0)) : 1.0;
    EXPECT_NEAR(sea.at(t).eta, r * 0.8 * std::sin(2.0 * kPi * 0.25 * t + 0.3), 1e-12) << t;
  }
}

}  // namespace
}  // namespace wavebuoy
