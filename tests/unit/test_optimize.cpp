// The design problem (problem.hpp) and the optimizers (optimize.hpp): parsing, the output table,
// parallel evaluation, NLopt, the grid, constraints, NSGA-II fronts.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/run/simulate.hpp"
#include "wavebuoy/study/engine.hpp"
#include "wavebuoy/study/optimize.hpp"
#include "wavebuoy/study/sweep.hpp"

namespace wavebuoy {
namespace {

Config short_rk4(double duration = 10.0) {
  ConfigBuilder b;
  b.apply_override("sim.scheme=rk4");
  b.apply_override("sim.duration=" + std::to_string(duration));
  return b.build();
}

// An analytic evaluator (no simulation): a smooth bowl with its top at I = 0.3, GR = 2, and a
// second output that grows with I (for constraints and fronts).
DesignEvaluator bowl() {
  return [](const Config& c) {
    Figures f;
    f.has_summary = false;
    const double i = c.pto.inertia, gr = c.pto.gear_ratio;
    f.extra = {{"score", 10.0 - (i - 0.3) * (i - 0.3) * 40.0 - (gr - 2.0) * (gr - 2.0)},
               {"cost", i}};
    return f;
  };
}

std::vector<DesignParameter> two_params() {
  return {parse_parameter("pto.inertia=0.05:0.5"), parse_parameter("pto.gear_ratio=0.5:5")};
}

TEST(Problem, ParametersParseAndReportBadInput) {
  const DesignParameter p = parse_parameter("pto.inertia=0.05:0.5:0.01");
  EXPECT_EQ(p.key, "pto.inertia");
  EXPECT_DOUBLE_EQ(p.lower, 0.05);
  EXPECT_DOUBLE_EQ(p.upper, 0.5);
  EXPECT_DOUBLE_EQ(p.step, 0.01);
  EXPECT_EQ(parse_parameter("pto.gear_ratio=1:2").step, 0.0);
  try {
    (void)parse_parameter("pto.inertai=0.1:0.5");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'pto.inertia'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)parse_parameter("pto.inertia=0.5:0.1"), ConfigError);
  EXPECT_THROW((void)parse_parameter("pto.inertia=0.1:0.5:0"), ConfigError);
  EXPECT_THROW((void)parse_parameter("pto.inertia=0.1"), ConfigError);
  EXPECT_THROW((void)parse_parameter("sim.scheme=1:2"), ConfigError);  // not numeric
}

TEST(Problem, ObjectivesAndConstraintsTakeAliases) {
  EXPECT_EQ(parse_objective("mean_power").output, "mean_electrical_power_w");
  EXPECT_TRUE(parse_objective("mean_power").maximize);
  const Objective t = parse_objective("min:peak_tension");
  EXPECT_EQ(t.output, "peak_tension_n");
  EXPECT_FALSE(t.maximize);
  const Constraint c = parse_constraint("peak_tension<=3000");
  EXPECT_EQ(c.output, "peak_tension_n");
  EXPECT_TRUE(c.at_most);
  EXPECT_DOUBLE_EQ(c.bound, 3000.0);
  EXPECT_LT(c.g(2999.0), 0.0);
  EXPECT_GT(c.g(3001.0), 0.0);
  const Constraint r = parse_constraint("mean_rpm>=60");
  EXPECT_FALSE(r.at_most);
  EXPECT_GT(r.g(50.0), 0.0);
  EXPECT_THROW((void)parse_constraint("peak_tension<3000"), ConfigError);
  EXPECT_THROW((void)parse_constraint("peak_tenson<=3000"), ConfigError);
  EXPECT_EQ(parse_objective("max:score", {"score"}).output, "score");
}

// The output table must give the same numbers as `simulate --json` under the same names.
TEST(Problem, SummaryOutputsMatchTheJsonSummary) {
  const Config c = short_rk4();
  const Summary s = simulate(c).summary;
  const nlohmann::json j = summary_to_json(s, c);
  ASSERT_EQ(summary_outputs().size(), sweep_summary_columns().size());
  for (const auto& o : summary_outputs()) {
    // docs/model.md §17's outputs are in the JSON of a controlled run only (0 here).
    if (o.json == SummaryOutput::Json::control) {
      EXPECT_FALSE(j.contains(o.name)) << o.name;
      EXPECT_EQ(o.get(s), 0.0) << o.name;
      EXPECT_EQ(find_summary_output(o.name), &o);
      continue;
    }
    ASSERT_TRUE(j.contains(o.name)) << o.name;
    EXPECT_EQ(o.get(s), j[o.name].get<double>()) << o.name;
    EXPECT_EQ(find_summary_output(o.name), &o);
  }
  EXPECT_EQ(find_summary_output("nonsense"), nullptr);
}

TEST(Problem, FitnessFollowsPagmoConventions) {
  const SimulationProblem p(short_rk4(), two_params(), parse_objective("mean_power"),
                            {parse_constraint("peak_tension<=1")});
  EXPECT_EQ(p.nobj(), 1u);
  EXPECT_EQ(p.nic(), 1u);
  const auto [lo, hi] = p.bounds();
  EXPECT_EQ(lo, (std::vector<double>{0.05, 0.5}));
  EXPECT_EQ(hi, (std::vector<double>{0.5, 5.0}));
  const std::vector<double> f = p.fitness({0.1, 1.0});
  ASSERT_EQ(f.size(), 2u);
  const Summary s = p.evaluate({0.1, 1.0});
  EXPECT_EQ(f[0], -s.mean_electrical_power_w);  // maximised: negated
  EXPECT_GT(f[1], 0.0);                         // peak tension > 1 N: violated
  const Evaluation e = p.evaluate_design({0.1, 1.0});
  EXPECT_FALSE(e.feasible);
  EXPECT_GT(e.violation, 0.0);
}

TEST(Problem, ParallelForStoresByIndexAndRethrows) {
  std::vector<double> out(1000);
  ASSERT_TRUE(parallel_for(out.size(), 2, [&](std::size_t i) { out[i] = std::sqrt(i); }));
  for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i], std::sqrt(i));
  EXPECT_THROW(parallel_for(100, 2,
                            [](std::size_t i) {
                              if (i == 37) throw std::runtime_error("case 37");
                            }),
               std::runtime_error);
  std::atomic<std::size_t> ran{0};
  const bool done = parallel_for(
      100000, 2,
      [&](std::size_t) {
        ++ran;
        std::this_thread::sleep_for(std::chrono::microseconds(50));
      },
      [](std::size_t d, std::size_t) { return d < 10; });
  EXPECT_FALSE(done);
  EXPECT_LT(ran.load(), 100000u);
}

TEST(Optimize, NloptFindsTheTopOfAKnownBowlWithinBudget) {
  const SimulationProblem p(short_rk4(), two_params(), parse_objective("score", {"score"}), {},
                            bowl());
  OptimizeOptions o;
  o.max_evaluations = 200;
  const OptimizeResult r = optimize(p, o);
  EXPECT_LE(r.evaluations, 200u);
  EXPECT_EQ(r.history.size(), r.evaluations);
  EXPECT_NEAR(r.best.x[0], 0.3, 1e-3);
  EXPECT_NEAR(r.best.x[1], 2.0, 1e-2);
  EXPECT_NEAR(r.best.objective, 10.0, 1e-4);
  ASSERT_EQ(r.stages.size(), 2u);
  EXPECT_EQ(r.stages[0].name, "DIRECT-L");
  EXPECT_EQ(r.stages[1].name, "BOBYQA");
  for (const auto& e : r.history) EXPECT_LE(e.objective, r.best.objective);
  // Deterministic.
  const OptimizeResult again = optimize(p, o);
  EXPECT_EQ(again.best.x, r.best.x);
  EXPECT_EQ(again.evaluations, r.evaluations);
}

TEST(Optimize, AStartDesignIsEvaluatedFirstAndNeverLost) {
  const SimulationProblem p(short_rk4(), two_params(), parse_objective("score", {"score"}), {},
                            bowl());
  OptimizeOptions o;
  o.max_evaluations = 8;  // far too few to find the top alone
  o.initial = {{0.3, 2.0}};
  const OptimizeResult r = optimize(p, o);
  EXPECT_EQ(r.history.front().x, (std::vector<double>{0.3, 2.0}));
  EXPECT_EQ(r.best.objective, 10.0);
  EXPECT_EQ(r.stages.front().name, "start");
  o.initial = {{0.3}};
  EXPECT_THROW((void)optimize(p, o), ConfigError);
}

TEST(Optimize, ConstraintsAreHonouredByEveryRoute) {
  // The bowl's top (I = 0.3) is cut off by cost = I <= 0.2: the best is on the boundary.
  for (const char* global : {"direct-l", "crs2"}) {
    for (const char* local : {"auto", "bobyqa", "neldermead"}) {
      const SimulationProblem p(short_rk4(), two_params(), parse_objective("score", {"score"}),
                                {parse_constraint("cost<=0.2", {"cost"})}, bowl());
      OptimizeOptions o;
      o.global = global;
      o.local = local;
      o.max_evaluations = 300;
      const OptimizeResult r = optimize(p, o);
      EXPECT_TRUE(r.feasible) << global << " " << local;
      EXPECT_LE(r.best.x[0], 0.2) << global << " " << local;
      EXPECT_NEAR(r.best.x[0], 0.2, 0.01) << global << " " << local;
      EXPECT_LE(r.evaluations, 300u);
    }
  }
  // Nothing feasible: the least violating design, reported as such.
  const SimulationProblem p(short_rk4(), two_params(), parse_objective("score", {"score"}),
                            {parse_constraint("cost<=0.01", {"cost"})}, bowl());
  const OptimizeResult r = optimize(p, OptimizeOptions{});
  EXPECT_FALSE(r.feasible);
  EXPECT_NEAR(r.best.x[0], 0.05, 1e-3);
}

TEST(Optimize, GridEvaluatesEveryPointAndKeepsTheBest) {
  std::vector<DesignParameter> ps = {parse_parameter("pto.inertia=0.1:0.5:0.1"),
                                     parse_parameter("pto.gear_ratio=0.5:2.5:0.5")};
  const SimulationProblem p(short_rk4(), ps);
  OptimizeOptions o;
  o.method = "grid";
  o.threads = 2;
  const OptimizeResult r = optimize(p, o);
  EXPECT_EQ(r.evaluations, 25u);
  double best = -1.0;
  for (const auto& e : r.history) best = std::max(best, e.objective);
  EXPECT_EQ(r.best.objective, best);
  o.threads = 1;
  EXPECT_EQ(optimize(p, o).best.x, r.best.x);
  // Every grid parameter needs a step.
  const SimulationProblem nostep(short_rk4(), two_params());
  EXPECT_THROW((void)optimize(nostep, o), ConfigError);
  o.method = "annealing";
  EXPECT_THROW((void)optimize(p, o), ConfigError);
}

TEST(Pareto, FrontIsNonDominatedSortedAndThreadCountFree) {
  const SimulationProblem p(short_rk4(), two_params(), parse_objective("max:score", {"score"}), {},
                            bowl());
  ParetoOptions o;
  o.objectives = {parse_objective("max:score", {"score"}), parse_objective("min:cost", {"cost"})};
  o.population = 24;
  o.generations = 20;
  o.threads = 1;
  const ParetoResult one = pareto_front(p, o);
  o.threads = 2;
  const ParetoResult two = pareto_front(p, o);
  ASSERT_EQ(one.front.size(), two.front.size());
  for (std::size_t i = 0; i < one.front.size(); ++i) EXPECT_EQ(one.front[i].x, two.front[i].x);
  ASSERT_GE(one.front.size(), 5u);
  EXPECT_EQ(one.evaluations, 24u * 21u);
  for (std::size_t a = 0; a < one.front.size(); ++a) {
    const double sa = one.front[a].figures.value("score"), ca = one.second[a];
    EXPECT_LE(ca, 0.3 + 1e-9);  // beyond the bowl's top, more cost buys no score
    if (a > 0) {
      EXPECT_GE(sa, one.front[a - 1].figures.value("score"));
    }
    for (std::size_t b = 0; b < one.front.size(); ++b) {
      if (a == b) continue;
      const double sb = one.front[b].figures.value("score"), cb = one.second[b];
      EXPECT_FALSE(sb >= sa && cb <= ca && (sb > sa || cb < ca));
    }
  }
  o.population = 10;
  EXPECT_THROW((void)pareto_front(p, o), ConfigError);
}

// Issue #23 §2: a share that gives the global stage no evaluation runs the local stage alone (it
// was a null dereference); a share that is not a fraction (NaN, inf, -1, 2) is refused at once
// (it hung, its memory growing).
TEST(Optimize, GlobalShareIsAFractionAndZeroRunsTheLocalStageAlone) {
  const SimulationProblem p(short_rk4(), two_params(), parse_objective("max:score", {"score"}), {},
                            bowl());
  OptimizeOptions o;
  o.max_evaluations = 40;
  for (const double share : {0.0, 0.01, 1.0}) {
    o.global_share = share;
    const OptimizeResult r = optimize(p, o);
    EXPECT_LE(r.evaluations, 40u) << share;
    EXPECT_GT(r.best.objective, 9.0) << share;
  }
  for (const double share : {std::nan(""), HUGE_VAL, -HUGE_VAL, -1.0, 1.5}) {
    o.global_share = share;
    EXPECT_THROW((void)optimize(p, o), ConfigError) << share;
  }
  o.global_share = 0.8;
  o.max_evaluations = kMaxOptimizeEvaluations + 1;
  EXPECT_THROW((void)optimize(p, o), ConfigError);
}

// Issue #23 §2: a design whose configuration is refused (here a buoy too heavy to float) is
// infeasible, counted and named by its case, on every route; the study goes on.
TEST(Optimize, InvalidDesignsAreInfeasibleCountedAndNamed) {
  const std::vector<DesignParameter> ps = {parse_parameter("buoy.mass=100:1000:300")};
  const SimulationProblem p(short_rk4(5.0), ps);
  OptimizeOptions o;
  o.method = "grid";
  const OptimizeResult g = optimize(p, o);
  EXPECT_EQ(g.evaluations, 4u);  // 100, 400, 700, 1000: the last two sink
  EXPECT_EQ(g.invalid, 2u);
  EXPECT_TRUE(g.best.valid);
  EXPECT_NE(g.first_invalid.find("case buoy.mass=700: "), std::string::npos) << g.first_invalid;
  EXPECT_NE(g.first_invalid.find("too heavy to float"), std::string::npos) << g.first_invalid;
  EXPECT_EQ(g.first_invalid.find("default"), std::string::npos) << g.first_invalid;
  EXPECT_EQ(optimize_to_json(g, p)["invalid_designs"], 2);
  EXPECT_NE(optimize_to_text(g, p).find("2 of the 4 designs evaluated are invalid"),
            std::string::npos);

  const SimulationProblem q(short_rk4(5.0), {parse_parameter("buoy.mass=100:1000")});
  o.method = "nlopt";
  o.max_evaluations = 12;
  const OptimizeResult n = optimize(q, o);
  EXPECT_GT(n.invalid, 0u);
  EXPECT_TRUE(n.best.valid);
  EXPECT_LT(n.best.x[0], 530.0);

  ParetoOptions po;
  po.population = 8;
  po.generations = 2;
  const ParetoResult f = pareto_front(q, po);
  EXPECT_GT(f.invalid, 0u);
  EXPECT_NE(f.first_invalid.find("case buoy.mass="), std::string::npos) << f.first_invalid;
  for (const auto& e : f.front) EXPECT_TRUE(e.valid);

  // Only invalid designs: the study's error, naming the first.
  const SimulationProblem all(short_rk4(5.0), {parse_parameter("buoy.mass=900:1000:100")});
  o.method = "grid";
  try {
    (void)optimize(all, o);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("case buoy.mass=900"), std::string::npos) << e.what();
  }
}

// Issue #23 §2: request_stop() (the Python package's Ctrl-C) stops the grid, NLopt and NSGA-II
// between evaluations with Interrupted.
TEST(Optimize, RequestStopInterruptsEveryRoute) {
  std::atomic<int> calls{0};
  auto slow = [&](const Config& c) {
    if (++calls == 3) request_stop();
    return bowl()(c);
  };
  const SimulationProblem p(short_rk4(), two_params(), parse_objective("max:score", {"score"}), {},
                            slow);
  OptimizeOptions o;
  o.max_evaluations = 1000;
  EXPECT_THROW((void)optimize(p, o), Interrupted);
  EXPECT_LT(calls.load(), 10);
  clear_stop();
  calls = 0;
  const SimulationProblem gp(
      short_rk4(),
      {parse_parameter("pto.inertia=0.05:0.5:0.001"), parse_parameter("pto.gear_ratio=0.5:5:0.1")},
      parse_objective("max:score", {"score"}), {}, slow);
  o.method = "grid";
  o.threads = 1;
  EXPECT_THROW((void)optimize(gp, o), Interrupted);
  EXPECT_LT(calls.load(), 100);
  clear_stop();
  calls = 0;
  ParetoOptions po;
  po.objectives = {parse_objective("max:score", {"score"}), parse_objective("min:cost", {"cost"})};
  po.population = 16;
  po.generations = 50;
  po.threads = 1;
  EXPECT_THROW((void)pareto_front(p, po), Interrupted);
  EXPECT_LT(calls.load(), 40);
  clear_stop();
  // Cleared: the next study runs.
  o.method = "nlopt";
  o.max_evaluations = 10;
  calls = 100;
  EXPECT_NO_THROW((void)optimize(p, o));
}

}  // namespace
}  // namespace wavebuoy

// docs/model.md §18: the shape keys are design parameters like any other (buoy.radius and
// buoy.height of a cylinder): every grid point is the run of its own configuration.
namespace wavebuoy {
namespace {

TEST(Optimize, ACylinderHullsRadiusAndHeight) {
  ConfigBuilder b;
  for (const char* o :
       {"sim.scheme=rk4", "sim.duration=10", "buoy.shape=cylinder", "buoy.height=0.8"}) {
    b.apply_override(o);
  }
  const Config base = b.build();
  std::vector<DesignParameter> ps = {parse_parameter("buoy.radius=0.4:0.6:0.1"),
                                     parse_parameter("buoy.height=0.6:1.0:0.2")};
  const SimulationProblem p(base, ps);
  OptimizeOptions o;
  o.method = "grid";
  o.threads = 2;
  const OptimizeResult r = optimize(p, o);
  EXPECT_EQ(r.evaluations, 9u);
  double best = -1.0, lowest = 1e300;
  for (const auto& e : r.history) {
    best = std::max(best, e.objective);
    lowest = std::min(lowest, e.objective);
  }
  EXPECT_EQ(r.best.objective, best);
  EXPECT_LT(lowest, best);  // the shape matters
  // The best design run on its own gives the same power.
  Config c = base;
  set_number(c, "buoy.radius", r.best.x[0]);
  set_number(c, "buoy.height", r.best.x[1]);
  EXPECT_DOUBLE_EQ(simulate(c).summary.mean_electrical_power_w, best);
}

}  // namespace
}  // namespace wavebuoy
