// Validation of the linear PTO's control (docs/model.md §17) on the OES Task 10 / WEC-Sim sphere
// (R = 5 m, m = 261 800 kg, tests/data/bem/sphere.h5): passive and reactive mean power against the
// frequency domain at the ten Task 10 periods in both schemes; latching and declutching: the
// adaptive scheme's switching times converge, rk4 converges to it, and a direct convolution of
// K(t) with its own latch gives the same power; the MPC holds its bounds and lies between the
// best passive damper and unconstrained reactive control. Figures are printed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "wavebuoy/bem/database.hpp"
#include "wavebuoy/config/config.hpp"
#include "wavebuoy/control/controlled.hpp"
#include "wavebuoy/control/linear.hpp"
#include "wavebuoy/model/hydro.hpp"
#include "wavebuoy/model/integrate.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy {
namespace {

const std::string kData = WAVEBUOY_TEST_DATA_DIR;
const std::string kH5 = kData + "/bem/sphere.h5";
constexpr double kMass = 261800.0, kRho = 1000.0, kG = 9.81;

std::vector<std::string> sphere(double amplitude, double period, double duration) {
  return {"buoy.radius=5", "buoy.mass=261800", "water.density=1000", "water.gravity=9.81",
          "hydro.drag_coefficient=0", "hydro.radiation=bem", "hydro.bem_file=\"" + kH5 + "\"",
          "hydro.hydrostatics=linear", "hydro.excitation=linear", "pto.type=linear",
          "wave.amplitude=" + std::to_string(amplitude),
          "wave.frequency=" + std::to_string(1.0 / period),
          "sim.duration=" + std::to_string(duration),
          // WEC-Sim's window: the last ten wave periods.
          "sim.average_start=" + std::to_string(duration - 10.0 * period)};
}

Config build(std::vector<std::string> overrides, const std::vector<std::string>& extra) {
  ConfigBuilder b;
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  for (const std::string& o : overrides) b.apply_override(o);
  return b.build();
}

const HeaveDatabase& database() {
  static const HeaveDatabase db = read_bem_file(kH5).rescaled(kRho, kG);
  return db;
}

double interp(const std::vector<double>& y, double w) {
  const HeaveDatabase& db = database();
  const auto it = std::upper_bound(db.omega.begin(), db.omega.end(), w);
  const auto i = static_cast<std::size_t>(it - db.omega.begin());
  const double f = (w - db.omega[i - 1]) / (db.omega[i] - db.omega[i - 1]);
  return y[i - 1] + f * (y[i] - y[i - 1]);
}

// The frequency domain's mean PTO power 1/2 c w^2 |X A / Z|^2, Z = -w^2 (m + A(w)) + i w (B(w) +
// c) + C33 + k.
double frequency_domain_power(double amplitude, double w, double c, double k) {
  const HeaveDatabase& db = database();
  const std::complex<double> X = db.excitation_at(HeaveDatabase::Excitation::total, w);
  const std::complex<double> Z(-w * w * (kMass + interp(db.added_mass, w)) + db.stiffness + k,
                               w * (interp(db.damping, w) + c));
  const double v = w * std::abs(X) * amplitude / std::abs(Z);
  return 0.5 * c * v * v;
}

// The Task 10 regular waves (T [s], A [m]) and their dampers (c [kN s/m]).
const std::vector<double> kT = {3, 4, 4.4, 5, 6, 7, 8, 9, 10, 11};
const std::vector<double> kA = {0.177, 0.314, 0.380, 0.491, 0.706,
                                0.961, 1.256, 1.589, 1.962, 2.374};
const std::vector<double> kC = {398.736, 118.150, 90.081,  161.049, 322.292,
                                479.669, 633.980, 784.083, 932.118, 1077.123};

// docs/model.md §17.1: passive (the Task 10 damper) and reactive (the complex conjugate of the
// intrinsic impedance: c = B(w), k = w^2 (m + A(w)) - C33) within 0.5 % of the frequency domain
// in both schemes.
TEST(ControlSphere, PassiveAndReactivePowerMatchTheFrequencyDomain) {
  const HeaveDatabase& db = database();
  std::printf(
      "[control FD] T [s]: passive / reactive mean PTO power, simulated (adaptive, rk4) / "
      "frequency domain [kW]\n");
  for (std::size_t i = 0; i < kT.size(); ++i) {
    const double w = 2.0 * std::numbers::pi / kT[i];
    struct Case {
      double c, k;
    };
    const Case passive{kC[i] * 1e3, 0.0};
    const Case reactive{interp(db.damping, w),
                        w * w * (kMass + interp(db.added_mass, w)) - db.stiffness};
    double shown[2][3] = {};
    int col = 0;
    for (const Case& cs : {passive, reactive}) {
      const double expected = frequency_domain_power(kA[i], w, cs.c, cs.k);
      shown[col][2] = expected;
      int scheme = 0;
      for (const char* s : {"sim.scheme=adaptive", "sim.scheme=rk4"}) {
        const Config c =
            build(sphere(kA[i], kT[i], 600.0),
                  {s, "sim.dt=0.01", "sim.rtol=1e-8", "sim.atol=1e-8",
                   "pto.damping=" + std::to_string(cs.c), "pto.stiffness=" + std::to_string(cs.k)});
        const Summary r = simulate(c).summary;
        shown[col][scheme] = r.mean_pto_power_w;
        EXPECT_NEAR(r.mean_pto_power_w / expected, 1.0, 0.005)
            << "T = " << kT[i] << (col == 0 ? " passive " : " reactive ") << s;
        EXPECT_LT(std::abs(r.energy.residual), 1e-6);
        ++scheme;
      }
      ++col;
    }
    std::printf("  T %4.1f  passive %9.3f %9.3f / %9.3f   reactive %10.3f %10.3f / %10.3f\n", kT[i],
                shown[0][0] / 1e3, shown[0][1] / 1e3, shown[0][2] / 1e3, shown[1][0] / 1e3,
                shown[1][1] / 1e3, shown[1][2] / 1e3);
  }
}

// WEC-Sim's latching case: H 2.5 m, T 9.6664 s, Kp = 4.9181e4 N s/m.
std::vector<std::string> latch_case(double latch_time, double duration = 400.0) {
  std::vector<std::string> o = sphere(1.25, 9.6664, duration);
  o.push_back("pto.damping=4.9181e4");
  o.push_back("control.policy=latch");
  o.push_back("control.latch_time=" + std::to_string(latch_time));
  return o;
}

// The switching times of a run of the Controlled system (the library's own composition).
std::vector<double> switch_times(const Config& c) {
  const CumminsParams cp = cummins_params(c, sea_from_config(c));
  using Sys = BasicBuoySystem<sxc::integrals + 16>;
  const bool latch = c.control.policy == LoadPolicy::latch;
  control::Controlled sys(
      Sys(buoy_params(c), cp),
      control::ReversalPolicy(
          latch ? control::ReversalPolicy::Kind::latch : control::ReversalPolicy::Kind::declutch,
          latch ? c.control.latch_time : c.control.declutch_time));
  auto x = sys.initial_state();
  struct Quiet {
    void point(double, const Sys::State&) {}
    void sample(double, const Sys::State&) {}
    void mark(std::size_t, double, const Sys::State&) {}
  } obs;
  IntegrationOptions opt;
  opt.t1 = c.sim.duration;
  opt.dt = c.sim.dt;
  opt.rtol = c.sim.rtol;
  opt.atol = c.sim.atol;
  opt.max_step = 0.05 * 9.6664;
  if (c.sim.scheme == Scheme::rk4) {
    integrate_fixed_rk4(sys, x, opt, obs);
  } else {
    integrate_adaptive_events(sys, x, opt, obs);
  }
  return sys.policy().switch_times();
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double m = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    m = std::max(m, std::abs(a[i] - b[i]));
  }
  return m;
}

// docs/model.md §17.2: the adaptive scheme's switching times converge with its tolerance; rk4's
// converge to them as dt -> 0 (first order: the switch waits for the step's end).
TEST(ControlSphere, LatchAndDeclutchSwitchingTimesConverge) {
  for (const bool latch : {true, false}) {
    std::vector<std::string> base = latch ? latch_case(2.5666, 100.0) : sphere(0.5, 3.5, 100.0);
    if (!latch) {
      base.push_back("pto.damping=2.3202e5");
      base.push_back("control.policy=declutch");
      base.push_back("control.declutch_time=0.6");
    }
    const auto run = [&](std::vector<std::string> extra) {
      return switch_times(build(base, extra));
    };
    const std::vector<double> ref = run({"sim.rtol=1e-11", "sim.atol=1e-11"});
    ASSERT_GT(ref.size(), 10u);
    const double e6 = max_difference(run({"sim.rtol=1e-6", "sim.atol=1e-6"}), ref);
    const double e8 = max_difference(run({"sim.rtol=1e-8", "sim.atol=1e-8"}), ref);
    std::printf(
        "[control %s] %zu switchings in 100 s; adaptive max |t - t_ref|: rtol 1e-6 %.2e s, "
        "1e-8 %.2e s\n",
        latch ? "latch" : "declutch", ref.size(), e6, e8);
    EXPECT_LT(e8, e6);
    EXPECT_LT(e8, 1e-5);
    double last = 1e9;
    for (const double dt : {0.02, 0.01, 0.005}) {
      const double e = max_difference(run({"sim.scheme=rk4", "sim.dt=" + std::to_string(dt)}), ref);
      std::printf("  rk4 dt %.3f s: max |t - t_ref| %.2e s\n", dt, e);
      EXPECT_LT(e, last);
      // The step's delay of each switching (up to dt) shifts the next ones a little: over the
      // 40-odd switchings of 100 s they stay within a few steps.
      EXPECT_LT(e, 3.0 * dt);
      last = e;
    }
  }
}

// The latched sphere by a direct convolution of the database's K(t), independent of the
// state-space fit and the integrators: Heun's method at K's step h, the memory by the trapezoidal
// rule, the latch at the step where z' changes sign (held for round(T_L / h) steps).
double convolution_latch_power(double latch_time, double duration, double window_start) {
  const HeaveDatabase& db = database();
  const double h = db.irf_t[1] - db.irf_t[0];
  const double M = kMass + db.added_mass_inf, C = db.stiffness, c = 4.9181e4;
  const double w = 2.0 * std::numbers::pi / 9.6664, a = 1.25;
  const std::complex<double> X = db.excitation_at(HeaveDatabase::Excitation::total, w);
  const auto Fe = [&](double t) { return a * std::abs(X) * std::sin(w * t + std::arg(X)); };
  const auto n = static_cast<std::size_t>(std::llround(duration / h));
  const std::size_t nk = std::min(db.irf_k.size(), n + 1);
  std::vector<double> z(n + 1, 0.0), v(n + 1, 0.0);
  const auto memory = [&](std::size_t j, double vj) {
    if (j == 0) return 0.0;
    double sum = 0.5 * db.irf_k[0] * vj;
    if (j < nk) sum += 0.5 * db.irf_k[j] * v[0];
    for (std::size_t k = j >= nk ? j - nk + 1 : 1; k < j; ++k) sum += db.irf_k[j - k] * v[k];
    return h * sum;
  };
  const auto hold_steps = static_cast<std::size_t>(std::llround(latch_time / h));
  std::size_t held_until = 0;
  double dir = 0.0, energy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * h;
    if (i < held_until) {  // held: z' = 0, the memory decays
      z[i + 1] = z[i];
      v[i + 1] = 0.0;
      continue;
    }
    const double a0 = (Fe(t) - C * z[i] - memory(i, v[i]) - c * v[i]) / M;
    const double zp = z[i] + h * v[i], vp = v[i] + h * a0;
    const double a1 = (Fe(t + h) - C * zp - memory(i + 1, vp) - c * vp) / M;
    z[i + 1] = z[i] + 0.5 * h * (v[i] + vp);
    v[i + 1] = v[i] + 0.5 * h * (a0 + a1);
    if (t >= window_start) energy += 0.5 * h * c * (v[i] * v[i] + v[i + 1] * v[i + 1]);
    if (dir == 0.0 && v[i + 1] != 0.0) dir = v[i + 1] > 0.0 ? 1.0 : -1.0;
    if (dir * v[i + 1] < 0.0) {  // a reversal: latch
      v[i + 1] = 0.0;
      held_until = i + 1 + hold_steps;
      dir = -dir;
    }
  }
  return energy / (duration - window_start);
}

TEST(ControlSphere, LatchPowerMatchesADirectConvolution) {
  const double tl = 2.3;
  const double ws = 400.0 - 10.0 * 9.6664;
  const double ref = convolution_latch_power(tl, 400.0, ws);
  const Summary s = simulate(build(latch_case(tl), {})).summary;
  std::printf(
      "[control latch] T_L %.4f s: state space, adaptive %.3f kW; direct convolution %.3f kW\n", tl,
      s.mean_pto_power_w / 1e3, ref / 1e3);
  EXPECT_NEAR(s.mean_pto_power_w / ref, 1.0, 0.02);
  EXPECT_GT(s.latched_fraction, 0.3);
}

// docs/model.md §17.4: WEC-Sim's MPC case. The bounds hold (to the tolerance of docs/model.md
// §17.4: the MPC bounds the state at its sample points); the power is at least the best passive
// damper's in the same sea and at most unconstrained reactive control's.
TEST(ControlSphere, MpcHoldsItsBoundsBetweenPassiveAndReactive) {
  const std::vector<std::string> sea = {"wave.type=jonswap", "wave.hs=2.5", "wave.tp=8",
                                        "sim.average_start=100"};
  std::vector<std::string> base = sphere(1.0, 8.0, 400.0);
  base.erase(std::remove_if(base.begin(), base.end(),
                            [](const std::string& o) {
                              return o.rfind("wave.amplitude", 0) == 0 ||
                                     o.rfind("wave.frequency", 0) == 0 ||
                                     o.rfind("sim.average_start", 0) == 0;
                            }),
             base.end());
  base.insert(base.end(), sea.begin(), sea.end());
  const Summary mpc = simulate(build(base, {"control.policy=mpc", "control.max_force=2e6",
                                            "control.max_force_rate=1.5e6",
                                            "control.max_position=4", "control.max_velocity=3"}))
                          .summary;
  // The best passive damper in this sea: a scan of c around the intrinsic impedance at Tp.
  double best_passive = 0.0, best_c = 0.0;
  for (double c = 1e5; c <= 1.6e6; c *= 1.25) {
    const double p =
        simulate(build(base, {"pto.damping=" + std::to_string(c)})).summary.mean_pto_power_w;
    if (p > best_passive) best_passive = p, best_c = c;
  }
  // Unconstrained optimal control: each component's 1/8 |X a|^2 / B, the most any control can
  // absorb from this sea (and reactive control tuned at Tp, for the record).
  const HeaveDatabase& db = database();
  const Config probe = build(base, {});
  double optimal = 0.0;
  for (const WaveComponent& wc : sea_from_config(probe).components) {
    const double X = std::abs(db.excitation_at(HeaveDatabase::Excitation::total, wc.omega));
    optimal += X * X * wc.amplitude * wc.amplitude / (8.0 * interp(db.damping, wc.omega));
  }
  const double w = 2.0 * std::numbers::pi / 8.0;
  const double cr = interp(db.damping, w),
               kr = w * w * (kMass + interp(db.added_mass, w)) - db.stiffness;
  const Summary reactive = simulate(build(base, {"pto.damping=" + std::to_string(cr),
                                                 "pto.stiffness=" + std::to_string(kr)}))
                               .summary;
  const ControlDetails& d = mpc.control_details;
  std::printf(
      "[control MPC] JONSWAP Hs 2.5 m Tp 8 s: MPC %.1f kW (%llu solves, %llu not optimal, "
      "%.2f ms mean); best passive %.1f kW (c = %.3g); reactive at Tp %.1f kW; optimal "
      "(unconstrained) %.1f kW; peaks: force "
      "%.4g N, rate %.4g N/s, |z - z_eq| %.3f m, |z'| %.3f m/s\n",
      mpc.mean_pto_power_w / 1e3, static_cast<unsigned long long>(d.mpc_solves),
      static_cast<unsigned long long>(d.mpc_failures), 1e3 * d.mpc_solve_mean_s, best_passive / 1e3,
      best_c, reactive.mean_pto_power_w / 1e3, optimal / 1e3, mpc.peak_pto_force_n,
      mpc.peak_pto_force_rate_n_per_s, mpc.peak_excursion_m, mpc.peak_speed_m_per_s);
  EXPECT_EQ(d.mpc_failures, 0u);
  EXPECT_LE(mpc.peak_pto_force_n, 2e6 * (1.0 + 1e-6));
  EXPECT_LE(mpc.peak_pto_force_rate_n_per_s, 1.5e6 * (1.0 + 1e-6));
  EXPECT_LE(mpc.peak_excursion_m, 4.0 * 1.1);
  EXPECT_LE(mpc.peak_speed_m_per_s, 3.0 * 1.1);
  EXPECT_GE(mpc.mean_pto_power_w, best_passive);
  EXPECT_LE(mpc.mean_pto_power_w, optimal);
}

}  // namespace
}  // namespace wavebuoy
