// The evaluation engine (every study's pool) and the inputs loaded once per study: chunks run
// once each, results by index whatever the thread count, hooks on the calling thread that can
// stop a run, exceptions rethrown after the workers stop; the sea of a study loaded once and
// shared, and the same results through the cache as without it.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/run/batch.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/run/simulate.hpp"
#include "wavebuoy/study/engine.hpp"
#include "wavebuoy/study/matrix.hpp"
#include "wavebuoy/study/optimize.hpp"
#include "wavebuoy/study/problem.hpp"

namespace wavebuoy {
namespace {

TEST(Engine, EveryChunkOnceAndHooksOnTheCallingThread) {
  for (unsigned threads : {1u, 2u, 3u}) {
    const std::size_t n = 103;
    std::vector<std::atomic<int>> seen(n);
    std::vector<std::size_t> firsts;
    const auto caller = std::this_thread::get_id();
    bool hooks_on_caller = true;
    EngineHooks hooks;
    hooks.on_chunk = [&](std::size_t first, std::size_t count) {
      hooks_on_caller = hooks_on_caller && std::this_thread::get_id() == caller;
      EXPECT_EQ(count, std::min<std::size_t>(4, n - first));
      firsts.push_back(first);
      return true;
    };
    const bool done = run_chunks(
        n, 4, threads,
        [&](std::size_t first, std::size_t count) {
          for (std::size_t i = first; i < first + count; ++i) seen[i].fetch_add(1);
        },
        hooks);
    EXPECT_TRUE(done);
    EXPECT_TRUE(hooks_on_caller);
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(seen[i].load(), 1) << i;
    EXPECT_EQ(firsts.size(), 26u);
  }
}

TEST(Engine, AHookStopsTheRunAndExceptionsAreRethrown) {
  std::atomic<std::size_t> ran{0};
  EngineHooks stop_after_two;
  std::size_t chunks = 0;
  stop_after_two.on_chunk = [&](std::size_t, std::size_t) { return ++chunks < 2; };
  // Each chunk takes a millisecond: the run stops long before the 100 chunks are done.
  EXPECT_FALSE(run_chunks(
      400, 4, 2,
      [&](std::size_t, std::size_t) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        ran.fetch_add(1);
      },
      stop_after_two));
  EXPECT_LT(ran.load(), 50u);

  EXPECT_THROW(run_chunks(40, 4, 2,
                          [](std::size_t first, std::size_t) {
                            if (first == 8) throw NumericalError(1.0, "from a worker");
                          }),
               NumericalError);
  EngineHooks throwing;
  throwing.on_chunk = [](std::size_t, std::size_t) -> bool { throw IoError("from a hook"); };
  EXPECT_THROW(run_chunks(
                   40, 4, 2, [](std::size_t, std::size_t) {}, throwing),
               IoError);
  // parallel_for is the engine with chunks of one.
  std::vector<int> out(57, 0);
  EXPECT_TRUE(parallel_for(out.size(), 2, [&](std::size_t i) { out[i] = static_cast<int>(i); }));
  for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i], static_cast<int>(i));
}

Config short_rk4() {
  Config c = ConfigBuilder{}.build();
  c.sim.duration = 10.0;
  c.sim.scheme = Scheme::rk4;
  return c;
}

TEST(Engine, EvaluatesDesignsByIndexForAnyThreadCount) {
  const SimulationProblem problem(short_rk4(),
                                  std::vector<std::string>{"pto.inertia", "pto.gear_ratio"});
  auto point = [](std::size_t i) {
    return std::vector<double>{0.05 + 0.05 * static_cast<double>(i % 5),
                               1.0 + 0.5 * static_cast<double>(i / 5)};
  };
  std::vector<Evaluation> one, two;
  ASSERT_TRUE(evaluate_parallel(problem, 11, point, 1, one));
  ASSERT_TRUE(evaluate_parallel(problem, 11, point, 2, two));
  ASSERT_EQ(one.size(), 11u);
  for (std::size_t i = 0; i < 11; ++i) {
    EXPECT_EQ(one[i].x, point(i));
    EXPECT_EQ(one[i].figures.summary.mean_electrical_power_w,
              two[i].figures.summary.mean_electrical_power_w);
    // The same number as one simulate() of the design (the SIMD batch is bit-identical).
    EXPECT_EQ(one[i].figures.summary.mean_electrical_power_w,
              simulate(problem.configure(point(i))).summary.mean_electrical_power_w);
  }
}

TEST(Engine, AStoppedGridSearchIsAnInterruptionNotABadInput) {
  const SimulationProblem problem(
      short_rk4(), std::vector<DesignParameter>{parse_parameter("pto.inertia=0.05:0.5:0.05")});
  OptimizeOptions o;
  o.method = "grid";
  o.progress = [](std::size_t done, std::size_t) { return done < 4; };
  EXPECT_THROW((void)optimize(problem, o), Interrupted);
}

Config irregular() {
  Config c = short_rk4();
  c.wave.type = WaveType::jonswap;
  c.wave.hs = 1.0;
  c.wave.te = 5.0;
  c.wave.components = 50;
  c.sim.scheme = Scheme::adaptive;
  return c;
}

TEST(SeaCache, OneSeaPerDistinctWaveSectionSharedByEveryCase) {
  SeaCache cache;
  Config a = irregular();
  Config b = a;
  b.pto.inertia = 0.3;  // another design, the same sea
  const auto sa = cache.get(a), sb = cache.get(b);
  EXPECT_EQ(sa.get(), sb.get());
  EXPECT_EQ(cache.size(), 1u);
  Config c = a;
  c.wave.seed = 1.0;  // another sea
  EXPECT_NE(cache.get(c).get(), sa.get());
  EXPECT_EQ(cache.size(), 2u);
  // The cached sea is the configuration's sea, and a run with it is the same run.
  const Sea direct = sea_from_config(b);
  ASSERT_EQ(sb->components.size(), direct.components.size());
  for (std::size_t i = 0; i < direct.components.size(); ++i) {
    EXPECT_EQ(sb->components[i].phase, direct.components[i].phase);
    EXPECT_EQ(sb->components[i].amplitude, direct.components[i].amplitude);
  }
  EXPECT_EQ(simulate(b, *sb).summary.mean_electrical_power_w,
            simulate(b).summary.mean_electrical_power_w);
  // Regular waves are built on demand, not stored.
  (void)cache.get(short_rk4());
  EXPECT_EQ(cache.size(), 2u);
}

TEST(SeaCache, ABatchAndAProblemLoadEachSeaOnce) {
  std::vector<Config> configs;
  for (double inertia : {0.1, 0.2, 0.3}) {
    Config c = irregular();
    c.pto.inertia = inertia;
    configs.push_back(c);
  }
  SeaCache cache;
  const std::vector<Summary> cached = simulate_summaries(configs, cache);
  EXPECT_EQ(cache.size(), 1u);
  for (std::size_t i = 0; i < configs.size(); ++i) {
    EXPECT_EQ(cached[i].mean_electrical_power_w,
              simulate(configs[i]).summary.mean_electrical_power_w);
  }
}

TEST(SeaCache, AnnualEnergyThroughACacheIsTheSame) {
  ScatterTable site;
  site.hs = {0.75, 1.25};
  site.te = {5.5};
  site.count = {3.0, 1.0};
  site.records = 4.0;
  Config design = ConfigBuilder{}.build();
  AepOptions o;
  o.duration = 60.0;
  const AepResult plain = annual_energy(design, site, o);
  SeaCache cache;
  o.seas = &cache;
  const AepResult first = annual_energy(design, site, o);
  const AepResult again = annual_energy(design, site, o);
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_EQ(first.aep_kwh, plain.aep_kwh);
  EXPECT_EQ(again.aep_kwh, plain.aep_kwh);
}

}  // namespace
}  // namespace wavebuoy
