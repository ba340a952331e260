// Unit tests of the configuration: schema, defaults (the paper's Table 1), TOML/JSON loading with
// source locations, overrides, cross-key validation, TOML/JSON output and the layering.
#include <cmath>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/config/layers.hpp"
#include "wavebuoy/errors.hpp"

namespace wavebuoy {
namespace {

const std::string kDataDir = std::string(WAVEBUOY_TEST_DATA_DIR) + "/config";

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Every key of the schema has the same value in both configs.
void expect_same(const Config& a, const Config& b) {
  for (const KeySpec& spec : config_schema()) {
    if (spec.kind == KeySpec::Kind::real) {
      const double x = get_number(a, spec.key), y = get_number(b, spec.key);
      // (NaN: an optional key left unset, sim.initial_z.)
      if (!(std::isnan(x) && std::isnan(y))) {
        EXPECT_EQ(x, y) << spec.key;
      }
    } else {
      EXPECT_EQ(get_text(a, spec.key), get_text(b, spec.key)) << spec.key;
    }
  }
}

// Loads `text` as "case.toml" and returns the error it raises (fails the test if none).
ConfigError load_error(const std::string& text) {
  ConfigBuilder builder;
  try {
    builder.load_string(text, "case.toml");
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return ConfigError(SourceLocation{}, "", "none");
}

// Loads `text` (which must load) and returns the error of build() (fails the test if none).
ConfigError build_error(const std::string& text) {
  ConfigBuilder builder;
  builder.load_string(text, "case.toml");
  try {
    (void)builder.build();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError from build() for:\n" << text;
  return ConfigError(SourceLocation{}, "", "none");
}

ConfigError override_error(const std::string& assignment) {
  ConfigBuilder builder;
  try {
    builder.apply_override(assignment);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for override " << assignment;
  return ConfigError(SourceLocation{}, "", "none");
}

ConfigError validate_error(const Config& config,
                           const std::map<std::string, SourceLocation, std::less<>>& where = {}) {
  try {
    validate(config, where);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError from validate()";
  return ConfigError(SourceLocation{}, "", "none");
}

// A valid configuration that differs from the defaults in every key, with awkward doubles.
Config modified_config() {
  Config c;
  c.wave.amplitude = 0.1 + 0.2;  // 0.30000000000000004
  c.wave.frequency = 1.0 / 3.0;
  c.wave.depth = 12.5;
  c.wave.phase = -1.25;
  c.wave.ramp = 7.0;
  c.buoy.radius = 0.6;
  c.buoy.mass = 123.456789;
  c.water.density = 1025.0;
  c.water.viscosity = 1.08e-3;
  c.water.gravity = 9.80665;
  c.hydro.drag_coefficient = 0.6;
  c.hydro.drag_model = DragModel::relative;
  c.hydro.froude_krylov = false;
  c.pto.spool_tension = 0.0;
  c.pto.sprocket_radius = 0.04;
  c.pto.gear_ratio = 2.2;
  c.pto.chain_ratio = 4.0;
  c.pto.inertia = 0.25;
  c.pto.friction = 1e-3;
  c.generator.back_torque = 3.3;
  c.generator.start_torque = 2.5;
  c.generator.power_constant = 31.25;  // efficiency (60/2 pi)^2/(K_P C_gen) = 0.88
  c.control.threshold_rpm = 190.5;
  c.control.hysteresis_rpm = 12.0;
  c.control.policy = LoadPolicy::threshold_upstroke;
  c.sim.duration = 123456.0;
  c.sim.dt = 0.01;
  c.sim.scheme = Scheme::rk4;
  c.sim.rtol = 1e-7;
  c.sim.atol = 1e-12;
  c.sim.max_step = 0.05;
  c.sim.output_dt = 0.1;
  c.sim.average_start = 10.0;
  c.sim.average_end = 50.0;
  c.bench.amplitude = 0.12;
  c.bench.frequency = 0.25;
  c.bench.rectifier = Rectifier::single;
  return c;
}

// ---------------------------------------------------------------------------------------------
// Schema

TEST(ConfigSchema, HasEveryKeyInOrder) {
  const std::vector<std::string> expected = {"wave.amplitude",
                                             "wave.frequency",
                                             "wave.depth",
                                             "wave.phase",
                                             "wave.ramp",
                                             "wave.type",
                                             "wave.hs",
                                             "wave.tp",
                                             "wave.te",
                                             "wave.gamma",
                                             "wave.seed",
                                             "wave.components",
                                             "wave.frequency_grid",
                                             "wave.f_min",
                                             "wave.f_max",
                                             "wave.spectrum_file",
                                             "wave.spectrum_row",
                                             "wave.record_file",
                                             "buoy.radius",
                                             "buoy.mass",
                                             "buoy.shape",
                                             "buoy.height",
                                             "buoy.profile",
                                             "buoy.profile_file",
                                             "buoy.draft",
                                             "water.density",
                                             "water.viscosity",
                                             "water.gravity",
                                             "hydro.drag_coefficient",
                                             "hydro.drag_model",
                                             "hydro.froude_krylov",
                                             "hydro.fk_pressure",
                                             "hydro.radiation",
                                             "hydro.bem_file",
                                             "hydro.bem_body",
                                             "hydro.accept_poor_fit",
                                             "hydro.excitation",
                                             "hydro.hydrostatics",
                                             "pto.spool_tension",
                                             "pto.sprocket_radius",
                                             "pto.gear_ratio",
                                             "pto.chain_ratio",
                                             "pto.inertia",
                                             "pto.friction",
                                             "pto.type",
                                             "pto.damping",
                                             "pto.stiffness",
                                             "pto.chain_stiffness",
                                             "pto.chain_damping",
                                             "generator.back_torque",
                                             "generator.start_torque",
                                             "generator.power_constant",
                                             "generator.model",
                                             "generator.ke",
                                             "generator.pole_pairs",
                                             "generator.winding_resistance",
                                             "generator.winding_inductance",
                                             "generator.load_resistance",
                                             "generator.rated_power",
                                             "generator.rated_rpm",
                                             "generator.rated_efficiency",
                                             "generator.corner_rpm",
                                             "control.threshold_rpm",
                                             "control.hysteresis_rpm",
                                             "control.policy",
                                             "control.latch_time",
                                             "control.declutch_time",
                                             "control.dt",
                                             "control.horizon",
                                             "control.mpc_dt",
                                             "control.max_force",
                                             "control.max_force_rate",
                                             "control.max_position",
                                             "control.max_velocity",
                                             "control.efficiency",
                                             "control.load_table",
                                             "control.mppt_step",
                                             "control.mppt_period",
                                             "sim.duration",
                                             "sim.dt",
                                             "sim.scheme",
                                             "sim.rtol",
                                             "sim.atol",
                                             "sim.max_step",
                                             "sim.output_dt",
                                             "sim.average_start",
                                             "sim.average_end",
                                             "sim.initial_z",
                                             "sim.initial_zdot",
                                             "bench.amplitude",
                                             "bench.frequency",
                                             "bench.rectifier"};
  const auto& schema = config_schema();
  ASSERT_EQ(schema.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(schema[i].key, expected[i]);
    EXPECT_FALSE(schema[i].unit.empty()) << schema[i].key;
    EXPECT_FALSE(schema[i].doc.empty()) << schema[i].key;
    EXPECT_EQ(find_key(expected[i]), &schema[i]);
  }
  EXPECT_EQ(find_key("pto.gear_ratoi"), nullptr);
  EXPECT_EQ(find_key("pto"), nullptr);
}

TEST(ConfigSchema, KindsUnitsAndRanges) {
  const KeySpec* scheme = find_key("sim.scheme");
  ASSERT_NE(scheme, nullptr);
  EXPECT_EQ(scheme->kind, KeySpec::Kind::choice);
  EXPECT_EQ(scheme->choices, (std::vector<std::string>{"rk4", "adaptive"}));
  const KeySpec* drag = find_key("hydro.drag_model");
  ASSERT_NE(drag, nullptr);
  EXPECT_EQ(drag->choices, (std::vector<std::string>{"absolute", "relative"}));
  EXPECT_EQ(find_key("hydro.froude_krylov")->kind, KeySpec::Kind::boolean);

  const KeySpec* inertia = find_key("pto.inertia");
  EXPECT_EQ(inertia->kind, KeySpec::Kind::real);
  EXPECT_EQ(inertia->unit, "kg m^2");
  EXPECT_TRUE(inertia->has_min);
  EXPECT_FALSE(inertia->min_inclusive);
  EXPECT_EQ(inertia->min, 0.0);
  EXPECT_FALSE(inertia->has_max);

  const KeySpec* amplitude = find_key("wave.amplitude");
  EXPECT_EQ(amplitude->unit, "m");
  EXPECT_TRUE(amplitude->has_min);
  EXPECT_TRUE(amplitude->min_inclusive);

  const KeySpec* rtol = find_key("sim.rtol");
  EXPECT_TRUE(rtol->has_min);
  EXPECT_FALSE(rtol->min_inclusive);
  EXPECT_TRUE(rtol->has_max);
  EXPECT_TRUE(rtol->max_inclusive);
  EXPECT_EQ(rtol->max, 0.01);

  const KeySpec* phase = find_key("wave.phase");
  EXPECT_EQ(phase->unit, "rad");
  EXPECT_FALSE(phase->has_min);
  EXPECT_FALSE(phase->has_max);

  EXPECT_EQ(find_key("water.density")->unit, "kg/m^3");
  EXPECT_EQ(find_key("water.viscosity")->unit, "kg/(m s)");
  EXPECT_EQ(find_key("generator.power_constant")->unit, "RPM^2/W");
  EXPECT_EQ(find_key("control.threshold_rpm")->unit, "RPM");
  EXPECT_TRUE(contains(find_key("control.threshold_rpm")->doc, "L"));
}

TEST(ConfigSchema, SuggestKey) {
  EXPECT_EQ(suggest_key("pto.gear_ratoi"), "pto.gear_ratio");
  EXPECT_EQ(suggest_key("gear_ratoi"), "pto.gear_ratio");
  EXPECT_EQ(suggest_key("pto.gearratio"), "pto.gear_ratio");
  EXPECT_EQ(suggest_key("generator.gear_ratio"), "pto.gear_ratio");
  EXPECT_EQ(suggest_key("wave.amplitud"), "wave.amplitude");
  EXPECT_EQ(suggest_key("sim.sheme"), "sim.scheme");
  EXPECT_EQ(suggest_key("duration"), "sim.duration");
  EXPECT_EQ(suggest_key("PTO.Inertia"), "pto.inertia");
}

// ---------------------------------------------------------------------------------------------
// Defaults

TEST(ConfigDefaults, AreThePapersTable1) {
  const Config c = ConfigBuilder().build();
  EXPECT_EQ(c.wave.amplitude, 1.0);
  EXPECT_EQ(c.wave.frequency, 0.2);
  EXPECT_EQ(c.buoy.radius, 0.5);
  EXPECT_EQ(c.buoy.mass, 200.0);
  EXPECT_EQ(c.water.density, 997.0);
  EXPECT_EQ(c.hydro.drag_coefficient, 0.45);
  EXPECT_EQ(c.pto.spool_tension, 100.0);
  EXPECT_EQ(c.sim.duration, 60.0);
  EXPECT_EQ(c.sim.dt, 0.02);
  EXPECT_EQ(c.generator.back_torque, 6.36);
  EXPECT_EQ(c.pto.friction, 0.5);
  EXPECT_EQ(c.generator.start_torque, 5.0);
  EXPECT_EQ(c.pto.inertia, 0.1);
  EXPECT_EQ(c.pto.gear_ratio, 1.0);
  EXPECT_EQ(c.control.threshold_rpm, 0.0);
  EXPECT_EQ(c.pto.sprocket_radius, 0.05);
  EXPECT_EQ(c.pto.chain_ratio, 1.0);
  EXPECT_EQ(c.generator.power_constant, 16.6);
}

TEST(ConfigDefaults, EqualTheStructDefaults) {
  const Config built = ConfigBuilder().build();
  expect_same(built, Config{});
  EXPECT_NO_THROW(validate(Config{}));
  EXPECT_EQ(ConfigBuilder().location_of("pto.inertia").str(), "default");
}

TEST(ConfigDefaults, ModifiedConfigIsValid) {
  EXPECT_NO_THROW(validate(modified_config()));
}

// ---------------------------------------------------------------------------------------------
// TOML output and round trip

TEST(ConfigToml, DefaultsRoundTrip) {
  for (const bool comments : {true, false}) {
    const std::string text = config_to_toml(Config{}, comments);
    ConfigBuilder builder;
    builder.load_string(text, "defaults.toml");
    expect_same(builder.build(), Config{});
  }
}

TEST(ConfigToml, ModifiedRoundTrip) {
  const Config modified = modified_config();
  for (const bool comments : {true, false}) {
    const std::string text = config_to_toml(modified, comments);
    ConfigBuilder builder;
    builder.load_string(text, "modified.toml");
    const Config loaded = builder.build();
    expect_same(loaded, modified);
    EXPECT_EQ(loaded.wave.amplitude, 0.1 + 0.2);
    EXPECT_EQ(loaded.wave.frequency, 1.0 / 3.0);
    EXPECT_EQ(loaded.sim.scheme, Scheme::rk4);
    EXPECT_EQ(loaded.hydro.drag_model, DragModel::relative);
    EXPECT_FALSE(loaded.hydro.froude_krylov);
  }
}

TEST(ConfigToml, LayoutAndComments) {
  const std::string text = config_to_toml(Config{}, true);
  EXPECT_EQ(
      text.rfind("# wavebuoy configuration. Defaults are the paper's Table 1. SI units.\n", 0), 0U);
  EXPECT_TRUE(contains(text, "\n[wave]\n"));
  EXPECT_TRUE(contains(text, "\n\n[buoy]\n"));
  EXPECT_TRUE(contains(text, "\n\n[sim]\n"));
  EXPECT_TRUE(contains(text, "[kg m^2] (> 0)\ninertia = 0.1\n"));
  EXPECT_TRUE(contains(text, "[m] (>= 0)\namplitude = 1.0\n"));
  EXPECT_TRUE(contains(text, "(one of: rk4, adaptive)\nscheme = \"adaptive\"\n"));
  EXPECT_TRUE(contains(text, "(true or false)\nfroude_krylov = true\n"));
  EXPECT_TRUE(contains(text, "(in (0, 0.01])\nrtol = 1e-06\n"));
  EXPECT_TRUE(contains(text, "duration = 60.0\n"));
  EXPECT_TRUE(contains(text, "Load-control threshold L"));

  const std::string plain = config_to_toml(Config{}, false);
  EXPECT_FALSE(contains(plain, "[kg m^2]"));
  EXPECT_TRUE(contains(plain, "[pto]\nspool_tension = 100.0\n"));
}

TEST(ConfigToml, GetText) {
  const Config c;
  EXPECT_EQ(get_text(c, "pto.inertia"), "0.1");
  EXPECT_EQ(get_text(c, "sim.duration"), "60.0");
  EXPECT_EQ(get_text(c, "sim.rtol"), "1e-06");
  EXPECT_EQ(get_text(c, "hydro.froude_krylov"), "true");
  EXPECT_EQ(get_text(c, "sim.scheme"), "\"adaptive\"");
  EXPECT_EQ(get_text(c, "hydro.drag_model"), "\"absolute\"");
  EXPECT_THROW((void)get_text(c, "sim.shceme"), ConfigError);
}

// ---------------------------------------------------------------------------------------------
// TOML loading

TEST(ConfigLoad, FileSetsValuesAndLocations) {
  ConfigBuilder builder;
  const std::string path = kDataDir + "/case.toml";
  builder.load_file(path);
  const Config c = builder.build();
  EXPECT_EQ(c.wave.amplitude, 0.75);
  EXPECT_EQ(c.wave.frequency, 0.25);
  EXPECT_EQ(c.pto.chain_ratio, 4.0);  // TOML integer accepted for a real key
  EXPECT_EQ(c.pto.gear_ratio, 2.2);
  EXPECT_EQ(c.control.threshold_rpm, 190.0);
  EXPECT_EQ(c.sim.scheme, Scheme::rk4);
  EXPECT_EQ(c.sim.duration, 30.0);
  EXPECT_EQ(c.buoy.radius, 0.5);  // untouched keys keep the defaults
  EXPECT_EQ(builder.location_of("pto.gear_ratio").str(), path + ":8:14");
  EXPECT_EQ(builder.location_of("sim.scheme").str(), path + ":15:10");
  EXPECT_EQ(builder.location_of("buoy.radius").str(), "default");
}

TEST(ConfigLoad, MissingFileOrADirectoryIsBadInputNamingItsLabel) {
  ConfigBuilder builder;
  const std::string path = kDataDir + "/does_not_exist.toml";
  try {
    builder.load_file(path, "--config");
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--config " + path + ": cannot read: No such file", 0),
              0U)
        << e.what();
  }
  try {
    builder.load_file(kDataDir);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "configuration file " + kDataDir + ": is a directory");
  }
}

TEST(ConfigLoad, UnknownKeyInFile) {
  ConfigBuilder builder;
  const std::string path = kDataDir + "/typo.toml";
  try {
    builder.load_file(path);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ":5:3: unknown key 'pto.gear_ratoi' (did you mean 'pto.gear_ratio'?)");
    EXPECT_EQ(e.key(), "pto.gear_ratoi");
  }
}

TEST(ConfigLoad, UnknownKeyLocationAndSuggestion) {
  const ConfigError e =
      load_error("[wave]\namplitude = 1.0\n\n[pto]\ninertia = 0.2\ngear_ratoi = 2.0\n");
  EXPECT_TRUE(contains(e.what(), "case.toml:6:1")) << e.what();
  EXPECT_TRUE(contains(e.what(), "unknown key 'pto.gear_ratoi'")) << e.what();
  EXPECT_TRUE(contains(e.what(), "did you mean 'pto.gear_ratio'?")) << e.what();
  EXPECT_EQ(e.where().line, 6);
  EXPECT_EQ(e.where().column, 1);
  EXPECT_EQ(e.where().origin, "case.toml");
}

TEST(ConfigLoad, FirstErrorInDocumentOrder) {
  const ConfigError e = load_error("[sim]\nzzz = 1\n[wave]\nampl = 1\n");
  EXPECT_EQ(e.key(), "sim.zzz");
  EXPECT_EQ(e.where().line, 2);
}

TEST(ConfigLoad, DottedKeysAtTopLevel) {
  ConfigBuilder builder;
  builder.load_string("pto.inertia = 0.3\nsim.scheme = \"rk4\"\n", "case.toml");
  EXPECT_EQ(builder.current().pto.inertia, 0.3);
  EXPECT_EQ(builder.current().sim.scheme, Scheme::rk4);
  const ConfigError e = load_error("pto.gear_ratoi = 2\n");
  EXPECT_TRUE(contains(e.what(), "did you mean 'pto.gear_ratio'?")) << e.what();
  EXPECT_EQ(e.where().line, 1);
}

TEST(ConfigLoad, UnknownSection) {
  const ConfigError e = load_error("[wave]\namplitude = 1.0\n[pot]\ninertia = 0.2\n");
  EXPECT_TRUE(contains(e.what(), "case.toml:3:")) << e.what();
  EXPECT_TRUE(contains(e.what(), "unknown section 'pot' (did you mean 'pto'?)")) << e.what();

  EXPECT_TRUE(contains(load_error("[simulation]\ndt = 0.01\n").what(),
                       "unknown section 'simulation' (did you mean 'sim'?)"));
  EXPECT_TRUE(contains(load_error("[gear_ratio]\n").what(),
                       "unknown section 'gear_ratio' (did you mean 'pto.gear_ratio'?)"));

  const ConfigError top = load_error("# comment\nduration = 10.0\n");
  EXPECT_TRUE(
      contains(top.what(), "case.toml:2:1: unknown key 'duration' (did you mean 'sim.duration'?)"))
      << top.what();

  const ConfigError not_table = load_error("pto = 3\n");
  EXPECT_TRUE(contains(not_table.what(), "must be a table")) << not_table.what();
  EXPECT_TRUE(contains(not_table.what(), "case.toml:1:")) << not_table.what();
}

TEST(ConfigLoad, WrongTypes) {
  {
    const ConfigError e = load_error("[pto]\ngear_ratio = \"two\"\n");
    EXPECT_EQ(std::string(e.what()),
              "case.toml:2:14: pto.gear_ratio must be a number (got string \"two\")");
    EXPECT_EQ(e.key(), "pto.gear_ratio");
    EXPECT_EQ(e.message(), "pto.gear_ratio must be a number (got string \"two\")");
  }
  {
    const ConfigError e = load_error("[pto]\ngear_ratio = true\n");
    EXPECT_TRUE(contains(e.what(), "must be a number (got boolean true)")) << e.what();
  }
  {
    const ConfigError e = load_error("[pto]\ngear_ratio = [1, 2]\n");
    EXPECT_TRUE(contains(e.what(), "must be a number (got array)")) << e.what();
  }
  {
    const ConfigError e = load_error("[pto]\ngear_ratio.x = 1\n");
    EXPECT_TRUE(contains(e.what(), "pto.gear_ratio must be a number (got table)")) << e.what();
  }
  {
    const ConfigError e = load_error("[sim]\nduration = 2020-01-01\n");
    EXPECT_TRUE(contains(e.what(), "case.toml:2:12: sim.duration must be a number (got date"))
        << e.what();
  }
  {
    const ConfigError e = load_error("[sim.extra]\na = 1\n");
    EXPECT_TRUE(contains(e.what(), "unknown key 'sim.extra'")) << e.what();
  }
  {
    const ConfigError e = load_error("[hydro]\nfroude_krylov = \"yes\"\n");
    EXPECT_TRUE(
        contains(e.what(), "hydro.froude_krylov must be true or false (got string \"yes\")"))
        << e.what();
  }
  {
    const ConfigError e = load_error("[sim]\nscheme = \"rk45\"\n");
    EXPECT_EQ(std::string(e.what()),
              "case.toml:2:10: sim.scheme must be one of rk4, adaptive (got \"rk45\")");
  }
  {
    const ConfigError e = load_error("[sim]\nscheme = 4\n");
    EXPECT_TRUE(contains(e.what(), "sim.scheme must be one of rk4, adaptive (got integer 4)"))
        << e.what();
  }
  {
    const ConfigError e = load_error("[hydro]\ndrag_model = \"Relative\"\n");
    EXPECT_TRUE(contains(e.what(), "must be one of absolute, relative")) << e.what();
  }
}

TEST(ConfigLoad, PerKeyRangesWithLocation) {
  {
    const ConfigError e = load_error("[buoy]\nradius = 0.0\n");
    EXPECT_EQ(std::string(e.what()), "case.toml:2:10: buoy.radius must be > 0 (got 0)");
  }
  {
    const ConfigError e = load_error("[buoy]\nradius = -0.5\n");
    EXPECT_EQ(std::string(e.what()), "case.toml:2:10: buoy.radius must be > 0 (got -0.5)");
  }
  {
    const ConfigError e = load_error("[buoy]\nmass = -1\n");
    EXPECT_EQ(std::string(e.what()), "case.toml:2:8: buoy.mass must be > 0 (got -1)");
  }
  {
    const ConfigError e = load_error("[sim]\n\ndt = 0\n");
    EXPECT_EQ(std::string(e.what()), "case.toml:3:6: sim.dt must be > 0 (got 0)");
  }
  {
    const ConfigError e = load_error("[pto]\ninertia = -0.1\n");
    EXPECT_EQ(e.message(), "pto.inertia must be > 0 (got -0.1)");
  }
  {
    const ConfigError e = load_error("[pto]\nfriction = -0.5\n");
    EXPECT_EQ(e.message(), "pto.friction must be >= 0 (got -0.5)");
  }
  {
    const ConfigError e = load_error("[sim]\nrtol = 0.5\n");
    EXPECT_EQ(e.message(), "sim.rtol must be in (0, 0.01] (got 0.5)");
  }
  {
    const ConfigError e = load_error("[wave]\nphase = inf\n");
    EXPECT_EQ(e.message(), "wave.phase must be finite (got inf)");
  }
  {
    const ConfigError e = load_error("[wave]\namplitude = nan\n");
    EXPECT_TRUE(contains(e.message(), "wave.amplitude must be finite")) << e.what();
  }
  ConfigBuilder ok;
  EXPECT_NO_THROW(
      ok.load_string("[wave]\nphase = -3.5\namplitude = 0\n[sim]\nrtol = 0.01\n", "case.toml"));
}

TEST(ConfigLoad, SyntaxErrorLocation) {
  const ConfigError e = load_error("[wave]\namplitude = = 1\n");
  EXPECT_EQ(e.where().origin, "case.toml");
  EXPECT_EQ(e.where().line, 2);
  EXPECT_GT(e.where().column, 0);
  EXPECT_TRUE(contains(e.what(), "case.toml:2:")) << e.what();

  const ConfigError dup = load_error("[pto]\ninertia = 1.0\ninertia = 2.0\n");
  EXPECT_EQ(dup.where().line, 3);
}

TEST(ConfigLoad, FailedLoadLeavesConfigUnchanged) {
  ConfigBuilder builder;
  EXPECT_THROW(builder.load_string("[pto]\ninertia = 0.3\ngear_ratoi = 1\n", "case.toml"),
               ConfigError);
  EXPECT_EQ(builder.current().pto.inertia, 0.1);
  EXPECT_EQ(builder.location_of("pto.inertia").str(), "default");
}

// ---------------------------------------------------------------------------------------------
// Cross-key validation

TEST(ConfigValidate, DtAboveATenthOfThePeriod) {
  const ConfigError e = build_error("[sim]\ndt = 1.0\n");
  EXPECT_EQ(std::string(e.what()),
            "case.toml:2:6: sim.dt = 1 s is above a tenth of the wave period (0.5 s)");
  EXPECT_EQ(e.key(), "sim.dt");
  // Exactly a tenth is allowed.
  ConfigBuilder ok;
  ok.load_string("[sim]\ndt = 0.5\n", "case.toml");
  EXPECT_NO_THROW((void)ok.build());
  // Located at the frequency when only the frequency was set.
  const ConfigError f = build_error("[wave]\nfrequency = 10.0\n");
  EXPECT_TRUE(contains(f.what(), "case.toml:2:13: sim.dt = 0.02 s is above")) << f.what();
}

TEST(ConfigValidate, TooHeavyToFloat) {
  const ConfigError e = build_error("[buoy]\nmass = 600.0\n");
  EXPECT_TRUE(contains(e.what(),
                       "case.toml:2:8: buoy too heavy to float: weight + spool tension "
                       "= 5986.0 N exceeds the buoyancy of the fully submerged sphere ("))
      << e.what();
  EXPECT_TRUE(contains(e.what(), " N)")) << e.what();
  EXPECT_EQ(e.key(), "buoy.mass");

  // Only the radius was set: the error points at it.
  const ConfigError r = build_error("\n[buoy]\nradius = 0.3\n");
  EXPECT_TRUE(contains(r.what(), "case.toml:3:10: buoy too heavy to float")) << r.what();

  // Spool tension counts too.
  const ConfigError t = build_error("[pto]\nspool_tension = 4000.0\n");
  EXPECT_TRUE(contains(t.what(), "case.toml:2:17: buoy too heavy")) << t.what();
}

TEST(ConfigValidate, DefaultLocationAndWhereMap) {
  Config c;
  c.buoy.mass = 1000.0;
  const ConfigError e = validate_error(c);
  EXPECT_EQ(e.where().str(), "default");
  EXPECT_EQ(std::string(e.what()).rfind("default: buoy too heavy to float", 0), 0U) << e.what();

  SourceLocation radius_loc;
  radius_loc.origin = "a.toml";
  radius_loc.line = 4;
  radius_loc.column = 10;
  const ConfigError w = validate_error(c, {{"buoy.radius", radius_loc}});
  EXPECT_EQ(w.where().str(), "a.toml:4:10");

  Config bad;
  bad.pto.inertia = -0.1;
  EXPECT_EQ(std::string(validate_error(bad).what()), "default: pto.inertia must be > 0 (got -0.1)");
}

TEST(ConfigValidate, OtherCrossKeyRules) {
  {
    Config c;
    c.sim.duration = 0.01;
    EXPECT_EQ(validate_error(c).message(), "sim.dt = 0.02 s exceeds sim.duration = 0.01 s");
  }
  {
    Config c;
    c.wave.depth = 3.0;  // must be > 2*(0.5 + 1) = 3
    const ConfigError e = validate_error(c);
    EXPECT_EQ(e.key(), "wave.depth");
    EXPECT_TRUE(contains(e.message(), "wave.depth = 3 m")) << e.what();
    c.wave.depth = 3.5;
    EXPECT_NO_THROW(validate(c));
  }
  {
    Config c;
    c.control.threshold_rpm = 100.0;
    c.control.hysteresis_rpm = 150.0;
    EXPECT_EQ(validate_error(c).key(), "control.hysteresis_rpm");
    c.control.hysteresis_rpm = 100.0;
    EXPECT_NO_THROW(validate(c));
  }
  {
    Config c;
    c.sim.average_start = 60.0;  // window [60, 60) is empty
    EXPECT_EQ(validate_error(c).key(), "sim.average_start");
    c.sim.average_start = 10.0;
    c.sim.average_end = 5.0;
    EXPECT_EQ(validate_error(c).key(), "sim.average_start");
    c.sim.average_end = 70.0;
    EXPECT_EQ(validate_error(c).key(), "sim.average_end");
    c.sim.average_end = 60.0;
    EXPECT_NO_THROW(validate(c));
  }
  {
    Config c;
    c.sim.output_dt = 61.0;
    EXPECT_EQ(validate_error(c).key(), "sim.output_dt");
  }
  {
    Config c;
    c.sim.max_step = 61.0;
    EXPECT_EQ(validate_error(c).key(), "sim.max_step");
  }
}

// ---------------------------------------------------------------------------------------------
// Overrides and layers

TEST(ConfigOverride, ValidForms) {
  ConfigBuilder b;
  b.apply_override("pto.gear_ratio=2.2");
  EXPECT_EQ(b.current().pto.gear_ratio, 2.2);
  EXPECT_EQ(b.location_of("pto.gear_ratio").str(), "set pto.gear_ratio=2.2");

  b.apply_override("control.threshold_rpm=190");
  EXPECT_EQ(b.current().control.threshold_rpm, 190.0);

  b.apply_override("sim.scheme=rk4");
  EXPECT_EQ(b.current().sim.scheme, Scheme::rk4);
  b.apply_override("sim.scheme=adaptive");
  EXPECT_EQ(b.current().sim.scheme, Scheme::adaptive);
  b.apply_override("sim.scheme=\"rk4\"");
  EXPECT_EQ(b.current().sim.scheme, Scheme::rk4);

  b.apply_override("hydro.froude_krylov=false");
  EXPECT_FALSE(b.current().hydro.froude_krylov);
  b.apply_override("hydro.drag_model=relative");
  EXPECT_EQ(b.current().hydro.drag_model, DragModel::relative);

  b.apply_override("  pto.inertia = 0.3  ");
  EXPECT_EQ(b.current().pto.inertia, 0.3);
  b.apply_override("sim.rtol=1e-6");
  EXPECT_EQ(b.current().sim.rtol, 1e-6);

  b.set("wave.phase", "-1.5", SourceLocation{"api"});
  EXPECT_EQ(b.current().wave.phase, -1.5);
  EXPECT_EQ(b.location_of("wave.phase").str(), "api");
  EXPECT_NO_THROW((void)b.build());
}

TEST(ConfigOverride, BadForms) {
  EXPECT_TRUE(contains(override_error("pto.gear_ratio").what(), "expected section.key=value"));
  EXPECT_TRUE(contains(override_error("=2").what(), "missing key"));
  EXPECT_TRUE(contains(override_error("pto.gear_ratio=").what(), "pto.gear_ratio has no value"));
  EXPECT_EQ(std::string(override_error("pto.gear_ratio=two").what()),
            "set pto.gear_ratio=two: pto.gear_ratio must be a number (got \"two\")");
  EXPECT_EQ(std::string(override_error("sim.scheme=rk45").what()),
            "set sim.scheme=rk45: sim.scheme must be one of rk4, adaptive (got \"rk45\")");
  EXPECT_TRUE(contains(override_error("sim.scheme=\"rk45\"").what(),
                       "must be one of rk4, adaptive (got \"rk45\")"));
  EXPECT_EQ(std::string(override_error("pto.gear_ratoi=2").what()),
            "set pto.gear_ratoi=2: unknown key 'pto.gear_ratoi' (did you mean "
            "'pto.gear_ratio'?)");
  EXPECT_TRUE(contains(override_error("gear_ratio=2").what(), "did you mean 'pto.gear_ratio'?"));
  EXPECT_TRUE(contains(override_error("hydro.froude_krylov=1").what(),
                       "must be true or false (got integer 1)"));
  EXPECT_TRUE(contains(override_error("hydro.froude_krylov=yes").what(),
                       "must be true or false (got \"yes\")"));
  EXPECT_EQ(std::string(override_error("pto.gear_ratio=-1").what()),
            "set pto.gear_ratio=-1: pto.gear_ratio must be > 0 (got -1)");
  EXPECT_TRUE(contains(override_error("pto.gear_ratio=1 2").what(), "must be a number"));
  EXPECT_TRUE(contains(override_error("pto.gear_ratio=1\nsim.dt = 2").what(), "must be a number"));
  EXPECT_TRUE(contains(override_error("sim.scheme=true").what(), "(got boolean true)"));

  ConfigBuilder b;
  EXPECT_THROW(b.apply_override("pto.inertia=-3"), ConfigError);
  EXPECT_EQ(b.current().pto.inertia, 0.1);
  EXPECT_EQ(b.location_of("pto.inertia").str(), "default");
}

TEST(ConfigOverride, LaterLayersOverrideEarlier) {
  ConfigBuilder b;
  const std::string path = kDataDir + "/case.toml";
  b.load_file(path);
  EXPECT_EQ(b.current().pto.gear_ratio, 2.2);
  EXPECT_EQ(b.location_of("pto.gear_ratio").str(), path + ":8:14");

  b.load_string("[pto]\ngear_ratio = 3.0\n", "second.toml");
  EXPECT_EQ(b.current().pto.gear_ratio, 3.0);
  EXPECT_EQ(b.location_of("pto.gear_ratio").str(), "second.toml:2:14");
  EXPECT_EQ(b.current().pto.chain_ratio, 4.0);  // from the first file, still there
  EXPECT_EQ(b.location_of("pto.chain_ratio").str(), path + ":7:15");

  b.load_json(nlohmann::json{{"pto", {{"gear_ratio", 3.5}}}}, "dict");
  EXPECT_EQ(b.current().pto.gear_ratio, 3.5);
  EXPECT_EQ(b.location_of("pto.gear_ratio").str(), "dict");

  b.apply_override("pto.gear_ratio=4");
  const Config c = b.build();
  EXPECT_EQ(c.pto.gear_ratio, 4.0);
  EXPECT_EQ(c.sim.scheme, Scheme::rk4);
  EXPECT_EQ(b.location_of("pto.gear_ratio").str(), "set pto.gear_ratio=4");

  // A validation error located at the override that caused it.
  b.apply_override("sim.dt=1");
  try {
    (void)b.build();
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("set sim.dt=1: sim.dt = 1 s is above", 0), 0U)
        << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// JSON

TEST(ConfigJson, LoadNestedAndDotted) {
  ConfigBuilder b;
  b.load_json(nlohmann::json::parse(R"({
      "pto": {"inertia": 0.2, "chain_ratio": 4},
      "sim": {"scheme": "rk4", "duration": 30},
      "hydro": {"froude_krylov": false, "drag_model": "relative"},
      "wave.amplitude": 0.5,
      "control.threshold_rpm": 120
    })"),
              "params.json");
  const Config c = b.build();
  EXPECT_EQ(c.pto.inertia, 0.2);
  EXPECT_EQ(c.pto.chain_ratio, 4.0);
  EXPECT_EQ(c.sim.scheme, Scheme::rk4);
  EXPECT_EQ(c.sim.duration, 30.0);
  EXPECT_FALSE(c.hydro.froude_krylov);
  EXPECT_EQ(c.hydro.drag_model, DragModel::relative);
  EXPECT_EQ(c.wave.amplitude, 0.5);
  EXPECT_EQ(c.control.threshold_rpm, 120.0);
  EXPECT_EQ(b.location_of("pto.inertia").str(), "params.json");
  EXPECT_EQ(b.location_of("wave.amplitude").str(), "params.json");
}

TEST(ConfigJson, Errors) {
  const auto json_error = [](const nlohmann::json& j) {
    ConfigBuilder b;
    try {
      b.load_json(j, "dict");
    } catch (const ConfigError& e) {
      EXPECT_EQ(b.current().pto.gear_ratio, 1.0);  // unchanged
      return std::string(e.what());
    }
    ADD_FAILURE() << "no ConfigError for " << j.dump();
    return std::string();
  };
  EXPECT_EQ(json_error({{"pto", {{"gear_ratio", 2.0}, {"inertia", "two"}}}}),
            "dict: pto.inertia must be a number (got string \"two\")");
  EXPECT_EQ(json_error({{"pto", {{"gear_ratoi", 2.0}}}}),
            "dict: unknown key 'pto.gear_ratoi' (did you mean 'pto.gear_ratio'?)");
  EXPECT_EQ(json_error({{"pto.gear_ratoi", 2.0}}),
            "dict: unknown key 'pto.gear_ratoi' (did you mean 'pto.gear_ratio'?)");
  EXPECT_TRUE(contains(json_error({{"pot", {{"inertia", 2.0}}}}),
                       "unknown section 'pot' (did you mean 'pto'?)"));
  EXPECT_TRUE(contains(json_error({{"pto", 3}}), "must be an object"));
  EXPECT_TRUE(contains(json_error(nlohmann::json::array({1, 2})), "must be a JSON object"));
  EXPECT_TRUE(contains(json_error({{"sim", {{"scheme", "rk45"}}}}),
                       "sim.scheme must be one of rk4, adaptive (got \"rk45\")"));
  EXPECT_TRUE(contains(json_error({{"hydro", {{"froude_krylov", 0}}}}), "must be true or false"));
  EXPECT_TRUE(contains(json_error({{"buoy", {{"radius", 0}}}}), "buoy.radius must be > 0 (got 0)"));
  EXPECT_TRUE(contains(json_error({{"buoy", {{"radius", nullptr}}}}), "(got null)"));
}

TEST(ConfigJson, OutputStructureAndRoundTrip) {
  const nlohmann::json j = config_to_json(Config{});
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.size(), 9U);
  std::size_t keys = 0;
  for (const auto& [section, values] : j.items()) {
    ASSERT_TRUE(values.is_object()) << section;
    keys += values.size();
  }
  // The circuit generator's 10 keys (docs/model.md §15) are written only for generator.model =
  // circuit (or when set), the compliant chain's 2 (§16) only for pto.chain_stiffness > 0, the
  // control policies' 13 (§17) only for one of §17's policies, the hull's 6 (§18) only for a
  // shape that is not the sphere.
  EXPECT_EQ(keys, config_schema().size() - 31);
  EXPECT_FALSE(j["generator"].contains("model"));
  {
    Config circuit;
    circuit.generator.model = GeneratorModel::circuit;
    std::size_t all = 0;
    const nlohmann::json jc = config_to_json(circuit);
    for (const auto& [section, values] : jc.items()) all += values.size();
    EXPECT_EQ(all, config_schema().size() - 21);
    circuit.pto.chain_stiffness = 1e5;
    all = 0;
    const nlohmann::json jk = config_to_json(circuit);
    for (const auto& [section, values] : jk.items()) all += values.size();
    EXPECT_EQ(all, config_schema().size() - 19);
    circuit.control.policy = LoadPolicy::latch;
    all = 0;
    const nlohmann::json jl = config_to_json(circuit);
    for (const auto& [section, values] : jl.items()) all += values.size();
    EXPECT_EQ(all, config_schema().size() - 6);
    circuit.buoy.shape = hull::Shape::cylinder;
    all = 0;
    const nlohmann::json jh = config_to_json(circuit);
    for (const auto& [section, values] : jh.items()) all += values.size();
    EXPECT_EQ(all, config_schema().size());
  }
  EXPECT_TRUE(j["pto"]["inertia"].is_number_float());
  EXPECT_EQ(j["pto"]["inertia"].get<double>(), 0.1);
  EXPECT_TRUE(j["sim"]["duration"].is_number_float());
  EXPECT_EQ(j["sim"]["scheme"], "adaptive");
  EXPECT_EQ(j["hydro"]["drag_model"], "absolute");
  EXPECT_TRUE(j["hydro"]["froude_krylov"].is_boolean());
  EXPECT_EQ(j["hydro"]["froude_krylov"].get<bool>(), true);

  const Config modified = modified_config();
  ConfigBuilder b;
  b.load_json(config_to_json(modified), "dict");
  expect_same(b.build(), modified);
  // Through JSON text too.
  ConfigBuilder t;
  t.load_json(nlohmann::json::parse(config_to_json(modified).dump()), "text");
  expect_same(t.build(), modified);
}

// ---------------------------------------------------------------------------------------------
// Numeric access

TEST(ConfigAccess, GetAndSetNumber) {
  Config c;
  EXPECT_EQ(get_number(c, "pto.inertia"), 0.1);
  EXPECT_EQ(get_number(c, "generator.power_constant"), 16.6);
  set_number(c, "pto.inertia", 0.25);
  EXPECT_EQ(c.pto.inertia, 0.25);
  EXPECT_EQ(get_number(c, "pto.inertia"), 0.25);
  set_number(c, "wave.phase", -2.0);
  EXPECT_EQ(c.wave.phase, -2.0);

  try {
    set_number(c, "pto.inertia", -1.0);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "set_number: pto.inertia must be > 0 (got -1)");
  }
  EXPECT_EQ(c.pto.inertia, 0.25);
  EXPECT_THROW(set_number(c, "sim.rtol", 0.1), ConfigError);
  EXPECT_THROW(set_number(c, "wave.phase", std::nan("")), ConfigError);
  EXPECT_THROW((void)get_number(c, "sim.scheme"), ConfigError);
  EXPECT_THROW(set_number(c, "hydro.froude_krylov", 1.0), ConfigError);
  try {
    (void)get_number(c, "pto.inertai");
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(contains(e.what(), "did you mean 'pto.inertia'?")) << e.what();
  }
  // Every real key is reachable by name.
  const Config defaults;
  for (const KeySpec& spec : config_schema()) {
    if (spec.kind != KeySpec::Kind::real) continue;
    Config x;
    const double v0 = get_number(x, spec.key);
    const double v = std::isnan(v0) ? 0.25 : v0 + 0.001;  // NaN: unset (sim.initial_z)
    set_number(x, spec.key, v);
    EXPECT_EQ(get_number(x, spec.key), v) << spec.key;
    EXPECT_EQ(get_text(x, spec.key) == get_text(defaults, spec.key), false) << spec.key;
  }
}

// ---------------------------------------------------------------------------------------------
// Layering (layers.hpp): base, configuration, shortcuts, overrides

// The first two layers as the program gives them for a command with a base override (as
// `wavebuoy study`: sim.scheme=rk4) and `--config FILE`.
ConfigLayers cli_like_layers(const std::string& file) {
  ConfigLayers layers;
  layers.base.push_back(ConfigSetting::assignment("sim.scheme=rk4", "--set sim.scheme=rk4"));
  layers.config = ConfigSource::file(file);
  return layers;
}

ConfigError layers_error(const ConfigLayers& layers) {
  try {
    (void)layered_config(layers);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError from the layers";
  return ConfigError(SourceLocation{}, "", "none");
}

TEST(ConfigLayers, NoLayersAreTheDefaults) {
  expect_same(layered_config(ConfigLayers{}), Config{});
  EXPECT_EQ(layered_builder(ConfigLayers{}).location_of("sim.dt").str(), "default");
}

TEST(ConfigLayers, FileBeatsBase) {
  const std::string path = kDataDir + "/case.toml";  // sim.scheme = "rk4", pto.gear_ratio = 2.2
  ConfigLayers layers;
  layers.base.push_back(ConfigSetting::assignment("sim.scheme=adaptive", "base"));
  layers.base.push_back(ConfigSetting::assignment("pto.inertia=0.3", "base"));
  layers.config = ConfigSource::file(path);
  const ConfigBuilder b = layered_builder(layers);
  EXPECT_EQ(b.current().sim.scheme, Scheme::rk4);
  EXPECT_EQ(b.location_of("sim.scheme").str(), path + ":15:10");
  EXPECT_EQ(b.current().pto.inertia, 0.3);  // the file does not set it
  EXPECT_EQ(b.location_of("pto.inertia").str(), "base");
}

TEST(ConfigLayers, ShortcutBeatsFileAndSetBeatsShortcut) {
  const std::string path = kDataDir + "/case.toml";  // pto.gear_ratio = 2.2 at 8:14
  ConfigLayers layers = cli_like_layers(path);
  layers.shortcuts.push_back(ConfigSetting::text_value("pto.gear_ratio", "3", "--gear 3"));
  ConfigBuilder b = layered_builder(layers);
  EXPECT_EQ(b.current().pto.gear_ratio, 3.0);
  EXPECT_EQ(b.location_of("pto.gear_ratio").str(), "--gear 3");
  EXPECT_EQ(b.current().pto.chain_ratio, 4.0);  // from the file, still there
  EXPECT_EQ(b.location_of("pto.chain_ratio").str(), path + ":7:15");

  layers.overrides.push_back(
      ConfigSetting::assignment("pto.gear_ratio=3.5", "--set pto.gear_ratio=3.5"));
  b = layered_builder(layers);
  EXPECT_EQ(b.current().pto.gear_ratio, 3.5);
  EXPECT_EQ(b.location_of("pto.gear_ratio").str(), "--set pto.gear_ratio=3.5");

  // Overrides in order: the last one wins.
  layers.overrides.push_back(ConfigSetting::assignment("pto.gear_ratio=4", "second"));
  EXPECT_EQ(layered_config(layers).pto.gear_ratio, 4.0);
}

TEST(ConfigLayers, ExtraShortcutsBetweenSimShortcutsAndSets) {
  // The program: the sim shortcuts, then a command's own (the bench's), then each --set.
  ConfigLayers layers;
  layers.shortcuts.push_back(ConfigSetting::text_value("sim.dt", "0.01", "--dt 0.01"));
  layers.shortcuts.push_back(
      ConfigSetting::text_value("bench.frequency", "0.5", "--frequency 0.5"));
  layers.shortcuts.push_back(ConfigSetting::text_value("sim.dt", "0.02", "--extra-dt 0.02"));
  layers.overrides.push_back(
      ConfigSetting::assignment("bench.frequency=0.4", "--set bench.frequency=0.4"));
  const ConfigBuilder b = layered_builder(layers);
  EXPECT_EQ(b.current().sim.dt, 0.02);
  EXPECT_EQ(b.location_of("sim.dt").str(), "--extra-dt 0.02");
  EXPECT_EQ(b.current().bench.frequency, 0.4);
  EXPECT_EQ(b.location_of("bench.frequency").str(), "--set bench.frequency=0.4");
}

TEST(ConfigLayers, TextAndJsonValues) {
  ConfigLayers layers;
  layers.config = ConfigSource::toml("[pto]\ninertia = 0.2\n", "<toml string>");
  layers.overrides.push_back(
      ConfigSetting::json_value("pto.gear_ratio", 2.5, "overrides['pto.gear_ratio']=2.5"));
  layers.overrides.push_back(ConfigSetting::json_value(
      "sim", nlohmann::json{{"scheme", "rk4"}, {"dt", 0.01}}, "sim={'scheme': 'rk4'}"));
  layers.overrides.push_back(ConfigSetting::text_value("sim.scheme", "adaptive", "scheme"));
  const ConfigBuilder b = layered_builder(layers);
  EXPECT_EQ(b.current().pto.inertia, 0.2);
  EXPECT_EQ(b.location_of("pto.inertia").str(), "<toml string>:2:11");
  EXPECT_EQ(b.current().pto.gear_ratio, 2.5);
  EXPECT_EQ(b.location_of("pto.gear_ratio").str(), "overrides['pto.gear_ratio']=2.5");
  EXPECT_EQ(b.current().sim.dt, 0.01);  // a section name takes an object of its keys
  EXPECT_EQ(b.location_of("sim.dt").str(), "sim={'scheme': 'rk4'}");
  EXPECT_EQ(b.current().sim.scheme, Scheme::adaptive);

  layers.config = ConfigSource::json(nlohmann::json{{"pto", {{"inertia", 0.4}}}}, "config dict");
  EXPECT_EQ(layered_builder(layers).location_of("pto.inertia").str(), "config dict");
}

TEST(ConfigLayers, ErrorsAtTheirLabels) {
  const std::string path = kDataDir + "/case.toml";
  ConfigLayers layers = cli_like_layers(path);
  layers.shortcuts.push_back(ConfigSetting::text_value("sim.dt", "1", "--dt 1"));
  // Validation names the shortcut that set sim.dt (case.toml sets wave.frequency = 0.25 Hz).
  EXPECT_EQ(std::string(layers_error(layers).what()),
            "--dt 1: sim.dt = 1 s is above a tenth of the wave period (0.4 s)");

  // A per-key error at the setting's label, in its turn.
  layers.shortcuts.push_back(ConfigSetting::text_value("sim.rtol", "1", "--rtol 1"));
  EXPECT_EQ(std::string(layers_error(layers).what()),
            "--rtol 1: sim.rtol must be in (0, 0.01] (got 1)");
  layers.shortcuts.pop_back();

  layers.overrides.push_back(
      ConfigSetting::assignment("pto.gear_ratoi=2", "--set pto.gear_ratoi=2"));
  EXPECT_EQ(
      std::string(layers_error(layers).what()),
      "--set pto.gear_ratoi=2: unknown key 'pto.gear_ratoi' (did you mean 'pto.gear_ratio'?)");
  layers.overrides.clear();

  layers.overrides.push_back(ConfigSetting::json_value("dt", 1, "dt=1"));
  EXPECT_EQ(std::string(layers_error(layers).what()),
            "dt=1: unknown key 'dt' (did you mean 'sim.dt'?)");
  layers.overrides.clear();
  layers.overrides.push_back(ConfigSetting::json_value("sim.dt", "x", "sim__dt='x'"));
  EXPECT_EQ(std::string(layers_error(layers).what()),
            "sim__dt='x': sim.dt must be a number (got string \"x\")");
  layers.overrides.clear();

  // The first bad layer reports: a bad file before a bad shortcut.
  layers.config = ConfigSource::toml("[pto]\ngear_ratio = -2\n", "bad.toml");
  layers.shortcuts.push_back(ConfigSetting::text_value("sim.rtol", "1", "--rtol 1"));
  EXPECT_EQ(std::string(layers_error(layers).what()),
            "bad.toml:2:14: pto.gear_ratio must be > 0 (got -2)");
}

TEST(ConfigLayers, FailureThrownInItsTurn) {
  const ConfigError window(SourceLocation{"--window 5"}, "sim.average_start",
                           "expected --window START:END");
  ConfigLayers layers;
  layers.shortcuts.push_back(ConfigSetting::failed(std::make_exception_ptr(window)));
  layers.overrides.push_back(ConfigSetting::assignment("pto.inertia=-1", "--set pto.inertia=-1"));
  ConfigError e = layers_error(layers);
  EXPECT_EQ(std::string(e.what()), "--window 5: expected --window START:END");
  EXPECT_EQ(e.key(), "sim.average_start");

  // An earlier bad setting reports first.
  layers.shortcuts.insert(layers.shortcuts.begin(),
                          ConfigSetting::text_value("sim.dt", "-1", "--dt -1"));
  e = layers_error(layers);
  EXPECT_EQ(std::string(e.what()), "--dt -1: sim.dt must be > 0 (got -1)");

  // A missing file is bad input, in its turn.
  layers.shortcuts.clear();
  layers.config = ConfigSource::file(kDataDir + "/no_such_file.toml", "--config");
  EXPECT_THROW((void)layered_builder(layers), ConfigError);
}

// ---------------------------------------------------------------------------------------------
// Integer keys (issue #22): typed as integers in the schema, written without a decimal point in
// TOML and as JSON integers, read from an integer or a float with a whole value.

TEST(ConfigIntegerKeys, SchemaTypesThemAsIntegers) {
  for (const char* key : {"wave.seed", "wave.components", "wave.spectrum_row"}) {
    const KeySpec* k = find_key(key);
    ASSERT_NE(k, nullptr) << key;
    EXPECT_EQ(k->kind, KeySpec::Kind::integer) << key;
    EXPECT_EQ(kind_name(k->kind), "integer");
    EXPECT_TRUE(is_numeric(k->kind));
    EXPECT_TRUE(k->has_max) << key;
  }
  const KeySpec* components = find_key("wave.components");
  EXPECT_TRUE(components->has_min);
  EXPECT_EQ(components->min, 1.0);
  EXPECT_TRUE(components->min_inclusive);
  EXPECT_EQ(components->max, 100000.0);
  EXPECT_EQ(find_key("wave.seed")->min, 0.0);
  EXPECT_EQ(find_key("wave.seed")->max, 9007199254740992.0);  // 2^53
  // The physical keys stay real.
  EXPECT_EQ(find_key("wave.hs")->kind, KeySpec::Kind::real);
  EXPECT_EQ(find_key("generator.pole_pairs")->kind, KeySpec::Kind::real);
}

TEST(ConfigIntegerKeys, WrittenAsIntegers) {
  const Config defaults;
  const std::string toml = config_to_toml(defaults);
  EXPECT_TRUE(contains(toml, "\nseed = 0\n")) << toml;
  EXPECT_TRUE(contains(toml, "\ncomponents = 200\n")) << toml;
  EXPECT_TRUE(contains(toml, "\nspectrum_row = 0\n")) << toml;
  EXPECT_FALSE(contains(toml, "seed = 0.0"));
  EXPECT_TRUE(contains(toml, "\ngamma = 3.3\n"));  // a real key keeps its float text
  EXPECT_TRUE(contains(toml, "\nradius = 0.5\n"));
  EXPECT_TRUE(contains(toml, "\nmass = 200.0\n"));
  EXPECT_TRUE(contains(toml, "(a whole number >= 1, at most 100000)")) << toml;

  Config c;
  c.wave.seed = 9007199254740992.0;
  c.wave.components = 64;
  const nlohmann::json j = config_to_json(c);
  EXPECT_TRUE(j["wave"]["seed"].is_number_integer());
  EXPECT_EQ(j["wave"]["seed"].get<std::int64_t>(), 9007199254740992LL);
  EXPECT_TRUE(j["wave"]["components"].is_number_integer());
  EXPECT_EQ(j["wave"]["components"].dump(), "64");
  EXPECT_TRUE(j["wave"]["spectrum_row"].is_number_integer());
  EXPECT_TRUE(j["buoy"]["mass"].is_number_float());
  EXPECT_EQ(get_text(c, "wave.seed"), "9007199254740992");
  EXPECT_EQ(get_text(c, "wave.components"), "64");
}

TEST(ConfigIntegerKeys, ReadFromIntegersAndWholeFloats) {
  ConfigBuilder b;
  b.load_string("[wave]\nseed = 3\ncomponents = 50.0\n", "case.toml");
  EXPECT_EQ(b.current().wave.seed, 3.0);
  EXPECT_EQ(b.current().wave.components, 50.0);
  b.load_json(nlohmann::json{{"wave", {{"seed", 4.0}, {"spectrum_row", 2}}}}, "dict");
  EXPECT_EQ(b.current().wave.seed, 4.0);
  EXPECT_EQ(b.current().wave.spectrum_row, 2.0);
  b.apply_override("wave.seed=5");
  EXPECT_EQ(b.current().wave.seed, 5.0);
  Config c;
  set_number(c, "wave.seed", 6.0);
  EXPECT_EQ(get_number(c, "wave.seed"), 6.0);
}

TEST(ConfigIntegerKeys, OtherValuesRefusedWithTheirLocation) {
  ConfigError e = load_error("[wave]\nseed = 3.5\n");
  EXPECT_EQ(std::string(e.what()),
            "case.toml:2:8: wave.seed must be a whole number >= 0, at most 9007199254740992 "
            "(got float 3.5)");
  EXPECT_EQ(e.key(), "wave.seed");
  e = load_error("[wave]\ntype = \"pm\"\ncomponents = 0\n");
  EXPECT_EQ(std::string(e.what()),
            "case.toml:3:14: wave.components must be a whole number >= 1, at most 100000 (got "
            "integer 0)");
  e = load_error("[wave]\ncomponents = 100001\n");
  EXPECT_TRUE(contains(e.what(), "at most 100000 (got integer 100001)")) << e.what();
  e = load_error("[wave]\nseed = -1\n");
  EXPECT_TRUE(contains(e.what(), "wave.seed must be a whole number >= 0")) << e.what();
  e = load_error("[wave]\nseed = \"7\"\n");
  EXPECT_EQ(std::string(e.what()),
            "case.toml:2:8: wave.seed must be a whole number (got string \"7\")");
  e = load_error("[wave]\nseed = nan\n");
  EXPECT_TRUE(contains(e.what(), "wave.seed must be a whole number")) << e.what();

  ConfigBuilder b;
  try {
    b.load_json(nlohmann::json{{"wave", {{"spectrum_row", 1.25}}}}, "dict");
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& err) {
    EXPECT_EQ(std::string(err.what()),
              "dict: wave.spectrum_row must be a whole number >= 0, at most 1000000000 (got "
              "number 1.25)");
  }
  Config c;
  try {
    set_number(c, "wave.seed", 1.5);
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& err) {
    EXPECT_TRUE(contains(err.what(), "wave.seed = 1.5 must be a whole number")) << err.what();
  }
  // A Config filled in code is checked by validate() too.
  c.wave.components = 2.5;
  EXPECT_THROW(validate(c), ConfigError);
}

TEST(ConfigIntegerKeys, WrittenFileReadsBackToTheSameBytes) {
  // The defaults, and a configuration that is not: an irregular sea with every integer key set,
  // the circuit generator and the compliant chain (their keys are written only then).
  std::vector<Config> configs(2);
  Config& c = configs[1];
  c.wave.type = WaveType::jonswap;
  c.wave.tp = 8.25;
  c.wave.hs = 2.0;
  c.wave.seed = 123456789012.0;
  c.wave.components = 64;
  c.wave.spectrum_row = 3;
  c.pto.inertia = 0.1 + 0.2;  // a real whose shortest text has 17 digits
  c.pto.chain_stiffness = 1e6;
  c.generator.model = GeneratorModel::circuit;
  c.generator.ke = 2.0;
  c.sim.initial_z = -0.125;
  for (const Config& config : configs) {
    for (const bool comments : {true, false}) {
      const std::string a = config_to_toml(config, comments);
      ConfigBuilder b;
      b.load_string(a, "a.toml");
      const std::string again = config_to_toml(b.current(), comments);
      EXPECT_EQ(again, a);
      expect_same(b.current(), config);
      ConfigBuilder j;
      j.load_json(config_to_json(config), "dict");
      EXPECT_EQ(config_to_toml(j.current(), comments), a);
    }
  }
  EXPECT_TRUE(contains(config_to_toml(c), "\nseed = 123456789012\n"));
}

TEST(ConfigReference, MarkdownHasEveryKeyWithTypeAndDefault) {
  const std::string md = config_reference_markdown();
  EXPECT_EQ(md, config_reference_markdown());  // deterministic
  EXPECT_TRUE(contains(md, "\n## [wave]\n"));
  EXPECT_TRUE(contains(md, "\n## [generator]\n"));
  for (const KeySpec& spec : config_schema()) {
    EXPECT_TRUE(contains(md, "\n| `" + spec.key + "` | ")) << spec.key;
  }
  EXPECT_TRUE(contains(md,
                       "\n| `wave.seed` | integer | `0` | - | a whole number >= 0, at most "
                       "9007199254740992 | Random-phase seed: same seed, same sea |\n"))
      << md;
  EXPECT_TRUE(contains(md, "\n| `pto.inertia` | float | `0.1` | kg m^2 | > 0 | "));
  EXPECT_TRUE(contains(md,
                       "\n| `sim.scheme` | string (choice) | `\"adaptive\"` | - | `rk4`, "
                       "`adaptive` | "));
  EXPECT_TRUE(
      contains(md, "\n| `hydro.froude_krylov` | boolean | `true` | - | `true`, `false` | "));
  // Markup in a description is escaped (C_gen, n*GR/r).
  EXPECT_TRUE(contains(md, "C\\_gen")) << md;
  EXPECT_TRUE(contains(md, "n\\*GR/r"));
}

}  // namespace
}  // namespace wavebuoy

// docs/model.md §18: the hull's keys.
namespace wavebuoy {
namespace {

TEST(ConfigHull, ShapesTakeTheirKeysAndRefuseTheOthers) {
  {
    ConfigBuilder b;
    b.load_string("[buoy]\nshape = \"cylinder\"\nradius = 0.35\nheight = 1.0\n", "case.toml");
    const Config c = b.build();
    EXPECT_EQ(c.buoy.shape, hull::Shape::cylinder);
    const auto h = buoy_hull(c);
    EXPECT_NEAR(h->total_volume(), std::numbers::pi * 0.35 * 0.35, 1e-12);
    const std::string toml = config_to_toml(c, false);
    EXPECT_TRUE(contains(toml, "shape = \"cylinder\"\nheight = 1.0\n")) << toml;
    ConfigBuilder back;
    back.load_string(toml, "back.toml");
    expect_same(back.build(), c);
  }
  EXPECT_TRUE(contains(build_error("[buoy]\nheight = 1.0\n").what(),
                       "case.toml:2:10: buoy.height applies to buoy.shape = \"cylinder\", not to "
                       "buoy.shape = \"sphere\""));
  EXPECT_TRUE(
      contains(build_error("[buoy]\nshape = \"cylinder\"\n").what(), "needs buoy.height > 0"));
  EXPECT_TRUE(contains(build_error("[buoy]\nprofile = [[0, 1, 0], [1, 1, 0]]\n").what(),
                       "buoy.profile applies to buoy.shape = \"profile\""));
  EXPECT_TRUE(contains(build_error("[buoy]\nshape = \"profile\"\nradius = 0.4\n"
                                   "profile = [[0, 1, 0], [1, 1, 0]]\n")
                           .what(),
                       "case.toml:3:10: buoy.radius applies to"));
  EXPECT_TRUE(contains(build_error("[buoy]\nshape = \"profile\"\n").what(), "needs buoy.profile"));
  EXPECT_TRUE(contains(build_error("[buoy]\nshape = \"profile\"\n"
                                   "profile = [[-1, 0.5, 0], [-2, 1, 0]]\n")
                           .what(),
                       "case.toml:3:11: buoy.profile: profile point 2: z = -2 is below the "
                       "previous point's z = -1"));
  EXPECT_TRUE(contains(load_error("[buoy]\nprofile = [[0, 1], [1, 1, 0]]\n").what(),
                       "case.toml:2:11: buoy.profile must be an array of [z, r_outer, r_inner] "
                       "number triples (got an array whose element 1 is not an array of 3 "
                       "numbers)"));
  EXPECT_TRUE(contains(load_error("[hydro]\nfk_pressure = \"disc\"\n").what(),
                       "hydro.fk_pressure must be one of axis, ring"));
}

TEST(ConfigHull, EquilibriumMassAtTheDraft) {
  ConfigBuilder b;
  b.load_string(
      "[buoy]\nshape = \"profile\"\nmass = \"equilibrium\"\ndraft = 0.5\n"
      "profile = [[-1.0, 0.4, 0.0], [-0.5, 0.6, 0.1], [1.0, 0.6, 0.1]]\n",
      "case.toml");
  const Config c = b.build();
  EXPECT_TRUE(c.buoy.mass_equilibrium);
  const auto h = buoy_hull(c);
  EXPECT_NEAR(buoy_mass(c), c.water.density * h->submerged_volume(-0.5), 1e-9);
  const std::string toml = config_to_toml(c, false);
  EXPECT_TRUE(contains(toml, "mass = \"equilibrium\"\n")) << toml;
  EXPECT_TRUE(contains(toml, "profile = [[-1.0, 0.4, 0.0], [-0.5, 0.6, 0.1], [1.0, 0.6, 0.1]]\n"))
      << toml;
  const nlohmann::json j = config_to_json(c);
  EXPECT_EQ(j["buoy"]["mass"], "equilibrium");
  ConfigBuilder back;
  back.load_json(j, "dict");
  expect_same(back.build(), c);
  // A number in place of the word.
  Config n = c;
  set_number(n, "buoy.mass", 150.0);
  EXPECT_FALSE(n.buoy.mass_equilibrium);
  EXPECT_EQ(buoy_mass(n), 150.0);
  EXPECT_TRUE(contains(build_error("[buoy]\nmass = \"equilibrium\"\n").what(),
                       "needs buoy.draft, the keel's depth"));
  EXPECT_TRUE(contains(build_error("[buoy]\ndraft = 0.3\n").what(),
                       "buoy.draft is the design draft of buoy.mass = \"equilibrium\""));
}

TEST(ConfigHull, ProfileCsvErrorsCarryTheirLocation) {
  const hull::Profile p =
      parse_profile_csv("z,r_outer,r_inner\n-0.5,0.3,0\n\n0.5,0.3,0\n", "hull.csv");
  ASSERT_EQ(p.points.size(), 2u);
  EXPECT_EQ(p.points[1].z, 0.5);
  auto error = [](const std::string& text) {
    try {
      (void)parse_profile_csv(text, "hull.csv");
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), "buoy.profile_file");
      return std::string(e.what());
    }
    ADD_FAILURE() << text;
    return std::string();
  };
  EXPECT_EQ(error(""), "hull.csv:1:1: empty file: expected a header 'z,r_outer,r_inner'");
  EXPECT_EQ(error("z,r_outer\n"),
            "hull.csv:1:1: the header must name the columns 'z', 'r_outer' and 'r_inner' "
            "(missing 'r_inner')");
  EXPECT_EQ(error("z,r_outer,r_inner\n0,1,x\n"),
            "hull.csv:2:5: column 'r_inner': 'x' is not a number");
  EXPECT_EQ(error("z,r_outer,r_inner\n0,1,0\n1,1\n"),
            "hull.csv:3:1: expected 3 cells as in the header, got 2");
  EXPECT_EQ(error("z,r_outer,r_inner\n0,1,0\n\n-1,1,0\n"),
            "hull.csv:4:1: profile point 2: z = -1 is below the previous point's z = 0 (the "
            "points go from the keel up)");
}

}  // namespace
}  // namespace wavebuoy
