// Speed of one run (issue: Table 1, 60 s, one core): the paper's RK4 at dt = 0.02 and the
// event-located adaptive scheme, with the cost per right-hand-side evaluation.
//   build/bench/bench_simulate --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include "wavebuoy/buoy_system.hpp"
#include "wavebuoy/config.hpp"
#include "wavebuoy/simulate.hpp"

namespace {

wavebuoy::Config table1(wavebuoy::Scheme scheme, double threshold = 0.0) {
  wavebuoy::Config c = wavebuoy::ConfigBuilder{}.build();
  c.sim.scheme = scheme;
  c.control.threshold_rpm = threshold;
  return c;
}

void run(benchmark::State& state, const wavebuoy::Config& c) {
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
  wavebuoy::BuoySystem sys(wavebuoy::BuoyParams::from_config(table1(wavebuoy::Scheme::rk4)));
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

BENCHMARK(BM_Table1_RK4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Table1_Adaptive)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Threshold150_RK4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Threshold150_Adaptive)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RightHandSide);

}  // namespace

BENCHMARK_MAIN();
