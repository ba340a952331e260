// docs/model.md §17: the linear PTO's control policies through simulate(): a user-defined
// controller, the energy balance and the power split of every policy, the conversion efficiency,
// and the refusals (each naming its key).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/control/controller.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy {
namespace {

const std::string kOut = std::string(WAVEBUOY_TEST_DATA_DIR) + "/bem/sphere.out";

// The WEC-Sim sphere in H 2.5 m, T 9.6664 s, 100 s, averaged after 50 s.
Config sphere(const std::vector<std::string>& extra) {
  ConfigBuilder b;
  for (const std::string& o :
       {std::string("buoy.radius=5"), std::string("buoy.mass=261800"),
        std::string("water.density=1000"), std::string("water.gravity=9.81"),
        std::string("hydro.drag_coefficient=0"), std::string("hydro.radiation=bem"),
        "hydro.bem_file=\"" + kOut + "\"", std::string("hydro.hydrostatics=linear"),
        std::string("hydro.excitation=linear"), std::string("pto.type=linear"),
        std::string("wave.amplitude=1.25"), std::string("wave.frequency=0.10345"),
        std::string("sim.duration=100"), std::string("sim.average_start=50")}) {
    b.apply_override(o);
  }
  for (const std::string& o : extra) b.apply_override(o);
  return b.build();
}

std::string config_error_key(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.key();
  }
  return "no error";
}

// A damper as a user-defined controller: F = c z'.
class Damper final : public control::Controller {
 public:
  explicit Damper(double c) : c_(c) {}
  double pto_force(const control::Measurement& m) override {
    ++calls;
    last_t = m.t;
    EXPECT_EQ(m.tick + 1, calls);
    return c_ * m.zdot;
  }
  std::uint64_t calls = 0;
  double last_t = -1.0;

 private:
  double c_;
};

TEST(Control, AUserDamperAtEveryStepIsThePassiveDamper) {
  const Config passive = sphere({"pto.damping=8.8345e5", "sim.scheme=rk4", "sim.dt=0.005"});
  const Config user = sphere({"sim.scheme=rk4", "sim.dt=0.005"});
  Damper d(8.8345e5);
  RunOptions o;
  o.controller = &d;
  const Summary a = simulate(passive).summary;
  const Summary b = simulate(user, o).summary;
  // Held over each 5 ms step: a lag of half a step in a 9.7 s wave.
  EXPECT_NEAR(b.mean_pto_power_w / a.mean_pto_power_w, 1.0, 2e-3);
  EXPECT_EQ(d.calls, 20000u);  // t = 0, 0.005, ..., 99.995 s (none at the run's end)
  EXPECT_NEAR(d.last_t, 99.995, 1e-9);
  EXPECT_EQ(b.control_details.policy, "user");
  EXPECT_EQ(b.control_details.ticks, 20000u);
  EXPECT_LT(std::abs(b.energy.residual), 1e-6);
  // The adaptive scheme stops at every tick of control.dt.
  Damper e(8.8345e5);
  o.controller = &e;
  const Summary c = simulate(sphere({"control.dt=0.05"}), o).summary;
  EXPECT_EQ(e.calls, 2000u);
  EXPECT_NEAR(c.mean_pto_power_w / a.mean_pto_power_w, 1.0, 0.02);
}

TEST(Control, AControllersExceptionEndsTheRun) {
  struct Failing final : control::Controller {
    double pto_force(const control::Measurement& m) override {
      if (m.t > 10.0) throw std::runtime_error("controller failed");
      return 0.0;
    }
  } f;
  RunOptions o;
  o.controller = &f;
  EXPECT_THROW((void)simulate(sphere({}), o), std::runtime_error);
  struct NotANumber final : control::Controller {
    double pto_force(const control::Measurement&) override { return std::nan(""); }
  } n;
  o.controller = &n;
  EXPECT_THROW((void)simulate(sphere({}), o), NumericalError);
}

// Every policy closes the buoy's energy balance; the PTO's work is P+ - P-.
TEST(Control, EveryPolicyClosesTheEnergyBalance) {
  const std::vector<std::vector<std::string>> cases = {
      {"pto.damping=8.8345e5"},
      {"pto.damping=4.9181e4", "pto.stiffness=-5.7335e5"},
      {"pto.damping=4.9181e4", "control.policy=latch", "control.latch_time=2.5"},
      {"pto.damping=2.3202e5", "control.policy=declutch", "control.declutch_time=0.6"},
      {"control.policy=mpc", "control.max_force=2e6", "control.horizon=10"},
  };
  for (const auto& extra : cases) {
    for (const char* scheme : {"sim.scheme=adaptive", "sim.scheme=rk4"}) {
      std::vector<std::string> o = extra;
      o.emplace_back(scheme);
      o.emplace_back("sim.dt=0.01");
      const Summary s = simulate(sphere(o)).summary;
      EXPECT_TRUE(s.control) << extra.back();
      EXPECT_LT(std::abs(s.energy.residual), scheme[11] == 'a' ? 1e-6 : 1e-3)
          << extra.back() << " " << scheme;
      EXPECT_NEAR(s.mean_pto_absorbed_power_w - s.mean_pto_returned_power_w, s.mean_pto_power_w,
                  1e-9 * s.mean_pto_absorbed_power_w)
          << extra.back();
      EXPECT_GT(s.mean_pto_power_w, 0.0) << extra.back();
    }
  }
  const Summary latch = simulate(sphere(cases[2])).summary;
  EXPECT_GT(latch.latched_fraction, 0.2);
  EXPECT_EQ(latch.declutched_fraction, 0.0);
  EXPECT_GT(latch.control_details.reversals, 15u);
  const Summary declutch = simulate(sphere(cases[3])).summary;
  EXPECT_GT(declutch.declutched_fraction, 0.05);
  const Summary mpc = simulate(sphere(cases[4])).summary;
  EXPECT_EQ(mpc.control_details.mpc_solves, 200u);  // a tick every control.mpc_dt = 0.5 s
  EXPECT_LE(mpc.peak_pto_force_n, 2e6 * (1.0 + 1e-9));
}

// Reactive control sends power back; with a conversion efficiency eta the electrical power is
// eta P+ - P-/eta, which it can turn negative.
TEST(Control, ReactivePowerFlowsBothWaysThroughTheEfficiency) {
  const std::vector<std::string> reactive = {"pto.damping=4.9181e4", "pto.stiffness=-5.7335e5"};
  const Summary ideal = simulate(sphere(reactive)).summary;
  std::vector<std::string> lossy = reactive;
  lossy.emplace_back("control.efficiency=0.8");
  const Summary s = simulate(sphere(lossy)).summary;
  EXPECT_GT(s.mean_pto_returned_power_w, 0.5 * s.mean_pto_absorbed_power_w);
  EXPECT_NEAR(ideal.mean_electrical_power_w, ideal.mean_pto_power_w,
              1e-12 * ideal.mean_pto_absorbed_power_w);
  EXPECT_NEAR(s.mean_electrical_power_w,
              0.8 * s.mean_pto_absorbed_power_w - s.mean_pto_returned_power_w / 0.8,
              1e-9 * s.mean_pto_absorbed_power_w);
  EXPECT_LT(s.mean_electrical_power_w, 0.0);  // WEC-Sim's "ReactiveWithPTO" lesson
}

TEST(Control, BadControlInputIsRefusedNamingItsKey) {
  // C33 = rho g pi R^2 ~ 7.7e5 N/m: k = -8e5 leaves the buoy statically unstable.
  EXPECT_EQ(config_error_key([] { (void)simulate(sphere({"pto.stiffness=-8e5"})); }),
            "pto.stiffness");
  EXPECT_EQ(config_error_key([] {
              (void)simulate(sphere({"control.policy=mpc", "sim.scheme=rk4", "sim.dt=0.03"}));
            }),
            "control.dt");
  EXPECT_EQ(config_error_key([] {
              (void)sphere({"control.policy=mpc", "pto.damping=1e5"});
            }),
            "pto.damping");
  EXPECT_EQ(config_error_key([] { (void)sphere({"control.latch_time=2"}); }), "control.latch_time");
  EXPECT_EQ(config_error_key([] { (void)sphere({"control.policy=table"}); }), "control.policy");
  EXPECT_EQ(config_error_key([] {
              ConfigBuilder b;
              b.apply_override("control.policy=passive");
              (void)b.build();
            }),
            "control.policy");
  EXPECT_EQ(config_error_key([] {
              ConfigBuilder b;
              for (const char* o : {"pto.type=linear", "control.policy=mpc"}) b.apply_override(o);
              (void)b.build();
            }),
            "control.policy");
  Damper d(1e5);
  RunOptions o;
  o.controller = &d;
  EXPECT_EQ(config_error_key([&] { (void)simulate(Config{}, o); }), "pto.type");
  EXPECT_EQ(config_error_key([&] { (void)simulate(sphere({"pto.damping=1e5"}), o); }),
            "pto.damping");
}

}  // namespace
}  // namespace wavebuoy
