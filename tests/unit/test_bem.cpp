// docs/model.md §14: the BEM readers (BEMIO .h5, Capytaine .nc, WAMIT .out), Hulme's hemisphere,
// K(t), A_inf and the radiation fit, against the values the data's READMEs name and each other.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "wavebuoy/bem/database.hpp"
#include "wavebuoy/errors.hpp"

namespace wavebuoy {
namespace {

namespace fs = std::filesystem;
const std::string kDir = std::string(WAVEBUOY_TEST_DATA_DIR) + "/bem/";
const std::string kH5 = kDir + "sphere.h5";
const std::string kOut = kDir + "sphere.out";
const std::string kNc = kDir + "wecsim_capytaine_sphere_hydrodynamics.nc";

// The databases are read once (each read is a few ms, the K(t) of the .out a few more).
const HeaveDatabase& h5() {
  static const HeaveDatabase db = read_bem_file(kH5);
  return db;
}
const HeaveDatabase& out() {
  static const HeaveDatabase db = read_bem_file(kOut);
  return db;
}
const HeaveDatabase& nc() {
  static const HeaveDatabase db = read_bem_file(kNc);
  return db;
}

double interp(const std::vector<double>& x, const std::vector<double>& y, double v) {
  const auto hi = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), v) - x.begin());
  if (hi == 0) return y.front();
  if (hi >= x.size()) return y.back();
  const double f = (v - x[hi - 1]) / (x[hi] - x[hi - 1]);
  return (1 - f) * y[hi - 1] + f * y[hi];
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no ConfigError)";
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "wavebuoy_test_bem";
  fs::create_directories(d);
  return d / name;
}

TEST(BemH5, KnownValuesOfTheReadme) {
  const HeaveDatabase& db = h5();
  EXPECT_EQ(db.format, "bemio-h5");
  EXPECT_DOUBLE_EQ(db.rho, 1000.0);
  EXPECT_DOUBLE_EQ(db.g, 9.81);
  EXPECT_DOUBLE_EQ(db.depth, 200.0);  // what the file says (the WAMIT run is deep water)
  ASSERT_EQ(db.omega.size(), 240u);
  EXPECT_NEAR(db.omega.front(), 0.05, 1e-6);  // 2 pi / T, T printed to 7 digits
  EXPECT_NEAR(db.omega.back(), 12.0, 1e-4);
  EXPECT_NEAR(db.added_mass_inf, 130.8768e3, 0.1);
  EXPECT_FALSE(db.added_mass_inf_computed);
  EXPECT_NEAR(db.stiffness, 78.531 * 1000 * 9.81, 1.0);
  EXPECT_NEAR(db.volume, 261.724, 1e-3);
  ASSERT_EQ(db.irf_k.size(), 1001u);
  EXPECT_FALSE(db.irf_computed);
  EXPECT_NEAR(db.irf_t[1] - db.irf_t[0], 0.015, 1e-12);
  EXPECT_NEAR(db.irf_k[0], 96698.0, 1.0);
  ASSERT_EQ(db.headings.size(), 1u);
  EXPECT_EQ(db.headings[0], 0.0);
  ASSERT_EQ(db.excitation.size(), 1u);
  // BEMIO's readWAMIT found no Froude-Krylov block in sphere.out: the file's froude-krylov and
  // scattering datasets hold NaN, and are not kept.
  EXPECT_TRUE(db.froude_krylov.empty());
  EXPECT_TRUE(db.diffraction.empty());
  EXPECT_NE(db.note.find("froude-krylov"), std::string::npos);
  // Long waves: the heave excitation tends to the hydrostatic rho g Awp, in phase.
  const std::complex<double> x0 = db.excitation[0][0];
  EXPECT_NEAR(std::abs(x0) / db.stiffness, 1.0, 0.01);
  EXPECT_NEAR(std::arg(x0), 0.0, 0.01);
}

// sphere.h5 was made from sphere.out: A(w) and B(w) agree to the .out's 7 printed digits (and the
// period's 7 digits in omega: 2e-6 relative); the phase is printed in whole degrees.
TEST(BemWamit, AgreesWithTheH5MadeFromIt) {
  const HeaveDatabase &a = h5(), &b = out();
  EXPECT_EQ(b.format, "wamit-out");
  EXPECT_DOUBLE_EQ(b.depth, 0.0);
  ASSERT_EQ(a.omega.size(), b.omega.size());
  double bmax = 0.0;
  for (double v : a.damping) bmax = std::max(bmax, v);
  for (std::size_t k = 0; k < a.omega.size(); ++k) {
    EXPECT_NEAR(b.omega[k], a.omega[k], 2e-6 * a.omega[k]);
    EXPECT_NEAR(b.added_mass[k], a.added_mass[k], 2e-6 * std::abs(a.added_mass[k])) << k;
    EXPECT_NEAR(b.damping[k], a.damping[k], 2e-6 * std::abs(a.damping[k]) + 1e-9 * bmax) << k;
    const std::complex<double> xa = a.excitation[0][k], xb = b.excitation[0][k];
    EXPECT_NEAR(std::abs(xb), std::abs(xa), 2e-6 * std::abs(xa) + 1e-6) << k;
    EXPECT_LT(std::abs(std::remainder(std::arg(xb) - std::arg(xa), 2 * std::numbers::pi)),
              0.51 * std::numbers::pi / 180.0)
        << k;
  }
  EXPECT_NEAR(b.added_mass_inf, a.added_mass_inf, 2e-6 * a.added_mass_inf);
  EXPECT_NEAR(b.stiffness, a.stiffness, 1e-5 * a.stiffness);
  EXPECT_NEAR(b.volume, a.volume, 1e-6 * a.volume);
  EXPECT_TRUE(b.froude_krylov.empty());  // this report has no Froude-Krylov block
  // K(t) computed from B against the file's (BEMIO's) K: same B, same integral.
  EXPECT_TRUE(b.irf_computed);
  for (std::size_t i = 0; i < b.irf_t.size(); i += 7)
    EXPECT_NEAR(b.irf_k[i], interp(a.irf_t, a.irf_k, b.irf_t[i]), 5e-3 * a.irf_k[0]) << b.irf_t[i];
}

TEST(BemH5, ComputedKernelMatchesTheFilesKernel) {
  const HeaveDatabase& db = h5();
  const std::vector<double> k = impulse_response(db, 0.015, 15.0);
  ASSERT_EQ(k.size(), db.irf_k.size());
  double err = 0.0;
  for (std::size_t i = 0; i < k.size(); ++i) err = std::max(err, std::abs(k[i] - db.irf_k[i]));
  EXPECT_LT(err / db.irf_k[0], 5e-3);
  // BEMIO's A_inf from A(w) and K(t), against WAMIT's own A_inf.
  EXPECT_NEAR(infinite_frequency_added_mass(db) / db.added_mass_inf, 1.0, 0.02);
}

// Hulme's table normalisation: A / (rho 2/3 pi R^3), B / (rho 2/3 pi R^3 omega), kR = omega^2 R/g.
TEST(BemCapytaine, HeaveMatchesHulmeInDeepWater) {
  const HeaveDatabase& db = nc();
  EXPECT_EQ(db.format, "capytaine-nc");
  EXPECT_DOUBLE_EQ(db.rho, 1000.0);
  EXPECT_DOUBLE_EQ(db.g, 9.81);
  EXPECT_DOUBLE_EQ(db.depth, 50.0);
  EXPECT_TRUE(db.added_mass_inf_computed);
  EXPECT_TRUE(db.irf_computed);
  EXPECT_TRUE(std::isnan(db.volume));
  EXPECT_NEAR(db.stiffness, 7.6997e5, 1e2);
  const double r = 5.0, m0 = 1000 * 2.0 / 3.0 * std::numbers::pi * r * r * r;
  const HeaveDatabase hu = hulme_hemisphere(r, 1000, 9.81);
  for (double kr : {0.5, 1.0}) {
    const double w = std::sqrt(kr * 9.81 / r);
    const double a = interp(db.omega, db.added_mass, w) / m0;
    const double b = interp(db.omega, db.damping, w) / (m0 * w);
    const double ah = interp(hu.omega, hu.added_mass, w) / m0;
    const double bh = interp(hu.omega, hu.damping, w) / (m0 * w);
    EXPECT_NEAR(a / ah, 1.0, 0.02) << kr;
    EXPECT_NEAR(b / bh, 1.0, 0.02) << kr;
  }
  // A_inf computed the BEMIO way against WAMIT's for the same sphere (50 m depth, a coarse
  // low-frequency end: 1.5 %).
  EXPECT_NEAR(db.added_mass_inf / h5().added_mass_inf, 1.0, 0.015);
}

// Capytaine's e^{-iwt} conjugated: the phase agrees with WAMIT's where the depth does not matter.
TEST(BemCapytaine, ExcitationIsConjugatedToWamitsConvention) {
  for (double w : {1.0, 1.5, 2.0, 3.0}) {  // kh = 5 ... 46
    const std::complex<double> xc = nc().excitation_at(HeaveDatabase::Excitation::total, w);
    const std::complex<double> xw = h5().excitation_at(HeaveDatabase::Excitation::total, w);
    EXPECT_NEAR(std::abs(xc) / std::abs(xw), 1.0, 0.03) << w;
    EXPECT_LT(std::abs(std::remainder(std::arg(xc) - std::arg(xw), 2 * std::numbers::pi)),
              3.0 * std::numbers::pi / 180.0)
        << w;
    // total = Froude-Krylov + scattering, all three conjugated alike.
    const std::complex<double> fc = nc().excitation_at(HeaveDatabase::Excitation::froude_krylov, w);
    const std::complex<double> sc = nc().excitation_at(HeaveDatabase::Excitation::diffraction, w);
    EXPECT_LT(std::abs(fc + sc - xc), 0.01 * std::abs(xc)) << w;
  }
  EXPECT_THROW((void)nc().excitation_at(HeaveDatabase::Excitation::total, 20.0), ConfigError);
}

TEST(BemHulme, MatchesWamitsSphereAtFiveMetres) {
  const HeaveDatabase hu = hulme_hemisphere(5.0, 1000, 9.81);
  EXPECT_EQ(hu.omega.size(), 25u);
  EXPECT_TRUE(hu.excitation.empty());
  EXPECT_NEAR(hu.added_mass_inf / h5().added_mass_inf, 1.0, 2e-3);
  EXPECT_NEAR(hu.stiffness / h5().stiffness, 1.0, 2e-3);
  double bmax = 0.0;
  for (double v : h5().damping) bmax = std::max(bmax, v);
  for (std::size_t k = 0; k < hu.omega.size(); ++k) {
    const double w = hu.omega[k];
    EXPECT_NEAR(hu.added_mass[k], interp(h5().omega, h5().added_mass, w),
                0.01 * h5().added_mass_inf)
        << w;
    EXPECT_NEAR(hu.damping[k], interp(h5().omega, h5().damping, w), 0.01 * bmax) << w;
  }
  // K(t) with the tail, against the file's.
  for (std::size_t i = 0; i < hu.irf_t.size() && hu.irf_t[i] <= 15.0; i += 3)
    EXPECT_NEAR(hu.irf_k[i], interp(h5().irf_t, h5().irf_k, hu.irf_t[i]), 0.01 * h5().irf_k[0])
        << hu.irf_t[i];
  // Froude scaling: R = 0.5 is R = 5 with lambda = 0.1.
  const HeaveDatabase small = hulme_hemisphere(0.5, 1000, 9.81);
  EXPECT_NEAR(small.omega[3] / hu.omega[3], std::sqrt(10.0), 1e-12);
  EXPECT_NEAR(small.damping[3] / hu.damping[3], std::pow(0.1, 2.5), 1e-12);
}

TEST(BemFit, ReproducesKernelAndCoefficients) {
  struct Case {
    const HeaveDatabase* db;
    double b_tol, a_tol;  // measured 0.0043 / 0.020 (.h5, .out), 0.013 / 0.15 (.nc), 0.0066 /
                          // 0.0081 (Hulme); the .nc's A error is its 50 m depth's low-frequency end
  };
  const HeaveDatabase hu5 = hulme_hemisphere(5.0, 1000, 9.81),
                      hu05 = hulme_hemisphere(0.5, 1000, 9.81);
  for (const Case& c : {Case{&h5(), 0.01, 0.03}, Case{&out(), 0.01, 0.03}, Case{&nc(), 0.02, 0.2},
                        Case{&hu5, 0.01, 0.015}, Case{&hu05, 0.01, 0.015}}) {
    const RadiationFit f = fit_radiation(*c.db);
    SCOPED_TRACE(c.db->source);
    EXPECT_TRUE(f.met);
    EXPECT_LE(f.max_kernel_relative, 0.01);
    EXPECT_GE(f.r2, 0.999);
    EXPECT_LE(f.order, 6u);
    EXPECT_EQ(f.order, f.model.order());
    EXPECT_FALSE(f.method.empty());
    for (const RadiationMode& m : f.model.modes) EXPECT_LT(m.sigma, 0.0);
    EXPECT_LE(f.damping_error, c.b_tol);
    EXPECT_LE(f.added_mass_error, c.a_tol);
    EXPECT_EQ(f.model.added_mass_inf, c.db->added_mass_inf);
    // The order is the smallest that meets the criteria.
    for (const RadiationFitCandidate& k : f.candidates)
      if (k.order < f.order) {
        EXPECT_FALSE(k.met);
      }
  }
  // A stricter criterion needs a higher order; an impossible one returns the best, not met.
  RadiationFitOptions strict;
  strict.max_kernel_error = 1e-3;
  EXPECT_GT(fit_radiation(h5(), strict).order, fit_radiation(h5()).order);
  RadiationFitOptions impossible;
  impossible.max_kernel_error = 1e-12;
  impossible.max_order = 4;
  const RadiationFit f = fit_radiation(h5(), impossible);
  EXPECT_FALSE(f.met);
  EXPECT_LE(f.order, 4u);
}

TEST(BemFit, Deterministic) {
  const RadiationFit a = fit_radiation(h5()), b = fit_radiation(h5());
  ASSERT_EQ(a.model.modes.size(), b.model.modes.size());
  EXPECT_EQ(std::memcmp(a.model.modes.data(), b.model.modes.data(),
                        a.model.modes.size() * sizeof(RadiationMode)),
            0);
}

TEST(BemDatabase, Rescaled) {
  const HeaveDatabase s = h5().rescaled(1025.0, 9.80665);
  EXPECT_NEAR(s.added_mass_inf / h5().added_mass_inf, 1.025, 1e-12);
  EXPECT_NEAR(s.damping[10] / h5().damping[10], 1.025, 1e-12);
  EXPECT_NEAR(s.irf_k[0] / h5().irf_k[0], 1.025, 1e-12);
  EXPECT_NEAR(s.stiffness / h5().stiffness, 1025.0 * 9.80665 / 9810.0, 1e-12);
  EXPECT_NEAR(std::abs(s.excitation[0][5]) / std::abs(h5().excitation[0][5]),
              1025.0 * 9.80665 / 9810.0, 1e-12);
}

TEST(BemErrors, MissingGarbageTruncatedAndBadDatasets) {
  EXPECT_NE(message_of([] { (void)read_bem_file(kDir + "nope.h5"); }).find("nope.h5: cannot open"),
            std::string::npos);
  EXPECT_NE(message_of([] { (void)read_bem_file(kDir + "README.md"); }).find("unknown BEM"),
            std::string::npos);
  const std::string garbage = scratch("garbage.h5").string();
  std::ofstream(garbage) << "this is not HDF5\n";
  EXPECT_NE(message_of([&] { (void)read_bem_file(garbage); }).find("garbage.h5: not an HDF5 file"),
            std::string::npos);
  // The first 64 kB of sphere.h5: the superblock is there, the data is not.
  const std::string cut = scratch("cut.h5").string();
  {
    std::ifstream in(kH5, std::ios::binary);
    std::vector<char> buf(65536);
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    std::ofstream(cut, std::ios::binary).write(buf.data(), in.gcount());
  }
  EXPECT_NE(message_of([&] { (void)read_bem_file(cut); }).find("cut.h5"), std::string::npos);
  for (const char* name : {"garbage.nc", "garbage.out"}) {
    const std::string p = scratch(name).string();
    std::ofstream(p) << "this is not a BEM file\n";
    EXPECT_NE(message_of([&] { (void)read_bem_file(p); }).find(name), std::string::npos) << name;
  }
  // A small HDF5 file: rho and g, w, then added_mass/all with 2 dimensions.
  const std::string bad = scratch("bad.h5").string();
  {
    const hid_t f = H5Fcreate(bad.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    auto write = [&](const char* name, std::vector<hsize_t> dims, const std::vector<double>& v) {
      const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
      H5Pset_create_intermediate_group(lcpl, 1);
      const hid_t s = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
      const hid_t d = H5Dcreate2(f, name, H5T_NATIVE_DOUBLE, s, lcpl, H5P_DEFAULT, H5P_DEFAULT);
      H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
      H5Dclose(d);
      H5Sclose(s);
      H5Pclose(lcpl);
    };
    write("simulation_parameters/rho", {1, 1}, {1000.0});
    EXPECT_NE(message_of([&] { (void)read_bem_file(bad); }).find("bad.h5"), std::string::npos);
    write("simulation_parameters/g", {1, 1}, {9.81});
    write("simulation_parameters/w", {3, 1}, {1.0, 2.0, 3.0});
    write("body1/hydro_coeffs/added_mass/all", {6, 6}, std::vector<double>(36, 1.0));
    H5Fclose(f);
  }
  EXPECT_EQ(message_of([&] { (void)read_bem_file(bad); }),
            bad + ": dataset body1/hydro_coeffs/added_mass/all: expected 3 dimensions, found 2");
  fs::remove_all(scratch("x").parent_path());
}

}  // namespace
}  // namespace wavebuoy
