// docs/model.md §14.8: the BEM readers on the non-spherical hulls' files (tests/data/bem): every
// Capytaine layout (1.4 NetCDF-4 with string labels and no hydrostatics, 2.3 NetCDF-3), the
// excitation conventions, and the body of a multi-body file (hydro.bem_body) in .out, .nc, .h5.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "common/capytaine_nc.hpp"
#include "wavebuoy/bem/database.hpp"
#include "wavebuoy/errors.hpp"

namespace wavebuoy {
namespace {

namespace fs = std::filesystem;
const std::string kDir = std::string(WAVEBUOY_TEST_DATA_DIR) + "/bem/";

struct Caught {
  std::string message, key;
};
Caught caught(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return {e.what(), e.key()};
  }
  return {"(no ConfigError)", ""};
}
bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// WecOptTool's Capytaine 1.4 WaveBot file: NetCDF-4, labels as strings ("HEAVE"), no
// excitation_force (its two parts), no hydrostatics, incoming_waves_convention = "nemoh".
TEST(BemHulls, ReadsCapytaine14WaveBot) {
  const HeaveDatabase db = read_bem_file(kDir + "wecopttool_wavebot_bem.nc");
  EXPECT_EQ(db.producer, "capytaine 1.4");
  EXPECT_EQ(db.convention, "nemoh");
  EXPECT_EQ(db.rho, 1025.0);
  EXPECT_EQ(db.omega.size(), 50u);
  EXPECT_EQ(db.body, 1u);
  EXPECT_EQ(db.bodies, 1u);
  EXPECT_EQ(db.body_name, "WaveBot_immersed");
  EXPECT_TRUE(std::isnan(db.stiffness));
  EXPECT_TRUE(has(db.note, "no hydrostatics in the file")) << db.note;
  EXPECT_TRUE(has(db.note, "excitation = Froude_Krylov_force + diffraction_force")) << db.note;
  ASSERT_EQ(db.excitation.size(), 1u);
  ASSERT_EQ(db.froude_krylov.size(), 1u);
  for (std::size_t k = 0; k < db.omega.size(); ++k)
    EXPECT_LT(std::abs(db.excitation[0][k] - db.froude_krylov[0][k] - db.diffraction[0][k]),
              1e-9 * std::abs(db.excitation[0][k]));
  EXPECT_TRUE(db.added_mass_inf_computed);
}

// The excitation phase convention (docs/model.md §14.2, §14.8): the Capytaine 1.4 ("nemoh")
// WaveBot against the WAMIT run of the same body, at their common frequencies (WAMIT's depth
// 6.1 m is deep water there: k h >= 2.5 from 2 rad/s). Read as WAMIT's e^{+i omega t}, the
// phases agree; conjugated (as a 2.x file is) they would differ by 2 arg X. Below 5.4 rad/s the
// moduli agree within 7 %; above, Capytaine's coarse lid-less mesh has irregular frequencies.
TEST(BemHulls, NemohConventionMatchesWamitPhase) {
  const HeaveDatabase nc = read_bem_file(kDir + "wecopttool_wavebot_bem.nc");
  const HeaveDatabase out = read_bem_file(kDir + "waveBotBuoy.out");
  double worst = 0.0, worst_low = 0.0, worst_flipped = 0.0, worst_modulus = 0.0;
  std::size_t compared = 0;
  for (double w : nc.omega) {
    if (w < 2.0 || w > 8.0) continue;
    const std::complex<double> a = nc.excitation_at(HeaveDatabase::Excitation::total, w) / nc.rho;
    const std::complex<double> b = out.excitation_at(HeaveDatabase::Excitation::total, w) / out.rho;
    const double d = std::abs(std::arg(a / b));
    const double flipped = std::abs(std::arg(std::conj(a) / b));
    std::printf(
        "  omega %5.2f: |X| capytaine %.4g, wamit %.4g (per rho); phase %+7.2f, %+7.2f deg\n", w,
        std::abs(a), std::abs(b), std::arg(a) * 180 / std::numbers::pi,
        std::arg(b) * 180 / std::numbers::pi);
    worst = std::max(worst, d);
    if (w <= 5.4) {
      worst_low = std::max(worst_low, d);
      worst_modulus = std::max(worst_modulus, std::abs(std::abs(a) / std::abs(b) - 1.0));
    }
    worst_flipped = std::max(worst_flipped, flipped);
    ++compared;
  }
  std::printf(
      "[wavebot excitation] %zu frequencies 2 ... 8 rad/s: max phase difference %.2f deg "
      "(%.2f deg up to 5.4 rad/s; conjugated: %.2f deg), max |X| difference up to 5.4 "
      "rad/s %.1f %%\n",
      compared, worst * 180 / std::numbers::pi, worst_low * 180 / std::numbers::pi,
      worst_flipped * 180 / std::numbers::pi, 100 * worst_modulus);
  EXPECT_GE(compared, 15u);
  EXPECT_LT(worst_low * 180 / std::numbers::pi, 2.0);
  EXPECT_LT(worst * 180 / std::numbers::pi, 10.0);
  EXPECT_GT(worst_flipped * 180 / std::numbers::pi, 150.0);
  EXPECT_LT(worst_modulus, 0.07);
}

// A Capytaine 1.x file with incoming_waves_convention = "nemoh" holds WAMIT's phasors already;
// one without the attribute (Capytaine 2.x) or with "wamit" holds their conjugates; any other
// value is refused.
TEST(BemHulls, ConventionAttributeDecidesTheConjugation) {
  testing::CapytaineNc d;
  for (int k = 1; k <= 40; ++k) {
    const double w = 0.25 * k;
    d.omega.push_back(w);
    d.added_mass.push_back(100.0);
    d.damping.push_back(50.0 * w * std::exp(-w));
    d.excitation.emplace_back(1000.0, 300.0);
  }
  const std::string dir = fs::temp_directory_path() / ("wb_conv_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string p = dir + "/x.nc";
  for (const auto& [conv, im] : std::vector<std::pair<std::string, double>>{
           {"", -300.0}, {"nemoh", 300.0}, {"wamit", -300.0}}) {
    d.convention = conv;
    testing::write_capytaine_nc(p, d);
    const HeaveDatabase db = read_bem_file(p);
    EXPECT_EQ(db.convention, conv.empty() ? std::string("capytaine") : conv);
    EXPECT_DOUBLE_EQ(db.excitation[0][3].imag(), im) << conv;
    EXPECT_DOUBLE_EQ(db.excitation[0][3].real(), 1000.0) << conv;
  }
  d.convention = "aquadyn";
  testing::write_capytaine_nc(p, d);
  EXPECT_TRUE(has(caught([&] { (void)read_bem_file(p); }).message,
                  "incoming_waves_convention = 'aquadyn'"));
  fs::remove_all(dir);
}

// The WEC-Sim cylinder's Capytaine 2.3.1 file (NetCDF-3): C33 is capytaine_KH.dat's K33.
TEST(BemHulls, ReadsCapytaine23Cylinder) {
  const HeaveDatabase db = read_bem_file(kDir + "cylinder_hydrodynamics.nc");
  EXPECT_EQ(db.producer, "capytaine 2.3.1");
  EXPECT_EQ(db.convention, "capytaine");
  EXPECT_EQ(db.body_name, "floating_cylinder");
  EXPECT_NEAR(db.stiffness, 3764.558, 1e-3);
  EXPECT_FALSE(db.froude_krylov.empty());
}

// rm3.out: two bodies. By default body 1, with a note naming it and the key; hydro.bem_body = 2
// the spar; 3 is refused naming the key.
TEST(BemHulls, MultiBodyWamitOut) {
  const std::string f = kDir + "rm3.out";
  const HeaveDatabase b1 = read_bem_file(f);
  EXPECT_EQ(b1.body, 1u);
  EXPECT_EQ(b1.bodies, 2u);
  EXPECT_NEAR(b1.volume, 725.834, 1e-3);
  EXPECT_NEAR(b1.stiffness, 285.52 * 1000.0 * b1.g, 1e-6 * b1.stiffness);
  EXPECT_TRUE(has(b1.note, "multi-body file (2 bodies")) << b1.note;
  EXPECT_TRUE(has(b1.note, "body 1 taken")) << b1.note;
  EXPECT_TRUE(has(b1.note, "hydro.bem_body")) << b1.note;
  const HeaveDatabase b2 = read_bem_file(f, 2);
  EXPECT_EQ(b2.body, 2u);
  EXPECT_NEAR(b2.volume, 886.691, 1e-3);
  EXPECT_NEAR(b2.stiffness, 28.238 * 1000.0 * b2.g, 1e-6 * b2.stiffness);
  EXPECT_NE(b1.added_mass[10], b2.added_mass[10]);
  EXPECT_TRUE(has(b2.note, "(hydro.bem_body = 2)")) << b2.note;
  const Caught c = caught([&] { (void)read_bem_file(f, 3); });
  EXPECT_EQ(c.key, "hydro.bem_body");
  EXPECT_TRUE(has(c.message, "hydro.bem_body = 3, but the file holds 2 bodies")) << c.message;
}

// rm3_hydrodynamics.nc: the same two bodies, named; the float's heave agrees with rm3.out's.
TEST(BemHulls, MultiBodyCapytaineNc) {
  const std::string f = kDir + "rm3_hydrodynamics.nc";
  const HeaveDatabase b1 = read_bem_file(f);
  EXPECT_EQ(b1.bodies, 2u);
  EXPECT_EQ(b1.body_name, "rm3_float");
  EXPECT_TRUE(has(b1.note, "1 'rm3_float', 2 'rm3_spar'")) << b1.note;
  const HeaveDatabase b2 = read_bem_file(f, 2);
  EXPECT_EQ(b2.body_name, "rm3_spar");
  const HeaveDatabase w1 = read_bem_file(kDir + "rm3.out");
  // C33: Capytaine's and WAMIT's meshes of the float, within 1 %.
  EXPECT_NEAR(b1.stiffness / w1.stiffness, 1.0, 0.01);
  const double w = 1.0;
  const auto at = [](const HeaveDatabase& d, double x) {
    for (std::size_t i = 0; i + 1 < d.omega.size(); ++i)
      if (d.omega[i + 1] >= x)
        return d.added_mass[i] + (x - d.omega[i]) / (d.omega[i + 1] - d.omega[i]) *
                                     (d.added_mass[i + 1] - d.added_mass[i]);
    return d.added_mass.back();
  };
  std::printf("[rm3] A33(1 rad/s): capytaine %.6g kg, wamit %.6g kg\n", at(b1, w), at(w1, w));
  EXPECT_NEAR(at(b1, w) / at(w1, w), 1.0, 0.05);
  EXPECT_EQ(caught([&] { (void)read_bem_file(f, 5); }).key, "hydro.bem_body");
}

// A single-body file: body 1 of 1, no note on bodies; a second body is refused.
TEST(BemHulls, SingleBodyFilesRefuseABodyBeyondTheirs) {
  for (const char* name : {"sphere.h5", "sphere.out", "wecsim_capytaine_sphere_hydrodynamics.nc"}) {
    const HeaveDatabase db = read_bem_file(kDir + name, 1);
    EXPECT_EQ(db.bodies, 1u) << name;
    EXPECT_FALSE(has(db.note, "multi-body")) << name;
    const Caught c = caught([&] { (void)read_bem_file(kDir + name, 2); });
    EXPECT_EQ(c.key, "hydro.bem_body") << name;
    EXPECT_TRUE(has(c.message, "holds 1 body")) << c.message;
  }
}

}  // namespace
}  // namespace wavebuoy
