// The SIMD batch of fixed-step runs (batch.hpp) gives bit-for-bit the summaries of simulate(), for
// every mode, relay, wave and window, in any mix of batchable and other cases.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "batch_kernel.hpp"  // src/: the kernel itself
#include "wavebuoy/run/batch.hpp"

namespace wavebuoy {
namespace {

Config make(const std::vector<std::string>& overrides) {
  ConfigBuilder b;
  b.apply_override("sim.scheme=rk4");
  for (const auto& o : overrides) b.apply_override(o);
  return b.build();
}

// Every output, compared as text with all digits (and the event counts).
std::string fingerprint(const Summary& s, const Config& c) {
  return summary_to_json(s, c).dump();
}

void expect_same(const std::vector<Config>& cs) {
  const std::vector<Summary> batch = simulate_summaries(cs);
  ASSERT_EQ(batch.size(), cs.size());
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const Summary one = simulate(cs[i]).summary;
    EXPECT_EQ(fingerprint(batch[i], cs[i]), fingerprint(one, cs[i])) << "case " << i;
  }
}

TEST(Batch, OnlyTheFastFixedStepPathIsBatched) {
  EXPECT_TRUE(batchable(make({})));
  EXPECT_FALSE(batchable(make({"sim.scheme=adaptive"})));
  EXPECT_FALSE(batchable(make({"wave.depth=5"})));
  EXPECT_FALSE(batchable(make({"hydro.drag_model=relative"})));
}

TEST(Batch, Table1AndThePapersGridCornersMatchSimulate) {
  std::vector<Config> cs;
  for (double inertia : {0.05, 0.18, 0.5}) {
    for (double gr : {0.5, 1.0, 2.2, 5.0}) {
      for (double l : {0.0, 100.0, 190.0}) {
        cs.push_back(
            make({"pto.inertia=" + std::to_string(inertia), "pto.gear_ratio=" + std::to_string(gr),
                  "control.threshold_rpm=" + std::to_string(l)}));
      }
    }
  }
  expect_same(cs);  // 36 cases: nine full batches
}

TEST(Batch, RandomDesignsWavesAndWindowsMatchSimulate) {
  std::mt19937_64 rng(20261213);
  auto u = [&](double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  };
  std::vector<Config> cs;
  for (int i = 0; i < 23; ++i) {  // not a multiple of four: a partly empty batch
    std::vector<std::string> o = {
        "pto.inertia=" + std::to_string(u(0.05, 0.5)),
        "pto.gear_ratio=" + std::to_string(u(0.5, 5.0)),
        "control.threshold_rpm=" + std::to_string(i % 3 == 0 ? 0.0 : u(40.0, 200.0)),
        "control.hysteresis_rpm=" + std::to_string(i % 4 == 1 && i % 3 != 0 ? u(0.0, 30.0) : 0.0),
        "generator.start_torque=" + std::to_string(u(0.0, 40.0)),
        "pto.friction=" + std::to_string(u(0.0, 1.0)),
        "wave.amplitude=" + std::to_string(u(0.05, 1.2)),
        "wave.frequency=" + std::to_string(u(0.1, 0.9)),  // k R up to 1.6: the exact psi/chi
        "wave.phase=" + std::to_string(u(0.0, 6.28)),
        "hydro.froude_krylov=" + std::string(i % 5 == 2 ? "false" : "true"),
        "sim.duration=" + std::string(i % 2 ? "20" : "30"),
        "sim.average_start=" + std::string(i % 3 == 1 ? "5" : "0"),
    };
    if (i % 7 == 3) o.push_back("wave.ramp=4");
    cs.push_back(make(o));
  }
  // A mix with cases that are not batchable: they run through simulate() in place.
  cs.push_back(make({"sim.scheme=adaptive", "sim.duration=10"}));
  cs.push_back(make({"wave.depth=4", "sim.duration=10"}));
  expect_same(cs);
}

}  // namespace
}  // namespace wavebuoy

namespace wavebuoy {
namespace {

// Both compilations of the kernel (AVX2 and baseline) give the same bits, for random lanes in
// every mode of the fixed-step scheme (the machine picks one at run time; the other must not
// differ).
TEST(BatchKernel, Avx2AndBaselineBuildsAgreeBitForBit) {
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "no AVX2 on this CPU";
  namespace bk = batch_kernel;
  std::mt19937_64 rng(7);
  auto u = [&](double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  };
  for (int trial = 0; trial < 2000; ++trial) {
    bk::Constants k{};
    bk::StepState s{};
    double x[bk::state_size][bk::lanes];
    for (std::size_t l = 0; l < bk::lanes; ++l) {
      const double R = u(0.2, 1.0);
      k.R[l] = R;
      k.sphere[l] = 4.0 / 3.0 * 3.141592653589793 * R * R * R;
      k.pi_rr[l] = 3.141592653589793 * R * R;
      k.rho_g[l] = u(9000, 10100);
      k.weight[l] = u(500, 3000);
      k.fk_scale[l] = -u(5e4, 7e4);
      k.drag_scale[l] = u(0, 500);
      k.inv_m[l] = 1.0 / u(50, 400);
      k.inv_inertia[l] = 1.0 / u(0.05, 0.5);
      k.k[l] = u(0.01, 1.5);  // beyond |k u| = 1/4: the exact psi/chi
      k.T0[l] = u(0, 200);
      k.inv_coupled_mass[l] = 1.0 / u(50, 4000);
      k.G[l] = u(5, 100);
      k.inertia[l] = u(0.05, 0.5);
      k.friction[l] = u(0, 1);
      k.back[l] = u(1, 10);
      k.start[l] = u(0, 10);
      k.fk_on[l] = rng() % 4 ? -1 : 0;
      const int mode = static_cast<int>(rng() % 3);  // the fixed-step scheme has no sliding
      s.stuck[l] = mode == 0 ? -1 : 0;
      s.free[l] = mode == 1 ? -1 : 0;
      s.coupled[l] = mode == 2 ? -1 : 0;
      s.spinning[l] = mode == 1 && rng() % 2 ? -1 : 0;
      s.c[l] = rng() % 2 ? 1.0 : 0.0;
      for (auto& e : s.stage_eta) e[l] = u(-1.2, 1.2);
      s.start_force[l] = u(-3000, 3000);
      for (std::size_t j = 0; j < bk::state_size; ++j) x[j][l] = u(-1.0, 1.0);
    }
    double a[bk::state_size][bk::lanes], b[bk::state_size][bk::lanes];
    std::memcpy(a, x, sizeof x);
    std::memcpy(b, x, sizeof x);
    bk::rk4_step_avx2(k, s, a, 0.02);
    bk::rk4_step_baseline(k, s, b, 0.02);
    ASSERT_EQ(std::memcmp(a, b, sizeof a), 0) << "trial " << trial;
  }
}

}  // namespace
}  // namespace wavebuoy

namespace wavebuoy {
namespace {

// docs/model.md §5.1 (issue #15): at the paper's joint optimum the fixed-step relay chatters on
// L = 190 RPM; the peak tension reported is the sliding solution's, and converges to the adaptive
// scheme's as dt shrinks (a bare load state's tension gave 4649, 4457 and 4376 N at dt = 0.02,
// 0.005 and 0.001 s over 60 s against 3216 N).
std::vector<std::string> joint_optimum(const std::string& dt) {
  return {"pto.inertia=0.18", "pto.gear_ratio=2.2", "control.threshold_rpm=190", "sim.duration=20",
          "sim.dt=" + dt};
}

TEST(FixedStepChatter, PeakTensionConvergesToTheAdaptiveOne) {
  Config adaptive = make(joint_optimum("0.01"));
  adaptive.sim.scheme = Scheme::adaptive;
  adaptive.sim.rtol = 1e-9;
  adaptive.sim.atol = 1e-11;
  const double ref = simulate(adaptive).summary.peak_tension_n;
  double last = 0.0;
  for (const char* dt : {"0.02", "0.005", "0.001"}) {
    const double err = std::abs(simulate(make(joint_optimum(dt))).summary.peak_tension_n - ref);
    EXPECT_LT(err, 0.02 * ref) << "dt = " << dt;
    if (last > 0.0) {
      EXPECT_LT(err, last) << "dt = " << dt;
    }
    last = err;
  }
  EXPECT_LT(last, 0.002 * ref);
}

// The batch reports the same chattering tension, bit for bit, beside cases that do not chatter.
TEST(FixedStepChatter, BatchMatchesSimulate) {
  std::vector<Config> cs;
  for (const char* dt : {"0.02", "0.005"}) {
    cs.push_back(make(joint_optimum(dt)));
    std::vector<std::string> o = joint_optimum(dt);
    o.push_back("control.threshold_rpm=150");
    cs.push_back(make(o));
    o.push_back("control.hysteresis_rpm=10");  // a relay with hysteresis never chatters
    cs.push_back(make(o));
  }
  expect_same(cs);
  // The chattering lane (L = 190 RPM, dt = 0.005 s) reports the sliding solution's tension.
  Config adaptive = cs[3];
  adaptive.sim.scheme = Scheme::adaptive;
  const double ref = simulate(adaptive).summary.peak_tension_n;
  EXPECT_NEAR(simulate_summaries(cs)[3].peak_tension_n, ref, 0.01 * ref);
}

// Runs whose relay never chatters keep their peak tension bit for bit (the values of the build
// before the chatter rule, d95afc6): Table 1 (L = 0) and a relay with hysteresis.
TEST(FixedStepChatter, RunsThatDoNotChatterKeepTheirPeakTension) {
  EXPECT_EQ(simulate(make({})).summary.peak_tension_n, 2736.998149163729);
  EXPECT_EQ(simulate(make({"control.threshold_rpm=150", "control.hysteresis_rpm=10"}))
                .summary.peak_tension_n,
            2711.7952799864697);
}

}  // namespace
}  // namespace wavebuoy
