// The SIMD batch of fixed-step runs (batch.hpp) gives bit-for-bit the summaries of simulate(), for
// every mode, relay, wave and window, in any mix of batchable and other cases.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "batch_kernel.hpp"  // src/: the kernel itself
#include "common/batch_testing.hpp"
#include "wavebuoy/run/batch.hpp"

namespace wavebuoy {
namespace {

using namespace batch_testing;  // NOLINT(google-build-using-namespace): a test file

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
  expect_same(cs);  // 36 cases: nine full batches of four, four and a half of eight
}

// Every group size from 1 to 9, of mixed designs: full, partly empty and single-case groups of
// four and eight lanes.
TEST(Batch, EveryGroupSizeMatchesSimulate) {
  for (std::size_t n = 1; n <= 9; ++n) {
    std::vector<Config> cs;
    for (std::size_t i = 0; i < n; ++i) {
      cs.push_back(make({"pto.inertia=" + std::to_string(0.05 + 0.05 * static_cast<double>(i)),
                         "pto.gear_ratio=" + std::to_string(1.0 + 0.4 * static_cast<double>(i)),
                         "control.threshold_rpm=" + std::to_string(i % 3 == 0 ? 0.0 : 150.0),
                         "hydro.froude_krylov=" + std::string(i % 4 == 3 ? "false" : "true"),
                         "wave.amplitude=" + std::to_string(0.3 + 0.1 * static_cast<double>(i)),
                         "sim.duration=8"}));
    }
    SCOPED_TRACE(n);
    expect_same(cs);
  }
}

// The kernel takes runs of up to batch_kernel::max_run steps, which stop wherever the scalar loop
// would act between steps: a lane's mark (its averaging window's start and end, different in each
// lane), a ramp (different lengths in one group), the wave's rotation restarting, a short last
// step (durations that are no multiple of dt) and a lane leaving its mode.
TEST(Batch, RunsOfStepsStopWhereTheScalarLoopWould) {
  for (const char* grid : {"sim.duration=10.007;sim.dt=0.02", "sim.duration=7.3;sim.dt=0.013",
                           "sim.duration=3;sim.dt=0.0005"}) {
    const std::string g = grid;
    const std::string duration = g.substr(0, g.find(';')), dt = g.substr(g.find(';') + 1);
    std::vector<Config> cs;
    for (std::size_t i = 0; i < 11; ++i) {
      const double x = static_cast<double>(i);
      cs.push_back(
          make({duration, dt, "pto.inertia=" + std::to_string(0.05 + 0.04 * x),
                "pto.gear_ratio=" + std::to_string(0.8 + 0.3 * x),
                "control.threshold_rpm=" + std::to_string(i % 3 == 0 ? 0.0 : 90.0 + 9 * x),
                "wave.ramp=" + std::string(i % 3 == 0 ? "0" : (i % 3 == 1 ? "1.01" : "2.3")),
                "sim.average_start=" + std::to_string(0.013 * x * x)}));
    }
    SCOPED_TRACE(g);
    expect_same(cs);
  }
}

TEST(BatchKernel, VariantsAndTheirLanes) {
  namespace bk = batch_kernel;
  EXPECT_TRUE(bk::supported(bk::Variant::baseline));
  EXPECT_TRUE(bk::supported(bk::best_variant()));
  EXPECT_EQ(bk::lane_count(bk::Variant::avx512), 8u);
  EXPECT_EQ(bk::lane_count(bk::Variant::avx2), 4u);
  EXPECT_EQ(bk::lane_count(bk::Variant::baseline), 4u);
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512vl")) {
    EXPECT_EQ(bk::best_variant(), bk::Variant::avx512);
  } else {
    EXPECT_THROW(bk::force_variant(bk::Variant::avx512), std::runtime_error);
  }
  {
    const ForceVariant force(bk::Variant::baseline);
    EXPECT_EQ(bk::active_variant(), bk::Variant::baseline);
  }
  EXPECT_STREQ(bk::name(bk::Variant::avx512), "avx512");
}

TEST(Batch, RandomDesignsWavesAndWindowsMatchSimulate) {
  std::mt19937_64 rng(20261213);
  auto u = [&](double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  };
  std::vector<Config> cs;
  for (int i = 0; i < 23; ++i) {  // not a multiple of four or eight: a partly empty batch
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

// Random lanes in every mode of the fixed-step scheme.
template <std::size_t lanes>
struct KernelCase {
  batch_kernel::ConstantsT<lanes> k{};
  batch_kernel::StepStateT<lanes> s{};
  batch_kernel::TrackT<lanes> tr{};
  batch_kernel::RunT run{};
  double x[batch_kernel::state_size][lanes];
};

// Calls f(a, b) on every per-lane array of two TrackT (a of 8 lanes, b of 4).
template <class A, class B, class F>
void each_track_array(A& a, B& b, F f) {
  for (auto [p, q] : {std::pair{&a.tension, &b.tension}, std::pair{&a.rpm, &b.rpm}}) {
    f(p->t0, q->t0), f(p->t1, q->t1), f(p->t2, q->t2), f(p->v0, q->v0), f(p->v1, q->v1);
    f(p->v2, q->v2), f(p->peak, q->peak), f(p->m2, q->m2), f(p->n, q->n);
  }
  f(a.peak_speed, b.peak_speed), f(a.last_t, b.last_t), f(a.ws, b.ws), f(a.we, b.we);
  for (std::size_t m = 0; m < 3; ++m) f(a.mode_time[m], b.mode_time[m]);
}

template <std::size_t lanes>
KernelCase<lanes> random_kernel_case(std::mt19937_64& rng) {
  namespace bk = batch_kernel;
  auto u = [&](double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  };
  KernelCase<lanes> c;
  auto& k = c.k;
  auto& s = c.s;
  for (std::size_t l = 0; l < lanes; ++l) {
    random_buoy_constants(k, l, u, rng);
    k.m[l] = u(50, 400);
    k.on_rpm[l] = rng() % 3 ? u(0, 300) : 0.0;
    k.off_rpm[l] = rng() % 2 ? k.on_rpm[l] : u(0, k.on_rpm[l]);
    k.rest_tolerance[l] = u(0, 1e-6);
    k.z_bound[l] = rng() % 8 ? 1e3 : 0.5;
    k.omega_L[l] = k.on_rpm[l] * 3.141592653589793 / 30.0;
    k.bare_threshold[l] = k.on_rpm[l] > 0.0 && !(k.off_rpm[l] < k.on_rpm[l]) ? -1 : 0;
    const int mode = static_cast<int>(rng() % 3);  // the fixed-step scheme has no sliding
    s.stuck[l] = mode == 0 ? -1 : 0;
    s.free[l] = mode == 1 ? -1 : 0;
    s.coupled[l] = mode == 2 ? -1 : 0;
    s.spinning[l] = mode == 1 && rng() % 2 ? -1 : 0;
    s.c[l] = rng() % 2 ? 1.0 : 0.0;
    s.amplitude[l] = u(0, 1.2);
    const double ph = u(-4, 4), rot = u(0, 0.3);
    s.s0[l] = std::sin(ph);
    s.c0[l] = std::cos(ph);
    s.rotor_cos[l] = std::cos(rot);
    s.rotor_sin[l] = std::sin(rot);
    for (auto& r : s.ramp) r[l] = rng() % 3 ? 1.0 : u(0, 1);
    s.cached[l] = rng() % 2 ? -1 : 0;
    s.cached_force[l] = u(-3000, 3000);
    s.chattering[l] = mode == 2 && k.bare_threshold[l] && rng() % 2 ? -1 : 0;
    for (std::size_t j = 0; j < bk::state_size; ++j) c.x[j][l] = u(-1.0, 1.0);
    auto& tr = c.tr;
    tr.ws[l] = rng() % 4 ? 0.0 : u(0, 2);
    tr.we[l] = rng() % 4 ? 60.0 : u(0, 2);
    tr.last_t[l] = u(0, 1);
    for (auto& m : tr.mode_time) m[l] = u(0, 10);
    tr.peak_speed[l] = u(0, 2);
    for (auto* q : {&tr.tension, &tr.rpm}) {
      q->t0[l] = u(0, 1), q->t1[l] = q->t0[l] + u(0, 0.1), q->t2[l] = q->t1[l] + u(0, 0.1);
      q->v0[l] = u(0, 3000), q->v1[l] = u(0, 3000), q->v2[l] = u(0, 3000);
      q->peak[l] = u(0, 3000);
      q->m2[l] = static_cast<std::int64_t>(rng() % 4);
      q->n[l] = static_cast<std::int64_t>(rng() % 4);
    }
  }
  // A run of up to six steps (the kernel stops after the first in which a lane is not steady).
  c.run.h = 0.02;
  c.run.n = 1 + rng() % 6;
  for (std::size_t j = 0; j < c.run.n; ++j) {
    c.run.t_end[j] = (rng() % 2 ? c.tr.tension.t2[0] : 1.1) + 0.02 * static_cast<double>(j);
    c.run.end_is_stage[j] = rng() % 8 != 0;
  }
  return c;
}

// The compilations of the kernel (AVX-512, AVX2 and baseline) give the same bits, for random lanes
// in every mode of the fixed-step scheme (the machine picks one at run time; the others must not
// differ): the four-lane ones lane for lane, and the eight-lane one against two four-lane calls
// with the run cut to the steps it took (where all eight lanes stayed steady, so did each four).
TEST(BatchKernel, AllCompilationsAgreeBitForBit) {
  namespace bk = batch_kernel;
  if (!bk::supported(bk::Variant::avx2) && !bk::supported(bk::Variant::avx512)) {
    GTEST_SKIP() << "neither AVX2 nor AVX-512 on this CPU";
  }
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 2000; ++trial) {
    KernelCase<8> c = random_kernel_case<8>(rng);
    std::size_t taken8 = 0;
    double b8[bk::state_size][8];
    bk::StepOutT<8> bo8;
    bk::TrackT<8> bt8 = c.tr;
    bk::StepStateT<8> bs8 = c.s;
    if (bk::supported(bk::Variant::avx512)) {
      std::memcpy(b8, c.x, sizeof b8);
      taken8 = bk::rk4_step_avx512(c.k, bs8, b8, c.run, bo8, bt8);
      ASSERT_GE(taken8, 1U);
      ASSERT_LE(taken8, c.run.n);
      c.run.n = taken8;
    }
    double ref[bk::state_size][8];
    bk::StepStateT<8> ref_s = c.s;
    bk::StepOutT<8> ref_out;
    bk::TrackT<8> ref_tr = c.tr;
    for (std::size_t half = 0; half < 2; ++half) {  // lanes 0-3 and 4-7 through the baseline
      KernelCase<4> q;
      auto take = [&](auto& dst, const auto& src) {
        for (std::size_t l = 0; l < 4; ++l) dst[l] = src[4 * half + l];
      };
      auto& k = q.k;
      take(k.R, c.k.R), take(k.sphere, c.k.sphere), take(k.pi_rr, c.k.pi_rr);
      take(k.rho_g, c.k.rho_g), take(k.weight, c.k.weight), take(k.fk_scale, c.k.fk_scale);
      take(k.drag_scale, c.k.drag_scale), take(k.inv_m, c.k.inv_m);
      take(k.inv_inertia, c.k.inv_inertia), take(k.inv_coupled_mass, c.k.inv_coupled_mass);
      take(k.k, c.k.k), take(k.T0, c.k.T0), take(k.G, c.k.G), take(k.inertia, c.k.inertia);
      take(k.friction, c.k.friction), take(k.back, c.k.back), take(k.start, c.k.start);
      take(k.fk_on, c.k.fk_on), take(k.m, c.k.m), take(k.on_rpm, c.k.on_rpm);
      take(k.off_rpm, c.k.off_rpm), take(k.rest_tolerance, c.k.rest_tolerance);
      take(k.z_bound, c.k.z_bound), take(k.omega_L, c.k.omega_L);
      take(k.bare_threshold, c.k.bare_threshold), take(q.s.chattering, c.s.chattering);
      take(q.s.stuck, c.s.stuck), take(q.s.free, c.s.free), take(q.s.coupled, c.s.coupled);
      take(q.s.spinning, c.s.spinning), take(q.s.c, c.s.c);
      take(q.s.amplitude, c.s.amplitude), take(q.s.s0, c.s.s0), take(q.s.c0, c.s.c0);
      take(q.s.rotor_cos, c.s.rotor_cos), take(q.s.rotor_sin, c.s.rotor_sin);
      for (std::size_t e = 0; e < 3; ++e) take(q.s.ramp[e], c.s.ramp[e]);
      take(q.s.cached, c.s.cached), take(q.s.cached_force, c.s.cached_force);
      for (std::size_t j = 0; j < bk::state_size; ++j) take(q.x[j], c.x[j]);
      each_track_array(c.tr, q.tr, [&](auto& all, auto& four) { take(four, all); });
      q.run = c.run;
      double a[bk::state_size][4];
      std::memcpy(a, q.x, sizeof a);
      bk::StepOutT<4> ao;
      bk::TrackT<4> at = q.tr;
      bk::StepStateT<4> as = q.s;
      const std::size_t taken = bk::rk4_step_baseline(q.k, as, a, q.run, ao, at);
      if (taken8 != 0) {
        ASSERT_EQ(taken, taken8) << "trial " << trial;
      }
      if (bk::supported(bk::Variant::avx2)) {
        double b[bk::state_size][4];
        std::memcpy(b, q.x, sizeof b);
        bk::StepOutT<4> bo;
        bk::TrackT<4> bt = q.tr;
        bk::StepStateT<4> bs = q.s;
        ASSERT_EQ(bk::rk4_step_avx2(q.k, bs, b, q.run, bo, bt), taken) << "trial " << trial;
        ASSERT_EQ(std::memcmp(a, b, sizeof a), 0) << "avx2, trial " << trial;
        ASSERT_EQ(std::memcmp(&ao, &bo, sizeof ao), 0) << "avx2 outputs, trial " << trial;
        ASSERT_EQ(std::memcmp(&as, &bs, sizeof as), 0) << "avx2 state, trial " << trial;
        each_track_array(at, bt, [&](auto& x4, auto& y4) {
          ASSERT_EQ(std::memcmp(x4, y4, sizeof x4), 0) << "avx2 tracking, trial " << trial;
        });
      }
      each_track_array(ref_tr, at, [&](auto& all, auto& four) {
        for (std::size_t l = 0; l < 4; ++l) all[4 * half + l] = four[l];
      });
      for (std::size_t j = 0; j < bk::state_size; ++j) {
        for (std::size_t l = 0; l < 4; ++l) ref[j][4 * half + l] = a[j][l];
      }
      for (std::size_t l = 0; l < 4; ++l) {
        for (std::size_t e = 0; e < 3; ++e) ref_out.stage_eta[e][4 * half + l] = ao.stage_eta[e][l];
        ref_out.s_end[4 * half + l] = ao.s_end[l];
        ref_out.c_end[4 * half + l] = ao.c_end[l];
        ref_out.end_force[4 * half + l] = ao.end_force[l];
        ref_out.steady[4 * half + l] = ao.steady[l];
        ref_out.tension[4 * half + l] = ao.tension[l];
        ref_out.switched_on[4 * half + l] = ao.switched_on[l];
        ref_out.switched_off[4 * half + l] = ao.switched_off[l];
        ref_s.c[4 * half + l] = as.c[l];
        ref_s.chattering[4 * half + l] = as.chattering[l];
        ref_s.cached[4 * half + l] = as.cached[l];
        ref_s.cached_force[4 * half + l] = as.cached_force[l];
      }
    }
    if (taken8 != 0) {
      each_track_array(bt8, ref_tr, [&](auto& x8, auto& y8) {
        ASSERT_EQ(std::memcmp(x8, y8, sizeof x8), 0) << "avx512 tracking, trial " << trial;
      });
      ASSERT_EQ(std::memcmp(ref, b8, sizeof b8), 0) << "avx512, trial " << trial;
      ASSERT_EQ(std::memcmp(&ref_out, &bo8, sizeof bo8), 0) << "avx512 outputs, trial " << trial;
      ASSERT_EQ(std::memcmp(&ref_s, &bs8, sizeof bs8), 0) << "avx512 state, trial " << trial;
    }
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
