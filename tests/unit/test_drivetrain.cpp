// Unit tests of the drivetrain (docs/model.md §4): transmission, shaft torque, coupled dynamics and
// clutch force, sliding load fraction, static-friction rule, plastic merge, generator power, load
// relay, and the free shaft spin-down end to end through BuoySystem and both integrators.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/model/buoy_system.hpp"
#include "wavebuoy/model/drivetrain.hpp"
#include "wavebuoy/model/integrate.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMass = 200.0;

Drivetrain table1() {
  Drivetrain d;
  d.G = transmission(1.0, 1.0, 0.05);
  d.inertia = 0.1;
  d.friction = 0.5;
  d.back_torque = 6.36;
  d.start_torque = 5.0;
  d.power_constant = 16.6;
  return d;
}

TEST(DrivetrainKinematics, TransmissionIsNTimesGROverR) {
  EXPECT_NEAR(transmission(1.0, 1.0, 0.05), 20.0, 1e-13);  // Table 1
  EXPECT_NEAR(transmission(4.0, 1.0, 0.05), 80.0, 1e-12);  // the prototype's double loop
  EXPECT_NEAR(transmission(1.0, 2.2, 0.05), 44.0, 1e-12);
  EXPECT_NEAR(transmission(2.0, 3.0, 0.1), 60.0, 1e-12);
  EXPECT_NEAR(Drivetrain{}.G, 20.0, 1e-13);  // the struct's default is Table 1 too
}

TEST(DrivetrainKinematics, RpmConversion) {
  EXPECT_NEAR(to_rpm(2.0 * kPi), 60.0, 1e-12);
  EXPECT_NEAR(to_rpm(1.0), 60.0 / (2.0 * kPi), 1e-14);
  EXPECT_NEAR(from_rpm(60.0), 2.0 * kPi, 1e-14);
  EXPECT_NEAR(from_rpm(170.0), 170.0 * 2.0 * kPi / 60.0, 1e-13);
  EXPECT_EQ(to_rpm(0.0), 0.0);
  for (double w : {0.1, 3.0, 17.7, 250.0}) EXPECT_NEAR(from_rpm(to_rpm(w)), w, 1e-12 * w);
}

TEST(DrivetrainTorque, ShaftTorque) {
  const Drivetrain d = table1();
  // (c C_gen + beta) omega + T_start [turning]
  EXPECT_NEAR(shaft_torque(d, 10.0, 1.0, true), 6.86 * 10.0 + 5.0, 1e-12);
  EXPECT_NEAR(shaft_torque(d, 10.0, 0.0, true), 0.5 * 10.0 + 5.0, 1e-12);
  EXPECT_NEAR(shaft_torque(d, 10.0, 0.25, true), (0.25 * 6.36 + 0.5) * 10.0 + 5.0, 1e-12);
  EXPECT_NEAR(shaft_torque(d, 10.0, 1.0, false), 68.6, 1e-12);
  EXPECT_EQ(shaft_torque(d, 0.0, 1.0, false), 0.0);
  EXPECT_NEAR(shaft_torque(d, 0.0, 1.0, true), 5.0, 1e-15);  // coupled at rest: Coulomb torque
}

TEST(DrivetrainCoupled, AccelerationAndClutchForceAreConsistent) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> force(-3000.0, 3000.0), torque(-50.0, 300.0),
      mass(20.0, 800.0), inertia(0.01, 1.0), gain(2.0, 200.0);
  for (int i = 0; i < 2000; ++i) {
    Drivetrain d = table1();
    d.G = gain(rng);
    d.inertia = inertia(rng);
    const double m = mass(rng), F = force(rng), tau = torque(rng);
    const double a = coupled_acceleration(d, 1.0 / coupled_mass(d, m), F, tau);
    // (m + I G^2) a = F - G tau.
    EXPECT_NEAR((m + d.inertia * d.G * d.G) * a, F - d.G * tau,
                1e-11 * (std::abs(F) + d.G * std::abs(tau)));
    // Clutch force T - T0 = G (I omega' + tau) with omega' = G a.
    const double pull = clutch_force(d, m, 1.0 / coupled_mass(d, m), F, tau);
    const double expected = d.G * (d.inertia * d.G * a + tau);
    EXPECT_NEAR(pull, expected, 1e-11 * (std::abs(F) + d.G * std::abs(tau)));
    // The buoy's own equation: m a = F - (T - T0).
    EXPECT_NEAR(m * a, F - pull, 1e-10 * (std::abs(F) + d.G * std::abs(tau)));
    // The clutch pulls (T > T0) iff the free buoy would out-accelerate the free shaft, in shaft
    // units: G F / m > -tau / I.
    const double buoy_free = d.G * F / m, shaft_free = -tau / d.inertia;
    if (std::abs(buoy_free - shaft_free) > 1e-9 * (std::abs(buoy_free) + std::abs(shaft_free))) {
      EXPECT_EQ(pull > 0.0, buoy_free > shaft_free)
          << "F=" << F << " tau=" << tau << " m=" << m << " I=" << d.inertia << " G=" << d.G;
    }
  }
}

TEST(DrivetrainCoupled, Table1Numbers) {
  const Drivetrain d = table1();
  // F = 1000 N, omega = 20 rad/s with the load on: tau = 6.86 * 20 + 5 = 142.2 N m;
  // (200 + 0.1 * 400) a = 1000 - 20 * 142.2 = -1844 -> a = -7.6833 m/s^2.
  const double tau = shaft_torque(d, 20.0, 1.0, true);
  EXPECT_DOUBLE_EQ(coupled_mass(d, kMass), 240.0);
  EXPECT_NEAR(coupled_acceleration(d, 1.0 / 240.0, 1000.0, tau), -1844.0 / 240.0, 1e-12);
  // Clutch force 20 * (0.1 * 20 * 1000 + 200 * 142.2) / 240 = 2536.67 N.
  EXPECT_NEAR(clutch_force(d, kMass, 1.0 / 240.0, 1000.0, tau), 20.0 * (2000.0 + 28440.0) / 240.0,
              1e-9);
}

TEST(DrivetrainSliding, LoadFractionHoldsTheSpeed) {
  const Drivetrain d = table1();
  const double omega = from_rpm(170.0);
  // c* (F/G - beta omega - T_start) / (C_gen omega): with c = c* the coupled acceleration is 0.
  for (double F : {200.0, 500.0, 1000.0, 2000.0, 3000.0, 5000.0}) {
    const double cs = sliding_load_fraction(d, F, omega);
    const double tau = shaft_torque(d, omega, cs, true);
    EXPECT_NEAR(coupled_acceleration(d, 1.0 / coupled_mass(d, kMass), F, tau), 0.0, 1e-12 * F) << F;
    EXPECT_NEAR(tau, F / d.G, 1e-12 * F) << F;
    // Larger force, more load needed.
    EXPECT_GT(sliding_load_fraction(d, F * 1.1, omega), cs);
  }
  // At F/G = beta omega + T_start no load is needed; with F/G = (C_gen + beta) omega + T_start
  // the full load.
  EXPECT_NEAR(sliding_load_fraction(d, d.G * (0.5 * omega + 5.0), omega), 0.0, 1e-12);
  EXPECT_NEAR(sliding_load_fraction(d, d.G * (6.86 * omega + 5.0), omega), 1.0, 1e-12);
}

TEST(DrivetrainRest, RestRuleBoundaries) {
  const Drivetrain d = table1();  // G T_start = 100 N
  EXPECT_EQ(rest_rule(d, -500.0), RestOutcome::fall);
  EXPECT_EQ(rest_rule(d, -1e-12), RestOutcome::fall);
  EXPECT_EQ(rest_rule(d, 0.0), RestOutcome::fall);
  EXPECT_EQ(rest_rule(d, std::numeric_limits<double>::denorm_min()), RestOutcome::stuck);
  EXPECT_EQ(rest_rule(d, 1e-9), RestOutcome::stuck);
  EXPECT_EQ(rest_rule(d, 50.0), RestOutcome::stuck);
  EXPECT_EQ(rest_rule(d, 100.0), RestOutcome::stuck);  // (0, G T_start] is stuck
  EXPECT_EQ(rest_rule(d, std::nextafter(100.0, 200.0)), RestOutcome::breakaway);
  EXPECT_EQ(rest_rule(d, 1e4), RestOutcome::breakaway);
  Drivetrain d2 = d;
  d2.G = 44.0;  // GR 2.2
  EXPECT_EQ(rest_rule(d2, 219.0), RestOutcome::stuck);
  EXPECT_EQ(rest_rule(d2, 221.0), RestOutcome::breakaway);
}

TEST(DrivetrainMerge, PlasticMergeConservesMomentum) {
  std::mt19937_64 rng(777);
  std::uniform_real_distribution<double> speed(-3.0, 3.0), shaft(0.0, 80.0), inertia(0.02, 0.5),
      gain(5.0, 80.0);
  for (int i = 0; i < 1000; ++i) {
    Drivetrain d = table1();
    d.inertia = inertia(rng);
    d.G = gain(rng);
    const double v = speed(rng), w = shaft(rng);
    const Merge mg = plastic_merge(d, kMass, v, w);
    const double I = d.inertia, G = d.G;
    const double scale = kMass * std::abs(v) + I * G * w;
    // Momentum in the buoy frame.
    EXPECT_NEAR((kMass + I * G * G) * mg.v, kMass * v + I * G * w, 1e-12 * scale);
    EXPECT_NEAR(mg.omega, G * mg.v, 1e-12 * (std::abs(mg.omega) + 1.0));
    // Dissipation of a perfectly plastic collision: 1/2 mu (v - w/G)^2, mu = m IG^2/(m + IG^2).
    const double mu = kMass * I * G * G / (kMass + I * G * G);
    const double energy = 0.5 * kMass * v * v + 0.5 * I * w * w;
    EXPECT_NEAR(mg.loss, 0.5 * mu * (v - w / G) * (v - w / G), 1e-10 * energy + 1e-12);
    EXPECT_GE(mg.loss, -1e-12 * energy);
    // The chain's work on the drivetrain = buoy KE lost = merge loss + shaft KE gained.
    EXPECT_NEAR(mg.work, 0.5 * kMass * (v * v - mg.v * mg.v), 1e-10 * energy + 1e-12);
    EXPECT_NEAR(mg.work, mg.loss + 0.5 * I * (mg.omega * mg.omega - w * w), 1e-10 * energy + 1e-12);
  }
  // Matched speeds: nothing is lost.
  const Drivetrain d = table1();
  const Merge same = plastic_merge(d, kMass, 1.5, 30.0);
  EXPECT_NEAR(same.v, 1.5, 1e-14);
  EXPECT_NEAR(same.loss, 0.0, 1e-10);
  // Table 1: buoy at 1 m/s catches a shaft at rest: v+ = 200 / 240.
  const Merge catch_up = plastic_merge(d, kMass, 1.0, 0.0);
  EXPECT_NEAR(catch_up.v, 200.0 / 240.0, 1e-14);
  EXPECT_NEAR(catch_up.omega, 20.0 * 200.0 / 240.0, 1e-12);
  EXPECT_NEAR(catch_up.loss, 0.5 * (200.0 * 40.0 / 240.0), 1e-10);
}

TEST(DrivetrainGenerator, ElectricalPowerAndEfficiency) {
  const Drivetrain d = table1();
  // P_e = c RPM^2 / K_P.
  EXPECT_NEAR(electrical_power(d, 1.0, from_rpm(170.0)), 170.0 * 170.0 / 16.6, 1e-9);
  EXPECT_NEAR(electrical_power(d, 0.5, from_rpm(100.0)), 0.5 * 1e4 / 16.6, 1e-9);
  EXPECT_EQ(electrical_power(d, 0.0, 30.0), 0.0);
  EXPECT_NEAR(generator_input_power(d, 1.0, 20.0), 6.36 * 400.0, 1e-9);
  // docs/model.md §4: P_e / input = (60 / 2 pi)^2 / (K_P C_gen) ~ 0.86, independent of speed and c.
  const double ratio = (60.0 / (2.0 * kPi)) * (60.0 / (2.0 * kPi)) / (16.6 * 6.36);
  EXPECT_NEAR(ratio, 0.8637, 1e-4);
  for (double w : {1.0, 10.0, 25.0, 60.0}) {
    for (double c : {1.0, 0.3}) {
      EXPECT_NEAR(electrical_power(d, c, w) / generator_input_power(d, c, w), ratio, 1e-12);
    }
  }
}

TEST(DrivetrainRelay, ThresholdAndHysteresis) {
  // L = 170 RPM, no hysteresis: on iff RPM >= L, whatever the previous state.
  const LoadRelay bare{170.0, 170.0};
  EXPECT_FALSE(bare.has_hysteresis());
  for (bool on : {false, true}) {
    EXPECT_FALSE(bare.next(on, 0.0));
    EXPECT_FALSE(bare.next(on, 169.999));
    EXPECT_TRUE(bare.next(on, 170.0));
    EXPECT_TRUE(bare.next(on, 250.0));
  }
  // 20 RPM band: on at >= 170, off below 150.
  const LoadRelay band{170.0, 150.0};
  EXPECT_TRUE(band.has_hysteresis());
  EXPECT_FALSE(band.next(false, 160.0));
  EXPECT_FALSE(band.next(false, 169.9));
  EXPECT_TRUE(band.next(false, 170.0));
  EXPECT_TRUE(band.next(true, 160.0));
  EXPECT_TRUE(band.next(true, 150.0));
  EXPECT_FALSE(band.next(true, 149.99));
  // A sweep up and down traces the loop.
  bool on = false;
  std::vector<std::pair<double, bool>> path;
  for (double rpm : {100.0, 160.0, 171.0, 160.0, 151.0, 149.0, 160.0, 170.0}) {
    on = band.next(on, rpm);
    path.emplace_back(rpm, on);
  }
  const std::vector<bool> expected{false, false, true, true, true, false, false, true};
  for (std::size_t i = 0; i < path.size(); ++i) EXPECT_EQ(path[i].second, expected[i]) << i;
}

TEST(DrivetrainRelay, ZeroThresholdIsAlwaysOn) {
  const LoadRelay zero{0.0, 0.0};
  for (bool on : {false, true}) {
    for (double rpm : {0.0, 1e-300, 1.0, 500.0}) EXPECT_TRUE(zero.next(on, rpm)) << rpm;
  }
  // Through the configuration: L = 0 by default.
  const BuoyParams p = buoy_params(Config{});
  EXPECT_TRUE(p.relay.next(false, 0.0));
  EXPECT_NEAR(p.drive.G, 20.0, 1e-13);
}

// ---------------------------------------------------------------------------------------------
// Free shaft spin-down, I w' = -(b w + T_s): w(t) = (w0 + T_s/b) e^{-b t / I} - T_s/b until
// t* = (I/b) ln(1 + b w0 / T_s). Table 1 load on: b = beta + C_gen = 6.86, T_s = 5, I = 0.1.

struct SpinDown {
  double I = 0.1, b = 0.5 + 6.36, Ts = 5.0, w0 = 30.0;
  [[nodiscard]] double lambda() const { return b / I; }
  [[nodiscard]] double stop_time() const { return I / b * std::log(1.0 + b * w0 / Ts); }
  [[nodiscard]] double omega(double t) const {
    if (t >= stop_time()) return 0.0;
    return (w0 + Ts / b) * std::exp(-lambda() * t) - Ts / b;
  }
  // int_0^t w dt and int_0^t w^2 dt for t <= t*.
  [[nodiscard]] double int_w(double t) const {
    const double A = w0 + Ts / b, B = Ts / b;
    return A * (-std::expm1(-lambda() * t)) / lambda() - B * t;
  }
  [[nodiscard]] double int_w2(double t) const {
    const double A = w0 + Ts / b, B = Ts / b, l = lambda();
    return A * A * (-std::expm1(-2.0 * l * t)) / (2.0 * l) -
           2.0 * A * B * (-std::expm1(-l * t)) / l + B * B * t;
  }
};

TEST(DrivetrainSpinDown, AnalyticSolutionIsSelfConsistent) {
  // Guards against a wrong reference: w(t*) = 0 and the energy balance of the spin-down
  // 1/2 I w0^2 = b int w^2 + T_s int w.
  const SpinDown s;
  EXPECT_NEAR(s.stop_time(), 0.1 / 6.86 * std::log(1.0 + 6.86 * 30.0 / 5.0), 1e-15);
  EXPECT_NEAR(s.stop_time(), 0.05454, 1e-4);
  EXPECT_NEAR((s.w0 + s.Ts / s.b) * std::exp(-s.lambda() * s.stop_time()) - s.Ts / s.b, 0.0, 1e-12);
  const double ts = s.stop_time();
  EXPECT_NEAR(s.b * s.int_w2(ts) + s.Ts * s.int_w(ts), 0.5 * s.I * s.w0 * s.w0, 1e-10);
}

// Puts a Table 1 BuoySystem (calm sea, load on) into free mode with the shaft at w0 and the buoy
// moving down at 0.5 m/s (so that the clutch cannot engage during the spin-down).
struct FreeSpinSetup {
  BuoySystem sys;
  BuoyState x{};
  explicit FreeSpinSetup(double w0)
      : sys([] {
          BuoyParams p = buoy_params(Config{});
          p.sea.components.at(0).amplitude = 0.0;  // calm: the shaft is all that moves fast
          return p;
        }()) {
    x = sys.initial_state();
    EXPECT_EQ(sys.mode(), Mode::stuck);
    EXPECT_TRUE(sys.load_on());  // L = 0: always loaded
    sys.handle(1, 0.0, x);       // stuck -> coupled (break-away)
    EXPECT_EQ(sys.mode(), Mode::coupled);
    x[sx::v] = -0.5;
    x[sx::w] = w0;
    sys.handle(0, 0.0, x);  // coupled -> free: the shaft runs ahead
    EXPECT_EQ(sys.mode(), Mode::free);
    for (std::size_t i = sx::e_abs; i < sx::count; ++i) x[i] = 0.0;  // the integrals of §6
  }
};

struct RecordingObserver {
  std::vector<std::pair<double, BuoyState>> points, samples;
  std::vector<std::pair<double, BuoyState>> marks;
  std::vector<std::size_t> mark_index;
  void point(double t, const BuoyState& x) { points.emplace_back(t, x); }
  void sample(double t, const BuoyState& x) { samples.emplace_back(t, x); }
  void mark(std::size_t i, double t, const BuoyState& x) {
    mark_index.push_back(i);
    marks.emplace_back(t, x);
  }
};

std::uint64_t events_of(const BuoySystem& sys, EventKind kind) {
  return sys.event_counts()[static_cast<std::size_t>(kind)];
}

TEST(DrivetrainSpinDown, AdaptiveSimulatorMatchesAnalytic) {
  const SpinDown s;
  FreeSpinSetup setup(s.w0);
  const std::array<double, 7> marks{0.005, 0.01, 0.02, 0.03, 0.045, 0.054, 0.08};
  IntegrationOptions opt;
  opt.t0 = 0.0;
  opt.t1 = 0.1;
  opt.rtol = 1e-12;
  opt.atol = 1e-12;
  opt.max_step = 0.01;
  opt.output_dt = 0.001;
  opt.marks = marks;
  RecordingObserver obs;
  integrate_adaptive_events(setup.sys, setup.x, opt, obs);

  EXPECT_EQ(setup.sys.mode(), Mode::free);
  EXPECT_EQ(events_of(setup.sys, EventKind::shaft_stop), 1u);
  EXPECT_EQ(events_of(setup.sys, EventKind::engage), 0u);
  // The stop event: the observer sees the same t twice, the shaft stopped after it.
  double t_stop = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 1; i < obs.points.size(); ++i) {
    if (obs.points[i].first == obs.points[i - 1].first) {
      t_stop = obs.points[i].first;
      EXPECT_LE(std::abs(obs.points[i - 1].second[sx::w]), 1e-9);
      EXPECT_EQ(obs.points[i].second[sx::w], 0.0);
    }
  }
  EXPECT_NEAR(t_stop, s.stop_time(), 1e-9);
  // omega(t) on the marks and on the uniform grid.
  ASSERT_EQ(obs.marks.size(), marks.size());
  for (std::size_t i = 0; i < marks.size(); ++i) {
    EXPECT_EQ(obs.marks[i].first, marks[i]);
    EXPECT_NEAR(obs.marks[i].second[sx::w], s.omega(marks[i]), 1e-8) << "t = " << marks[i];
  }
  ASSERT_GE(obs.samples.size(), 100u);
  for (const auto& [t, x] : obs.samples) {
    EXPECT_NEAR(x[sx::w], s.omega(t), 1e-8) << "t = " << t;
  }
  // The integrals of docs/model.md §6 over the spin-down (load on: c = 1).
  const BuoyState& end = setup.x;
  const double ts = s.stop_time();
  EXPECT_EQ(end[sx::w], 0.0);
  EXPECT_NEAR(end[sx::q_w], s.int_w(ts), 1e-8);
  EXPECT_NEAR(end[sx::q_w2], s.int_w2(ts), 1e-7);
  EXPECT_NEAR(end[sx::q_cw2], s.int_w2(ts), 1e-7);
  EXPECT_NEAR(end[sx::e_abs], 0.0, 1e-12);  // free: the chain does no work
  // Energy: the flywheel's kinetic energy went into generator, friction and Coulomb torque.
  const Drivetrain& d = setup.sys.params().drive;
  EXPECT_NEAR(
      d.back_torque * end[sx::q_cw2] + d.friction * end[sx::q_w2] + d.start_torque * end[sx::q_w],
      0.5 * d.inertia * s.w0 * s.w0, 1e-6);
}

TEST(DrivetrainSpinDown, FixedStepSimulatorMatchesAnalytic) {
  // The paper's scheme: RK4 at fixed dt, the shaft stop decided after the step that crosses it.
  // On the affine ODE, RK4 is exactly w_n + T_s/b = (w0 + T_s/b) R(-lambda dt)^n with
  // R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24.
  const SpinDown s;
  FreeSpinSetup setup(s.w0);
  IntegrationOptions opt;
  opt.t0 = 0.0;
  opt.t1 = 0.1;
  opt.dt = 1e-4;
  opt.output_dt = 1e-4;
  RecordingObserver obs;
  const IntegrationStats stats = integrate_fixed_rk4(setup.sys, setup.x, opt, obs);
  EXPECT_EQ(stats.steps, 1000u);
  EXPECT_EQ(events_of(setup.sys, EventKind::shaft_stop), 1u);
  ASSERT_EQ(obs.samples.size(), 1001u);
  const double z = -s.lambda() * opt.dt;
  const double R = 1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z / 24.0)));
  const double B = s.Ts / s.b;
  double discrete = s.w0;
  bool stopped = false;
  std::size_t n_stop = 0;
  for (std::size_t n = 0; n < obs.samples.size(); ++n) {
    const auto& [t, x] = obs.samples[n];
    EXPECT_NEAR(t, static_cast<double>(n) * opt.dt, 1e-15);
    if (!stopped && discrete <= 0.0) {
      stopped = true;
      n_stop = n;
    }
    if (stopped) {
      EXPECT_EQ(x[sx::w], 0.0) << "t = " << t;
    } else {
      EXPECT_NEAR(x[sx::w], discrete, 1e-11) << "t = " << t;
      EXPECT_NEAR(x[sx::w], s.omega(t), 5e-5) << "t = " << t;  // RK4 error at lambda dt = 0.07
    }
    discrete = (discrete + B) * R - B;
  }
  // Stopped at the first step point at or after t* (to the discretisation error of t*).
  ASSERT_TRUE(stopped);
  const double t_stop = static_cast<double>(n_stop) * opt.dt;
  EXPECT_GE(t_stop, s.stop_time() - 1e-6);
  EXPECT_LT(t_stop - opt.dt, s.stop_time() + 1e-6);
}

}  // namespace
}  // namespace wavebuoy
