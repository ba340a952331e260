// docs/model.md §17.5: the chain drive's control policies (latch, declutch, table, mppt): the
// adaptive scheme's event times converge with the tolerance, rk4 converges to the adaptive result
// as dt -> 0, the energy balance closes, a constant table c = 1 is the threshold 0, a latch the
// chain cannot hold is reported, perturb and observe finds the swept optimum from two starts, the
// load table's reader and the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/control/chain_policy.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/model/chain_actuated.hpp"
#include "wavebuoy/model/integrate.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/run/simulate.hpp"
#include "wavebuoy/run/summary.hpp"

namespace wavebuoy {
namespace {

Config config(const std::vector<std::string>& overrides = {}) {
  ConfigBuilder b;
  for (const auto& o : overrides) b.apply_override(o);
  return b.build();
}

// Table 1 over 40 s, averaged over the last 20 s, with a policy's overrides.
std::vector<std::string> table1(std::vector<std::string> extra) {
  std::vector<std::string> v = {"sim.duration=40", "sim.average_start=20"};
  v.insert(v.end(), extra.begin(), extra.end());
  return v;
}
const std::vector<std::string> kLatch = {"control.policy=latch", "control.latch_time=0.5"};
const std::vector<std::string> kDeclutch = {"control.policy=declutch", "control.declutch_time=0.3"};

double rel(double a, double b) {
  return std::abs(a - b) / std::abs(b);
}

// An observer that keeps nothing (the actuation record is the system's).
struct NullObserver {
  template <class State>
  void point(double, const State&) {}
  template <class State>
  void sample(double, const State&) {}
  template <class State>
  void mark(std::size_t, double, const State&) {}
};

// The actuation record of a run of the paper's system under `c`'s policy.
ChainActuation actuation(const Config& c) {
  const ChainPolicy policy(c);
  BuoyParams p = buoy_params(c);
  p.relay = policy.relay(p.relay);
  ChainActuatedSystem<0> sys(std::move(p), policy.actuators());
  auto x = sys.initial_state();
  IntegrationOptions opt;
  opt.t1 = c.sim.duration;
  opt.dt = c.sim.dt;
  opt.rtol = c.sim.rtol;
  opt.atol = c.sim.atol;
  opt.max_step = 0.05 / c.wave.frequency;
  NullObserver obs;
  if (c.sim.scheme == Scheme::rk4) {
    integrate_fixed_rk4(sys, x, opt, obs);
  } else {
    integrate_adaptive_events(sys, x, opt, obs);
  }
  return sys.actuation();
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::string tol(double rtol) {
  return "sim.rtol=" + num(rtol);
}
std::string atol(double rtol) {
  return "sim.atol=" + num(rtol * 1e-2);
}

// The largest difference of the interval ends (reversal, release or the inhibit's end) between two
// records of the same run; a different count is a failure.
double interval_gap(const std::vector<std::pair<double, double>>& a,
                    const std::vector<std::pair<double, double>>& b) {
  EXPECT_EQ(a.size(), b.size());
  double gap = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    gap = std::max({gap, std::abs(a[i].first - b[i].first), std::abs(a[i].second - b[i].second)});
  }
  return gap;
}

// docs/model.md §17.5: the latch's reversals (events ż = 0 located by the adaptive scheme) and
// releases (time guards) converge with the tolerance: the gap to a tight reference shrinks as
// rtol falls (measured: 2.4e-5 s at 1e-5, 1.1e-7 s at 1e-7, 1e-9 s at 1e-9).
TEST(ChainControl, LatchEventTimesConvergeWithTolerance) {
  std::vector<std::string> v = table1(kLatch);
  const auto run = [&](double r) {
    auto o = v;
    o.push_back(tol(r));
    o.push_back(atol(r));
    return actuation(config(o));
  };
  const ChainActuation ref = run(1e-11);
  ASSERT_GE(ref.held.size(), 6u);
  const double g5 = interval_gap(run(1e-5).held, ref.held);
  const double g7 = interval_gap(run(1e-7).held, ref.held);
  const double g9 = interval_gap(run(1e-9).held, ref.held);
  std::printf("latch: gaps %.3g %.3g %.3g s\n", g5, g7, g9);
  EXPECT_LT(g7, 0.2 * g5);
  EXPECT_LT(g9, 0.2 * g7);
  EXPECT_LT(g7, 1e-5);
  // A release is its reversal plus T_L.
  for (const auto& [s, e] : ref.held) EXPECT_NEAR(e - s, 0.5, 1e-12);
}

TEST(ChainControl, DeclutchEventTimesConvergeWithTolerance) {
  std::vector<std::string> v = table1(kDeclutch);
  const auto run = [&](double r) {
    auto o = v;
    o.push_back(tol(r));
    o.push_back(atol(r));
    return actuation(config(o));
  };
  const ChainActuation ref = run(1e-11);
  ASSERT_GE(ref.declutched.size(), 6u);
  const double g5 = interval_gap(run(1e-5).declutched, ref.declutched);
  const double g7 = interval_gap(run(1e-7).declutched, ref.declutched);
  const double g9 = interval_gap(run(1e-9).declutched, ref.declutched);
  std::printf("declutch: gaps %.3g %.3g %.3g s\n", g5, g7, g9);
  EXPECT_LT(g7, 0.2 * g5);
  EXPECT_LT(g9, 0.2 * g7);
  EXPECT_LT(g7, 1e-5);
}

// rk4 converges to the adaptive result as dt -> 0: the mean electrical power, and the reversal,
// release and inhibit-end times to within a step.
void expect_rk4_converges(const std::vector<std::string>& policy, bool latch) {
  std::vector<std::string> v = table1(policy);
  auto tight = v;
  tight.push_back("sim.rtol=1e-10");
  tight.push_back("sim.atol=1e-12");
  const Config ca = config(tight);
  const double p_ref = simulate(ca).summary.mean_electrical_power_w;
  const ChainActuation a_ref = actuation(ca);
  double last = 1e300, first = 0.0;
  for (const double dt : {0.02, 0.005, 0.00125}) {
    auto o = v;
    o.push_back("sim.scheme=rk4");
    o.push_back("sim.dt=" + std::to_string(dt));
    const Config c = config(o);
    const double err = rel(simulate(c).summary.mean_electrical_power_w, p_ref);
    EXPECT_LT(err, last) << "dt " << dt;
    std::printf("rk4 dt %g: power error %.3g, interval gap %.3g s\n", dt, err,
                interval_gap(latch ? actuation(c).held : actuation(c).declutched,
                             latch ? a_ref.held : a_ref.declutched));
    last = err;
    if (first == 0.0) first = err;
    const ChainActuation a = actuation(c);
    const auto& ia = latch ? a.held : a.declutched;
    const auto& ib = latch ? a_ref.held : a_ref.declutched;
    EXPECT_LT(interval_gap(ia, ib), 1.01 * dt) << "dt " << dt;
  }
  // Measured: 9.0e-4, 5.0e-4, 1.6e-4 (latch) and 8.6e-4, 5.8e-4, 2.2e-4 (declutch); the events
  // fall on the step grid (an error of up to a step in each reversal and release).
  EXPECT_LT(last, 3e-4);
  EXPECT_LT(last, 0.35 * first);
}

TEST(ChainControl, LatchRk4ConvergesToAdaptive) {
  expect_rk4_converges(kLatch, true);
}
TEST(ChainControl, DeclutchRk4ConvergesToAdaptive) {
  expect_rk4_converges(kDeclutch, false);
}

std::string write_table(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

// The energy balance of docs/model.md §6 closes with each policy, in both schemes (the brake does
// no work: it holds the buoy at rest, on the buoy's side of the clutches).
TEST(ChainControl, EnergyBalanceClosesWithEachPolicy) {
  const std::string table = write_table("wavebuoy_test_table_ramp.csv", "rpm,load\n0,0\n60,1\n");
  const std::vector<std::vector<std::string>> policies = {
      kLatch,
      kDeclutch,
      {"control.policy=table", "control.load_table=" + table},
      {"control.policy=mppt", "control.mppt_period=5", "control.threshold_rpm=40"},
      {"control.policy=latch", "control.latch_time=2.5"}};  // with latches not held
  for (const auto& p : policies) {
    for (const char* scheme : {"adaptive", "rk4"}) {
      auto o = table1(p);
      o.push_back(std::string("sim.scheme=") + scheme);
      const Summary s = simulate(config(o)).summary;
      EXPECT_TRUE(s.control);
      EXPECT_LT(std::abs(s.energy.residual), std::string(scheme) == "rk4" ? 1e-5 : 1e-7)
          << p[0] << " " << scheme;
      EXPECT_GT(s.mean_electrical_power_w, 0.0);
    }
  }
}

// A constant table c = 1 is the threshold 0 (always loaded), to rounding.
TEST(ChainControl, ConstantTableOneIsThresholdZero) {
  const std::string table = write_table("wavebuoy_test_table_one.csv", "rpm,load\n0,1\n");
  for (const char* scheme : {"adaptive", "rk4"}) {
    const std::string sc = std::string("sim.scheme=") + scheme;
    const Summary a = simulate(config(table1({sc}))).summary;
    const Summary b =
        simulate(config(table1({sc, "control.policy=table", "control.load_table=" + table})))
            .summary;
    EXPECT_LT(rel(b.mean_electrical_power_w, a.mean_electrical_power_w), 1e-12) << scheme;
    EXPECT_LT(rel(b.peak_tension_n, a.peak_tension_n), 1e-12) << scheme;
    EXPECT_EQ(b.steps, a.steps) << scheme;
    EXPECT_NEAR(b.loaded_fraction, 1.0, 1e-12);
  }
}

// A long latch outlasts the wave's pull: the chain goes slack (T0 + F < 0) and the buoy falls
// free; the run says so. A short one is always held.
TEST(ChainControl, LatchNotHeldIsReported) {
  const Summary s =
      simulate(config(table1({"control.policy=latch", "control.latch_time=2.5"}))).summary;
  EXPECT_GT(s.control_details.latch_failures, 0u);
  EXPECT_GT(s.control_details.unheld_fraction, 0.0);
  EXPECT_LT(s.control_details.unheld_fraction, 1.0);
  const Summary h = simulate(config(table1(kLatch))).summary;
  EXPECT_EQ(h.control_details.latch_failures, 0u);
  EXPECT_EQ(h.control_details.unheld_fraction, 0.0);
  EXPECT_GT(h.latched_fraction, 0.05);
  EXPECT_EQ(h.control_details.policy, "latch");
}

// Perturb and observe in an irregular sea (JONSWAP, fixed seed) ends, from below and from above,
// near the threshold a sweep of control.threshold_rpm finds best in the same sea, without being
// told the sea state: the paper's joint optimum design (I = 0.18, GR = 2.2) in Hm0 2.75 m, Tp
// 6.5 s, where the schedule of docs/tutorials/site-aep.md chooses L = 160 RPM (measured: the
// sweep's best 150 RPM, 287 W; mppt ends at 130 RPM from both starts, 262 W and 278 W over the last
// 2 h).
TEST(ChainControl, MpptEndsNearTheSweptOptimumFromTwoStarts) {
  const std::vector<std::string> sea = {"pto.inertia=0.18",  "pto.gear_ratio=2.2",
                                        "wave.type=jonswap", "wave.hs=2.75",
                                        "wave.tp=6.5",       "wave.seed=7"};
  double best_l = 0.0, best_p = -1.0;
  for (double L = 0.0; L <= 300.0; L += 30.0) {
    auto o = sea;
    o.insert(o.end(), {"sim.duration=7200", "sim.average_start=1800",
                       "control.threshold_rpm=" + std::to_string(L)});
    const double p = simulate(config(o)).summary.mean_electrical_power_w;
    if (p > best_p) {
      best_p = p;
      best_l = L;
    }
  }
  ASSERT_GT(best_l, 60.0);  // an interior optimum, away from the starts
  ASSERT_LT(best_l, 240.0);
  for (const double start : {0.0, 300.0}) {
    auto o = sea;
    o.insert(o.end(), {"sim.duration=14400", "sim.average_start=7200", "control.policy=mppt",
                       "control.mppt_period=60", "control.mppt_step=10",
                       "control.threshold_rpm=" + std::to_string(start)});
    const Summary s = simulate(config(o)).summary;
    EXPECT_NEAR(s.control_details.final_threshold_rpm, best_l, 40.0) << "from " << start;
    EXPECT_GT(s.mean_electrical_power_w, 0.85 * best_p) << "from " << start;
    EXPECT_EQ(s.control_details.ticks, 239u);
  }
}

TEST(ChainControl, LoadTableReader) {
  const LoadTable t = parse_load_table("x,rpm,load\n1,0,0\n2,100,1\n3,200,0.5\n", "t.csv");
  ASSERT_EQ(t.rpm.size(), 3u);
  EXPECT_DOUBLE_EQ(t(-5.0), 0.0);
  EXPECT_DOUBLE_EQ(t(50.0), 0.5);
  EXPECT_DOUBLE_EQ(t(150.0), 0.75);
  EXPECT_DOUBLE_EQ(t(500.0), 0.5);
  const auto message = [](const std::string& text) {
    try {
      (void)parse_load_table(text, "t.csv");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("rpm,c\n0,1\n").find("t.csv:1:1"), std::string::npos);
  EXPECT_NE(message("rpm,load\n0,1\n0,1\n").find("t.csv:3:1"), std::string::npos);
  EXPECT_NE(message("rpm,load\n0,1.5\n").find("t.csv:2:3"), std::string::npos);
  EXPECT_NE(message("rpm,load\n0,x\n").find("not a number"), std::string::npos);
  EXPECT_NE(message("rpm,load\n0\n").find("expected 2 cells"), std::string::npos);
  EXPECT_NE(message("rpm,load\n").find("at least one row"), std::string::npos);
  EXPECT_NE(message("").find("empty file"), std::string::npos);
}

// The compliant chain is refused, naming both keys; a missing table file is a clear error.
TEST(ChainControl, Refusals) {
  try {
    (void)simulate(config(
        table1({"control.policy=latch", "control.latch_time=0.5", "pto.chain_stiffness=1e6"})));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("control.policy"), std::string::npos);
    EXPECT_NE(m.find("pto.chain_stiffness"), std::string::npos);
  }
  EXPECT_THROW((void)simulate(config(
                   table1({"control.policy=table", "control.load_table=/nonexistent/table.csv"}))),
               ConfigError);
}

// The Cummins system with a chain (radiation from Hulme's sphere) takes the policies too, with its
// energy balance closed.
TEST(ChainControl, CumminsSystemWithChain) {
  for (const auto& p : {kLatch, kDeclutch}) {
    auto o = table1(p);
    o.push_back("hydro.radiation=hulme");
    const Summary s = simulate(config(o)).summary;
    EXPECT_TRUE(s.cummins);
    EXPECT_TRUE(s.control);
    EXPECT_GT(s.control_details.reversals, 3u);
    EXPECT_LT(std::abs(s.energy.residual), 1e-7) << p[0];
  }
}

}  // namespace
}  // namespace wavebuoy
