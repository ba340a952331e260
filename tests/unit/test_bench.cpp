// The prototype bench (docs/model.md §7): rectifier, relay policies, energy balance, the two
// schemes, invariants of the clutch, the free spin-down, the tension-record input and the shape of
// the paper's Figure 5.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/run/bench.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy {
namespace {

// Defaults (Table 1's generator, a = 0.10 m, f = 0.3 Hz) plus overrides.
Config bench_config(const std::vector<std::string>& overrides = {}) {
  ConfigBuilder b;
  for (const auto& o : overrides) b.apply_override(o);
  return b.build();
}

// A light drivetrain whose free shaft spins down slowly: the clutch releases before the end of
// each stroke (with Table 1's start torque the shaft is dragged to rest at every stroke end).
std::vector<std::string> light(std::vector<std::string> extra = {}) {
  std::vector<std::string> v = {"generator.start_torque=0.05", "pto.friction=0.01",
                                "generator.back_torque=0.5", "generator.power_constant=200"};
  v.insert(v.end(), extra.begin(), extra.end());
  return v;
}

Result run(const Config& c, double output_dt = 0.005) {
  Config x = c;
  x.sim.output_dt = output_dt;
  BenchOptions o;
  o.record_timeseries = true;
  return run_bench(x, o);
}

double drive_speed(const Config& c, double zdot) {
  const double G = transmission(c.pto.chain_ratio, c.pto.gear_ratio, c.pto.sprocket_radius);
  return c.bench.rectifier == Rectifier::both ? G * std::abs(zdot) : G * std::max(zdot, 0.0);
}

std::uint64_t events(const Summary& s, EventKind k) {
  return s.events[static_cast<std::size_t>(k)];
}

// docs/model.md §4 on the bench: the clutch only pulls, the shaft never turns backwards, and while
// coupled omega = u(t).
void expect_invariants(const Result& r, const Config& c) {
  ASSERT_GT(r.series.size(), 100u);
  const double T0 = c.pto.spool_tension;
  for (std::size_t i = 0; i < r.series.size(); ++i) {
    ASSERT_GE(r.series.tension[i], T0 - 1e-9 * T0) << "t = " << r.series.t[i];
    ASSERT_GE(r.series.omega[i], 0.0) << "t = " << r.series.t[i];
    if (r.series.mode[i] == Mode::coupled) {
      const double u = drive_speed(c, r.series.zdot[i]);
      ASSERT_NEAR(r.series.omega[i], u, 1e-9 * (1.0 + u)) << "t = " << r.series.t[i];
    }
    ASSERT_EQ(r.series.eta[i], 0.0);
    ASSERT_NE(r.series.mode[i], Mode::stuck);
  }
}

TEST(Bench, BothRectifierDrivesBothStrokes) {
  const Config c = bench_config(light());
  const Result r = run(c);
  const double cycles = c.sim.duration * c.bench.frequency;  // 18
  const double per_cycle = static_cast<double>(events(r.summary, EventKind::engage)) / cycles;
  EXPECT_NEAR(per_cycle, 2.0, 0.15);
  EXPECT_GT(events(r.summary, EventKind::release), 30u);
  bool coupled_down = false;
  for (std::size_t i = 0; i < r.series.size(); ++i) {
    if (r.series.mode[i] == Mode::coupled && r.series.zdot[i] < -0.01) coupled_down = true;
  }
  EXPECT_TRUE(coupled_down);
  expect_invariants(r, c);
}

TEST(Bench, SingleRectifierDrivesTheUpStrokeOnly) {
  const Config c = bench_config(light({"bench.rectifier=single"}));
  const Result r = run(c);
  const double cycles = c.sim.duration * c.bench.frequency;
  const double per_cycle = static_cast<double>(events(r.summary, EventKind::engage)) / cycles;
  EXPECT_NEAR(per_cycle, 1.0, 0.1);
  std::size_t coupled = 0;
  for (std::size_t i = 0; i < r.series.size(); ++i) {
    if (r.series.mode[i] != Mode::coupled) continue;
    ++coupled;
    ASSERT_GE(r.series.zdot[i], -1e-12) << "coupled on the down-stroke at t = " << r.series.t[i];
  }
  EXPECT_GT(coupled, 100u);
  expect_invariants(r, c);
  // Half the drive: less power than with both clutches.
  EXPECT_LT(r.summary.mean_electrical_power_w,
            0.7 * run(bench_config(light())).summary.mean_electrical_power_w);
}

TEST(Bench, EnergyBalanceClosesForEveryRectifierAndPolicy) {
  for (const char* rect : {"both", "single"}) {
    for (const char* policy : {"threshold", "threshold_upstroke", "always"}) {
      for (bool heavy : {false, true}) {
        std::vector<std::string> o = {std::string("bench.rectifier=") + rect,
                                      std::string("control.policy=") + policy,
                                      "control.threshold_rpm=20", "control.hysteresis_rpm=5"};
        const Config c = bench_config(heavy ? o : light(o));
        const Summary s = run_bench(c).summary;
        SCOPED_TRACE(std::string(rect) + " " + policy + (heavy ? " heavy" : " light"));
        EXPECT_LT(std::abs(s.energy.residual), 1e-6);
        EXPECT_GT(s.absorbed_energy_j, 0.0);
        EXPECT_GT(s.mean_electrical_power_w, 0.0);
        EXPECT_GT(s.energy.generator_j, 0.0);
      }
    }
  }
}

TEST(Bench, Rk4ConvergesToTheAdaptiveScheme) {
  for (const char* rect : {"both", "single"}) {
    for (bool heavy : {false, true}) {
      std::vector<std::string> o = {std::string("bench.rectifier=") + rect,
                                    "control.threshold_rpm=20", "control.hysteresis_rpm=5",
                                    "control.policy=threshold_upstroke"};
      Config c = bench_config(heavy ? o : light(o));
      const double ref = run_bench(c).summary.mean_electrical_power_w;
      c.sim.scheme = Scheme::rk4;
      c.sim.dt = 0.001;
      const Result r = run(c);
      SCOPED_TRACE(std::string(rect) + (heavy ? " heavy" : " light"));
      EXPECT_NEAR(r.summary.mean_electrical_power_w / ref, 1.0, 1e-3);
      expect_invariants(r, c);
    }
  }
}

TEST(Bench, InvariantsOfTheAdaptiveScheme) {
  for (const char* rect : {"both", "single"}) {
    for (bool heavy : {false, true}) {
      const std::vector<std::string> o = {std::string("bench.rectifier=") + rect};
      const Config c = bench_config(heavy ? o : light(o));
      SCOPED_TRACE(std::string(rect) + (heavy ? " heavy" : " light"));
      expect_invariants(run(c, 0.001), c);
    }
  }
}

TEST(Bench, UpstrokePolicyNeverLoadsTheDownStroke) {
  const Config c =
      bench_config(light({"control.policy=threshold_upstroke", "control.threshold_rpm=20"}));
  const Result r = run(c, 0.001);
  std::size_t loaded = 0;
  for (std::size_t i = 0; i < r.series.size(); ++i) {
    if (r.series.load[i] == 0.0) continue;
    ++loaded;
    ASSERT_GE(r.series.zdot[i], -1e-12) << "load on while z' < 0 at t = " << r.series.t[i];
    ASSERT_GE(r.series.rpm[i], 20.0 - 1e-6);
  }
  EXPECT_GT(loaded, 100u);
  // The plain threshold policy does load the down-stroke of the same run.
  Config t = c;
  t.control.policy = LoadPolicy::threshold;
  const Result rt = run(t, 0.001);
  bool down = false;
  for (std::size_t i = 0; i < rt.series.size(); ++i) {
    if (rt.series.load[i] > 0.0 && rt.series.zdot[i] < -0.01) down = true;
  }
  EXPECT_TRUE(down);
  EXPECT_LT(r.summary.loaded_fraction, rt.summary.loaded_fraction);
}

TEST(Bench, AlwaysPolicyKeepsTheLoadOn) {
  const Config c = bench_config(light({"control.policy=always", "control.threshold_rpm=500"}));
  const Result r = run(c);
  EXPECT_NEAR(r.summary.loaded_fraction, 1.0, 1e-12);
  EXPECT_EQ(events(r.summary, EventKind::load_off), 0u);
  for (double load : r.series.load) ASSERT_EQ(load, 1.0);
  // The threshold of 500 RPM is never reached: with the plain threshold the load stays off.
  Config t = c;
  t.control.policy = LoadPolicy::threshold;
  EXPECT_EQ(run_bench(t).summary.loaded_fraction, 0.0);
}

// A free, unloaded shaft: I w' = -(beta w + T_start), so
// w(t) = (w0 + T_start/beta) exp(-beta (t - t0) / I) - T_start / beta.
TEST(Bench, FreeSpinDownMatchesTheAnalyticSolution) {
  const Config c =
      bench_config({"generator.back_torque=1e-9", "generator.power_constant=1e11",
                    "generator.start_torque=0.2", "pto.friction=0.05", "bench.rectifier=single"});
  const Result r = run(c, 0.001);
  const double I = c.pto.inertia, beta = c.pto.friction, Ts = c.generator.start_torque;
  std::size_t checked = 0;
  double worst = 0.0;
  for (std::size_t i = 1; i < r.series.size(); ++i) {
    if (!(r.series.mode[i - 1] == Mode::coupled && r.series.mode[i] == Mode::free)) continue;
    const double t0 = r.series.t[i], w0 = r.series.omega[i];
    for (std::size_t k = i + 1; k < r.series.size() && r.series.mode[k] == Mode::free; ++k) {
      if (r.series.omega[k] <= 0.0) break;
      const double dt = r.series.t[k] - t0;
      const double w = (w0 + Ts / beta) * std::exp(-beta * dt / I) - Ts / beta;
      worst = std::max(worst, std::abs(r.series.omega[k] - w) / (1.0 + w));
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000u);
  EXPECT_LT(worst, 1e-6);
}

// ---------------------------------------------------------------------------------------------
// Tension input

TEST(Bench, TensionRecordReproducesTheRun) {
  for (bool heavy : {true, false}) {
    const std::vector<std::string> o = {"bench.rectifier=single"};
    const Config c = bench_config(heavy ? std::vector<std::string>{} : light(o));
    Config cw = c;
    cw.sim.average_start = 10.0;
    const Result r = run(cw, 0.001);
    TensionRecord rec{r.series.t, r.series.tension};
    BenchOptions opt;
    opt.tension_input = &rec;
    opt.record_timeseries = true;
    Config ct = c;
    ct.sim.output_dt = 0.01;
    // The record cannot carry the chain's impulse at t = 0 (the platform starts at full speed),
    // so the shaft starts from rest and lags for a few cycles: compare after that transient.
    ct.sim.average_start = 10.0;
    const Result rt = run_bench(ct, opt);
    SCOPED_TRACE(heavy ? "heavy, both" : "light, single");
    EXPECT_NEAR(rt.summary.mean_rpm / r.summary.mean_rpm, 1.0, 0.01);
    EXPECT_NEAR(rt.summary.mean_tension_n / r.summary.mean_tension_n, 1.0, 1e-3);
    EXPECT_LT(std::abs(rt.summary.energy.residual), 1e-6);
    for (std::size_t i = 0; i < rt.series.size(); ++i) ASSERT_GE(rt.series.omega[i], 0.0);
  }
}

TEST(Bench, TensionRecordClipsTheDuration) {
  TensionRecord rec{{0.0, 1.0, 2.0, 5.0}, {100.0, 900.0, 100.0, 100.0}};
  BenchOptions opt;
  opt.tension_input = &rec;
  const Summary s = run_bench(bench_config(), opt).summary;
  EXPECT_EQ(s.window_end_s, 5.0);
  EXPECT_GT(s.mean_rpm, 0.0);
  EXPECT_GE(events(s, EventKind::breakaway), 1u);
  EXPECT_LT(std::abs(s.energy.residual), 1e-6);
}

namespace fs = std::filesystem;

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("wavebuoy_test_bench_" + name);
  std::ofstream(p) << text;
  return p;
}

ConfigError csv_error(const std::string& name, const std::string& text) {
  const fs::path p = write_file(name, text);
  try {
    (void)read_tension_csv(p.string());
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for " << name;
  return ConfigError(SourceLocation{}, "", "");
}

TEST(Bench, ReadsATensionCsv) {
  const fs::path p = write_file("ok.csv", "mode,tension,t\nx,100,0\n\ny,250.5,0.5\r\nz,90,1.5\n");
  const TensionRecord rec = read_tension_csv(p.string());
  EXPECT_EQ(rec.t, (std::vector<double>{0.0, 0.5, 1.5}));
  EXPECT_EQ(rec.tension, (std::vector<double>{100.0, 250.5, 90.0}));
}

TEST(Bench, BadTensionCsvNamesTheLine) {
  ConfigError e = csv_error("nocol.csv", "t,force\n0,1\n1,2\n");
  EXPECT_EQ(e.where().line, 1);
  EXPECT_NE(std::string(e.what()).find("nocol.csv:1:"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("tension"), std::string::npos);

  e = csv_error("order.csv", "t,tension\n0,100\n1,200\n1,300\n");
  EXPECT_EQ(e.where().line, 4);
  EXPECT_NE(e.message().find("increasing"), std::string::npos) << e.message();

  e = csv_error("nan.csv", "t,tension\n0,100\n1,nan\n");
  EXPECT_EQ(e.where().line, 3);
  e = csv_error("text.csv", "t,tension\n0,100\n1,abc\n");
  EXPECT_EQ(e.where().line, 3);
  e = csv_error("short.csv", "t,tension\n0,100\n1\n");
  EXPECT_EQ(e.where().line, 3);
  e = csv_error("one.csv", "t,tension\n0,100\n");
  EXPECT_EQ(e.where().line, 2);
  EXPECT_NE(e.message().find("at least 2"), std::string::npos) << e.message();
  e = csv_error("empty.csv", "");
  EXPECT_EQ(e.where().line, 1);

  EXPECT_THROW((void)read_tension_csv("/nonexistent_dir/none.csv"), ConfigError);
}

// ---------------------------------------------------------------------------------------------
// Configuration

TEST(Bench, TimeStepIsCheckedAgainstTheBenchPeriod) {
  Config c = bench_config({"bench.frequency=0.5"});
  c.sim.dt = 0.25;  // a tenth of the wave period is 0.5 s, of the bench period 0.2 s
  try {
    (void)run_bench(c);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "sim.dt");
    EXPECT_NE(e.message().find("bench period"), std::string::npos) << e.message();
  }
}

TEST(Bench, SimulateRejectsTheBenchPolicies) {
  for (const char* p : {"threshold_upstroke", "always"}) {
    const Config c = bench_config({std::string("control.policy=") + p});
    try {
      (void)simulate(c);
      FAIL() << "no ConfigError";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), "control.policy");
      EXPECT_NE(e.message().find("only available in bench mode"), std::string::npos);
    }
  }
}

TEST(Bench, JsonAndText) {
  const Config c = bench_config(light({"control.policy=always", "bench.rectifier=single"}));
  const Summary s = run_bench(c).summary;
  const nlohmann::json j = bench_summary_to_json(s, c);
  for (const char* key :
       {"mean_electrical_power_w", "mean_generator_input_w", "absorbed_energy_j", "peak_tension_n",
        "mean_tension_n", "mean_rpm", "peak_rpm", "coupled_fraction", "loaded_fraction",
        "energy_balance_residual", "energy_balance", "events", "steps", "rhs_evaluations", "scheme",
        "generator_efficiency", "window_s", "config", "version"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["bench"]["amplitude_m"], 0.1);
  EXPECT_EQ(j["bench"]["frequency_hz"], 0.3);
  EXPECT_EQ(j["bench"]["rectifier"], "single");
  EXPECT_EQ(j["bench"]["policy"], "always");
  EXPECT_EQ(j["config"]["bench"]["rectifier"], "single");
  EXPECT_EQ(j["mean_electrical_power_w"], s.mean_electrical_power_w);
  const std::string text = bench_summary_to_text(s, c);
  for (const char* part : {"mean electrical power", "shaft speed", "energy-balance residual",
                           "rectifier single", "relay always"}) {
    EXPECT_NE(text.find(part), std::string::npos) << part << "\n" << text;
  }
  // Deterministic.
  EXPECT_EQ(bench_summary_to_json(run_bench(c).summary, c), j);
}

// ---------------------------------------------------------------------------------------------
// The paper's Figure 5: on the prototype (relay by RPM and platform position, one clutch) the
// RPM rises fast while the chain drives the shaft and decays slowly once it runs free, unloaded.
// The prototype's r, GR and generator constants are not given (docs/model.md §7); a light generator
// and drivetrain friction (C_gen = 0.1 N m s: ~40 W at 190 RPM, the measured order of 113 W) with
// GR = 1.5 (peak drive speed 216 RPM, above L = 150 RPM) stand in for the calibrated values.
TEST(Bench, Figure5Shape) {
  const Config c = bench_config(
      {"bench.amplitude=0.10", "bench.frequency=0.3", "pto.inertia=0.10", "pto.chain_ratio=4",
       "pto.gear_ratio=1.5", "generator.start_torque=0.05", "pto.friction=0.01",
       "generator.back_torque=0.1", "generator.power_constant=1000",
       "control.policy=threshold_upstroke", "control.threshold_rpm=150", "bench.rectifier=single"});
  const Result r = run(c, 0.001);
  const double t_from = c.sim.duration - 4.0 / c.bench.frequency;  // the last 4 cycles
  double rise = 0.0, rise_time = 0.0, decay = 0.0, decay_time = 0.0;
  for (std::size_t i = 1; i < r.series.size(); ++i) {
    if (r.series.t[i - 1] < t_from) continue;
    if (r.series.mode[i] != r.series.mode[i - 1] || r.series.load[i] != r.series.load[i - 1]) {
      continue;  // a switching instant inside the interval
    }
    const double dt = r.series.t[i] - r.series.t[i - 1];
    const double d = r.series.rpm[i] - r.series.rpm[i - 1];
    if (r.series.mode[i] == Mode::coupled) {
      rise += d;
      rise_time += dt;
    } else if (r.series.load[i] == 0.0 && r.series.omega[i] > 0.0) {
      decay += d;
      decay_time += dt;
    }
  }
  ASSERT_GT(rise_time, 0.5);
  ASSERT_GT(decay_time, 0.5);
  const double rise_rate = rise / rise_time, decay_rate = decay / decay_time;
  EXPECT_GT(rise_rate, 0.0);
  EXPECT_LT(decay_rate, 0.0);
  EXPECT_GT(rise_rate, 3.0 * std::abs(decay_rate))
      << "rise " << rise_rate << " RPM/s, decay " << decay_rate << " RPM/s";
  EXPECT_GT(r.summary.loaded_fraction, 0.0);  // the relay does switch the load on
  EXPECT_GT(r.summary.peak_rpm, 150.0);
}

}  // namespace
}  // namespace wavebuoy
