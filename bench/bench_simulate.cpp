// Speed of one run (issue: Table 1, 60 s, one core): the paper's RK4 at dt = 0.02 and the
// event-located adaptive scheme, with the cost per right-hand-side evaluation.
//   build/bench/bench_simulate --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <cmath>
#include <initializer_list>
#include <string>
#include <vector>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/model/buoy_system.hpp"
#include "wavebuoy/run/batch.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/run/responses.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace {

wavebuoy::Config table1(wavebuoy::Scheme scheme, double threshold = 0.0) {
  wavebuoy::Config c = wavebuoy::ConfigBuilder{}.build();
  c.sim.scheme = scheme;
  c.control.threshold_rpm = threshold;
  return c;
}

void run(benchmark::State& state, const wavebuoy::Config& c) {
  // A first run outside the timing: it reads and fits a radiation database once (docs/model.md
  // §14; shared by the later runs), which the timed runs should not include.
  benchmark::DoNotOptimize(wavebuoy::simulate(c).summary.mean_electrical_power_w);
  std::size_t rhs = 0;
  for (auto _ : state) {
    const wavebuoy::Result r = wavebuoy::simulate(c);
    rhs = r.summary.rhs_evaluations;
    benchmark::DoNotOptimize(r.summary.mean_electrical_power_w);
  }
  state.counters["rhs_per_run"] = static_cast<double>(rhs);
  state.counters["ns_per_rhs"] =
      benchmark::Counter(static_cast<double>(rhs) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["x_realtime"] = benchmark::Counter(
      c.sim.duration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Table1_RK4(benchmark::State& state) {
  run(state, table1(wavebuoy::Scheme::rk4));
}
void BM_Table1_Adaptive(benchmark::State& state) {
  run(state, table1(wavebuoy::Scheme::adaptive));
}
void BM_Threshold150_RK4(benchmark::State& state) {
  run(state, table1(wavebuoy::Scheme::rk4, 150.0));
}
void BM_Threshold150_Adaptive(benchmark::State& state) {
  run(state, table1(wavebuoy::Scheme::adaptive, 150.0));
}

// One right-hand-side evaluation of the coupled buoy (forces + drivetrain), in isolation.
void BM_RightHandSide(benchmark::State& state) {
  wavebuoy::BuoySystem sys(wavebuoy::buoy_params(table1(wavebuoy::Scheme::rk4)));
  wavebuoy::BuoyState x = sys.initial_state();
  wavebuoy::BuoyState dx{};
  double t = 0.0;
  for (auto _ : state) {
    t += 1e-3;  // a new time each call: no cache hits
    x[wavebuoy::sx::z] = 0.1 * (t - static_cast<double>(static_cast<long>(t)));
    sys(x, dx, t);
    benchmark::DoNotOptimize(dx);
  }
}

// docs/model.md §14: Table 1 with Hulme's radiation (A_inf and the memory states; the fit is
// made once, on the first run, and shared), and the OES Task 10 sphere's 40 s free decay with
// linear hydrostatics and the sphere.h5 radiation (targets 0.6 / 0.4 / 1 ms).
wavebuoy::Config with(wavebuoy::Config c, std::initializer_list<std::string> overrides) {
  wavebuoy::ConfigBuilder b;
  b.load_json(wavebuoy::config_to_json(c), "bench");
  for (const auto& o : overrides) b.apply_override(o);
  return b.build();
}
void BM_Table1Hulme_RK4(benchmark::State& state) {
  run(state, with(table1(wavebuoy::Scheme::rk4), {"hydro.radiation=hulme"}));
}
void BM_Table1Hulme_Adaptive(benchmark::State& state) {
  run(state, with(table1(wavebuoy::Scheme::adaptive), {"hydro.radiation=hulme"}));
}
void BM_OesDecay(benchmark::State& state) {
  wavebuoy::Config c =
      with(table1(wavebuoy::Scheme::adaptive),
           {"buoy.radius=5", "buoy.mass=261800", "water.density=1000", "hydro.drag_coefficient=0",
            "pto.type=none", "wave.amplitude=0", "sim.duration=40", "hydro.radiation=bem",
            "hydro.bem_file=\"" WAVEBUOY_TEST_DATA_DIR "/bem/sphere.h5\"",
            "hydro.hydrostatics=linear", "sim.initial_z=1"});
  run(state, c);
}
// docs/model.md §17 (issue #24's speed targets): 400 s of WEC-Sim's sphere (sphere.out, H 2.5 m,
// T 9.6664 s) with latching (adaptive; target <= 5 ms), and of the MPC in JONSWAP Hs 2.5 m Tp 8 s
// with its bounds, a 15 s horizon and 0.5 s steps (target <= 1 s).
wavebuoy::Config controlled_sphere(std::initializer_list<std::string> extra) {
  wavebuoy::Config c =
      with(table1(wavebuoy::Scheme::adaptive),
           {"buoy.radius=5", "buoy.mass=261800", "water.density=1000", "hydro.drag_coefficient=0",
            "hydro.radiation=bem", "hydro.bem_file=\"" WAVEBUOY_TEST_DATA_DIR "/bem/sphere.out\"",
            "hydro.hydrostatics=linear", "hydro.excitation=linear", "pto.type=linear",
            "sim.duration=400"});
  return with(c, extra);
}
void BM_SphereLatch400s(benchmark::State& state) {
  run(state, controlled_sphere({"wave.amplitude=1.25", "wave.frequency=0.10345",
                                "sim.average_start=303.336", "pto.damping=4.9181e4",
                                "control.policy=latch", "control.latch_time=2.5666"}));
}
void BM_SphereMpc400s(benchmark::State& state) {
  run(state, controlled_sphere({"wave.type=jonswap", "wave.hs=2.5", "wave.tp=8",
                                "sim.average_start=100", "control.policy=mpc",
                                "control.max_force=2e6", "control.max_force_rate=1.5e6",
                                "control.max_position=4", "control.max_velocity=3"}));
}
// docs/performance.md "Survival" (issue #26's target <= 0.5 s on one core): a 3-hour sea state
// (JONSWAP Hs 1.5 m, Tp 7 s, 200 components) on the paper's drivetrain (Table 1) with its RK4 at
// dt = 0.02, the summary only; and the same run recording the five responses the survival and
// site-loads studies take (run_responses: the time series, then T, RPM, Q, |z - z_eq|, |z'|).
wavebuoy::Config three_hours() {
  return with(table1(wavebuoy::Scheme::rk4), {"wave.type=jonswap", "wave.hs=1.5", "wave.tp=7",
                                              "wave.components=200", "sim.duration=10800"});
}
void BM_ThreeHourJonswap200_RK4(benchmark::State& state) {
  run(state, three_hours());
}
void BM_ThreeHourJonswap200_RK4_Responses(benchmark::State& state) {
  const wavebuoy::Config c = three_hours();
  for (auto _ : state) {
    const wavebuoy::ResponseSeries r = wavebuoy::run_responses(c);
    benchmark::DoNotOptimize(r.t.back());
  }
}
BENCHMARK(BM_ThreeHourJonswap200_RK4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ThreeHourJonswap200_RK4_Responses)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_SphereLatch400s)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SphereMpc400s)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_Table1Hulme_RK4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Table1Hulme_Adaptive)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OesDecay)->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_Table1_RK4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Table1_Adaptive)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Threshold150_RK4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Threshold150_Adaptive)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RightHandSide);

// Four Table 1 designs (I 0.1, 0.2, 0.3, 0.4) per iteration through the SIMD batch of fixed-step
// runs (batch.hpp), which sweeps and grids use; per run = time / 4.
void BM_Table1_RK4_Batch4(benchmark::State& state) {
  std::vector<wavebuoy::Config> cs;
  for (double inertia : {0.1, 0.2, 0.3, 0.4}) {
    cs.push_back(table1(wavebuoy::Scheme::rk4));
    cs.back().pto.inertia = inertia;
  }
  for (auto _ : state) {
    const std::vector<wavebuoy::Summary> s = wavebuoy::simulate_summaries(cs);
    benchmark::DoNotOptimize(s[0].mean_electrical_power_w);
  }
  state.counters["runs_per_s"] = benchmark::Counter(4.0 * static_cast<double>(state.iterations()),
                                                    benchmark::Counter::kIsRate);
}
// The same four designs one at a time (simulate), for the comparison.
void BM_Table1_RK4_OneByOne4(benchmark::State& state) {
  std::vector<wavebuoy::Config> cs;
  for (double inertia : {0.1, 0.2, 0.3, 0.4}) {
    cs.push_back(table1(wavebuoy::Scheme::rk4));
    cs.back().pto.inertia = inertia;
  }
  for (auto _ : state) {
    for (const auto& c : cs) {
      const wavebuoy::Result r = wavebuoy::simulate(c);
      benchmark::DoNotOptimize(r.summary.mean_electrical_power_w);
    }
  }
  state.counters["runs_per_s"] = benchmark::Counter(4.0 * static_cast<double>(state.iterations()),
                                                    benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Table1_RK4_Batch4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Table1_RK4_OneByOne4)->Unit(benchmark::kMicrosecond);

// Eight Table 1 designs (I 0.1 ... 0.8) per iteration through the batch: one group of eight lanes
// where the CPU has AVX-512, two of four otherwise (WAVEBUOY_SIMD forces a kernel, README); per
// run = time / 8.
void BM_Table1_RK4_Batch8(benchmark::State& state) {
  std::vector<wavebuoy::Config> cs;
  for (double inertia : {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8}) {
    cs.push_back(table1(wavebuoy::Scheme::rk4));
    cs.back().pto.inertia = inertia;
  }
  for (auto _ : state) {
    const std::vector<wavebuoy::Summary> s = wavebuoy::simulate_summaries(cs);
    benchmark::DoNotOptimize(s[0].mean_electrical_power_w);
  }
  state.counters["runs_per_s"] = benchmark::Counter(8.0 * static_cast<double>(state.iterations()),
                                                    benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Table1_RK4_Batch8)->Unit(benchmark::kMicrosecond);

// docs/model.md §14.7: four and eight Table 1 designs with Hulme's radiation (I 0.1 ... 0.8) per
// iteration through the batch of fixed-step Cummins runs; per run = time / 4 or / 8, against
// BM_Table1Hulme_RK4 (one at a time).
void table1_hulme_batch(benchmark::State& state, std::size_t n) {
  std::vector<wavebuoy::Config> cs;
  for (std::size_t i = 1; i <= n; ++i) {
    cs.push_back(with(table1(wavebuoy::Scheme::rk4), {"hydro.radiation=hulme"}));
    cs.back().pto.inertia = 0.1 * static_cast<double>(i);
  }
  for (auto _ : state) {
    const std::vector<wavebuoy::Summary> s = wavebuoy::simulate_summaries(cs);
    benchmark::DoNotOptimize(s[0].mean_electrical_power_w);
  }
  state.counters["runs_per_s"] =
      benchmark::Counter(static_cast<double>(n) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}
void BM_Table1Hulme_RK4_Batch4(benchmark::State& state) {
  table1_hulme_batch(state, 4);
}
void BM_Table1Hulme_RK4_Batch8(benchmark::State& state) {
  table1_hulme_batch(state, 8);
}
BENCHMARK(BM_Table1Hulme_RK4_Batch4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Table1Hulme_RK4_Batch8)->Unit(benchmark::kMicrosecond);

// Issue 5: a 20-minute irregular sea state (JONSWAP Hm0 = 2 m, Te = 7 s, 200 equal-energy
// components), the paper's RK4 at dt = 0.02 s on one core; target <= 1 s per run (issue 5), <= 60
// ms and <= 12 x BM_Regular1200_RK4 (issue 14).
void BM_Irregular200_RK4(benchmark::State& state) {
  wavebuoy::ConfigBuilder b;
  for (const char* s : {"wave.type=jonswap", "wave.hs=2.0", "wave.te=7.0", "wave.components=200",
                        "sim.scheme=rk4", "sim.dt=0.02", "sim.duration=1200.0"}) {
    b.apply_override(s);
  }
  run(state, b.build());
}
BENCHMARK(BM_Irregular200_RK4)->Unit(benchmark::kMillisecond);

// Issue 14: the regular wave of Table 1 for the same 20 minutes, the paper's RK4 at dt = 0.02 s
// (the yardstick of BM_Irregular200_RK4: target <= 12 x this).
void BM_Regular1200_RK4(benchmark::State& state) {
  wavebuoy::ConfigBuilder b;
  for (const char* s : {"sim.scheme=rk4", "sim.dt=0.02", "sim.duration=1200.0"}) {
    b.apply_override(s);
  }
  run(state, b.build());
}
BENCHMARK(BM_Regular1200_RK4)->Unit(benchmark::kMillisecond);

}  // namespace

// docs/model.md §18, docs/performance.md "Hulls": Table 1's wave for 400 s on the sphere (the
// closed forms and the fast path), a cylinder of the same radius (R 0.5, H 1 m) and a 20-segment
// profile (the sphere as a polygon of 21 points), in both schemes (targets: the cylinder <= 1.2x
// and the profile <= 2x the sphere).
std::string polygon_sphere(int segments) {
  std::string out = "buoy.profile=[";
  for (int i = 0; i <= segments; ++i) {
    const double a = -0.5 * 3.141592653589793 + 3.141592653589793 * i / segments;
    const double r = i == 0 || i == segments ? 0.0 : 0.5 * std::cos(a);
    out +=
        (i ? ", [" : "[") + std::to_string(0.5 * std::sin(a)) + ", " + std::to_string(r) + ", 0.0]";
  }
  return out + "]";
}
wavebuoy::Config hull400(wavebuoy::Scheme scheme, int shape) {
  wavebuoy::ConfigBuilder b;
  b.apply_override("sim.duration=400");
  b.apply_override(scheme == wavebuoy::Scheme::rk4 ? "sim.scheme=rk4" : "sim.scheme=adaptive");
  if (shape == 1) {
    b.apply_override("buoy.shape=cylinder");
    b.apply_override("buoy.height=1.0");
  } else if (shape == 2) {
    b.apply_override("buoy.shape=profile");
    b.apply_override(polygon_sphere(20));
  }
  return b.build();
}
void BM_Hull400_Sphere_RK4(benchmark::State& state) {
  run(state, hull400(wavebuoy::Scheme::rk4, 0));
}
void BM_Hull400_Cylinder_RK4(benchmark::State& state) {
  run(state, hull400(wavebuoy::Scheme::rk4, 1));
}
void BM_Hull400_Profile20_RK4(benchmark::State& state) {
  run(state, hull400(wavebuoy::Scheme::rk4, 2));
}
void BM_Hull400_Sphere_Adaptive(benchmark::State& state) {
  run(state, hull400(wavebuoy::Scheme::adaptive, 0));
}
void BM_Hull400_Cylinder_Adaptive(benchmark::State& state) {
  run(state, hull400(wavebuoy::Scheme::adaptive, 1));
}
void BM_Hull400_Profile20_Adaptive(benchmark::State& state) {
  run(state, hull400(wavebuoy::Scheme::adaptive, 2));
}
BENCHMARK(BM_Hull400_Sphere_RK4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Hull400_Cylinder_RK4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Hull400_Profile20_RK4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Hull400_Sphere_Adaptive)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Hull400_Cylinder_Adaptive)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Hull400_Profile20_Adaptive)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
