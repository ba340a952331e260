// The command-line program as a user runs it: exit codes, messages, JSON, files.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli_harness.hpp"
#include "wavebuoy/config/config.hpp"
#include "wavebuoy/io/files.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace {

namespace fs = std::filesystem;
using namespace wavebuoy_test;  // NOLINT(google-build-using-namespace): the test harness

TEST(Cli, SimulateDefaultsPrintsTheSummary) {
  const fs::path d = scratch("defaults");
  const CliRun r = wavebuoy_cli("simulate", d);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* part :
       {"mean electrical power", "mean generator input", "absorbed by drivetrain", "cable tension",
        "shaft speed", "time coupled", "loaded / sliding", "energy-balance residual", "Budal"}) {
    EXPECT_TRUE(contains(r.out, part)) << part << "\n" << r.out;
  }
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(Cli, JsonMatchesTheLibrary) {
  const fs::path d = scratch("json");
  const CliRun r = wavebuoy_cli(
      "simulate --json --set pto.gear_ratio=2.2 --set control.threshold_rpm=190 --scheme rk4", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  wavebuoy::ConfigBuilder b;
  b.apply_override("pto.gear_ratio=2.2");
  b.apply_override("control.threshold_rpm=190");
  b.apply_override("sim.scheme=rk4");
  const wavebuoy::Config c = b.build();
  const auto expected = wavebuoy::summary_to_json(wavebuoy::simulate(c).summary, c);
  EXPECT_EQ(j, expected);
  EXPECT_EQ(j["config"]["pto"]["gear_ratio"], 2.2);
}

TEST(Cli, TimeSeriesFile) {
  const fs::path d = scratch("timeseries");
  const CliRun r = wavebuoy_cli("simulate --duration 10 --output-dt 0.1 --timeseries ts.csv", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = slurp(d / "ts.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,eta,z,zdot,omega,rpm,tension,p_e,mode,load");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 101);
  EXPECT_EQ(file_count(d), 1u);  // no temporary left behind
}

TEST(Cli, UnknownKeyInFileSuggestsAndWritesNothing) {
  const fs::path d = scratch("unknown");
  std::ofstream(d / "case.toml") << "[pto]\ninertia = 0.2\ngear_ratoi = 2.0\n";
  const CliRun r = wavebuoy_cli("simulate --config case.toml --timeseries ts.csv --json", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "case.toml:3:")) << r.err;
  EXPECT_TRUE(contains(r.err, "pto.gear_ratio")) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(fs::exists(d / "ts.csv"));
}

TEST(Cli, OutOfRangeAndTypeErrorsExitTwo) {
  const fs::path d = scratch("range");
  std::ofstream(d / "heavy.toml") << "[buoy]\nmass = 900.0\n";
  CliRun r = wavebuoy_cli("simulate --config heavy.toml", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "heavy.toml:2:")) << r.err;
  EXPECT_TRUE(contains(r.err, "float")) << r.err;
  r = wavebuoy_cli("simulate --dt 1", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "tenth of the wave period")) << r.err;
  r = wavebuoy_cli("simulate --set buoy.radius=-1", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "--set buoy.radius=-1")) << r.err;
  r = wavebuoy_cli("simulate --set pto.gear_ratio=two", d);
  EXPECT_EQ(r.code, 2);
  r = wavebuoy_cli("simulate --no-such-flag", d);
  EXPECT_EQ(r.code, 2);
  r = wavebuoy_cli("simulate --timeseries /nonexistent_dir/x.csv --duration 1", d);
  EXPECT_EQ(r.code, 4);
  EXPECT_TRUE(contains(r.err, "/nonexistent_dir/x.csv")) << r.err;
}

TEST(Cli, RunawayStopsWithTimeAndState) {
  const fs::path d = scratch("runaway");
  // A 10 g buoy with a tiny flywheel is far too stiff for RK4 at dt = 0.02 s: it blows up.
  const CliRun r = wavebuoy_cli(
      "simulate --scheme rk4 --set buoy.mass=0.01 --set pto.spool_tension=0 "
      "--set pto.inertia=0.0001 --timeseries ts.csv",
      d);
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "at t = ")) << r.err;
  EXPECT_TRUE(contains(r.err, "z = ")) << r.err;
  EXPECT_TRUE(contains(r.err, "mode = ")) << r.err;
  EXPECT_FALSE(fs::exists(d / "ts.csv"));
}

TEST(Cli, ConfigPrintsACommentedFileThatRunsAsIs) {
  const fs::path d = scratch("config");
  const CliRun r = wavebuoy_cli("config", d);
  ASSERT_EQ(r.code, 0) << r.err;
  // Every key, except the circuit generator's (docs/model.md §15), written only for
  // generator.model = circuit.
  const CliRun rc = wavebuoy_cli("config --set generator.model=circuit --set generator.ke=2", d);
  ASSERT_EQ(rc.code, 0) << rc.err;
  // Likewise the compliant chain's (docs/model.md §16), written only for pto.chain_stiffness > 0.
  const CliRun rk = wavebuoy_cli("config --set pto.chain_stiffness=1000", d);
  ASSERT_EQ(rk.code, 0) << rk.err;
  // And the keys of docs/model.md §17's control policies, written only for such a policy.
  const CliRun rl = wavebuoy_cli("config --set control.policy=latch", d);
  ASSERT_EQ(rl.code, 0) << rl.err;
  for (const auto& spec : wavebuoy::config_schema()) {
    const std::string field = spec.key.substr(spec.key.find('.') + 1);
    const bool circuit_key =
        spec.key.rfind("generator.", 0) == 0 && spec.key != "generator.back_torque" &&
        spec.key != "generator.start_torque" && spec.key != "generator.power_constant";
    const bool chain_key = spec.key == "pto.chain_stiffness" || spec.key == "pto.chain_damping";
    const bool control_key = spec.key.rfind("control.", 0) == 0 &&
                             spec.key != "control.threshold_rpm" &&
                             spec.key != "control.hysteresis_rpm" && spec.key != "control.policy";
    // control.dt's name is sim.dt's too: this check by name cannot tell them apart.
    if (spec.key == "control.dt") continue;
    // docs/model.md §18: the hull's keys, written only for a shape that is not the sphere (checked
    // below); buoy.draft's name is not wave.depth's, so they can be told apart.
    const bool hull_key = spec.key == "buoy.shape" || spec.key == "buoy.height" ||
                          spec.key == "buoy.profile" || spec.key == "buoy.profile_file" ||
                          spec.key == "buoy.draft" || spec.key == "hydro.fk_pressure";
    if (hull_key) {
      EXPECT_FALSE(contains(r.out, "\n" + field + " = ")) << spec.key;
      continue;
    }
    const bool special = circuit_key || chain_key || control_key;
    EXPECT_EQ(contains(r.out, "\n" + field + " = "), !special) << spec.key;
    EXPECT_EQ(contains(rc.out, "\n" + field + " = "), !chain_key && !control_key) << spec.key;
    EXPECT_EQ(contains(rk.out, "\n" + field + " = "), !circuit_key && !control_key) << spec.key;
    EXPECT_EQ(contains(rl.out, "\n" + field + " = "), !circuit_key && !chain_key) << spec.key;
  }
  std::ofstream(d / "start.toml") << r.out;
  const CliRun a = wavebuoy_cli("simulate --json --config start.toml", d);
  const CliRun b = wavebuoy_cli("simulate --json", d);
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
}

// Issue #22: integer keys printed as integers, and a written file reads back to the same bytes.
TEST(Cli, ConfigWritesIntegerKeysAndReadsBackToTheSameBytes) {
  const fs::path d = scratch("config_integers");
  const std::vector<std::string> variants = {
      "", "--plain",
      "--set wave.type=jonswap --set wave.tp=8.5 --set wave.seed=42 --set wave.components=64 "
      "--set pto.inertia=0.3 --set generator.model=circuit --set generator.ke=2.5 "
      "--set pto.chain_stiffness=2e5"};
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const std::string a = std::vector<std::string>{"a0.toml", "a1.toml", "a2.toml"}.at(i);
    const std::string b = std::vector<std::string>{"b0.toml", "b1.toml", "b2.toml"}.at(i);
    CliRun r = wavebuoy_cli("config " + variants[i] + " -o " + a, d);
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string plain = i == 1 ? " --plain" : "";
    r = wavebuoy_cli("config --config " + a + plain + " -o " + b, d);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(slurp(d / b), slurp(d / a)) << variants[i];
    EXPECT_FALSE(contains(slurp(d / a), "seed = 0.0"));
  }
  const std::string text = slurp(d / "a2.toml");
  EXPECT_TRUE(contains(text, "\nseed = 42\n")) << text;
  EXPECT_TRUE(contains(text, "\ncomponents = 64\n")) << text;
  EXPECT_TRUE(contains(slurp(d / "a0.toml"), "\ncomponents = 200\n"));

  // A file written before integer keys were typed (seed = 0.0) still reads; 3.5 does not.
  std::ofstream(d / "old.toml") << "[wave]\nseed = 3.0\ncomponents = 200.0\n";
  CliRun r = wavebuoy_cli("config --config old.toml", d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "\nseed = 3\n")) << r.out;
  std::ofstream(d / "half.toml") << "[wave]\nseed = 3.5\n";
  r = wavebuoy_cli("config --config half.toml", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "half.toml:2:8: wave.seed must be a whole number")) << r.err;

  // The JSON summary's configuration holds integers.
  r = wavebuoy_cli("simulate --json --duration 5 --set wave.seed=7", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.at("config").at("wave").at("seed").is_number_integer()) << r.out;
  EXPECT_EQ(j.at("config").at("wave").at("seed"), 7);
  EXPECT_TRUE(j.at("config").at("wave").at("components").is_number_integer());
  EXPECT_TRUE(j.at("config").at("pto").at("inertia").is_number_float());
}

// A sweep over an integer key: whole values only, written as integers in the CSV and manifest.
TEST(Cli, SweepOverAnIntegerKey) {
  const fs::path d = scratch("sweep_integer");
  CliRun r = wavebuoy_cli(
      "sweep --vary wave.seed=0:2:1 --set wave.type=jonswap --set wave.tp=6 --set wave.hs=0.5 "
      "--set wave.components=20 --duration 10 --out s.csv",
      d);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = slurp(d / "s.csv");
  EXPECT_TRUE(contains(csv, "\n0,") && contains(csv, "\n1,") && contains(csv, "\n2,")) << csv;
  const nlohmann::json m = nlohmann::json::parse(slurp(d / "s.csv.json"));
  EXPECT_TRUE(m.at("base_config").at("wave").at("components").is_number_integer());
  EXPECT_EQ(m.at("base_config").at("wave").at("components"), 20);
  r = wavebuoy_cli("sweep --vary wave.seed=0:1:0.5 --out bad.csv", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "wave.seed = 0.5 must be a whole number")) << r.err;
  EXPECT_FALSE(fs::exists(d / "bad.csv"));
  r = wavebuoy_cli("optimize --param wave.seed=0:10", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "cannot optimize 'wave.seed': an integer key")) << r.err;
}

// Issue #22: the configuration reference as Markdown, generated from the schema.
TEST(Cli, ConfigMarkdownReference) {
  const fs::path d = scratch("config_markdown");
  const CliRun r = wavebuoy_cli("config --markdown", d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("# Configuration reference\n", 0), 0u) << r.out;
  for (const char* section :
       {"wave", "buoy", "water", "hydro", "pto", "generator", "control", "sim", "bench"}) {
    EXPECT_TRUE(contains(r.out, std::string("\n## [") + section + "]\n")) << section;
  }
  for (const auto& spec : wavebuoy::config_schema()) {
    EXPECT_TRUE(contains(r.out, "\n| `" + spec.key + "` | ")) << spec.key;
  }
  EXPECT_TRUE(contains(r.out,
                       "\n| `wave.components` | integer | `200` | - | a whole number >= 1, "
                       "at most 100000 | "))
      << r.out;
  EXPECT_TRUE(contains(r.out, "\n| `pto.gear_ratio` | float | `1.0` | - | > 0 | "));
  EXPECT_TRUE(contains(r.out, "\n| `wave.amplitude` | float | `1.0` | m | >= 0 | "));
  EXPECT_EQ(wavebuoy_cli("config --markdown", d).out, r.out);  // deterministic
  // The reference is of the schema: a configuration or --plain with it is refused.
  EXPECT_NE(wavebuoy_cli("config --markdown --plain", d).code, 0);
  EXPECT_NE(wavebuoy_cli("config --markdown --set wave.seed=2", d).code, 0);
  const CliRun o = wavebuoy_cli("config --markdown -o ref.md", d);
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(slurp(d / "ref.md"), r.out);
}

TEST(Cli, ExamplesRun) {
  const fs::path d = scratch("examples");
  const fs::path examples = fs::path(WAVEBUOY_SOURCE_DIR) / "examples";
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(examples)) {
    if (e.path().extension() != ".toml") continue;
    ++n;
    const CliRun r = wavebuoy_cli("simulate --json --config '" + e.path().string() + "'", d);
    EXPECT_EQ(r.code, 0) << e.path() << ": " << r.err;
  }
  EXPECT_GT(n, 0u);
}

// ---------------------------------------------------------------------------------------------
// wavebuoy bench (docs/model.md §7)

TEST(Cli, BenchPrintsTheSummary) {
  const fs::path d = scratch("bench");
  const CliRun r = wavebuoy_cli("bench --amplitude 0.10 --frequency 0.3 --duration 20", d);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* part : {"bench", "platform a = 0.1 m, f = 0.3 Hz", "rectifier both",
                           "mean electrical power", "shaft speed", "energy-balance residual"}) {
    EXPECT_TRUE(contains(r.out, part)) << part << "\n" << r.out;
  }
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(Cli, BenchJsonKeysAndShortcuts) {
  const fs::path d = scratch("bench_json");
  const CliRun r = wavebuoy_cli(
      "bench --json --amplitude 0.12 --rectifier single --policy threshold_upstroke "
      "--set control.threshold_rpm=20 --duration 20 --scheme rk4 --dt 0.005",
      d);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"mean_electrical_power_w", "mean_generator_input_w", "absorbed_energy_j", "peak_tension_n",
        "mean_tension_n", "mean_rpm", "peak_rpm", "coupled_fraction", "loaded_fraction",
        "energy_balance_residual", "events", "steps", "rhs_evaluations", "bench", "config",
        "version", "generator_efficiency"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["bench"]["amplitude_m"], 0.12);
  EXPECT_EQ(j["bench"]["frequency_hz"], 0.3);
  EXPECT_EQ(j["bench"]["rectifier"], "single");
  EXPECT_EQ(j["bench"]["policy"], "threshold_upstroke");
  EXPECT_EQ(j["scheme"], "rk4");
  EXPECT_EQ(j["config"]["control"]["threshold_rpm"], 20.0);
  EXPECT_GT(j["mean_electrical_power_w"].get<double>(), 0.0);
}

TEST(Cli, BenchBadInputExitsTwo) {
  const fs::path d = scratch("bench_bad");
  CliRun r = wavebuoy_cli("bench --rectifier triple", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "--rectifier triple")) << r.err;
  EXPECT_TRUE(contains(r.err, "bench.rectifier")) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  r = wavebuoy_cli("bench --policy sometimes", d);
  EXPECT_EQ(r.code, 2);
  r = wavebuoy_cli("bench --frequency 0.3 --dt 0.5", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "--dt 0.5")) << r.err;
  EXPECT_TRUE(contains(r.err, "bench period")) << r.err;
  r = wavebuoy_cli("simulate --set control.policy=always", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "only available in bench mode")) << r.err;
}

TEST(Cli, BenchTensionInput) {
  const fs::path d = scratch("bench_tension");
  CliRun r = wavebuoy_cli("bench --duration 10 --output-dt 0.001 --timeseries ts.csv", d);
  ASSERT_EQ(r.code, 0) << r.err;
  r = wavebuoy_cli("bench --json --tension-input ts.csv", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["bench"]["tension_input"], "ts.csv");
  EXPECT_EQ(j["window_s"][1], 10.0);  // clipped to the record's end
  EXPECT_GT(j["mean_rpm"].get<double>(), 0.0);

  std::ofstream(d / "bad.csv") << "t,tension\n0,100\n1,200\n0.5,300\n";
  r = wavebuoy_cli("bench --tension-input bad.csv --timeseries out.csv", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "bad.csv:4:")) << r.err;
  EXPECT_FALSE(fs::exists(d / "out.csv"));
  std::ofstream(d / "nocol.csv") << "time,tension\n0,100\n1,200\n";
  r = wavebuoy_cli("bench --tension-input nocol.csv", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "nocol.csv:1:")) << r.err;
  r = wavebuoy_cli("bench --tension-input missing.csv", d);
  EXPECT_EQ(r.code, 2);  // an input that cannot be read is bad input, naming the option
  EXPECT_TRUE(contains(r.err, "--tension-input missing.csv: cannot read")) << r.err;
}

}  // namespace

namespace {

TEST(CliPlots, SimulateAndBenchDrawValidImages) {
  const fs::path d = scratch("plots");
  CliRun r = wavebuoy_cli("simulate --duration 20 --plot run.png", d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(png_of_size(d / "run.png", 1200, 900));
  r = wavebuoy_cli("bench --duration 20 --plot fig5.png", d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(png_of_size(d / "fig5.png", 1200, 900));
  r = wavebuoy_cli("bench --duration 20 --plot fig5.svg", d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(slurp(d / "fig5.svg"), "<svg"));
  EXPECT_TRUE(contains(slurp(d / "fig5.svg"), "shaft speed [RPM]"));
  r = wavebuoy_cli("simulate --duration 5 --plot run.jpg", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, ".png or .svg")) << r.err;
  EXPECT_EQ(file_count(d), 3u);  // no temporaries left behind
}

TEST(CliCalibrate, ValidateReportsHeldOutErrors) {
  const fs::path d = scratch("validate");
  CliRun r = wavebuoy_cli("validate", d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "held out")) << r.out;
  EXPECT_TRUE(contains(r.out, "+17.40 % measured")) << r.out;
  EXPECT_TRUE(contains(r.out, "+20.08 % measured")) << r.out;
  r = wavebuoy_cli("validate --json", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["experiments"].size(), 3u);
  EXPECT_FALSE(j["experiments"][0]["held_out"].get<bool>());
  EXPECT_NEAR(j["experiments"][0]["power_error_pct"].get<double>(), 0.0, 0.01);
  EXPECT_NEAR(j["experiments"][0]["rpm_error_pct"].get<double>(), 0.0, 0.01);
  EXPECT_TRUE(j["experiments"][1].contains("power_error_pct"));
  EXPECT_NEAR(j["ratios"]["rpm_increase_measured_pct"].get<double>(), 17.40, 0.005);
}

// validate --splits (docs/model.md §15, §16) on a reduced budget: 6 splits for each of the 8
// models (rigid and compliant chain), finite held-out errors.
TEST(CliCalibrate, ValidateSplitsTable) {
  const fs::path d = scratch("validate_splits");
  CliRun r = wavebuoy_cli("validate --splits --starts 1 --max-evals 10", d);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* part :
       {"paper/driven", "paper/free", "circuit/driven", "circuit/free", "paper+chain/driven",
        "paper+chain/free", "circuit+chain/driven", "circuit+chain/free", "k_s", "E1+E2"}) {
    EXPECT_TRUE(contains(r.out, part)) << part << "\n" << r.out;
  }
  r = wavebuoy_cli("validate --splits --starts 1 --max-evals 10 --json", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["models"].size(), 8u);
  for (const auto& m : j["models"]) {
    ASSERT_EQ(m["splits"].size(), 6u) << m["model"];
    for (const auto& s : m["splits"]) {
      for (const auto& e : s["experiments"]) {
        if (e["held_out"].get<bool>() && e.contains("power_error_pct")) {
          EXPECT_TRUE(std::isfinite(e["power_error_pct"].get<double>()));
        }
      }
    }
  }
}

TEST(CliCalibrate, CalibrateFitsWarnsAndRejectsBadFiles) {
  const fs::path d = scratch("calibrate");
  CliRun r = wavebuoy_cli("calibrate --use a10cm_I0.10 --json", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["fitted"].contains("transmission"));
  EXPECT_TRUE(j["fitted"].contains("generator.power_constant"));
  EXPECT_TRUE(j["identifiable"].get<bool>());
  // Three parameters from two measured values: the fit is not unique, and says so.
  r = wavebuoy_cli(
      "calibrate --use a10cm_I0.10 --fit transmission,generator.power_constant,"
      "pto.friction",
      d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "warning:")) << r.out;
  EXPECT_TRUE(contains(r.err, "warning:")) << r.err;
  std::ofstream(d / "bad.csv") << "name,amplitude_m,frequency_hz,inertia_kgm2,mean_power_w\n"
                               << "x,0.1,0.3,oops,100\n";
  r = wavebuoy_cli("calibrate --experiments bad.csv", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "bad.csv:2:")) << r.err;
  r = wavebuoy_cli("calibrate --fit pto.gear_ratoi", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "pto.gear_ratio")) << r.err;
}

}  // namespace

namespace {

std::size_t line_count(const fs::path& p) {
  const std::string s = slurp(p);
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

// A real sweep killed with SIGKILL mid-run, then resumed: the same bytes as an uninterrupted run,
// and a finished sweep resumed does nothing.
TEST(CliSweep, KilledSweepResumesToTheSameFile) {
  const fs::path d = scratch("sweep_kill");
  const std::string grid =
      "--vary pto.inertia=0.05:0.5:0.01 --vary pto.gear_ratio=0.5:5:0.5 --duration 600";
  const std::string cmd = std::string("cd '") + d.string() + "' && ('" + WAVEBUOY_CLI + "' sweep " +
                          grid + " --threads 1 --out killed.csv > /dev/null 2>&1 & echo $! > pid)";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const fs::path journal = d / "killed.csv.partial";
  for (int i = 0; i < 2000 && !(fs::exists(journal) && line_count(journal) >= 40); ++i) {
    ::usleep(5000);
  }
  const std::string kill = "kill -9 $(cat '" + (d / "pid").string() + "')";
  ASSERT_EQ(std::system(kill.c_str()), 0);
  ::usleep(100000);
  ASSERT_TRUE(fs::exists(journal)) << "the sweep finished before it could be killed";
  EXPECT_FALSE(fs::exists(d / "killed.csv"));
  const std::size_t done = line_count(journal) - 2;  // magic and header lines
  EXPECT_GE(done, 38u);
  EXPECT_LT(done, 460u);

  CliRun r = wavebuoy_cli("sweep " + grid + " --threads 2 --out killed.csv --resume", d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "460 cases")) << r.out;
  EXPECT_FALSE(fs::exists(journal));
  r = wavebuoy_cli("sweep " + grid + " --threads 2 --out straight.csv", d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(d / "killed.csv"), slurp(d / "straight.csv"));
  EXPECT_EQ(line_count(d / "straight.csv"), 461u);
  r = wavebuoy_cli("sweep " + grid + " --out straight.csv --resume", d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "nothing to do")) << r.out;
  const nlohmann::json m = nlohmann::json::parse(slurp(d / "straight.csv.json"));
  EXPECT_EQ(m["cases"], 460);
  EXPECT_EQ(m["grid"].size(), 2u);
  r = wavebuoy_cli("sweep --vary pto.inertai=0.1,0.2", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "pto.inertia")) << r.err;
}

}  // namespace

TEST(CliPlots, SweepDrawsCurvesAndHeatMaps) {
  const fs::path d = scratch("sweep_plot");
  CliRun r = wavebuoy_cli(
      "sweep --vary pto.inertia=0.1:0.3:0.1 --duration 10 -o s1.csv --plot s1.png "
      "--plot-y mean_electrical_power_w --plot-y peak_tension_n",
      d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(png_of_size(d / "s1.png", 1200, 900));
  r = wavebuoy_cli(
      "sweep --vary pto.inertia=0.1,0.2 --vary pto.gear_ratio=1,2 --duration 10 -o s2.csv "
      "--plot s2.svg",
      d);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string svg = slurp(d / "s2.svg");
  EXPECT_TRUE(contains(svg, "<svg")) << svg.substr(0, 200);
  EXPECT_TRUE(contains(svg, "pto.inertia [kg m^2]"));
  EXPECT_TRUE(contains(svg, "mean electrical power [W]"));
  EXPECT_TRUE(contains(svg, "pto.gear_ratio = 2"));
  r = wavebuoy_cli(
      "sweep --vary pto.inertia=0.1,0.2 --vary control.threshold_rpm=0,100 --duration 10 "
      "-o s3.csv --plot s3.png --plot-style heatmap",
      d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(png_of_size(d / "s3.png", 1200, 900));
  // Bad plot options are refused before anything runs.
  r = wavebuoy_cli("sweep --vary pto.inertia=0.1,0.2 -o bad.csv --plot bad.png --plot-y nope", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "unknown summary column 'nope'")) << r.err;
  r = wavebuoy_cli(
      "sweep --vary pto.inertia=0.1,0.2 --vary pto.gear_ratio=1,2 --vary buoy.mass=150,200 "
      "-o bad.csv --plot bad.png",
      d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "1-D and 2-D sweeps")) << r.err;
  r = wavebuoy_cli("sweep --vary pto.inertia=0.1,0.2 -o bad.csv --plot bad.jpg", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, ".png or .svg")) << r.err;
  EXPECT_FALSE(fs::exists(d / "bad.csv"));
  EXPECT_EQ(file_count(d), 9u);  // three sweeps: CSV, manifest, figure; nothing else
}

// ---- issue 5: irregular seas, power matrix, annual energy ----
namespace {

TEST(CliIrregular, MatrixWritesCsvJsonPlotAndResumes) {
  const fs::path d = scratch("matrix");
  CliRun r = wavebuoy_cli(
      "matrix --hs 0.75,1.25 --te 5.5,6.5 --seeds 2 --duration 60 --set wave.components=40 "
      "-o m.csv --plot m.png --json",
      d);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("bins").size(), 4u);
  EXPECT_EQ(j.at("seeds"), 2);
  EXPECT_EQ(j.at("config").at("wave").at("type"), "jonswap");
  EXPECT_EQ(j.at("config").at("sim").at("scheme"), "rk4");
  EXPECT_GT(j.at("bins")[0].at("mean_power_w").get<double>(), 0.0);
  const std::string csv = slurp(d / "m.csv");
  EXPECT_TRUE(csv.starts_with("hs_m,te_s,mean_power_w,std_power_w,energy_flux_w_per_m,"));
  EXPECT_TRUE(png_of_size(d / "m.png", 1200, 900));
  EXPECT_TRUE(fs::exists(d / "m.json"));
  EXPECT_TRUE(fs::exists(d / "m.runs.csv"));
  r = wavebuoy_cli(
      "matrix --hs 0.75,1.25 --te 5.5,6.5 --seeds 2 --duration 60 --set wave.components=40 "
      "-o m.csv --resume",
      d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "(0 computed now)")) << r.out;
  EXPECT_EQ(slurp(d / "m.csv"), csv);
  // AEP from the matrix on a small stdmet file.
  std::ofstream(d / "site.txt") << "#YY MM DD hh mm WVHT DPD APD\n"
                                   "2021 1 1 0 40 1.1 7.0 5.0\n"
                                   "2021 1 1 1 40 0.9 7.0 4.8\n"
                                   "2021 1 1 2 40 MM MM MM\n"
                                   "2021 1 1 3 40 3.0 9.0 8.0\n";
  r = wavebuoy_cli("aep --ndbc site.txt --matrix m.csv --json", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json a = nlohmann::json::parse(r.out);
  EXPECT_EQ(a.at("sea_states"), 3.0);
  EXPECT_NEAR(a.at("outside_share").get<double>(), 1.0 / 3.0, 1e-12);
  EXPECT_GT(a.at("aep_kwh").get<double>(), 0.0);
  EXPECT_NEAR(a.at("aep_kwh").get<double>(), 8.766 * a.at("mean_power_w").get<double>(), 1e-9);
}

TEST(CliIrregular, BadInputsAreClearErrors) {
  const fs::path d = scratch("irregular_errors");
  CliRun r = wavebuoy_cli("simulate --set wave.type=jonswap", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "needs wave.tp or wave.te")) << r.err;
  r = wavebuoy_cli("matrix --hs 0.5:0.2:0.1 -o x.csv", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "--hs 0.5:0.2:0.1")) << r.err;
  r = wavebuoy_cli("aep --ndbc missing.txt", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "--ndbc missing.txt: cannot read")) << r.err;
  std::ofstream(d / "bad.toml") << "[wave]\ntype = \"spectrum\"\nspectrum_file = \"none.txt\"\n";
  r = wavebuoy_cli("simulate --config bad.toml", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "wave.spectrum_file ")) << r.err;
  EXPECT_FALSE(fs::exists(d / "x.csv"));
}

// Issue #11 §5: every input option refuses a directory with its name (exit 2), and a site
// record without a single valid sea state is an error naming the file, not "AEP 0.0 kWh".
TEST(CliReaders, InputsNameTheirOptionAndEmptySitesAreErrors) {
  const fs::path d = scratch("readers");
  fs::create_directories(d / "x");
  for (const std::string& cmd :
       {std::string("aep --ndbc x"), std::string("aep --ndbc site.txt --matrix x"),
        std::string("bench --tension-input x"), std::string("calibrate --experiments x"),
        std::string("validate --experiments x")}) {
    std::ofstream(d / "site.txt") << "#YY MM DD hh mm WVHT DPD APD\n2021 1 1 0 40 1.1 7.0 5.0\n";
    const CliRun r = wavebuoy_cli(cmd, d);
    EXPECT_EQ(r.code, 2) << cmd << ": " << r.err;
    const std::string option =
        cmd.substr(cmd.rfind(" --") + 1, cmd.rfind(' ') - cmd.rfind(" --") - 1);
    EXPECT_TRUE(contains(r.err, option + " x: is a directory")) << cmd << ": " << r.err;
  }
  std::ofstream(d / "record.toml") << "[wave]\ntype = \"record\"\nrecord_file = \"x\"\n";
  CliRun r = wavebuoy_cli("simulate --config record.toml", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "wave.record_file")) << r.err;
  EXPECT_TRUE(contains(r.err, "is a directory")) << r.err;

  std::ofstream(d / "calm.txt") << "\xEF\xBB\xBF#YY MM DD hh mm WVHT DPD APD\n"
                                   "2021 1 1 0 40 99.0 99.0 99.0\n"
                                   "2021 1 1 1 40 MM MM MM\n";
  r = wavebuoy_cli("aep --ndbc calm.txt --seeds 1 --duration 20", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "calm.txt: no valid sea state")) << r.err;
  std::ofstream(d / "twice.txt") << "#YY MM DD hh mm WVHT DPD APD\n"
                                    "2021 1 1 0 40 1.1 7.0 5.0\n"
                                    "2021 1 1 0 40 1.2 7.0 5.0\n";
  r = wavebuoy_cli("aep --ndbc twice.txt", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "twice.txt:3:1: duplicate time stamp 2021-01-01 00:40")) << r.err;
  std::ofstream(d / "nan.csv")
      << "hs_m,te_s,mean_power_w,std_power_w,energy_flux_w_per_m,capture_width_m,"
         "capture_width_ratio,seeds\n0.75,5.5,nan,3,1520,0.08,0.08,1\n";
  r = wavebuoy_cli("aep --ndbc site.txt --matrix nan.csv", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "nan.csv:2:10: mean_power_w: 'nan' is not a finite number")) << r.err;
}

// Issue #11 §6: a matrix killed (SIGKILL) once its journal has rows, then resumed, writes the
// same bytes in every file as an uninterrupted one: no run statistics in the result files. Four
// seeds, so that the 16 runs make two chunks of eight (engine_chunk) and the journal has rows
// before the end.
TEST(CliMatrix, KilledMatrixResumesToTheSameFiles) {
  const fs::path d = scratch("matrix_kill"), straight = scratch("matrix_straight");
  const std::string args = "matrix --hs 0.75,1.25 --te 5.5,6.5 --seeds 4 --duration 1200 -o m.csv";
  const std::string cmd = std::string("cd '") + d.string() + "' && ('" + WAVEBUOY_CLI + "' " +
                          args + " --threads 1 > /dev/null 2>&1 & echo $! > pid)";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const fs::path journal = d / "m.runs.csv.partial";
  for (int i = 0; i < 4000 && !(fs::exists(journal) && line_count(journal) >= 3); ++i) {
    ::usleep(2000);
  }
  const std::string kill = "kill -9 $(cat '" + (d / "pid").string() + "')";
  ASSERT_EQ(std::system(kill.c_str()), 0);
  ::usleep(100000);
  ASSERT_TRUE(fs::exists(journal)) << "the matrix finished before it could be killed";
  ASSERT_GE(line_count(journal), 3u) << "the journal has no row yet";
  EXPECT_FALSE(fs::exists(d / "m.json"));
  fs::remove(d / "pid");
  CliRun r = wavebuoy_cli(args + " --threads 2 --resume", d);
  ASSERT_EQ(r.code, 0) << r.err;
  r = wavebuoy_cli(args + " --threads 2", straight);
  ASSERT_EQ(r.code, 0) << r.err;
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(straight)) {
    SCOPED_TRACE(e.path().filename().string());
    ++files;
    EXPECT_EQ(slurp(d / e.path().filename()), slurp(e.path()));
  }
  EXPECT_EQ(files, 4u);  // m.csv, m.json, m.runs.csv, m.runs.csv.json
  EXPECT_EQ(file_count(d), files);
  EXPECT_FALSE(contains(slurp(d / "m.json"), "computed"));
  EXPECT_FALSE(contains(slurp(d / "m.runs.csv.json"), "wall_s"));
}

TEST(CliIrregular, IrregularSimulateIsDeterministic) {
  const fs::path d = scratch("irregular_sim");
  const std::string cmd =
      "simulate --json --scheme rk4 --duration 60 --set wave.type=pm --set wave.hs=1.5 "
      "--set wave.tp=8 --set wave.seed=7";
  const CliRun a = wavebuoy_cli(cmd, d);
  const CliRun b = wavebuoy_cli(cmd, d);
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  const CliRun c = wavebuoy_cli(cmd + " --set wave.seed=8", d);
  EXPECT_NE(nlohmann::json::parse(a.out).at("mean_electrical_power_w"),
            nlohmann::json::parse(c.out).at("mean_electrical_power_w"));
}

// Reliability (README "Reliability"): no non-finite result with exit 0, degenerate inputs exit 2
// naming the key, bounded time and memory.
TEST(Cli, NoNonFiniteResultDegenerateInputsExitTwo) {
  const fs::path d = scratch("degenerate");
  for (const char* s : {"generator.power_constant=1e-320", "wave.frequency=1e-300",
                        "generator.back_torque=0", "generator.power_constant=10"}) {
    const CliRun r = wavebuoy_cli(std::string("simulate --json --set ") + s, d);
    EXPECT_EQ(r.code, 2) << s << r.err;
    const std::string key = std::string(s).substr(0, std::string(s).find('='));
    EXPECT_TRUE(contains(r.err, key)) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  const CliRun ok = wavebuoy_cli("simulate --json --duration 10", d);
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_NEAR(nlohmann::json::parse(ok.out).at("generator_efficiency").get<double>(), 0.8637, 1e-4);
  const CliRun text = wavebuoy_cli("simulate --duration 10", d);
  EXPECT_TRUE(contains(text.out, "generator efficiency")) << text.out;
}

TEST(Cli, BoundedTimeAndMemory) {
  const fs::path d = scratch("bounded");
  CliRun r = wavebuoy_cli("simulate --set buoy.mass=1e-9", d);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(contains(r.err, "gives up at t = ")) << r.err;
  r = wavebuoy_cli("simulate --output-dt 1e-9 --timeseries ts.csv", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "sim.output_dt")) << r.err;
  EXPECT_TRUE(contains(r.err, "GiB")) << r.err;
  EXPECT_FALSE(fs::exists(d / "ts.csv"));
  r = wavebuoy_cli("simulate --set buoy.radius=2000 --duration 5", d);
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(Cli, SweepSameKeyTwiceAndFailingCase) {
  const fs::path d = scratch("sweep_twice");
  CliRun r = wavebuoy_cli(
      "sweep --vary pto.inertia=0.1,0.2 --vary pto.inertia=0.3 --duration 5 --out s.csv", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "pto.inertia")) << r.err;
  EXPECT_FALSE(fs::exists(d / "s.csv"));
  r = wavebuoy_cli(
      "sweep --vary buoy.mass=200,0.01 --scheme rk4 --set pto.spool_tension=0 "
      "--set pto.inertia=0.0001 --duration 20 --out f.csv",
      d);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(contains(r.err, "sweep case buoy.mass=0.01: ")) << r.err;
}

}  // namespace

namespace {

// The program with its stdout sent to `stdout_target` (e.g. /dev/full), stderr captured.
CliRun wavebuoy_stdout_to(const std::string& args, const fs::path& dir,
                          const std::string& stdout_target) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = std::string("cd '") + dir.string() + "' && '" + WAVEBUOY_CLI + "' " +
                          args + " > '" + stdout_target + "' 2> '" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = slurp(err);
  fs::remove(err);
  return r;
}

// A pid that is certainly not running: a child that has exited and been reaped.
long gone_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return static_cast<long>(child);
}

}  // namespace

// A device, FIFO or directory given as an output: a device is written in place (the node stays),
// a directory is refused with exit 4 before the run.
TEST(CliFiles, DevicesAreWrittenInPlaceAndDirectoriesRefused) {
  const fs::path d = scratch("special_outputs");
  const fs::path dev = d / "null";
  if (::mknod(dev.c_str(), S_IFCHR | 0666, ::makedev(1, 3)) == 0) {
    CliRun r = wavebuoy_cli("simulate --duration 2 --timeseries null", d);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::is_character_file(dev));
    r = wavebuoy_cli("config -o null", d);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::is_character_file(dev));
    // A sweep's output has its journal and lock beside it: a device is refused.
    r = wavebuoy_cli("sweep --vary pto.inertia=0.1,0.2 --duration 2 -o null", d);
    EXPECT_EQ(r.code, 4) << r.err;
    EXPECT_TRUE(contains(r.err, "--out: cannot write 'null': not a regular file")) << r.err;
    EXPECT_EQ(file_count(d), 1u);
  }
  // /dev/stdout with stdout redirected to a file: the CSV, then the summary, neither overwritten.
  const CliRun both = wavebuoy_cli("simulate --duration 1 --timeseries /dev/stdout", d);
  EXPECT_EQ(both.code, 0) << both.err;
  EXPECT_TRUE(both.out.starts_with("t,eta,z,")) << both.out.substr(0, 200);
  EXPECT_TRUE(contains(both.out, "\nwavebuoy 0.1.0 | ")) << both.out;
  EXPECT_TRUE(contains(both.out, "mean electrical power")) << both.out;
  fs::create_directories(d / "folder");
  for (const std::string args :
       {"simulate --duration 2 --timeseries folder", "config -o folder",
        "bench --duration 2 --timeseries folder", "sweep --vary pto.inertia=0.1,0.2 -o folder"}) {
    const CliRun r = wavebuoy_cli(args, d);
    EXPECT_EQ(r.code, 4) << args << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "'folder': it is a directory")) << args << ": " << r.err;
  }
  EXPECT_TRUE(fs::is_directory(d / "folder"));
}

// A write error on standard output is exit 4, for every command that prints results.
TEST(CliFiles, StdoutWriteErrorIsExitFour) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const fs::path d = scratch("stdout_full");
  for (const std::string args :
       {"simulate --duration 2 --json", "simulate --duration 2", "config", "bench --duration 2",
        "sweep --vary pto.inertia=0.1,0.2 --duration 2 -o s.csv",
        "matrix --hs 1 --te 6 --seeds 1 --duration 20 --set wave.components=20 -o m.csv",
        "--help"}) {
    const CliRun r = wavebuoy_stdout_to(args, d, "/dev/full");
    EXPECT_EQ(r.code, 4) << args << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "error: cannot write to standard output: "))
        << args << ": " << r.err;
  }
  const CliRun ok = wavebuoy_stdout_to("simulate --duration 2 --json", d, "/dev/null");
  EXPECT_EQ(ok.code, 0) << ok.err;
}

// Every output option is checked before the run starts, in every command: a bad plot extension
// is exit 2, a missing folder exit 4, and no other file of the command is written.
TEST(CliFiles, OutputsAreCheckedBeforeTheRun) {
  const fs::path d = scratch("outputs_first");
  const std::string pareto =
      "pareto --param pto.inertia=0.1:0.3 --population 8 --generations 1 --duration 5 ";
  for (const std::string& args : std::vector<std::string>{
           "simulate --duration 5 --timeseries ts.csv --plot x.jpg",
           "bench --duration 5 --timeseries ts.csv --plot x.jpg",
           "matrix --hs 1 --te 6 --seeds 1 --duration 20 -o m.csv --plot x.jpg",
           pareto + "-o front.csv --plot x.jpg",
           "sweep --vary pto.inertia=0.1,0.2 --duration 5 -o s.csv --plot x.jpg"}) {
    const CliRun r = wavebuoy_cli(args, d);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "--plot x.jpg: the plot file must end in .png or .svg"))
        << args << ": " << r.err;
    EXPECT_EQ(file_count(d), 0u) << args;
  }
  for (const auto& [args, flag] : std::vector<std::pair<std::string, std::string>>{
           {"simulate --duration 5 --timeseries ts.csv --plot nodir/x.png", "--plot"},
           {"simulate --duration 5 --timeseries nodir/ts.csv", "--timeseries"},
           {"bench --duration 5 --timeseries ts.csv --plot nodir/x.svg", "--plot"},
           {"config -o nodir/c.toml", "--out"},
           {"matrix --hs 1 --te 6 --seeds 1 --duration 20 -o m.csv --plot nodir/m.png", "--plot"},
           {"matrix --hs 1 --te 6 --seeds 1 --duration 20 -o nodir/m.csv", "--out"},
           {pareto + "-o front.csv --plot nodir/p.png", "--plot"},
           {pareto + "-o nodir/front.csv", "--out"},
           {"optimize --param pto.inertia=0.1:0.3 --max-evals 5 --duration 5 --history "
            "nodir/h.csv",
            "--history"},
           {"sweep --vary pto.inertia=0.1,0.2 --duration 5 -o nodir/s.csv", "--out"},
           {"sweep --vary pto.inertia=0.1,0.2 --duration 5 -o s.csv --plot nodir/s.png",
            "--plot"}}) {
    const CliRun r = wavebuoy_cli(args, d);
    EXPECT_EQ(r.code, 4) << args << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "error: " + flag + ": cannot write '")) << args << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "the folder 'nodir' does not exist")) << args << ": " << r.err;
    EXPECT_EQ(file_count(d), 0u) << args;
  }
  std::ofstream(d / "afile") << "x";
  const CliRun r = wavebuoy_cli("study paper --no-joint --max-evals 5 --out-dir afile/study", d);
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_TRUE(contains(r.err, "--out-dir: cannot create the folder 'afile/study'")) << r.err;
  EXPECT_EQ(file_count(d), 1u);
}

// Two processes writing the same --out: the second is refused (exit 4) naming the holder, and
// touches nothing. Temporaries of killed processes do not outlive the next sweep of that --out,
// including a resume that finds the sweep finished.
TEST(CliSweep, LockedOutputAndStaleTemporaries) {
  const fs::path d = scratch("sweep_lock");
  const std::string sweep = "sweep --vary pto.inertia=0.1,0.2 --duration 5 -o s.csv";
  {
    const wavebuoy::OutputLock lock((d / "s.csv").string());
    const CliRun r = wavebuoy_cli(sweep, d);
    EXPECT_EQ(r.code, 4) << r.err;
    EXPECT_TRUE(contains(r.err, "'s.csv' is being written by another wavebuoy process (pid " +
                                    std::to_string(static_cast<long>(::getpid())) + ")"))
        << r.err;
    EXPECT_EQ(file_count(d), 1u);  // the lock file only
  }
  const std::string gone = std::to_string(gone_pid());
  auto stale = [&] {
    for (const char* f : {"s.csv.tmp.", "s.csv.partial.tmp.", "s.csv.json.tmp."}) {
      std::ofstream(d / (f + gone + ".0")) << "half";
    }
  };
  stale();
  CliRun r = wavebuoy_cli(sweep, d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(file_count(d), 2u);  // s.csv, s.csv.json
  stale();
  r = wavebuoy_cli(sweep + " --resume", d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "nothing to do")) << r.out;
  EXPECT_EQ(file_count(d), 2u);
  EXPECT_TRUE(fs::exists(d / "s.csv.json"));
}

// ---------------------------------------------------------------------------------------------
// docs/model.md §18: hulls from the command line.

namespace wavebuoy {
namespace {

void put_hull_file(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

TEST(Cli, HullKeysRunAndRefuseWhatDoesNotApply) {
  const fs::path d = scratch("hull");
  const CliRun r = wavebuoy_cli(
      "simulate --json --duration 10 --set buoy.shape=cylinder --set buoy.height=1.0", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("hull"));
  EXPECT_EQ(j["hull"]["shape"], "cylinder");
  EXPECT_NEAR(j["hull"]["waterplane_m2"].get<double>(), 0.785398, 1e-6);
  // The sphere's JSON has no hull object (its output is as before).
  const CliRun s = wavebuoy_cli("simulate --json --duration 10", d);
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_FALSE(nlohmann::json::parse(s.out).contains("hull"));
  const CliRun bad = wavebuoy_cli("simulate --set buoy.height=1.0", d);
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad.err, "buoy.height applies to buoy.shape = \"cylinder\"")) << bad.err;
  // A profile from a CSV file, relative to the configuration file; a bad row names its line.
  put_hull_file(d / "hull.csv", "z,r_outer,r_inner\n-0.5,0.0,0\n-0.1,0.5,0\n0.5,0.5,0\n");
  put_hull_file(d / "case.toml",
                "[buoy]\nshape = \"profile\"\nprofile_file = \"hull.csv\"\nmass = 200.0\n");
  const CliRun p = wavebuoy_cli("simulate --duration 10 --config case.toml", d);
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_TRUE(contains(p.out, "hull (docs/model.md §18)")) << p.out;
  put_hull_file(d / "hull.csv", "z,r_outer,r_inner\n-0.5,0.0,0\n-0.6,0.5,0\n");
  const CliRun q = wavebuoy_cli("simulate --duration 10 --config case.toml", d);
  EXPECT_EQ(q.code, 2);
  EXPECT_TRUE(contains(q.err, "hull.csv:3:1: profile point 2: z = -0.6 is below")) << q.err;
  // The matrix's header names the hull (the sphere's is "R = 0.5 m, ...", as before).
  const CliRun m = wavebuoy_cli(
      "matrix --hs 0.75 --te 5.5 --seeds 1 --duration 20 --set wave.components=10 "
      "--set buoy.shape=cylinder --set buoy.height=1.0 -o m.csv",
      d);
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_TRUE(contains(m.out, "cylinder R = 0.5 m, H = 1 m, m = 200 kg, I = ")) << m.out;
  EXPECT_FALSE(contains(m.out, "R = 0.5 m, m = 200 kg")) << m.out;
}

}  // namespace
}  // namespace wavebuoy
