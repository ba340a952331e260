// Validation of the dynamics of a hull (docs/model.md §18.5): the sphere through the general
// per-segment path runs to the closed form's mean power within 1e-9 (both schemes, irregular sea
// and finite depth too); both schemes converge to the same mean power on a cylinder; the
// ring-averaged pressure's cost against the axis (the long-wave approximation) for the paper's
// buoy (k R = 0.08) and the 10 m OES sphere at T = 4 s (k R = 1.3). Figures printed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "simulate_detail.hpp"
#include "wavebuoy/config/config.hpp"
#include "wavebuoy/model/buoy_system.hpp"
#include "wavebuoy/model/hull.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy {
namespace {

Config build(const std::vector<std::string>& overrides) {
  ConfigBuilder b;
  for (const std::string& o : overrides) b.apply_override(o);
  return b.build();
}

double power(const Config& c, std::shared_ptr<const hull::Hull> h = nullptr) {
  BuoyParams p = buoy_params(c);
  if (h) p.hull = std::move(h);
  return detail::simulate_params(c, std::move(p), {}).summary.mean_electrical_power_w;
}

TEST(HullDynamics, SphereThroughTheGeneralPathIsTheClosedForm) {
  const auto zone = std::make_shared<const hull::Hull>(hull::Hull::sphere(0.5, false));
  const std::vector<std::vector<std::string>> cases = {
      {},  // Table 1, adaptive
      {"sim.scheme=rk4", "sim.dt=0.01"},
      {"wave.depth=8"},
      {"wave.type=jonswap", "wave.hs=1.5", "wave.tp=6", "wave.components=40", "sim.duration=120"},
      {"hydro.drag_model=relative"}};
  for (const auto& o : cases) {
    const Config c = build(o);
    const double closed = power(c), general = power(c, zone);
    std::printf("sphere closed form %.12g W, general path %.12g W (rel %.2e)\n", closed, general,
                std::abs(general / closed - 1.0));
    EXPECT_NEAR(general / closed, 1.0, 1e-9) << (o.empty() ? "Table 1" : o.front());
  }
  EXPECT_NEAR(power(build({})), 582.11, 0.005);  // Table 1, unchanged
}

// docs/model.md §18.5: the hull's inline path (one deep-water component, the axis pressure, drag
// on the buoy's velocity) against the general forces() (BuoyParams::hull_fast_path = false), on
// a cylinder, a cone-bottomed float with a step and an annular top, and the sphere as a zone,
// both schemes: the same mean power to 1e-12 relative.
TEST(HullDynamics, InlinePathEqualsTheGeneralPath) {
  const std::vector<std::vector<std::string>> hulls = {
      {"buoy.shape=cylinder", "buoy.height=1.0"},
      {"buoy.shape=profile",
       "buoy.profile=[[-0.6, 0.1, 0.0], [-0.3, 0.5, 0.0], [0.0, 0.5, 0.0], "
       "[0.0, 0.6, 0.1], [0.4, 0.6, 0.1]]"}};
  for (const auto& shape : hulls) {
    for (const char* scheme : {"sim.scheme=rk4", "sim.scheme=adaptive"}) {
      std::vector<std::string> o = shape;
      o.push_back(scheme);
      const Config c = build(o);
      BuoyParams fast = buoy_params(c);
      BuoyParams general = fast;
      general.hull_fast_path = false;
      ASSERT_TRUE(BuoySystem(fast).hull_fast_path()) << shape.front();
      ASSERT_FALSE(BuoySystem(general).hull_fast_path());
      const Result a = detail::simulate_params(c, fast, {});
      const Result b = detail::simulate_params(c, general, {});
      const double pa = a.summary.mean_electrical_power_w, pb = b.summary.mean_electrical_power_w;
      std::printf("%s, %s: inline %.15g W, general %.15g W (rel %.2e)\n", shape.front().c_str(),
                  scheme, pa, pb, std::abs(pa / pb - 1.0));
      EXPECT_GT(pb, 1.0);
      EXPECT_NEAR(pa / pb, 1.0, 1e-12) << shape.front() << ", " << scheme;
      EXPECT_NEAR(a.summary.energy.absorbed_j / b.summary.energy.absorbed_j, 1.0, 1e-12);
    }
  }
  // The sphere as one spherical zone takes the inline path too; the closed-form sphere, finite
  // depth, relative drag, the ring average and several components do not.
  BuoyParams p = buoy_params(build({}));
  EXPECT_FALSE(BuoySystem(p).hull_fast_path());
  p.hull = std::make_shared<const hull::Hull>(hull::Hull::sphere(0.5, false));
  EXPECT_TRUE(BuoySystem(p).hull_fast_path());
  for (const char* o : {"wave.depth=8", "hydro.drag_model=relative", "hydro.fk_pressure=ring"}) {
    EXPECT_FALSE(BuoySystem(buoy_params(build({"buoy.shape=cylinder", "buoy.height=1.0", o})))
                     .hull_fast_path())
        << o;
  }
  EXPECT_FALSE(
      BuoySystem(buoy_params(build({"buoy.shape=cylinder", "buoy.height=1.0", "wave.type=jonswap",
                                    "wave.hs=1.5", "wave.tp=6", "wave.components=40"})))
          .hull_fast_path());
}

TEST(HullDynamics, BothSchemesConvergeOnACylinder) {
  const std::vector<std::string> cyl = {"buoy.shape=cylinder", "buoy.height=1.0"};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.begin(), cyl.begin(), cyl.end());
    return power(build(extra));
  };
  const double ref = with({"sim.rtol=1e-10", "sim.atol=1e-12"});
  const double adaptive = with({});
  const double rk4_coarse = with({"sim.scheme=rk4", "sim.dt=0.01"});
  const double rk4_fine = with({"sim.scheme=rk4", "sim.dt=0.0025"});
  std::printf(
      "cylinder: adaptive (rtol 1e-10) %.8g W, adaptive (default) %.8g W, rk4 dt 0.01 "
      "%.8g W, dt 0.0025 %.8g W\n",
      ref, adaptive, rk4_coarse, rk4_fine);
  EXPECT_NEAR(adaptive / ref, 1.0, 1e-5);
  EXPECT_NEAR(rk4_fine / ref, 1.0, 2e-4);
  EXPECT_LT(std::abs(rk4_fine - ref), std::abs(rk4_coarse - ref) + 1e-9 * ref);
}

TEST(HullDynamics, RingAverageCostOfTheLongWaveApproximation) {
  // The paper's buoy, Table 1's wave (k R = 0.08).
  const double axis = power(build({})), ring = power(build({"hydro.fk_pressure=ring"}));
  std::printf("paper's sphere, Table 1: axis %.6g W, ring %.6g W (%+.3f %%)\n", axis, ring,
              100.0 * (ring / axis - 1.0));
  EXPECT_NEAR(ring / axis, 1.0, 0.01);
  // The linear FK amplitude ratio ring / axis at the still-water draft: for a hemisphere-like
  // immersion it is about 1 - (kR)^2 / 8 for small kR; at kR = 1.3 the axis overestimates.
  for (const double kR : {0.08, 1.3}) {
    const double R = kR < 1.0 ? 0.5 : 5.0;
    const auto h = std::make_shared<const hull::Hull>(hull::Hull::sphere(R));
    const hull::FkComponent fa(h, kR / R, 0.0, hull::FkPressure::axis);
    const hull::FkComponent fr(h, kR / R, 0.0, hull::FkPressure::ring);
    const double a = 1e-6;  // linear: eta_i = a, stretching about eta = 0, centre at still water
    const double lin = 1000.0 * 9.81 * a * h->waterplane_area(0.0);
    const double Fa = fa.force(1000.0, 9.81, 0.0, a, 0.0) + lin;
    const double Fr = fr.force(1000.0, 9.81, 0.0, a, 0.0) + lin;
    std::printf("half-immersed sphere R = %g m, kR = %.2f: |F_FK| ring / axis = %.5f\n", R, kR,
                Fr / Fa);
    EXPECT_LT(Fr / Fa, 1.0);
    if (kR < 1.0) {
      EXPECT_NEAR(Fr / Fa, 1.0, 0.01);
    }
  }
}

}  // namespace
}  // namespace wavebuoy
