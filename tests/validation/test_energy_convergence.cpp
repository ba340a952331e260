// Validation of the integrators on the full model (docs/model.md §5–§6): energy balance,
// convergence of the paper's RK4 towards the event-located adaptive solution, and tolerance
// convergence of the adaptive scheme, for Table 1, a load-threshold (sliding) case and a strong
// static-friction case.
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy {
namespace {

struct Case {
  std::string name;
  std::vector<std::string> overrides;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name;
}

Config make(const Case& c) {
  ConfigBuilder b;
  for (const auto& o : c.overrides) b.apply_override(o);
  return b.build();
}

const std::vector<Case>& cases() {
  static const std::vector<Case> all = {
      {"table1", {}},
      // A bare threshold traps the relay on RPM = L: sliding with c* in (0, 1).
      {"threshold_sliding", {"control.threshold_rpm=100"}},
      // Strong start-up torque: long stuck phases, break-away events.
      {"static_friction", {"generator.start_torque=80", "pto.inertia=0.25"}},
  };
  return all;
}

class Validation : public testing::TestWithParam<Case> {};

double mean_power(Config c, Scheme scheme, double dt_or_tol) {
  c.sim.scheme = scheme;
  if (scheme == Scheme::rk4) {
    c.sim.dt = dt_or_tol;
  } else {
    c.sim.rtol = dt_or_tol;
    c.sim.atol = dt_or_tol;
  }
  return simulate(c).summary.mean_electrical_power_w;
}

TEST_P(Validation, CaseExercisesItsRegime) {
  const Config c = make(GetParam());
  const Summary s = simulate(c).summary;
  if (GetParam().name == "threshold_sliding") {
    EXPECT_GT(s.sliding_fraction, 0.05);
  }
  if (GetParam().name == "static_friction") {
    EXPECT_GT(s.stuck_fraction, 0.05);
    EXPECT_GT(s.events[static_cast<std::size_t>(EventKind::breakaway)], 5u);
  }
  EXPECT_GT(s.mean_electrical_power_w, 1.0);
}

// docs/model.md §6: absorbed work = flywheel energy change + generator + friction + start torque
// (+ merge losses), to 1e-6 relative with the adaptive scheme.
TEST_P(Validation, EnergyBalanceAdaptive) {
  const Config c = make(GetParam());
  const Summary s = simulate(c).summary;
  EXPECT_LT(std::abs(s.energy.residual), 1e-6) << GetParam().name;
  EXPECT_GT(s.energy.absorbed_j, 0.0);
  EXPECT_LT(s.energy.merge_loss_j, 1e-6 * s.energy.absorbed_j);  // events leave no merges
}

// docs/model.md §5: the two schemes agree as dt -> 0.
TEST_P(Validation, Rk4ConvergesToAdaptive) {
  const Config c = make(GetParam());
  const double reference = mean_power(c, Scheme::adaptive, 1e-10);
  std::vector<double> err;
  for (double dt : {0.02, 0.01, 0.005, 0.0025}) {
    err.push_back(std::abs(mean_power(c, Scheme::rk4, dt) - reference) / reference);
  }
  for (std::size_t i = 0; i < err.size(); ++i) {
    RecordProperty("rel_err_dt" + std::to_string(i), std::to_string(err[i]));
  }
  // Errors shrink overall (events are first order for a fixed-step scheme) and end small.
  EXPECT_LT(err.back(), err.front() + 1e-12) << GetParam().name;
  EXPECT_LT(err.back(), 2e-3) << GetParam().name;
  EXPECT_LT(err[2] + err[3], err[0] + err[1] + 1e-12) << GetParam().name;
}

// Tolerance convergence: two tolerances agree to 1e-5 on mean power.
TEST_P(Validation, AdaptiveToleranceConvergence) {
  const Config c = make(GetParam());
  const double coarse = mean_power(c, Scheme::adaptive, c.sim.rtol);
  const double fine = mean_power(c, Scheme::adaptive, c.sim.rtol * 1e-3);
  EXPECT_LT(std::abs(coarse - fine) / fine, 1e-5) << GetParam().name;
}

INSTANTIATE_TEST_SUITE_P(Cases, Validation, testing::ValuesIn(cases()),
                         [](const testing::TestParamInfo<Case>& p) { return p.param.name; });

}  // namespace
}  // namespace wavebuoy
