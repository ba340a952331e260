// Irregular seas: IEC TS 62600-2 spectra, moments, synthesis, records, wave.* configuration.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <string>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/model/buoy_system.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/run/simulate.hpp"
#include "wavebuoy/sea/spectra.hpp"

namespace {

using namespace wavebuoy;

constexpr double kPi = std::numbers::pi;

DiscreteSpectrum fine(double hs, double tp, double gamma) {
  return discretize([=](double f) { return jonswap(f, hs, tp, gamma); }, 0.2 / tp, 60.0 / tp,
                    200000, FrequencyGrid::fixed);
}

Config irregular(const std::string& type) {
  ConfigBuilder b;
  b.apply_override("wave.type=" + type);
  b.apply_override("wave.hs=2.0");
  b.apply_override("wave.te=7.0");
  return b.build();
}

// The reference ratios were computed independently (plain Python, midpoint rule with 2e6
// points on [0.01, 200] fp): PM Te/Tp 0.857223, Tz/Tp 0.710382; JONSWAP 3.3: 0.903296, 0.777409.
TEST(Spectra, ShapeRatiosMatchAnIndependentQuadrature) {
  EXPECT_NEAR(te_over_tp(1.0), 0.857223, 2e-6);
  EXPECT_NEAR(tz_over_tp(1.0), 0.710382, 2e-5);
  EXPECT_NEAR(te_over_tp(3.3), 0.903296, 2e-6);
  EXPECT_NEAR(tz_over_tp(3.3), 0.777409, 2e-5);
}

TEST(Spectra, PiersonMoskowitzHasTheRequestedHm0AndPeak) {
  const SpectralMoments m = spectral_moments(fine(2.5, 9.0, 1.0));
  EXPECT_NEAR(m.hm0, 2.5, 2.5e-5);  // 4 sqrt(m0) = Hs exactly for PM
  EXPECT_NEAR(m.tp, 9.0, 1e-3);
  EXPECT_NEAR(m.te, 0.857223 * 9.0, 1e-4);
  EXPECT_EQ(pierson_moskowitz(0.0, 1.0, 8.0), 0.0);
  EXPECT_GT(pierson_moskowitz(0.125, 1.0, 8.0), pierson_moskowitz(0.1, 1.0, 8.0));
}

TEST(Spectra, JonswapNormalisationAndPeakEnhancement) {
  // At the peak the JONSWAP/PM ratio is (1 - 0.287 ln gamma) gamma.
  const double fp = 0.1;
  EXPECT_NEAR(jonswap(fp, 1.0, 10.0, 3.3) / pierson_moskowitz(fp, 1.0, 10.0),
              (1.0 - 0.287 * std::log(3.3)) * 3.3, 1e-12);
  // sigma = 0.07 below the peak, 0.09 above: at f = fp (1 +- 0.09) the exponent is -1/2 above.
  const double above = jonswap(fp * 1.09, 1.0, 10.0, 3.3) / pierson_moskowitz(fp * 1.09, 1.0, 10.0);
  EXPECT_NEAR(above, (1.0 - 0.287 * std::log(3.3)) * std::pow(3.3, std::exp(-0.5)), 1e-12);
  // The normalisation keeps Hm0 within ~0.2 % for gamma = 3.3 (IEC TS 62600-2).
  EXPECT_NEAR(spectral_moments(fine(1.0, 10.0, 3.3)).hm0, 1.0, 2e-3);
  EXPECT_EQ(jonswap(0.1, 1.0, 10.0, 1.0), pierson_moskowitz(0.1, 1.0, 10.0));
}

TEST(Spectra, DeepWaterFluxIsTheIecFormula) {
  const DiscreteSpectrum s = fine(2.0, 8.0, 1.0);
  const SpectralMoments m = spectral_moments(s);
  const double j = energy_flux(s, 1025.0, 9.81, 0.0);
  EXPECT_NEAR(j / (1025.0 * 9.81 * 9.81 * m.hm0 * m.hm0 * m.te / (64.0 * kPi)), 1.0, 1e-12);
  // Shallower water carries less flux at the same spectrum for long waves (c_g < deep c_g).
  EXPECT_LT(group_velocity(0.5, 9.81, 10.0), group_velocity(0.5, 9.81, 0.0));
  EXPECT_NEAR(group_velocity(2.0, 9.81, 1e4), 9.81 / 4.0, 1e-12);
}

TEST(Spectra, GridsKeepTheEnergy) {
  const auto S = [](double f) { return jonswap(f, 1.8, 8.0, 3.3); };
  const double lo = auto_f_min(0.125), hi = auto_f_max(0.125);
  const DiscreteSpectrum fixed = discretize(S, lo, hi, 200, FrequencyGrid::fixed);
  const DiscreteSpectrum equal = discretize(S, lo, hi, 200, FrequencyGrid::equal_energy);
  ASSERT_EQ(fixed.f.size(), 200u);
  ASSERT_EQ(equal.f.size(), 200u);
  const double m0_fixed = spectral_moments(fixed).m0, m0_equal = spectral_moments(equal).m0;
  EXPECT_NEAR(m0_equal / m0_fixed, 1.0, 1e-3);
  EXPECT_NEAR(fixed.df[0], (hi - lo) / 200.0, 1e-15);
  // Equal energy: every bin holds m0 / n, and the frequencies increase.
  for (std::size_t i = 0; i < equal.f.size(); ++i) {
    EXPECT_NEAR(equal.S[i] * equal.df[i], m0_equal / 200.0, 1e-12 * m0_equal);
    if (i > 0) {
      EXPECT_GT(equal.f[i], equal.f[i - 1]);
    }
  }
}

TEST(Spectra, SynthesisIsDeterministicPerSeedAndHasTheSpectrumsEnergy) {
  const DiscreteSpectrum s = discretize([](double f) { return pierson_moskowitz(f, 2.0, 9.0); },
                                        0.05, 0.5, 300, FrequencyGrid::fixed);
  const auto a = random_phase_components(s, 42, 9.81, 0.0);
  const auto b = random_phase_components(s, 42, 9.81, 0.0);
  const auto c = random_phase_components(s, 43, 9.81, 0.0);
  ASSERT_EQ(a.size(), 300u);
  double m0 = 0.0;
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].phase, b[i].phase);
    EXPECT_GE(a[i].phase, 0.0);
    EXPECT_LT(a[i].phase, 2.0 * kPi);
    EXPECT_NEAR(a[i].amplitude, std::sqrt(2.0 * s.S[i] * s.df[i]), 1e-15);
    EXPECT_NEAR(a[i].k, a[i].omega * a[i].omega / 9.81, 1e-15);
    differs = differs || a[i].phase != c[i].phase;
    m0 += 0.5 * a[i].amplitude * a[i].amplitude;
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(m0, spectral_moments(s).m0, 1e-12);
  // The uniform mapping is fixed: the first draw of mt19937_64(42), >> 11, times 2^-53.
  std::mt19937_64 rng(42);
  const std::uint64_t first = rng();
  EXPECT_EQ(a[0].phase, 2.0 * kPi * static_cast<double>(first >> 11) * 0x1.0p-53);
}

TEST(Spectra, RecordComponentsReproduceTheSamples) {
  ElevationRecord r;
  const double dt = 0.5;
  for (int j = 0; j < 64; ++j) {
    const double t = 10.0 + dt * j;
    r.t.push_back(t);
    r.eta.push_back(0.3 + 0.8 * std::sin(2.0 * kPi * 5.0 / 32.0 * t + 0.4) +
                    0.2 * std::cos(2.0 * kPi * 12.0 / 32.0 * t) + 0.05 * std::sin(1.3 * j * j));
  }
  const auto comps = record_components(r, 9.81, 0.0);
  double mean = 0.0;
  for (double e : r.eta) mean += e / 64.0;
  for (std::size_t j = 0; j < r.t.size(); ++j) {
    double eta = 0.0;
    for (const auto& c : comps) eta += c.amplitude * std::sin(c.omega * r.t[j] + c.phase);
    EXPECT_NEAR(eta, r.eta[j] - mean, 1e-12) << j;
  }
  // f_max drops the components above it.
  const auto low = record_components(r, 9.81, 0.0, 0.3);
  for (const auto& c : low) EXPECT_LE(c.omega, 2.0 * kPi * 0.3 * (1.0 + 1e-12));
  EXPECT_LT(low.size(), comps.size());
}

TEST(Spectra, RecordCsvErrorsNameTheLine) {
  const ElevationRecord ok = parse_elevation_record(
      "t,eta\n0,0\n0.5,0.1\n1,0.2\n1.5,0\n2,-0.1\n2.5,0\n3,0.1\n3.5,0\n", "r.csv");
  EXPECT_EQ(ok.t.size(), 8u);
  try {
    (void)parse_elevation_record("t,eta\n0,0\n0.5,x\n", "r.csv");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("r.csv:3:5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(
      (void)parse_elevation_record("0,0\n0.5,0\n1.1,0\n1.5,0\n2,0\n2.5,0\n3,0\n3.5,0\n", "r.csv"),
      ConfigError);                                                                // non-uniform
  EXPECT_THROW((void)parse_elevation_record("0,0\n1,0\n", "r.csv"), ConfigError);  // too short
}

TEST(SpectraConfig, DefaultsStayRegularAndKeysValidate) {
  const Config c = ConfigBuilder{}.build();
  EXPECT_EQ(c.wave.type, WaveType::regular);
  const Sea sea = sea_from_config(c);
  ASSERT_EQ(sea.components.size(), 1u);
  EXPECT_EQ(sea.components[0].amplitude, 1.0);

  auto error_of = [](std::initializer_list<std::string> sets) {
    ConfigBuilder b;
    try {
      for (const auto& s : sets) b.apply_override(s);
      (void)b.build();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of({"wave.type=pm"}).find("needs wave.tp or wave.te"), std::string::npos);
  EXPECT_NE(error_of({"wave.type=pm", "wave.tp=8", "wave.te=7"}).find("not both"),
            std::string::npos);
  EXPECT_NE(error_of({"wave.type=jonswap", "wave.tp=8", "wave.gamma=30"}).find("[1, 20]"),
            std::string::npos);
  EXPECT_NE(error_of({"wave.seed=1.5"})
                .find("set wave.seed=1.5: wave.seed must be a whole number >= 0, at most "
                      "9007199254740992 (got float 1.5)"),
            std::string::npos);
  EXPECT_NE(error_of({"wave.type=spectrum"}).find("needs wave.spectrum_file"), std::string::npos);
  EXPECT_NE(error_of({"wave.type=record"}).find("needs wave.record_file"), std::string::npos);
  EXPECT_NE(error_of({"wave.type=pm", "wave.tp=2", "sim.dt=0.1"}).find("shortest synthesised"),
            std::string::npos);
  EXPECT_NE(error_of({"wave.record_file=3"}).find("must be a string"), std::string::npos);
  EXPECT_EQ(error_of({"wave.type=jonswap", "wave.te=7", "wave.hs=2"}), "");
}

TEST(SpectraConfig, ConfigBuildsTheSynthesisedSea) {
  const Config c = irregular("jonswap");
  const Sea sea = sea_from_config(c);
  EXPECT_EQ(sea.components.size(), 200u);
  double m0 = 0.0;
  for (const auto& w : sea.components) m0 += 0.5 * w.amplitude * w.amplitude;
  EXPECT_NEAR(4.0 * std::sqrt(m0), 2.0, 0.02);  // [0.5 fp, 4 fp] holds > 99 % of m0
  const SpectralMoments m = spectral_moments(config_spectrum(c));
  EXPECT_NEAR(m.te, 7.0, 0.1);
  // Same seed, same sea; another seed, other phases.
  Config d = c;
  d.wave.seed = 1;
  EXPECT_EQ(sea_from_config(c).components[5].phase, sea.components[5].phase);
  EXPECT_NE(sea_from_config(d).components[5].phase, sea.components[5].phase);
  // Sweepable numerically.
  set_number(d, "wave.hs", 3.0);
  set_number(d, "wave.te", 9.0);
  EXPECT_EQ(get_number(d, "wave.seed"), 1.0);
  // Round trip through TOML keeps the new keys.
  d.wave.record_file = "some/file.csv";
  ConfigBuilder b;
  b.load_string(config_to_toml(d), "rt.toml");
  EXPECT_EQ(b.current().wave.type, WaveType::jonswap);
  EXPECT_EQ(b.current().wave.hs, 3.0);
  EXPECT_EQ(b.current().wave.record_file, "some/file.csv");  // no folder for "rt.toml"
}

TEST(SpectraConfig, FilePathsAreRelativeToTheConfigFile) {
  ConfigBuilder b;
  b.load_string("[wave]\nrecord_file = \"eta.csv\"\n", "cases/run.toml");
  EXPECT_EQ(b.current().wave.record_file, "cases/eta.csv");
  b.apply_override("wave.record_file=eta.csv");
  EXPECT_EQ(b.current().wave.record_file, "eta.csv");  // --set: relative to the current folder
}

TEST(SpectraConfig, IrregularRunIsDeterministicAndBothSchemesAgree) {
  Config c = irregular("jonswap");
  c.wave.hs = 1.0;
  c.sim.duration = 120.0;
  c.sim.scheme = Scheme::rk4;
  c.sim.dt = 0.01;
  const Summary a = simulate(c).summary;
  const Summary b = simulate(c).summary;
  EXPECT_EQ(a.mean_electrical_power_w, b.mean_electrical_power_w);
  EXPECT_GT(a.mean_electrical_power_w, 1.0);
  c.sim.scheme = Scheme::adaptive;
  c.sim.rtol = 1e-8;
  c.sim.atol = 1e-10;
  const Summary ad = simulate(c).summary;
  EXPECT_NEAR(ad.mean_electrical_power_w / a.mean_electrical_power_w, 1.0, 0.02);
  EXPECT_LT(std::abs(ad.energy.residual), 1e-5);
}

TEST(SpectraConfig, RecordFileDrivesARun) {
  const auto dir = std::filesystem::temp_directory_path() / "wavebuoy_test_record";
  std::filesystem::create_directories(dir);
  {
    std::ofstream out(dir / "eta.csv");
    out << std::setprecision(17);
    out << "t,eta\n";
    for (int j = 0; j < 600; ++j) {
      const double t = 0.1 * j;
      out << t << "," << 0.5 * std::sin(2.0 * kPi * 0.2 * t) + 0.2 * std::sin(2.0 * kPi * 0.35 * t)
          << "\n";
    }
  }
  ConfigBuilder b;
  b.load_string("[wave]\ntype = \"record\"\nrecord_file = \"eta.csv\"\n[sim]\nduration = 60.0\n",
                (dir / "case.toml").string());
  const Config c = b.build();
  const Sea sea = sea_from_config(c);
  ASSERT_EQ(sea.components.size(), 2u);  // 0.2 Hz and 0.35 Hz are bins of the 60 s record
  EXPECT_NEAR(sea.components[0].amplitude, 0.5, 1e-9);
  EXPECT_NEAR(sea.components[1].amplitude, 0.2, 1e-9);
  EXPECT_NEAR(sea.at(1.3).eta,
              0.5 * std::sin(2.0 * kPi * 0.2 * 1.3) + 0.2 * std::sin(2.0 * kPi * 0.35 * 1.3), 1e-9);
  EXPECT_GT(simulate(c).summary.mean_electrical_power_w, 0.0);
  std::filesystem::remove_all(dir);
}

}  // namespace
