// End-to-end properties of one run (docs/model.md §4–§6): start state, invariants of the switching
// logic, determinism, the averaging window, physical bounds (§9) and error reporting.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/model/buoy_system.hpp"
#include "wavebuoy/model/integrate.hpp"
#include "wavebuoy/run/batch.hpp"
#include "wavebuoy/run/bench.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/run/simulate.hpp"
#include "wavebuoy/run/summary.hpp"

namespace wavebuoy {
namespace {

Config table1(Scheme scheme = Scheme::adaptive) {
  Config c = ConfigBuilder{}.build();
  c.sim.scheme = scheme;
  return c;
}

Result run(const Config& c) {
  RunOptions o;
  o.record_timeseries = true;
  return simulate(c, o);
}

// The adaptive step's rotation (BuoySystem::wave_at after prepare_step): the series to d^15 / d^16
// is within two ulps of the library's sine and cosine over its whole range.
TEST(WaveRotation, SmallAngleSinCosMatchesLibm) {
  auto ulp = [](double x) {
    return std::nextafter(std::abs(x), std::numeric_limits<double>::infinity()) - std::abs(x);
  };
  for (int i = -5000; i <= 5000; ++i) {
    const double d = 0.5 * i / 5000.0;
    const detail::SinCos r = detail::small_angle_sincos(d);
    EXPECT_LE(std::abs(r.s - std::sin(d)), 2.0 * ulp(std::sin(d))) << d;
    EXPECT_LE(std::abs(r.c - std::cos(d)), 2.0 * ulp(std::cos(d))) << d;
  }
}

// With a step base (prepare_step), the wave at times within the step comes from the rotation; it
// agrees with the exact sine to rounding, for the regular wave and an irregular sea, and falls back
// to the sine beyond half a radian of phase.
TEST(WaveRotation, ElevationWithinAStepMatchesTheSine) {
  Config irregular = table1();
  irregular.wave.type = WaveType::jonswap;
  irregular.wave.hs = 1.5;
  irregular.wave.tp = 6.0;
  irregular.wave.components = 50;
  for (const Config& c : {table1(), irregular}) {
    const BuoyParams p = buoy_params(c);
    BuoySystem exact(p), rotated(p);
    for (const double t0 : {0.0, 3.7, 59.2}) {
      rotated.prepare_step(t0);
      for (const double dt : {0.0, 1e-3, 0.01, 0.05, 0.1, 0.25, 2.0}) {
        const double t = t0 + dt;
        double expect = 0.0;
        for (const auto& w : p.sea.components)
          expect += w.amplitude * std::sin(w.omega * t + w.phase);
        // z far below the surface: eta is all that is compared
        const double a = exact.forces(t, -5.0, 0.0).eta, b = rotated.forces(t, -5.0, 0.0).eta;
        EXPECT_NEAR(a, expect, 1e-14) << t;
        EXPECT_NEAR(b, expect, 1e-14) << t;
      }
    }
  }
}

TEST(Simulate, StartsStuckAtStaticEquilibrium) {
  const Result r = run(table1());
  ASSERT_GT(r.series.size(), 10u);
  EXPECT_NEAR(r.summary.z_equilibrium_m, 0.0653, 1e-4);
  EXPECT_DOUBLE_EQ(r.series.z[0], r.summary.z_equilibrium_m);
  EXPECT_EQ(r.series.zdot[0], 0.0);
  EXPECT_EQ(r.series.omega[0], 0.0);
  EXPECT_EQ(r.series.mode[0], Mode::stuck);
  // At rest in still water the cable carries the spool tension plus the (zero) net force.
  EXPECT_NEAR(r.series.tension[0], 100.0, 1e-6);
}

// docs/model.md §4: the clutch only pulls (T >= T0), the shaft never turns backwards, and while
// coupled omega = G z'.
void expect_invariants(const Result& r, const Config& c) {
  const double G = c.pto.chain_ratio * c.pto.gear_ratio / c.pto.sprocket_radius;
  for (std::size_t i = 0; i < r.series.size(); ++i) {
    const double T = r.series.tension[i];
    ASSERT_GE(T - c.pto.spool_tension, -1e-6 * c.pto.spool_tension - 1e-9)
        << "negative clutch force at t = " << r.series.t[i];
    ASSERT_GE(r.series.omega[i], 0.0) << "t = " << r.series.t[i];
    if (r.series.mode[i] == Mode::coupled || r.series.mode[i] == Mode::sliding) {
      ASSERT_NEAR(r.series.omega[i], G * r.series.zdot[i], 1e-9 * (1.0 + r.series.omega[i]));
      ASSERT_GE(r.series.zdot[i], 0.0);
    }
    if (r.series.mode[i] == Mode::stuck) {
      ASSERT_EQ(r.series.zdot[i], 0.0);
      ASSERT_EQ(r.series.omega[i], 0.0);
    }
    ASSERT_GE(r.series.load[i], 0.0);
    ASSERT_LE(r.series.load[i], 1.0);
  }
}

TEST(Simulate, ClutchNeverPushesAndShaftNeverReverses) {
  for (Scheme scheme : {Scheme::adaptive, Scheme::rk4}) {
    for (double L : {0.0, 120.0}) {
      for (double start : {5.0, 40.0}) {
        Config c = table1(scheme);
        c.control.threshold_rpm = L;
        c.generator.start_torque = start;
        c.pto.inertia = 0.25;
        c.pto.gear_ratio = 2.0;
        c.sim.output_dt = 0.005;
        SCOPED_TRACE(testing::Message() << "scheme " << static_cast<int>(scheme) << " L " << L
                                        << " T_start " << start);
        expect_invariants(run(c), c);
      }
    }
  }
}

TEST(Simulate, IdenticalResultsOnRepeatedRuns) {
  for (Scheme scheme : {Scheme::adaptive, Scheme::rk4}) {
    Config c = table1(scheme);
    c.control.threshold_rpm = 150.0;
    const Result a = run(c), b = run(c);
    EXPECT_EQ(summary_to_json(a.summary, c).dump(), summary_to_json(b.summary, c).dump());
    EXPECT_EQ(a.series.rpm, b.series.rpm);
    EXPECT_EQ(a.series.tension, b.series.tension);
  }
}

TEST(Simulate, PhysicalBoundsOfTable1) {
  const Config c = table1();
  const PhysicalBounds b = regular_wave_bounds(c);
  // docs/model.md §9: J = rho g^2 H^2 T / (32 pi), Budal pi rho g H V / (4 T) ~ 1.61 kW.
  const double pi = 3.14159265358979323846;
  EXPECT_NEAR(b.energy_flux_w_per_m, 997.0 * 9.81 * 9.81 * 4.0 * 5.0 / (32.0 * pi), 1e-9);
  EXPECT_NEAR(b.budal_bound_w, 1608.8, 0.5);
  EXPECT_NEAR(b.wavelength_m, 2.0 * pi * 9.81 / std::pow(2.0 * pi * 0.2, 2), 1e-9);
  const Result r = simulate(c);
  EXPECT_GT(r.summary.mean_absorbed_power_w, 0.0);
  EXPECT_LT(r.summary.mean_absorbed_power_w, b.budal_bound_w);
  EXPECT_NEAR(r.summary.absorbed_to_budal, r.summary.mean_absorbed_power_w / b.budal_bound_w,
              1e-12);
  // Generator output / input = (60/2pi)^2 / (K_P C_gen) whenever power flows (docs/model.md §4).
  const double ratio = std::pow(60.0 / (2.0 * pi), 2) / (16.6 * 6.36);
  EXPECT_NEAR(r.summary.mean_electrical_power_w / r.summary.mean_generator_input_w, ratio, 1e-12);
}

TEST(Simulate, SummaryFiguresAreConsistent) {
  const Config c = table1();
  const Result r = run(c);
  const Summary& s = r.summary;
  EXPECT_NEAR(s.mean_electrical_power_w * 60.0, s.electrical_energy_j,
              1e-9 * s.electrical_energy_j);
  EXPECT_NEAR(s.mean_absorbed_power_w * 60.0, s.absorbed_energy_j, 1e-9 * s.absorbed_energy_j);
  EXPECT_GE(s.peak_tension_n, s.mean_tension_n);
  EXPECT_GE(s.peak_rpm, s.mean_rpm);
  double max_rpm = 0.0, max_t = 0.0;
  for (std::size_t i = 0; i < r.series.size(); ++i) {
    max_rpm = std::max(max_rpm, r.series.rpm[i]);
    max_t = std::max(max_t, r.series.tension[i]);
  }
  // The peaks are located at least as high as any sample, and not far above.
  EXPECT_GE(s.peak_rpm, max_rpm - 1e-9);
  EXPECT_LT(s.peak_rpm, max_rpm * 1.01);
  EXPECT_GE(s.peak_tension_n, max_t - 1e-6);
  EXPECT_LT(s.peak_tension_n, max_t * 1.02);
  EXPECT_GT(s.coupled_fraction, 0.0);
  EXPECT_LE(s.coupled_fraction + s.stuck_fraction, 1.0 + 1e-12);
  EXPECT_NEAR(s.loaded_fraction, 1.0, 1e-12);  // L = 0: load always on
  EXPECT_EQ(s.sliding_fraction, 0.0);
}

TEST(Simulate, AveragingWindow) {
  Config c = table1();
  const Result full = simulate(c);
  c.sim.average_start = 20.0;
  c.sim.average_end = 50.0;
  const Result part = simulate(c);
  EXPECT_EQ(part.summary.window_start_s, 20.0);
  EXPECT_EQ(part.summary.window_end_s, 50.0);
  EXPECT_NE(part.summary.mean_electrical_power_w, full.summary.mean_electrical_power_w);
  // Energies are additive over windows: [0,20] + [20,50] + [50,60] = [0,60].
  double sum = part.summary.electrical_energy_j;
  for (auto [a, b] : {std::pair{0.0, 20.0}, std::pair{50.0, 60.0}}) {
    c.sim.average_start = a;
    c.sim.average_end = b;
    sum += simulate(c).summary.electrical_energy_j;
  }
  EXPECT_NEAR(sum, full.summary.electrical_energy_j, 1e-6 * full.summary.electrical_energy_j);
  EXPECT_LT(std::abs(part.summary.energy.residual), 1e-6);
}

TEST(Simulate, ThresholdSlidesAndHysteresisChatters) {
  Config c = table1();
  c.control.threshold_rpm = 100.0;
  const Result slide = simulate(c);
  EXPECT_GT(slide.summary.sliding_fraction, 0.0);
  EXPECT_GT(slide.summary.events[static_cast<std::size_t>(EventKind::slide_enter)], 0u);
  EXPECT_LT(slide.summary.loaded_fraction, 1.0);
  c.control.hysteresis_rpm = 10.0;
  const Result hyst = simulate(c);
  EXPECT_EQ(hyst.summary.sliding_fraction, 0.0);
  EXPECT_GT(hyst.summary.events[static_cast<std::size_t>(EventKind::load_on)], 0u);
  EXPECT_GT(hyst.summary.events[static_cast<std::size_t>(EventKind::load_off)], 0u);
}

TEST(Simulate, RuntimeOptionsChangeTheAnswerSensibly) {
  const double base = simulate(table1()).summary.mean_electrical_power_w;
  Config c = table1();
  c.wave.ramp = 10.0;  // a ramp delays the build-up: less energy in 60 s
  EXPECT_LT(simulate(c).summary.mean_electrical_power_w, base);
  c = table1();
  c.wave.depth = 1000.0;  // practically deep
  EXPECT_NEAR(simulate(c).summary.mean_electrical_power_w, base, 1e-6 * base);
  c.wave.depth = 6.0;  // finite depth changes the kinematics
  EXPECT_NE(simulate(c).summary.mean_electrical_power_w, base);
  c = table1();
  c.hydro.drag_model = DragModel::relative;
  EXPECT_NE(simulate(c).summary.mean_electrical_power_w, base);
  c = table1();
  c.hydro.froude_krylov = false;
  EXPECT_NE(simulate(c).summary.mean_electrical_power_w, base);
}

TEST(Simulate, NonFiniteStateIsReportedWithTimeAndState) {
  BuoySystem sys(buoy_params(table1()));
  BuoyState x = sys.initial_state();
  x[sx::v] = std::nan("");
  try {
    sys.check(12.5, x);
    FAIL() << "no NumericalError";
  } catch (const NumericalError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.time(), 12.5);
    EXPECT_NE(what.find("t = 12.5"), std::string::npos) << what;
    EXPECT_NE(what.find("z' = nan"), std::string::npos) << what;
    EXPECT_NE(what.find("mode = stuck"), std::string::npos) << what;
  }
  x[sx::v] = 0.0;
  x[sx::w] = 1e9;
  EXPECT_THROW(sys.check(1.0, x), NumericalError);
}

TEST(Simulate, JsonSummaryHasTheDocumentedKeys) {
  const Config c = table1();
  const nlohmann::json j = summary_to_json(simulate(c).summary, c);
  for (const char* key :
       {"mean_electrical_power_w", "mean_generator_input_w", "absorbed_energy_j", "peak_tension_n",
        "mean_tension_n", "mean_rpm", "peak_rpm", "coupled_fraction", "loaded_fraction",
        "sliding_fraction", "energy_balance_residual", "z_equilibrium_m", "budal_bound_w", "config",
        "version"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["config"]["pto"]["gear_ratio"], 1.0);
  EXPECT_EQ(j["config"]["sim"]["scheme"], "adaptive");
}

// ---------------------------------------------------------------------------------------------
// Reliability (README "Reliability"): no non-finite result with success, degenerate inputs
// refused, bounded time and memory.

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

ConfigError config_error(const std::vector<std::string>& overrides) {
  ConfigBuilder b;
  for (const auto& o : overrides) b.apply_override(o);
  try {
    (void)b.build();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError";
  return ConfigError(SourceLocation{}, "", "");
}

// Every run ends with check_summary_finite: a configuration that bypasses validation (filled in
// code) and gives an infinite power fails with the outputs, the time and the state named.
TEST(Reliability, NonFiniteResultIsANumericalError) {
  for (Scheme scheme : {Scheme::adaptive, Scheme::rk4}) {
    Config c = table1(scheme);
    c.sim.duration = 10.0;
    c.generator.power_constant = 1e-320;
    try {
      (void)simulate(c);
      FAIL() << "no NumericalError";
    } catch (const NumericalError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.time(), 10.0);
      EXPECT_NE(what.find("mean_electrical_power_w = inf"), std::string::npos) << what;
      EXPECT_NE(what.find("generator_efficiency = inf"), std::string::npos) << what;
      EXPECT_NE(what.find("t = 10 s"), std::string::npos) << what;
      EXPECT_NE(what.find("mode = "), std::string::npos) << what;
    }
    // The SIMD batch finishes its summaries itself: the same check.
    const std::vector<Config> cs(5, c);
    EXPECT_THROW((void)simulate_summaries(cs), NumericalError);
  }
  Config b = ConfigBuilder{}.build();
  b.sim.duration = 10.0;
  b.generator.power_constant = 1e-320;
  EXPECT_NE(error_of([&] { (void)run_bench(b); }).find("non-finite result"), std::string::npos);
  Summary s;
  s.peak_rpm = std::nan("");
  EXPECT_NE(error_of([&] {
              check_summary_finite(s, 3.0, [] { return std::string("z = 0 m"); });
            }).find("peak_rpm = nan"),
            std::string::npos);
}

// Validation refuses finite values that make the model degenerate, naming the key.
TEST(Reliability, DegenerateInputsAreRefusedNamingTheKey) {
  EXPECT_EQ(config_error({"generator.power_constant=1e-320"}).key(), "generator.power_constant");
  EXPECT_EQ(config_error({"pto.friction=1e-310"}).key(), "pto.friction");  // any key: subnormal
  EXPECT_EQ(config_error({"wave.frequency=1e-300"}).key(), "wave.frequency");
  // Eq. 10's efficiency (60/2 pi)^2/(K_P C_gen) above 1: more electrical output than input.
  const ConfigError e = config_error({"generator.back_torque=0"});
  EXPECT_EQ(e.key(), "generator.back_torque");
  EXPECT_NE(e.message().find("efficiency"), std::string::npos) << e.message();
  EXPECT_EQ(config_error({"generator.power_constant=10"}).key(), "generator.back_torque");
  EXPECT_NO_THROW((void)ConfigBuilder{}.build());
  const Summary s = simulate(table1()).summary;
  EXPECT_NEAR(s.generator_efficiency, 0.8637, 1e-4);
  EXPECT_NEAR(s.electrical_energy_j / s.energy.generator_j, s.generator_efficiency, 1e-12);
  const nlohmann::json j = summary_to_json(s, table1());
  EXPECT_EQ(j.at("generator_efficiency"), s.generator_efficiency);
  EXPECT_EQ(find_summary_output("generator_efficiency"), nullptr);  // not a sweep column
}

// The adaptive scheme gives up (step budget, step-size floor) instead of running for ever.
TEST(Reliability, AdaptiveSchemeGivesUpWithinItsBudget) {
  for (const char* o : {"buoy.mass=1e-9", "pto.friction=1e12"}) {
    ConfigBuilder b;
    b.apply_override(o);
    const std::string what = error_of([&] { (void)simulate(b.build()); });
    EXPECT_NE(what.find("the adaptive scheme gives up at t = "), std::string::npos) << o << what;
    EXPECT_NE(what.find("step size"), std::string::npos) << what;
  }
}

// Issue #23 §3: the step count of either scheme is bounded before the run: a fixed step of
// 1e-300 s (it ran for ever: the step count overflowed) and a max_step of 1e-12 s (the adaptive
// budget grew with 1/max_step) are refused, naming the key; the integrator itself refuses a
// fixed grid beyond the budget.
TEST(Reliability, StepCountIsBoundedForEitherScheme) {
  EXPECT_EQ(config_error({"sim.scheme=rk4", "sim.dt=1e-300"}).key(), "sim.dt");
  EXPECT_EQ(config_error({"sim.scheme=rk4", "sim.dt=1e-7", "sim.duration=60"}).key(), "sim.dt");
  EXPECT_EQ(config_error({"sim.max_step=1e-12"}).key(), "sim.max_step");
  EXPECT_NE(config_error({"sim.max_step=1e-12"}).message().find("step budget"), std::string::npos);
  IntegrationOptions o;
  o.t1 = 60.0;
  o.dt = 1e-300;
  EXPECT_THROW((void)detail::FixedGrid(o), ConfigError);
  o.dt = 0.02;
  EXPECT_EQ(detail::FixedGrid(o).n, 3000u);
}

// A time series above its memory budget is refused before the run, with the size it needs.
TEST(Reliability, TimeSeriesAboveItsBudgetIsRefused) {
  Config c = table1();
  c.sim.output_dt = 1e-9;
  try {
    (void)run(c);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "sim.output_dt");
    EXPECT_NE(e.message().find("GiB"), std::string::npos) << e.message();
  }
  c.sim.output_dt = 0.0;
  EXPECT_NO_THROW((void)run(c));
  // A run of the Cummins dynamics records two more columns, and its budget counts them: an
  // interval that the paper's nine columns would fit is refused.
  c.hydro.radiation = Radiation::hulme;
  const double fits_nine = TimeSeries::memory_budget_bytes /
                           static_cast<double>(TimeSeries::bytes_per_sample + sizeof(double));
  c.sim.output_dt = c.sim.duration / fits_nine;
  try {
    (void)run(c);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "sim.output_dt");
  }
}

// The runaway bound is relative to the body and the wave.
TEST(Reliability, RunawayBoundIsRelativeToTheBody) {
  ConfigBuilder b;
  b.apply_override("buoy.radius=2000");
  b.apply_override("sim.duration=5");
  EXPECT_NO_THROW((void)simulate(b.build()));
}

// A record sea gets the time-step rule of the synthesised seas, from its highest component.
TEST(Reliability, RecordSeaTimeStepRule) {
  const auto dir = std::filesystem::temp_directory_path() / "wavebuoy_test_record_dt";
  std::filesystem::create_directories(dir);
  const auto file = dir / "eta.csv";
  {
    std::ofstream out(file);
    out << "t,eta\n";
    for (int i = 0; i < 2000; ++i) {
      const double t = 0.01 * i;
      out << t << "," << 0.5 * std::sin(2.0 * 3.141592653589793 * 2.0 * t) << "\n";
    }
  }
  ConfigBuilder b;
  b.apply_override("wave.type=record");
  b.apply_override("wave.record_file=" + file.string());
  b.apply_override("sim.duration=5");
  b.apply_override("sim.dt=0.1");  // above a tenth of the 2 Hz component's period
  try {
    (void)simulate(b.build());
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "sim.dt");
    EXPECT_NE(e.message().find("record"), std::string::npos) << e.message();
  }
  // Measured records carry noise up to their Nyquist frequency: wave.f_max cuts it.
  b.apply_override("wave.f_max=3");
  b.apply_override("sim.dt=0.03");
  EXPECT_NO_THROW((void)simulate(b.build()));
}

}  // namespace
}  // namespace wavebuoy
