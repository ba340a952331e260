// No allocation inside the stepping loop: the number of heap allocations of a run does not grow
// with the simulated duration (counted by replacing the global operator new in this binary).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/run/simulate.hpp"
#include "wavebuoy/run/summary.hpp"

namespace {
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace wavebuoy {
namespace {

long allocations_of_run(Config c, double duration, bool series) {
  c.sim.duration = duration;
  RunOptions o;
  o.record_timeseries = series;
  const long before = allocations.load();
  const Result r = simulate(c, o);
  const long after = allocations.load();
  EXPECT_GT(r.summary.steps, 0u);
  return after - before;
}

TEST(Allocation, IndependentOfDuration) {
  (void)summary_fields();  // its one-time initialisation (read by every run's end-of-run check)
  for (Scheme scheme : {Scheme::rk4, Scheme::adaptive}) {
    for (bool series : {false, true}) {
      Config c = ConfigBuilder{}.build();
      c.sim.scheme = scheme;
      c.control.threshold_rpm = 120.0;  // switching events too
      const long short_run = allocations_of_run(c, 10.0, series);
      const long long_run = allocations_of_run(c, 300.0, series);
      EXPECT_EQ(short_run, long_run)
          << "scheme " << static_cast<int>(scheme) << " series " << series;
      EXPECT_LT(long_run, 40);
    }
  }
}

}  // namespace
}  // namespace wavebuoy
