// The compliant chain (docs/model.md §16): the stiff limit converges to the rigid chain (buoy and
// bench), the clutch switches where the chain force is zero, the energy balance closes with the
// chain's terms, the two schemes agree, the configuration is checked, and a rigid run is the same
// run as before.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/model/chain_system.hpp"
#include "wavebuoy/model/integrate.hpp"
#include "wavebuoy/run/batch.hpp"
#include "wavebuoy/run/bench.hpp"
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

// Table 1 over 40 s, averaged over the last 20 s (the default wave: A = 1 m, 0.2 Hz).
std::vector<std::string> table1(std::vector<std::string> extra = {}) {
  std::vector<std::string> v = {"sim.duration=40", "sim.average_start=20"};
  v.insert(v.end(), extra.begin(), extra.end());
  return v;
}

std::string kc(double k) {
  return "pto.chain_stiffness=" + std::to_string(k);
}
std::string cc(double c) {
  return "pto.chain_damping=" + std::to_string(c);
}

// Critical damping of the chain between the buoy's m and the shaft's I G^2 (docs/model.md §16).
double critical_damping(const Config& c, double k) {
  const double G = transmission(c.pto.chain_ratio, c.pto.gear_ratio, c.pto.sprocket_radius);
  const double M = c.pto.inertia * G * G;
  const double mu = c.buoy.mass * M / (c.buoy.mass + M);
  return 2.0 * std::sqrt(k * mu);
}

double rel(double a, double b) {
  return std::abs(a - b) / std::abs(b);
}

// docs/model.md §16: as k_c grows the compliant chain's mean power, mean RPM and peak tension
// approach the rigid chain's. On Table 1 (the shaft stops at every stroke and breaks away, the
// chain force continuous) the errors fall like 1/k_c: a decade of k_c gains about a factor 10
// (measured 9.5-10; at least 5 asserted), with and without damping.
TEST(Chain, StiffChainConvergesToRigidTable1) {
  const Config rigid_c = config(table1({"sim.rtol=1e-9", "sim.atol=1e-11"}));
  const Summary rigid = simulate(rigid_c).summary;
  for (const bool damped : {false, true}) {
    std::vector<double> e_power, e_rpm, e_tension;
    for (double k : {1e5, 1e6, 1e7}) {
      const Config c = config(table1({"sim.rtol=1e-9", "sim.atol=1e-11", kc(k),
                                      cc(damped ? critical_damping(rigid_c, k) : 0.0)}));
      const Summary s = simulate(c).summary;
      ASSERT_TRUE(s.chain);
      e_power.push_back(rel(s.mean_electrical_power_w, rigid.mean_electrical_power_w));
      e_rpm.push_back(rel(s.mean_rpm, rigid.mean_rpm));
      e_tension.push_back(rel(s.peak_tension_n, rigid.peak_tension_n));
    }
    for (std::size_t i = 1; i < e_power.size(); ++i) {
      EXPECT_LT(e_power[i], 0.2 * e_power[i - 1]) << damped << i;
      EXPECT_LT(e_rpm[i], 0.2 * e_rpm[i - 1]) << damped << i;
      EXPECT_LT(e_tension[i], 0.2 * e_tension[i - 1]) << damped << i;
    }
    EXPECT_LT(e_power.back(), 3e-4) << damped;
    EXPECT_LT(e_rpm.back(), 3e-4) << damped;
    EXPECT_LT(e_tension.back(), 3e-4) << damped;
  }
}

// The bench (docs/model.md §16.1): the same limit against the rigid bench of §7 (whose start merge
// the compliant chain replaces by a breakaway, before the window). Critically damped against the
// shaft (the platform is prescribed) the errors fall like 1/k_c; undamped, the peak tension keeps
// the overshoot of each engagement's step response (about 3 % here) however stiff the chain.
TEST(Chain, StiffChainConvergesToRigidBench) {
  const std::vector<std::string> light = {"generator.start_torque=0.05",
                                          "pto.friction=0.01",
                                          "generator.back_torque=0.5",
                                          "generator.power_constant=200",
                                          "sim.duration=20",
                                          "sim.average_start=10",
                                          "sim.rtol=1e-9",
                                          "sim.atol=1e-11"};
  const Config rigid_c = config(light);
  const Summary rigid = run_bench(rigid_c).summary;
  const double G =
      transmission(rigid_c.pto.chain_ratio, rigid_c.pto.gear_ratio, rigid_c.pto.sprocket_radius);
  std::vector<double> e_power, e_rpm, e_tension;
  for (double k : {1e5, 1e6, 1e7}) {
    std::vector<std::string> o = light;
    o.push_back(kc(k));
    o.push_back(cc(2.0 * std::sqrt(k * rigid_c.pto.inertia * G * G)));
    const Summary s = run_bench(config(o)).summary;
    ASSERT_TRUE(s.chain);
    EXPECT_NEAR(s.chain_shaft_stiffness_n_m_per_rad, k / (G * G), 1e-12 * k);
    e_power.push_back(rel(s.mean_electrical_power_w, rigid.mean_electrical_power_w));
    e_rpm.push_back(rel(s.mean_rpm, rigid.mean_rpm));
    e_tension.push_back(rel(s.peak_tension_n, rigid.peak_tension_n));
  }
  for (std::size_t i = 1; i < e_power.size(); ++i) {
    EXPECT_LT(e_power[i], 0.3 * e_power[i - 1]) << i;
    EXPECT_LT(e_rpm[i], 0.3 * e_rpm[i - 1]) << i;
  }
  EXPECT_LT(e_power.back(), 1e-4);
  EXPECT_LT(e_rpm.back(), 1e-4);
  EXPECT_LT(e_tension.back(), 1e-4);
  std::vector<std::string> o = light;
  o.push_back(kc(1e7));
  const Summary undamped = run_bench(config(o)).summary;
  EXPECT_LT(rel(undamped.mean_electrical_power_w, rigid.mean_electrical_power_w), 1e-3);
  EXPECT_GT(rel(undamped.peak_tension_n, rigid.peak_tension_n), 0.01);
}

// Observes every accepted point: at each point where the mode changes to or from an engaged
// mode, the chain force of the engaged side is ~0 (the clutch engages and releases on it).
struct EventProbe {
  const ChainBuoySystem& sys;
  Mode last = Mode::stuck;
  double last_force = 0.0;
  double worst = 0.0;
  int switches = 0;
  double scale = 1.0;
  void point(double t, const ChainBuoySystem::State& x) {
    const Mode m = sys.mode();
    const double P = sys.chain_force(x);
    if (m != last && (m == Mode::free || last == Mode::free)) {
      // the engaged side's force: after an engagement P now, after a release P before
      const double engaged = m == Mode::free ? last_force : P;
      worst = std::max(worst, std::abs(engaged) / scale);
      ++switches;
    }
    last = m;
    last_force = P;
    (void)t;
  }
  void sample(double, const ChainBuoySystem::State&) {}
  void mark(std::size_t, double, const ChainBuoySystem::State&) {}
};

TEST(Chain, EngageAndReleaseLocatedWhereTheChainForceIsZero) {
  for (double damping : {0.0, 2000.0}) {
    // a light drivetrain and a relay with hysteresis: the shaft runs ahead, the clutch releases
    // and engages again
    const Config c =
        config({"sim.duration=20", "wave.frequency=0.3", "wave.amplitude=0.5",
                "generator.start_torque=0.05", "pto.friction=0.01", "control.threshold_rpm=150",
                "control.hysteresis_rpm=20", "pto.inertia=0.25", kc(2e5), cc(damping)});
    ChainBuoySystem sys(buoy_params(c), ChainParams{2e5, damping});
    auto x = sys.initial_state();
    IntegrationOptions o;
    o.t1 = 20.0;
    o.rtol = 1e-8;
    o.atol = 1e-10;
    o.max_step = 0.1;
    EventProbe probe{sys};
    probe.scale = c.buoy.mass * c.water.gravity;  // relative to the weight
    integrate_adaptive_events(sys, x, o, probe);
    EXPECT_GT(probe.switches, 30) << damping;
    EXPECT_LT(probe.worst, 1e-6) << damping;
    EXPECT_GT(sys.event_counts()[static_cast<std::size_t>(EventKind::release)], 5u);
  }
}

// docs/model.md §16: the balance with the chain's stored and damped energy closes (adaptive, tight
// tolerance), with and without damping, with the circuit generator and a bare-threshold relay
// (the sliding regime), and on the bench.
TEST(Chain, EnergyBalanceCloses) {
  const std::vector<std::vector<std::string>> cases = {
      table1({kc(1e5), "sim.rtol=1e-10", "sim.atol=1e-12"}),
      table1({kc(2e4), cc(500), "sim.rtol=1e-10", "sim.atol=1e-12"}),
      table1({kc(5e4), cc(100), "control.threshold_rpm=200", "sim.rtol=1e-10", "sim.atol=1e-12"}),
      table1({kc(5e4), cc(300), "generator.model=circuit", "generator.rated_power=3093.54",
              "generator.rated_rpm=275", "generator.rated_efficiency=0.8637",
              "generator.corner_rpm=400", "sim.rtol=1e-10", "sim.atol=1e-12"}),
  };
  for (const auto& o : cases) {
    const Summary s = simulate(config(o)).summary;
    EXPECT_LT(std::abs(s.energy.residual), 1e-7) << o[2];
    EXPECT_GT(s.energy.chain_damping_j + std::abs(s.energy.chain_elastic_delta_j), 0.0) << o[2];
  }
  const Summary b =
      run_bench(
          config({"generator.start_torque=0.05", "pto.friction=0.01", "pto.inertia=0.25", kc(4000),
                  cc(20), "control.policy=threshold_upstroke", "control.threshold_rpm=100",
                  "sim.duration=20", "sim.average_start=10", "sim.rtol=1e-10", "sim.atol=1e-12"}))
          .summary;
  EXPECT_LT(std::abs(b.energy.residual), 1e-7);
  EXPECT_GT(b.energy.chain_damping_j, 0.0);
}

// The fixed-step scheme (re-deciding the clutch on the chain force after each step) converges to
// the adaptive result as dt shrinks.
TEST(Chain, Rk4AgreesWithAdaptiveAtSmallDt) {
  const std::vector<std::string> o = table1({kc(2e4), cc(300)});
  const Summary a = simulate(config(o)).summary;
  std::vector<std::string> r = o;
  r.push_back("sim.scheme=rk4");
  r.push_back("sim.dt=0.0005");
  const Summary f = simulate(config(r)).summary;
  EXPECT_EQ(f.scheme, "rk4");
  EXPECT_LT(rel(f.mean_electrical_power_w, a.mean_electrical_power_w), 5e-3);
  EXPECT_LT(rel(f.mean_rpm, a.mean_rpm), 5e-3);
  EXPECT_LT(rel(f.peak_tension_n, a.peak_tension_n), 2e-2);
}

TEST(Chain, ConfigValidation) {
  EXPECT_THROW(config({"pto.chain_stiffness=-1"}), ConfigError);
  EXPECT_THROW(config({"pto.chain_damping=-1", "pto.chain_stiffness=1000"}), ConfigError);
  EXPECT_THROW(config({"pto.chain_damping=10"}), ConfigError);  // damping without stiffness
  EXPECT_THROW(config({"pto.chain_stiffness=1000", "pto.type=linear", "pto.damping=100"}),
               ConfigError);
  // not combined with the Cummins dynamics: the error names both keys
  try {
    (void)simulate(config({"pto.chain_stiffness=1000", "hydro.radiation=hulme"}));
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("pto.chain_stiffness"), std::string::npos) << what;
    EXPECT_NE(what.find("hydro.radiation"), std::string::npos) << what;
  }
  // the bench's tension record: no effect, rejected
  TensionRecord rec{{0.0, 1.0, 2.0}, {100.0, 300.0, 100.0}};
  BenchOptions bo;
  bo.tension_input = &rec;
  EXPECT_THROW((void)run_bench(config({"pto.chain_stiffness=1000"}), bo), ConfigError);
  EXPECT_THROW(ChainBuoySystem(buoy_params(config()), ChainParams{0.0, 0.0}),
               std::invalid_argument);
  // RK4 with a step beyond the chain's stability limit is refused, naming sim.dt
  try {
    (void)simulate(
        config({"pto.chain_stiffness=4.8e5", "pto.chain_damping=400", "sim.scheme=rk4"}));
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sim.dt"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)run_bench(config({"pto.chain_stiffness=1e7", "sim.scheme=rk4"})), ConfigError);
  // a compliant run is not batched (its own system)
  EXPECT_TRUE(batchable(config({"sim.scheme=rk4"})));
  EXPECT_FALSE(batchable(config({"sim.scheme=rk4", "pto.chain_stiffness=1000"})));
}

// The default (k_c = 0) is the rigid chain: the same summary, byte for byte in JSON, with and
// without an explicit 0, and the chain's keys are not written for it.
TEST(Chain, RigidDefaultUnchanged) {
  const Config a = config(table1());
  const Config b = config(table1({"pto.chain_stiffness=0", "pto.chain_damping=0"}));
  const Summary sa = simulate(a).summary;
  const Summary sb = simulate(b).summary;
  EXPECT_FALSE(sa.chain);
  EXPECT_EQ(summary_to_json(sa, a).dump(), summary_to_json(sb, b).dump());
  EXPECT_EQ(summary_to_json(sa, a).dump().find("chain_stiffness"), std::string::npos);
  EXPECT_EQ(config_to_toml(a).find("chain_stiffness"), std::string::npos);
  const Config c = config(table1({kc(1e5)}));
  EXPECT_NE(config_to_toml(c).find("chain_stiffness"), std::string::npos);
  const nlohmann::json j = summary_to_json(simulate(c).summary, c);
  EXPECT_DOUBLE_EQ(j["chain"]["stiffness_n_per_m"].get<double>(), 1e5);
  EXPECT_DOUBLE_EQ(j["chain"]["shaft_stiffness_n_m_per_rad"].get<double>(), 1e5 / 400.0);
  EXPECT_TRUE(j["energy_balance"].contains("chain_damping_j"));
}

}  // namespace
// Issue #23 §3: examples/table1_compliant_chain.toml with light chain damping (c_c <= 1 N s/m)
// ran out of the adaptive scheme's step budget. The cause is not event chattering (the runs that
// finished had a handful of events) but stiffness: while free the stretch relaxes with time
// constant c_c / k_c (2 us at c_c = 1), and the explicit scheme's steps shrank to about 3 c_c /
// k_c. A relaxation faster than kInstantRelaxationS is now taken as instantaneous (the stored
// energy goes to the damper): the runs finish in about as many steps as the undamped chain and
// agree with it and with a damping just above the threshold.
TEST(Chain, LightChainDampingRunsWithinTheBudget) {
  const auto run = [](double c) { return simulate(config(table1({kc(4.8e5), cc(c)}))).summary; };
  const Summary undamped = run(0.0);
  for (const double c : {1e-6, 0.01, 1.0, 10.0}) {
    const Summary s = run(c);
    EXPECT_LT(s.steps, 4 * undamped.steps + 1000) << c;
    EXPECT_LT(rel(s.mean_electrical_power_w, undamped.mean_electrical_power_w), 1e-3) << c;
    EXPECT_LT(std::abs(s.energy.residual), 1e-4) << c;
  }
  // Just above the threshold the relaxation is integrated: the same physics within 1e-3.
  const Summary integrated = run(kInstantRelaxationS * 4.8e5 * 1.5);
  EXPECT_LT(rel(integrated.mean_electrical_power_w, undamped.mean_electrical_power_w), 1e-3);
  EXPECT_FALSE((ChainParams{4.8e5, 400.0}.relaxes_at_once()));
  EXPECT_TRUE((ChainParams{4.8e5, 1.0}.relaxes_at_once()));
  EXPECT_TRUE((ChainParams{4.8e5, 0.0}.relaxes_at_once()));
}

}  // namespace wavebuoy
