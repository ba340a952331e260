// `study controls` (src/study/controls.cpp): the cases of WEC-Sim's Controls suite as the study
// builds them (their axes, seas, windows and gains), the compiled-in database, and the
// complex-conjugate gains beside WEC-Sim's. The study itself runs in tests/cli (quick mode).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/files.hpp"
#include "wavebuoy/study/controls.hpp"

namespace wavebuoy {
namespace {

const std::string kSphere = std::string(WAVEBUOY_TEST_DATA_DIR) + "/bem/sphere.out";

Config sphere_base(const std::vector<std::string>& extra = {}) {
  ConfigBuilder b;
  for (const std::string& s : controls_base_settings(kSphere)) b.apply_override(s);
  for (const std::string& s : extra) b.apply_override(s);
  return b.build();
}

const ControlCase& find_case(const std::vector<ControlCase>& cases, const std::string& name) {
  const auto it = std::find_if(cases.begin(), cases.end(),
                               [&](const ControlCase& c) { return c.name == name; });
  EXPECT_NE(it, cases.end()) << name;
  return *it;
}

TEST(ControlsStudy, TheBuiltInDatabaseIsTheTestSuitesSphereOut) {
  EXPECT_EQ(controls_sphere_out(), read_file(kSphere));
}

TEST(ControlsStudy, TheSuitesCases) {
  const Config base = sphere_base();
  const std::vector<ControlCase> cases = controls_cases(base, false);
  ASSERT_EQ(cases.size(), controls_case_files().size());
  for (std::size_t i = 0; i < cases.size(); ++i) EXPECT_EQ(cases[i].csv, controls_case_files()[i]);

  // Passive: WEC-Sim's linspace(4.8345e5, 12.8345e5, 9).
  const ControlCase& passive = find_case(cases, "passive");
  ASSERT_EQ(passive.axes.size(), 1U);
  EXPECT_EQ(passive.axes[0].key, "pto.damping");
  ASSERT_EQ(passive.axes[0].values.size(), 9U);
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_DOUBLE_EQ(passive.axes[0].values[i], 4.8345e5 + 1e5 * static_cast<double>(i));
  }
  // Latching 2.0666 ... 2.9666 s by 0.1 s, declutching 0 ... 1.2 s by 0.1 s.
  const auto& latch = find_case(cases, "latch").axes.at(0);
  EXPECT_EQ(latch.key, "control.latch_time");
  ASSERT_EQ(latch.values.size(), 10U);
  EXPECT_DOUBLE_EQ(latch.values.front(), 2.0666);
  EXPECT_DOUBLE_EQ(latch.values.back(), 2.9666);
  EXPECT_DOUBLE_EQ(latch.values[3], 2.3666);
  const auto& declutch = find_case(cases, "declutch").axes.at(0);
  ASSERT_EQ(declutch.values.size(), 13U);
  EXPECT_DOUBLE_EQ(declutch.values.front(), 0.0);
  EXPECT_DOUBLE_EQ(declutch.values[7], 0.7);
  EXPECT_DOUBLE_EQ(declutch.values.back(), 1.2);

  // Each case is a valid configuration with its sea, policy, gains and window: 400 s, the last
  // 10 periods of the regular waves.
  const double T = 9.6664;
  for (const char* name : {"passive", "reactive", "latch"}) {
    const Config c = controls_case_config(base, find_case(cases, name));
    EXPECT_EQ(c.wave.type, WaveType::regular) << name;
    EXPECT_DOUBLE_EQ(c.wave.amplitude, 1.25) << name;
    EXPECT_NEAR(c.wave.frequency, 1.0 / T, 1e-12) << name;
    EXPECT_DOUBLE_EQ(c.sim.duration, 400.0) << name;
    EXPECT_NEAR(c.sim.average_start, 400.0 - 10.0 * T, 1e-9) << name;
  }
  const Config cl = controls_case_config(base, find_case(cases, "latch"));
  EXPECT_EQ(cl.control.policy, LoadPolicy::latch);
  EXPECT_DOUBLE_EQ(cl.pto.damping, 4.9181e4);
  const Config cd = controls_case_config(base, find_case(cases, "declutch"));
  EXPECT_EQ(cd.control.policy, LoadPolicy::declutch);
  EXPECT_DOUBLE_EQ(cd.pto.damping, 2.3202e5);
  EXPECT_DOUBLE_EQ(cd.wave.amplitude, 0.5);
  EXPECT_NEAR(cd.wave.frequency, 1.0 / 3.5, 1e-12);
  EXPECT_NEAR(cd.sim.average_start, 400.0 - 35.0, 1e-9);
  const Config cm = controls_case_config(base, find_case(cases, "mpc"));
  EXPECT_EQ(cm.control.policy, LoadPolicy::mpc);
  EXPECT_EQ(cm.wave.type, WaveType::jonswap);
  EXPECT_DOUBLE_EQ(cm.wave.hs, 2.5);
  EXPECT_DOUBLE_EQ(cm.wave.tp, 8.0);
  EXPECT_DOUBLE_EQ(cm.control.horizon, 15.0);
  EXPECT_DOUBLE_EQ(cm.control.mpc_dt, 0.5);
  EXPECT_DOUBLE_EQ(cm.control.max_force, 2e6);
  EXPECT_DOUBLE_EQ(cm.control.max_force_rate, 1.5e6);
  EXPECT_DOUBLE_EQ(cm.control.max_position, 4.0);
  EXPECT_DOUBLE_EQ(cm.control.max_velocity, 3.0);
  EXPECT_DOUBLE_EQ(cm.sim.average_start, 100.0);
  // The irregular cases share the sea and its three seeds.
  for (const char* name : {"passive_irregular", "reactive_irregular", "mpc"}) {
    const auto& axes = find_case(cases, name).axes;
    EXPECT_EQ(axes.back().key, "wave.seed") << name;
    EXPECT_EQ(axes.back().values, (std::vector<double>{1, 2, 3})) << name;
  }
}

TEST(ControlsStudy, TheReactiveGridIsStaticallyStableEverywhere) {
  const Config base = sphere_base();
  const std::vector<ControlCase> cases = controls_cases(base, false);
  const ControlCase& reactive = find_case(cases, "reactive");
  ASSERT_EQ(reactive.axes.size(), 2U);
  const auto& kp = reactive.axes[0].values;
  const auto& ki = reactive.axes[1].values;
  ASSERT_EQ(kp.size(), 9U);
  ASSERT_EQ(ki.size(), 9U);
  EXPECT_NEAR(kp.front(), 0.5 * 4.9181e4, 1e-6);
  EXPECT_NEAR(kp.back(), 1.5 * 4.9181e4, 1e-6);
  EXPECT_NEAR(kp[4], 4.9181e4, 1e-6);
  EXPECT_NEAR(ki[4], -5.7335e5, 1e-6);
  const double softest = *std::min_element(ki.begin(), ki.end());
  EXPECT_NEAR(softest, 1.2 * -5.7335e5, 1e-6);
  const ConjugateGains g =
      conjugate_gains(controls_case_config(base, reactive), 2 * std::numbers::pi / 9.6664);
  EXPECT_NEAR(g.hydrostatic_stiffness, 7.70e5, 0.01e5);  // rho g pi R^2
  EXPECT_GT(g.hydrostatic_stiffness + softest, 0.0);
  // Every point is a configuration the run accepts (C33 + k > 0 is checked when it starts).
  Config c = controls_case_config(base, reactive);
  for (const double k : ki) {
    c.pto.stiffness = k;
    EXPECT_NO_THROW(validate(c));
  }
}

TEST(ControlsStudy, ConjugateGainsOfTheDatabaseAreWecSimsPiGains) {
  // WEC-Sim's Controls/Reactive gains for T = 9.6664 s are the sphere's complex conjugate:
  // Kp = B(omega), Ki = omega^2 (m + A(omega)) - C33. The same database gives them here.
  const Config base = sphere_base();
  const ConjugateGains g = conjugate_gains(base, 2 * std::numbers::pi / 9.6664);
  EXPECT_NEAR(g.damping, 4.9181e4, 0.02 * 4.9181e4);
  EXPECT_NEAR(g.stiffness, -5.7335e5, 0.02 * 5.7335e5);
  // C33 + Ki = omega^2 (m + A) > 0: the conjugate gains never leave the buoy unstable.
  EXPECT_GT(g.hydrostatic_stiffness + g.stiffness, 0.0);
}

TEST(ControlsStudy, QuickModeAndTheCallersSettings) {
  // The caller's settings (here control.efficiency) reach every case; the cases set their own
  // sea, policy, gains and window.
  const Config base = sphere_base({"control.efficiency=0.8", "sim.scheme=rk4", "sim.dt=0.05"});
  const std::vector<ControlCase> cases = controls_cases(base, true);
  for (const ControlCase& c : cases) {
    for (const Axis& a : c.axes) EXPECT_LE(a.values.size(), 3U) << c.name << " " << a.key;
    const Config k = controls_case_config(base, c);
    EXPECT_DOUBLE_EQ(k.control.efficiency, 0.8) << c.name;
    EXPECT_EQ(k.sim.scheme, Scheme::rk4) << c.name;
    EXPECT_LT(k.sim.duration, 400.0) << c.name;
  }
  EXPECT_EQ(find_case(cases, "mpc").axes.back().values, std::vector<double>{1});
  // A setting that contradicts a case is bad input, located at the case.
  const Config latch_keys = sphere_base({"control.policy=latch", "control.latch_time=1"});
  try {
    (void)controls_case_config(latch_keys, find_case(cases, "passive"));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("control.latch_time"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wavebuoy
