// The Cummins dynamics in heave (docs/model.md §14) with radiation models built by hand: the
// paper's model as the limit without options, the memory force against a direct convolution of
// K(t), the radiation force on a stuck buoy, the energy balance with radiation and a linear PTO,
// and the configuration keys and their refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "common/convolution.hpp"
#include "simulate_detail.hpp"
#include "wavebuoy/config/config.hpp"
#include "wavebuoy/model/buoy_system.hpp"
#include "wavebuoy/model/hydro.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy {
namespace {

// K(t) = e^{-t} (80000 cos 1.5t + 20000 sin 1.5t) + 16698 e^{-3t}: of the shape and size of the
// OES sphere's (R = 5 m, K(0) = 96 698 N s^-1 m^-1), A_inf = 130 877 kg.
RadiationModel oes_like_radiation() {
  RadiationModel m;
  m.added_mass_inf = 130877.0;
  m.modes = {{-1.0, 1.5, 80000.0, 20000.0}, {-3.0, 0.0, 16698.0, 0.0}};
  return m;
}

// The same scaled to the paper's R = 0.5 m (K ~ rho R^2 sqrt(g R), times ~ sqrt(R/g)).
RadiationModel table1_radiation() {
  RadiationModel m;
  const double s = std::sqrt(10.0), k = std::pow(0.1, 2.5);
  m.added_mass_inf = 130.877 * 997.0 / 1000.0;
  m.modes = {{-1.0 * s, 1.5 * s, 80000.0 * k, 20000.0 * k}, {-3.0 * s, 0.0, 16698.0 * k, 0.0}};
  return m;
}

Config oes_decay_config() {
  ConfigBuilder b;
  for (const char* o :
       {"buoy.radius=5", "buoy.mass=261800", "water.density=1000", "water.gravity=9.81",
        "hydro.drag_coefficient=0", "pto.type=none", "wave.amplitude=0", "sim.duration=40",
        "sim.output_dt=0.01", "sim.rtol=1e-9", "sim.atol=1e-9", "hydro.hydrostatics=linear"}) {
    b.apply_override(o);
  }
  Config c = b.build();
  const double z_eq = hydro::equilibrium_height(1000.0, 9.81, 5.0, 261800.0, 0.0);
  c.sim.initial_z = z_eq + 1.0;
  return c;
}

// Direct convolution of the realisation's own kernel (tests/common/convolution.hpp).
std::vector<double> convolution_decay(const RadiationModel& rad, double m, double C, double z0,
                                      double h, double t_end) {
  const std::size_t n = static_cast<std::size_t>(std::llround(t_end / h));
  std::vector<double> K(n + 2);
  for (std::size_t i = 0; i < K.size(); ++i) K[i] = rad.kernel(static_cast<double>(i) * h);
  return testing::convolution_decay(K, m + rad.added_mass_inf, C, z0, h, n);  // about z_eq
}

TEST(Cummins, WithoutOptionsTheCumminsSystemIsThePapersModel) {
  // A Cummins system with no radiation, no PTO variant: the paper's model, step for step (RK4).
  ConfigBuilder b;
  b.apply_override("sim.scheme=rk4");
  const Config c = b.build();
  const Summary paper = simulate(c).summary;
  const Summary cummins =
      detail::simulate_cummins_params(c, buoy_params(c), CumminsParams{}, {}).summary;
  EXPECT_EQ(paper.mean_electrical_power_w, cummins.mean_electrical_power_w);
  EXPECT_EQ(paper.peak_tension_n, cummins.peak_tension_n);
  EXPECT_EQ(paper.absorbed_energy_j, cummins.absorbed_energy_j);
  EXPECT_TRUE(cummins.cummins);
  EXPECT_FALSE(paper.cummins);
  // The buoy's balance under RK4 carries the first-order snaps of the fixed-step re-decision
  // (z' set to 0 at rest after a step that overshot): about dt^1.
  EXPECT_LT(std::abs(cummins.energy.residual), 1e-4);
}

TEST(Cummins, DecayMatchesADirectConvolutionOfTheKernel) {
  const Config c = oes_decay_config();
  CumminsParams cp = cummins_params(c, sea_from_config(c));
  cp.radiation = oes_like_radiation();
  const Result r =
      detail::simulate_cummins_params(c, buoy_params(c), cp, RunOptions{.record_timeseries = true});
  const double z_eq = r.summary.z_equilibrium_m;
  const double h = 0.002;
  const std::vector<double> ref =
      convolution_decay(cp.radiation, c.buoy.mass, cp.stiffness, 1.0, h, 40.0);
  double max_diff = 0.0;
  for (std::size_t i = 0; i < r.series.size(); ++i) {
    const auto j = static_cast<std::size_t>(std::llround(r.series.t[i] / h));
    max_diff = std::max(max_diff, std::abs(r.series.z[i] - z_eq - ref[j]));
  }
  EXPECT_LT(max_diff, 1e-4) << "max |state space - convolution| = " << max_diff << " m";
  // The radiation damps it: well below the 1 m start after 40 s, and energy leaves by radiation.
  EXPECT_LT(std::abs(r.series.z.back() - z_eq), 0.1);
  EXPECT_GT(r.summary.radiated_energy_j, 0.9 * 0.5 * cp.stiffness);
  EXPECT_LT(std::abs(r.summary.energy.residual), 1e-6);
}

TEST(Cummins, AStuckBuoyFeelsTheRadiationForce) {
  BuoyParams p = buoy_params(ConfigBuilder().build());
  CumminsParams cp;
  cp.radiation = table1_radiation();
  CumminsSystem<8> sys(p, cp);
  auto x = sys.initial_state();
  ASSERT_EQ(sys.mode(), Mode::stuck);
  x[sxc::rad0] = 0.3;  // the memory of an earlier motion
  x[sxc::rad0 + 2] = -0.1;
  const double Fm = sys.memory_force(x);
  EXPECT_NE(Fm, 0.0);
  CumminsSystem<8>::Guards g{};
  ASSERT_EQ(sys.guards(x, 0.0, g), 2);
  const double F = sys.net_force(0.0, x[sx::z], 0.0) - Fm;
  EXPECT_NEAR(g[1], p.drive.G * p.drive.start_torque - F, 1e-9);
  // The states decay while stuck (z' = 0) and the tension carries the force.
  CumminsSystem<8>::State dx{};
  sys(x, dx, 0.0);
  EXPECT_EQ(dx[sx::z], 0.0);
  EXPECT_NEAR(dx[sxc::rad0], -std::sqrt(10.0) * 0.3, 1e-12);
  EXPECT_NEAR(dx[sxc::rad0 + 2], -3.0 * std::sqrt(10.0) * -0.1, 1e-12);
  EXPECT_NEAR(dx[sx::q_tension], p.T0 + F, 1e-9);
  EXPECT_EQ(sys.buoy_mass(), p.m + cp.radiation.added_mass_inf);
}

// The right-hand side writes every component of the derivative (no fill first): what the array
// held before does not matter, the slots above the realisation's order are 0, in every mode, and
// rhs_inline (the fixed-step loop's) gives operator()'s bits.
TEST(Cummins, TheRightHandSideWritesEveryDerivative) {
  BuoyParams p = buoy_params(ConfigBuilder().build());
  CumminsParams cp;
  cp.radiation = table1_radiation();
  ASSERT_LT(cp.radiation.order(), CumminsSystem<8>::max_radiation_order);
  CumminsSystem<8> sys(p, cp);
  auto x = sys.initial_state();
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += 0.01 * static_cast<double>(i + 1);
  for (double t : {0.0, 3.0, 7.5}) {  // stuck, then moving
    CumminsSystem<8>::State zeroed{}, dirty{}, inl{};
    dirty.fill(std::numeric_limits<double>::quiet_NaN());
    inl.fill(std::numeric_limits<double>::quiet_NaN());
    sys(x, zeroed, t);
    sys(x, dirty, t);
    sys.rhs_inline(x, inl, t);
    for (std::size_t i = 0; i < x.size(); ++i) {
      EXPECT_EQ(dirty[i], zeroed[i]) << i;
      EXPECT_EQ(inl[i], zeroed[i]) << i;
    }
    for (std::size_t i = sxc::rad0 + cp.radiation.order(); i < x.size(); ++i) {
      EXPECT_EQ(dirty[i], 0.0) << i;
    }
    sys.handle(1, t, x);  // stuck -> coupled (break-away), then the rest rule
    x[sx::v] = 0.2;       // moving
  }
}

// docs/model.md §14: the radiation states' derivatives and F_mem of a fit of two oscillating modes
// (Hulme's shape, whose loops are unrolled) are those of the realisation, x' = A x + B u and
// F_mem = C x, term by term.
TEST(Cummins, TwoOscillatingModesFollowTheRealisation) {
  BuoyParams p = buoy_params(ConfigBuilder().build());
  CumminsParams cp;
  cp.radiation.added_mass_inf = 130.0;
  cp.radiation.modes = {{-1.917813, 1.926049, -208.0182, -885.4313},
                        {-3.488539, 4.848011, 1164.229, 1240.049}};
  CumminsSystem<4> sys(p, cp);
  auto x = sys.initial_state();
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += 0.01 * static_cast<double>(i + 1);
  sys.handle(1, 0.0, x);  // stuck -> coupled
  const double u = 0.2;
  x[sx::v] = u;
  CumminsSystem<4>::State dx{};
  sys(x, dx, 0.5);
  ASSERT_NE(sys.mode(), Mode::stuck);
  double f = 0.0;
  for (std::size_t k = 0; k < 2; ++k) {
    const RadiationMode& m = cp.radiation.modes[k];
    const double a = x[sxc::rad0 + 2 * k], b = x[sxc::rad0 + 2 * k + 1];
    f += m.c1 * a + m.c2 * b;
    EXPECT_EQ(dx[sxc::rad0 + 2 * k], m.sigma * a - m.omega * b + u) << k;
    EXPECT_EQ(dx[sxc::rad0 + 2 * k + 1], m.omega * a + m.sigma * b) << k;
  }
  EXPECT_EQ(sys.memory_force(x), f);
  EXPECT_EQ(dx[sxc::e_rad], f * u);
}

TEST(Cummins, EnergyBalanceClosesWithRadiationAndTheChain) {
  for (const double rtol : {1e-6, 1e-9}) {
    ConfigBuilder b;
    b.apply_override(rtol < 1e-8 ? "sim.rtol=1e-9" : "sim.rtol=1e-6");
    b.apply_override(rtol < 1e-8 ? "sim.atol=1e-9" : "sim.atol=1e-6");
    const Config c = b.build();
    CumminsParams cp;
    cp.radiation = table1_radiation();
    const Summary s = detail::simulate_cummins_params(c, buoy_params(c), cp, {}).summary;
    EXPECT_GT(s.radiated_energy_j, 0.0);
    EXPECT_GT(s.mean_electrical_power_w, 100.0);
    EXPECT_LT(std::abs(s.energy.residual), rtol < 1e-8 ? 1e-9 : 1e-6)
        << "rtol " << rtol << ": residual " << s.energy.residual;
    // The drivetrain still balances on its own.
    const EnergyBalance& e = s.energy;
    const double drivetrain =
        e.flywheel_delta_j + e.generator_j + e.friction_j + e.start_torque_j + e.merge_loss_j;
    EXPECT_NEAR(e.absorbed_j, drivetrain, 1e-5 * std::abs(e.absorbed_j));
  }
}

TEST(Cummins, EnergyBalanceClosesWithALinearPtoInAnIrregularSea) {
  ConfigBuilder b;
  for (const char* o :
       {"pto.type=linear", "pto.damping=400", "pto.stiffness=500", "wave.type=jonswap", "wave.hs=1",
        "wave.tp=5", "wave.components=40", "sim.duration=60", "sim.rtol=1e-9", "sim.atol=1e-9",
        "hydro.hydrostatics=linear"}) {
    b.apply_override(o);
  }
  const Config c = b.build();
  CumminsParams cp = cummins_params(c, sea_from_config(c));
  cp.radiation = table1_radiation();
  const Summary s = detail::simulate_cummins_params(c, buoy_params(c), cp, {}).summary;
  EXPECT_GT(s.mean_pto_power_w, 1.0);
  // docs/model.md §17.1: a linear PTO's electrical power is eta P+ - P-/eta (eta = 1 here), the
  // PTO's work, spring included; the spring makes it send power back (P- > 0).
  EXPECT_GT(s.mean_pto_returned_power_w, 0.0);
  EXPECT_NEAR(s.mean_electrical_power_w, s.mean_pto_absorbed_power_w - s.mean_pto_returned_power_w,
              1e-12 * s.mean_pto_absorbed_power_w);
  EXPECT_NEAR(s.mean_electrical_power_w, s.mean_pto_power_w, 1e-9 * s.mean_pto_absorbed_power_w);
  EXPECT_EQ(s.peak_tension_n, 0.0);
  EXPECT_LT(std::abs(s.energy.residual), 1e-8) << s.energy.residual;
  // The same through the fixed-step scheme: second- to fourth-order close.
  Config rk = c;
  rk.sim.scheme = Scheme::rk4;
  rk.sim.dt = 0.005;
  const Summary r = detail::simulate_cummins_params(rk, buoy_params(rk), cp, {}).summary;
  EXPECT_NEAR(r.mean_pto_power_w, s.mean_pto_power_w, 1e-3 * s.mean_pto_power_w);
}

TEST(Cummins, InitialStateAndChainlessBuoyIsAlwaysFree) {
  Config c = oes_decay_config();
  c.sim.initial_zdot = -0.5;
  const Result r = simulate(c, RunOptions{.record_timeseries = true});
  EXPECT_NEAR(r.series.z.front(), c.sim.initial_z, 1e-12);
  EXPECT_NEAR(r.series.zdot.front(), -0.5, 1e-12);
  for (Mode m : r.series.mode) ASSERT_EQ(m, Mode::free);
  EXPECT_EQ(r.summary.events, (std::array<std::uint64_t, event_kind_count>{}));
  // Without radiation the linear decay is undamped: z - z_eq = a cos(w t) + b sin(w t).
  const double z_eq = r.summary.z_equilibrium_m;
  const double C = 1000.0 * 9.81 * std::numbers::pi * (25.0 - z_eq * z_eq);
  const double w = std::sqrt(C / 261800.0);
  for (std::size_t i = 0; i < r.series.size(); i += 97) {
    const double t = r.series.t[i];
    EXPECT_NEAR(r.series.z[i] - z_eq, std::cos(w * t) - 0.5 / w * std::sin(w * t), 1e-6);
  }
}

TEST(Cummins, RadiationOrderAboveTheLargestIsRefused) {
  const Config c = oes_decay_config();
  CumminsParams cp = cummins_params(c, sea_from_config(c));
  for (int i = 0; i < 17; ++i) cp.radiation.modes.push_back({-1.0 - i, 0.0, 1.0, 0.0});
  EXPECT_THROW((void)detail::simulate_cummins_params(c, buoy_params(c), cp, {}), ConfigError);
}

// The excitation and hydrostatics variants with the OES sphere's database, in regular and
// irregular seas with a linear PTO: every run closes its energy balance, and the linear
// excitation's power is that of the frequency domain's order of magnitude.
TEST(Cummins, ExcitationVariantsWithADatabase) {
  // Capytaine's run (sphere.h5's scattering coefficients are NaN: refused, below; the WAMIT
  // reader reads the Haskind excitation only).
  const std::string h5 =
      std::string(WAVEBUOY_TEST_DATA_DIR) + "/bem/wecsim_capytaine_sphere_hydrodynamics.nc";
  for (const char* sea : {"regular", "jonswap"}) {
    for (const char* excitation : {"linear", "froude_krylov_diffraction", "froude_krylov"}) {
      for (const char* hydrostatics : {"linear", "nonlinear"}) {
        ConfigBuilder b;
        for (const std::string& o :
             {std::string("buoy.radius=5"), std::string("buoy.mass=261800"),
              std::string("water.density=1000"), std::string("hydro.drag_coefficient=0"),
              std::string("hydro.radiation=bem"), "hydro.bem_file=\"" + h5 + "\"",
              std::string("hydro.excitation=") + excitation,
              std::string("hydro.hydrostatics=") + hydrostatics, std::string("pto.type=linear"),
              std::string("pto.damping=300000"), std::string("wave.amplitude=0.5"),
              std::string("wave.frequency=0.15"), std::string("wave.type=") + sea,
              std::string("wave.hs=1"), std::string("wave.tp=7"), std::string("wave.components=30"),
              std::string("sim.duration=60"), std::string("sim.rtol=1e-8"),
              std::string("sim.atol=1e-8")}) {
          b.apply_override(o);
        }
        const Summary s = simulate(b.build()).summary;
        SCOPED_TRACE(std::string(sea) + " " + excitation + " " + hydrostatics);
        EXPECT_LT(std::abs(s.energy.residual), 1e-6) << s.energy.residual;
        EXPECT_GT(s.mean_pto_power_w, 1e3);
        EXPECT_LT(s.mean_pto_power_w, 1e6);
      }
    }
  }
}

TEST(Cummins, DatabaseCoefficientsThatAreNotNumbersAreRefused) {
  ConfigBuilder b;
  for (const std::string& o :
       {std::string("buoy.radius=5"), std::string("buoy.mass=261800"),
        std::string("hydro.radiation=bem"),
        "hydro.bem_file=\"" + std::string(WAVEBUOY_TEST_DATA_DIR) + "/bem/sphere.h5\"",
        std::string("hydro.excitation=froude_krylov_diffraction"), std::string("pto.type=none")}) {
    b.apply_override(o);
  }
  EXPECT_THROW((void)simulate(b.build()), ConfigError);
}

TEST(Cummins, ABemBodyOfAnotherVolumeIsRefused) {
  ConfigBuilder b;
  b.apply_override("hydro.radiation=bem");
  b.apply_override("hydro.bem_file=\"" + std::string(WAVEBUOY_TEST_DATA_DIR) + "/bem/sphere.h5\"");
  const Config c = b.build();  // R = 0.5 m: the database is of the 5 m sphere
  try {
    (void)simulate(c);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("hydro.bem_file"), std::string::npos) << m;
    EXPECT_NE(m.find("261.7"), std::string::npos) << m;
    EXPECT_NE(m.find("0.261799"), std::string::npos) << m;
  }
}

TEST(Cummins, ConfigKeysAndTheirRefusals) {
  const auto refuses = [](std::initializer_list<const char*> overrides, const char* key) {
    ConfigBuilder b;
    for (const char* o : overrides) b.apply_override(o);
    try {
      (void)b.build();
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      return true;
    }
    return false;
  };
  EXPECT_TRUE(refuses({"hydro.radiation=bem"}, "hydro.bem_file"));
  EXPECT_TRUE(refuses({"hydro.excitation=linear"}, "hydro.bem_file"));
  EXPECT_TRUE(
      refuses({"hydro.excitation=froude_krylov_diffraction", "hydro.radiation=hulme"}, "hulme"));
  EXPECT_TRUE(refuses({"pto.damping=100"}, "pto.damping"));
  EXPECT_TRUE(refuses({"pto.stiffness=100"}, "pto.type"));
  EXPECT_TRUE(refuses({"hydro.radiation=hulme", "hydro.bem_file=\"x.h5\""}, "hydro.bem_file"));
  EXPECT_FALSE(refuses({"pto.type=linear", "pto.damping=100"}, ""));
  // Defaults: nothing of §14 active; the unset initial height round-trips through TOML and JSON.
  const Config d = ConfigBuilder().build();
  EXPECT_FALSE(cummins_active(d));
  EXPECT_TRUE(std::isnan(d.sim.initial_z));
  ConfigBuilder t;
  t.load_string(config_to_toml(d), "toml");
  EXPECT_TRUE(std::isnan(t.build().sim.initial_z));
  ConfigBuilder j;
  j.load_json(config_to_json(d), "json");
  EXPECT_TRUE(std::isnan(j.build().sim.initial_z));
  ConfigBuilder z;
  z.apply_override("sim.initial_z=0.2");
  EXPECT_TRUE(cummins_active(z.build()));
  // A run of the Cummins dynamics is never batched.
  ConfigBuilder l;
  l.apply_override("pto.type=none");
  EXPECT_TRUE(cummins_active(l.build()));
}

}  // namespace
}  // namespace wavebuoy
