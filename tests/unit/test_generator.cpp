// The circuit generator and the bench downstroke (docs/model.md §15): the circuit's power balance,
// its torque levelling off above the corner, the rated-point derivation, the stiff limit, the
// paper's law unchanged, the energy balance with copper losses on the buoy and on the bench, the
// configuration's checks, and `validate --splits` on a reduced budget.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/run/batch.hpp"
#include "wavebuoy/run/bench.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/run/simulate.hpp"
#include "wavebuoy/study/calibrate.hpp"

namespace wavebuoy {
namespace {

Config build(const std::vector<std::string>& overrides) {
  ConfigBuilder b;
  for (const auto& o : overrides) b.apply_override(o);
  return b.build();
}

const GeneratorCircuit kCircuit{2.0, 4.0, 1.5, 0.004, 10.0};  // k_e, p, R_w, L_w, R_L

TEST(CircuitGenerator, PowerBalanceIsExact) {
  for (double omega : {0.5, 5.0, 20.0, 60.0, 200.0, 2000.0}) {
    const GeneratorOperatingPoint op = operating_point(kCircuit, omega);
    const double in = op.torque * omega;
    EXPECT_NEAR(in, op.electrical_w + op.copper_w, 2e-15 * in) << omega;
    EXPECT_NEAR(op.electrical_w / in, 10.0 / 11.5, 1e-15) << omega;  // R_L / (R_w + R_L)
  }
}

TEST(CircuitGenerator, DrivetrainFollowsTheCircuit) {
  Drivetrain d;
  d.friction = 0.0;
  d.start_torque = 0.0;
  set_circuit(d, kCircuit);
  for (double omega : {1.0, 20.0, 300.0}) {
    const GeneratorOperatingPoint op = operating_point(kCircuit, omega);
    EXPECT_NEAR(shaft_torque(d, omega, 1.0, false), op.torque, 1e-13 * op.torque);
    EXPECT_NEAR(generator_input_power(d, 1.0, omega), op.torque * omega, 1e-13 * op.torque * omega);
    EXPECT_NEAR(electrical_power(d, 1.0, omega), op.electrical_w, 1e-13 * op.electrical_w);
    EXPECT_EQ(shaft_torque(d, omega, 0.0, false), 0.0);  // load off: open circuit, no current
  }
}

TEST(CircuitGenerator, TorqueLevelsOffAboveTheCorner) {
  const double wc = corner_speed(kCircuit);
  EXPECT_NEAR(wc, 11.5 / (4.0 * 0.004), 1e-12);
  const double t10 = operating_point(kCircuit, 10.0 * wc).torque;
  const double t100 = operating_point(kCircuit, 100.0 * wc).torque;
  EXPECT_NEAR(t10 * 10.0, t100 * 100.0, 0.01 * t10 * 10.0);  // tau ~ 1/omega
  // The peak of the torque is at the corner, half the linear law there.
  const double c0 = kCircuit.ke * kCircuit.ke / 11.5;
  EXPECT_NEAR(operating_point(kCircuit, wc).torque, 0.5 * c0 * wc, 1e-12 * c0 * wc);
  EXPECT_LT(operating_point(kCircuit, 2.0 * wc).torque, operating_point(kCircuit, wc).torque);
}

TEST(CircuitGenerator, RatedPointIsReproduced) {
  const GeneratorCircuit g = circuit_from_rated(500.0, 275.0, 0.85, 400.0, 0.0, 4.0, 10.0);
  const double wr = from_rpm(275.0);
  const GeneratorOperatingPoint op = operating_point(g, wr);
  EXPECT_NEAR(op.electrical_w, 500.0, 1e-9);
  EXPECT_NEAR(op.electrical_w / (op.torque * wr), 0.85, 1e-14);
  EXPECT_NEAR(to_rpm(corner_speed(g)), 400.0, 1e-9);
  // With the inductance given instead of the corner.
  const GeneratorCircuit h = circuit_from_rated(500.0, 275.0, 0.85, 0.0, 0.01, 4.0, 10.0);
  EXPECT_EQ(h.winding_inductance, 0.01);
  EXPECT_NEAR(operating_point(h, wr).electrical_w, 500.0, 1e-9);
  // Through the configuration.
  const Config c =
      build({"generator.model=circuit", "generator.rated_power=500", "generator.rated_rpm=275",
             "generator.rated_efficiency=0.85", "generator.corner_rpm=400"});
  const Drivetrain d = drivetrain_params(c);
  EXPECT_NEAR(electrical_power(d, 1.0, wr), 500.0, 1e-9);
  EXPECT_NEAR(d.load_share, 0.85, 1e-15);
}

TEST(CircuitGenerator, StiffLimitIsTheLinearLaw) {
  GeneratorCircuit g = kCircuit;
  g.winding_inductance = 0.0;
  Drivetrain d;
  set_circuit(d, g);
  EXPECT_EQ(d.inv_corner2, 0.0);
  Drivetrain paper = d;
  paper.circuit = false;
  for (double omega : {0.1, 10.0, 1000.0}) {
    EXPECT_EQ(shaft_torque(d, omega, 1.0, true), shaft_torque(paper, omega, 1.0, true));
    EXPECT_NEAR(operating_point(g, omega).torque / omega, g.ke * g.ke / 11.5, 1e-13);
  }
}

TEST(CircuitGenerator, PaperDefaultUnchanged) {
  const Result r = simulate(Config{});
  EXPECT_NEAR(r.summary.mean_electrical_power_w, 582.11, 0.005);
  EXPECT_EQ(r.summary.generator, GeneratorModel::paper);
  EXPECT_EQ(r.summary.energy.copper_loss_j, 0.0);
  EXPECT_FALSE(summary_to_json(r.summary, Config{})["energy_balance"].contains("copper_loss_j"));
  // The circuit keys are not written for a paper configuration.
  const nlohmann::json j = config_to_json(Config{});
  EXPECT_FALSE(j["generator"].contains("model"));
  EXPECT_FALSE(j["generator"].contains("ke"));
  EXPECT_TRUE(batchable(build({"sim.scheme=rk4"})));
  EXPECT_FALSE(batchable(build({"sim.scheme=rk4", "generator.model=circuit", "generator.ke=3"})));
}

std::vector<std::string> table1_circuit() {
  return {"generator.model=circuit", "generator.rated_power=3000", "generator.rated_rpm=275",
          "generator.rated_efficiency=0.8637", "generator.corner_rpm=400"};
}

TEST(CircuitGenerator, EnergyBalanceClosesOnTheBuoy) {
  for (const char* threshold : {"0", "150"}) {
    std::vector<std::string> o = table1_circuit();
    o.push_back(std::string("control.threshold_rpm=") + threshold);
    const Config c = build(o);
    const Result r = simulate(c);
    const EnergyBalance& e = r.summary.energy;
    EXPECT_LT(std::abs(e.residual), 1e-6) << threshold;
    EXPECT_GT(e.copper_loss_j, 0.0);
    EXPECT_NEAR(e.electrical_j + e.copper_loss_j, e.generator_j, 1e-9 * e.generator_j);
    EXPECT_NEAR(r.summary.generator_efficiency, 0.8637, 1e-12);
    EXPECT_NEAR(e.electrical_j / e.generator_j, 0.8637, 1e-12);
    const nlohmann::json j = summary_to_json(r.summary, c);
    EXPECT_TRUE(j["energy_balance"].contains("copper_loss_j"));
    EXPECT_EQ(j["config"]["generator"]["model"], "circuit");
  }
}

TEST(CircuitGenerator, EnergyBalanceClosesOnTheBench) {
  for (const char* rect : {"both", "single"}) {
    std::vector<std::string> o = table1_circuit();
    o.insert(o.end(), {std::string("bench.rectifier=") + rect, "generator.start_torque=0.05",
                       "pto.friction=0.01", "pto.chain_ratio=4", "sim.duration=40"});
    const Config c = build(o);
    const Result r = run_bench(c);
    EXPECT_LT(std::abs(r.summary.energy.residual), 1e-6) << rect;
    EXPECT_GT(r.summary.energy.copper_loss_j, 0.0);
    EXPECT_GT(r.summary.mean_electrical_power_w, 0.0);
  }
}

ConfigError config_error(const std::vector<std::string>& overrides) {
  try {
    (void)build(overrides);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError";
  return ConfigError(SourceLocation{}, "", "none");
}

TEST(CircuitGenerator, InconsistentKeysAreRefused) {
  EXPECT_EQ(config_error({"generator.ke=2"}).key(), "generator.ke");  // paper model
  EXPECT_EQ(config_error({"generator.model=circuit"}).key(), "generator.ke");
  std::vector<std::string> both = table1_circuit();
  both.push_back("generator.ke=2");
  EXPECT_EQ(config_error(both).key(), "generator.ke");
  EXPECT_EQ(config_error(
                {"generator.model=circuit", "generator.rated_power=500", "generator.rated_rpm=275"})
                .key(),
            "generator.rated_efficiency");
  std::vector<std::string> over = table1_circuit();
  over.back() = "generator.rated_efficiency=1.2";
  over.push_back("generator.corner_rpm=400");
  EXPECT_EQ(config_error(over).key(), "generator.rated_efficiency");
  std::vector<std::string> two = table1_circuit();
  two.push_back("generator.winding_inductance=0.01");
  EXPECT_EQ(config_error(two).key(), "generator.corner_rpm");
}

// The prototype's downstroke (docs/model.md §15): "free" = rectifier single, so the down-stroke
// leaves the chain at the spool tension and the shaft spinning down.
TEST(BenchDownstroke, FreeDownstrokeModelsUseTheSingleRectifier) {
  for (const PrototypeModel& m : prototype_models()) {
    const Config c = model_config(prototype_config(), m);
    EXPECT_EQ(c.generator.model, m.generator) << m.name;
    EXPECT_EQ(c.bench.rectifier, m.downstroke) << m.name;
    const bool free = m.name.find("/free") != std::string::npos;
    EXPECT_EQ(free, m.downstroke == Rectifier::single) << m.name;
  }
  // The circuit base has the paper's low-speed law: same C_gen and efficiency.
  const Config paper = prototype_config();
  const Config circuit = model_config(paper, prototype_models()[2]);
  const Drivetrain dp = drivetrain_params(paper), dc = drivetrain_params(circuit);
  EXPECT_NEAR(dc.back_torque, dp.back_torque, 1e-12);
  EXPECT_NEAR(dc.load_share, 91.18906528 / (16.6 * 6.36), 1e-9);
}

// The free downstroke on the bench with the circuit generator: while the platform moves down the
// chain only carries the spool tension and the shaft is never coupled, so its RPM falls.
TEST(BenchDownstroke, FreeDownstrokeOnlySpinsDown) {
  const PrototypeModel free_model = prototype_models()[3];  // circuit/free
  ASSERT_EQ(free_model.name, "circuit/free");
  Config c =
      experiment_config(model_config(prototype_config(), free_model), paper_experiments()[0]);
  c.pto.gear_ratio = 2.0;
  c.sim.output_dt = 0.01;
  BenchOptions o;
  o.record_timeseries = true;
  const Result r = run_bench(c, o);
  std::size_t down = 0;
  for (std::size_t i = 1; i < r.series.size(); ++i) {
    if (r.series.t[i] < 10.0 || !(r.series.zdot[i] < 0.0) || !(r.series.zdot[i - 1] < 0.0))
      continue;
    ++down;
    EXPECT_EQ(r.series.tension[i], c.pto.spool_tension) << r.series.t[i];
    EXPECT_NE(r.series.mode[i], Mode::coupled) << r.series.t[i];
    EXPECT_LE(r.series.omega[i], r.series.omega[i - 1]) << r.series.t[i];
  }
  EXPECT_GT(down, 100u);
  EXPECT_LT(std::abs(r.summary.energy.residual), 1e-6);
}

TEST(ValidateSplits, SixSplitsPerModelWithFiniteNumbers) {
  const SplitTable t = validate_splits(prototype_config(), paper_experiments(), {1, 12});
  ASSERT_EQ(t.models.size(), 8u);  // paper, circuit x driven, free x rigid, compliant chain
  ASSERT_EQ(t.splits.size(), 8u * 6u);
  for (const SplitResult& r : t.splits) {
    EXPECT_EQ(r.fitted.size() + r.held_out.size(), 3u);
    ASSERT_EQ(r.predictions.size(), 3u);
    for (const Prediction& p : r.predictions) {
      EXPECT_TRUE(std::isfinite(p.mean_power_w) && p.mean_power_w > 0.0) << r.model;
      EXPECT_TRUE(std::isfinite(p.mean_rpm) && p.mean_rpm > 0.0) << r.model;
    }
    EXPECT_TRUE(std::isfinite(r.G));
    EXPECT_TRUE(std::isfinite(r.efficiency));
    const bool chain = r.model.find("+chain") != std::string::npos;  // docs/model.md §16
    if (chain) {
      EXPECT_GE(r.chain_shaft_stiffness, 0.5) << r.model;
      EXPECT_LE(r.chain_shaft_stiffness, 500.0) << r.model;
      EXPECT_GT(r.fit.config.pto.chain_damping, 0.0) << r.model;
    } else {
      EXPECT_EQ(r.chain_shaft_stiffness, 0.0) << r.model;
    }
    if (r.model.rfind("circuit", 0) == 0) {
      EXPECT_TRUE(std::isfinite(r.corner_rpm));
      if (r.fitted.size() == 1) {
        EXPECT_FALSE(r.fit.identifiable);  // 3 parameters, 2 data
      }
    }
  }
  EXPECT_EQ(t.json["models"].size(), 8u);
  EXPECT_EQ(t.json["models"][0]["splits"].size(), 6u);
  EXPECT_EQ(t.json["models"][0]["chain"], "rigid");
  EXPECT_EQ(t.json["models"][4]["chain"], "compliant");
  EXPECT_TRUE(t.json["models"][4]["splits"][0].contains("chain_shaft_stiffness_n_m_per_rad"));
  EXPECT_FALSE(t.json.contains("not_yet"));
}

}  // namespace
}  // namespace wavebuoy
