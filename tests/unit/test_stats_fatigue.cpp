// Rainflow counting, DEL and Miner's sum (docs/model.md §19.3): ASTM E1049's example, hand
// counts, sines.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <vector>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/stats/fatigue.hpp"

namespace {

using namespace wavebuoy;
using namespace wavebuoy::stats;

// total count per range
std::map<double, double> by_range(const std::vector<Cycle>& cycles) {
  std::map<double, double> m;
  for (const Cycle& c : cycles) m[c.range] += c.count;
  return m;
}

// ASTM E1049-85 (2017) §5.4.4, Fig. 6: the load history -2, 1, -3, 5, -1, 3, -4, 4, -2 and its
// table of cycles: range 3: 0.5, 4: 1.5, 6: 0.5, 8: 1.0, 9: 0.5 (the four-point rule with the
// residue's ranges as half cycles is the three-point rule of the standard).
TEST(Rainflow, AstmE1049ExampleWithHalfCycles) {
  const std::vector<double> x{-2, 1, -3, 5, -1, 3, -4, 4, -2};
  const auto cycles = rainflow(x, {Residue::half, 0});
  const auto m = by_range(cycles);
  const std::map<double, double> expected{{3, 0.5}, {4, 1.5}, {6, 0.5}, {8, 1.0}, {9, 0.5}};
  EXPECT_EQ(m, expected);
  // the closed cycle is (-1, 3): mean 1
  ASSERT_FALSE(cycles.empty());
  EXPECT_EQ(cycles[0].count, 1.0);
  EXPECT_EQ(cycles[0].range, 4.0);
  EXPECT_EQ(cycles[0].mean, 1.0);
}

// The same history with fatpack's residue (hand-counted): the first pass closes (-1, 3); the
// residue -2, 1, -3, 5, -4, 4, -2 joined to itself (its first and last values are equal, so the
// second copy starts at its second point) closes (-2, 1), (4, -3) and (-4, 5).
TEST(Rainflow, AstmE1049ExampleWithRepeatedResidue) {
  const std::vector<double> x{-2, 1, -3, 5, -1, 3, -4, 4, -2};
  const auto cycles = rainflow(x);
  ASSERT_EQ(cycles.size(), 4u);
  const double ranges[] = {4, 3, 7, 9};
  const double means[] = {1, -0.5, 0.5, 0.5};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(cycles[i].range, ranges[i]) << i;
    EXPECT_EQ(cycles[i].mean, means[i]) << i;
    EXPECT_EQ(cycles[i].count, 1.0) << i;
  }
}

TEST(Rainflow, ReversalsDropRepeatsAndMonotoneRuns) {
  const std::vector<double> x{0, 1, 1, 2, 2, 1, 0, 0, 3, 3};
  EXPECT_EQ(reversals(x), (std::vector<double>{0, 2, 0, 3}));
  // a hand count: 0 2 0 3 -> no closed cycle; residue ranges 2, 2, 3 as half cycles
  const auto m = by_range(rainflow(x, {Residue::half, 0}));
  EXPECT_EQ(m, (std::map<double, double>{{2, 1.0}, {3, 0.5}}));
}

TEST(Rainflow, HandCountedNestedCycles) {
  // 0 4 1 3 2 6 0: (3, 2) closes first (range 1), then (4, 1) (range 3); residue 0 6 0
  const std::vector<double> x{0, 4, 1, 3, 2, 6, 0};
  const auto cycles = rainflow(x, {Residue::half, 0});
  const auto m = by_range(cycles);
  EXPECT_EQ(m, (std::map<double, double>{{1, 1.0}, {3, 1.0}, {6, 1.0}}));
  // repeated residue: 0 6 0 joined -> 0 6 0 6 0 closes one full cycle of 6
  const auto r = by_range(rainflow(x));
  EXPECT_EQ(r, (std::map<double, double>{{1, 1.0}, {3, 1.0}, {6, 1.0}}));
}

// A sine of amplitude a gives one cycle of range 2a per period.
TEST(Rainflow, SineGivesOneCycleOfTwiceTheAmplitudePerPeriod) {
  const double a = 3.5;
  const int periods = 25, per = 40;
  std::vector<double> x;
  for (int i = 0; i <= periods * per; ++i) {
    x.push_back(a * std::sin(2.0 * std::numbers::pi * i / per));
  }
  x.back() = 0.0;  // a whole number of periods, ending where it began
  for (const Residue r : {Residue::repeat, Residue::half}) {
    const auto cycles = rainflow(x, {r, 0});
    double total = 0.0;
    for (const Cycle& c : cycles) {
      total += c.count;
      if (c.count == 1.0) {
        EXPECT_NEAR(c.range, 2.0 * a, 1e-12);
        EXPECT_NEAR(c.mean, 0.0, 1e-12);
      }
    }
    // repeat: the residue 0, a, -a, 0 closes the last period; half: its ranges a, 2a, a count
    // half each (one period's worth of damage in ranges)
    if (r == Residue::repeat) {
      EXPECT_EQ(total, periods);
    } else {
      EXPECT_EQ(total, periods - 1 + 1.5);
    }
  }
  // with fatpack's 256 load classes the extremes fall on the end classes exactly
  const auto classed = rainflow(x, {Residue::repeat, 256});
  for (const Cycle& c : classed) EXPECT_NEAR(c.range, 2.0 * a, 1e-9);
}

// DEL of a sine: every range is 2a; numpy's histogram of equal values spans [2a - 0.5,
// 2a + 0.5], so with 100 bins the count sits in the bin of midpoint 2a + 0.005.
TEST(DamageEquivalentLoad, SineMatchesTheClosedForm) {
  const double a = 10.0, period = 8.0, dt = 0.1;
  const int n = 36000;  // one hour
  std::vector<double> x;
  for (int i = 0; i < n; ++i) x.push_back(a * std::sin(2.0 * std::numbers::pi * i * dt / period));
  const double T = n * dt;
  const auto cycles = rainflow(x, {Residue::repeat, 256});
  double count = 0.0;
  for (const Cycle& c : cycles) count += c.count;
  for (const double m : {3.0, 5.0, 10.0}) {
    const double del = damage_equivalent_load(x, m, 100, T);
    const double expected = (2.0 * a + 0.005) * std::pow(count / T, 1.0 / m);
    EXPECT_NEAR(del, expected, 1e-9 * expected) << m;
    // the equivalent frequency scales it by f_eq^(-1/m)
    EXPECT_NEAR(damage_equivalent_load(x, m, 100, T, 0.125), expected * std::pow(8.0, 1.0 / m),
                1e-9 * expected);
  }
}

TEST(DamageEquivalentLoad, TwoAmplitudesBinnedAsNumpy) {
  // hand count: three cycles of range 2, three of range 10 (two of each close in the first
  // pass, one of each in the joined residue 0 1 -1 5 -5 | 1 -1 5 -5 0)
  std::vector<double> x{0};
  for (int i = 0; i < 3; ++i) {
    x.push_back(1);
    x.push_back(-1);
  }
  for (int i = 0; i < 3; ++i) {
    x.push_back(5);
    x.push_back(-5);
  }
  x.push_back(0);
  EXPECT_EQ(by_range(rainflow(x)), (std::map<double, double>{{2, 3.0}, {10, 3.0}}));
  // numpy.histogram: 100 bins over [2, 10], midpoints 2.04 ... 9.96
  const auto exact = range_count(rainflow(x), 100);
  ASSERT_EQ(exact.range.size(), 100u);
  EXPECT_NEAR(exact.range.front(), 2.04, 1e-12);
  EXPECT_NEAR(exact.range.back(), 9.96, 1e-12);
  EXPECT_EQ(exact.count.front(), 3.0);
  EXPECT_EQ(exact.count.back(), 3.0);
  // the DEL classifies into 256 load classes first (the +-1 reversals move to class centres)
  const auto rc = range_count(rainflow(x, {Residue::repeat, 256}), 100);
  EXPECT_EQ(rc.count.front(), 3.0);
  EXPECT_EQ(rc.count.back(), 3.0);
  const double del = damage_equivalent_load(x, 4.0, 100, 60.0);
  const double expected = std::pow(
      (3.0 * std::pow(rc.range.front(), 4.0) + 3.0 * std::pow(rc.range.back(), 4.0)) / 60.0, 0.25);
  EXPECT_NEAR(del, expected, 1e-12 * expected);
}

TEST(Miner, SumOfCycleCountsOverTheSnCurve) {
  const std::vector<Cycle> cycles{{2.0, 0.0, 1.0}, {4.0, 1.0, 0.5}, {1.0, 0.0, 3.0}};
  // N(S) = k S^-m, k = 1e6, m = 3: D = (8 + 0.5 * 64 + 3) / 1e6
  EXPECT_DOUBLE_EQ(miner_damage(cycles, 3.0, 1e6), 43.0 / 1e6);
  EXPECT_THROW(miner_damage(cycles, 0.0, 1e6), ConfigError);
  EXPECT_THROW(miner_damage(cycles, 3.0, -1.0), ConfigError);
}

TEST(Rainflow, BadInputIsRefused) {
  EXPECT_THROW(rainflow(std::vector<double>{0.0, NAN, 1.0}), ConfigError);
  EXPECT_THROW(damage_equivalent_load(std::vector<double>{1, 1, 1}, 3, 100, 10), ConfigError);
  EXPECT_THROW(damage_equivalent_load(std::vector<double>{1, 2, 1}, -3, 100, 10), ConfigError);
  EXPECT_THROW(damage_equivalent_load(std::vector<double>{1, 2, 1}, 3, 0, 10), ConfigError);
  EXPECT_THROW(damage_equivalent_load(std::vector<double>{1, 2, 1}, 3, 100, 0), ConfigError);
  EXPECT_TRUE(rainflow(std::vector<double>{1.0}).empty());
  EXPECT_TRUE(rainflow(std::vector<double>{2.0, 2.0, 2.0}).empty());
}

}  // namespace
