// docs/model.md §14: the BEM readers (BEMIO .h5, Capytaine .nc, WAMIT .out), Hulme's hemisphere,
// K(t), A_inf and the radiation fit, against the values the data's READMEs name and each other.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <netcdf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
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

// ---- issue #23: a database must be physical (docs/model.md §14.2, "Checks on reading") ----

std::string slurp_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// sphere.out up to (not including) its `keep + 1`-th "Wave period (sec) =" block.
std::string wamit_cut_after(std::size_t keep) {
  const std::string text = slurp_file(kOut);
  std::size_t at = 0;
  for (std::size_t i = 0; i <= keep; ++i) at = text.find("Wave period (sec) =", at + 1);
  return text.substr(0, text.rfind('\n', at) + 1);
}

// sphere.out with the heave line "3 3 A B" of the `block`-th period block replaced.
std::string wamit_with_heave(std::size_t block, const std::string& a, const std::string& b) {
  std::string text = slurp_file(kOut);
  std::size_t at = 0;
  for (std::size_t i = 0; i < block; ++i) at = text.find("Wave period (sec) =", at + 1);
  const std::size_t line = text.find("\n     3     3 ", at) + 1;
  const std::size_t end = text.find('\n', line);
  text.replace(line, end - line, "     3     3   " + a + "   " + b);
  return text;
}

std::string replace_first(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(BemChecks, WamitReportCutAfterSixOfItsPeriodsIsRefused) {
  const std::string cut = wamit_cut_after(6);
  const std::string m = message_of([&] { (void)parse_wamit_out(cut, "cut.out"); });
  EXPECT_NE(m.find("cut.out: the header lists 240 wave periods, but the report holds 6"),
            std::string::npos)
      << m;
  // Without the header's table, the same cut is refused by the frequency count; a longer cut
  // (30 periods: omega <= 1.5 rad/s, B still near its peak) by B's decay.
  std::string no_table = cut;
  no_table = replace_first(no_table, "Period       Time           RAD", "Periods not listed here");
  EXPECT_NE(message_of([&] {
              (void)parse_wamit_out(no_table, "cut.out");
            }).find("6 frequencies: at least 10"),
            std::string::npos);
  std::string thirty = replace_first(wamit_cut_after(30), "Period       Time           RAD",
                                     "Periods not listed here");
  EXPECT_NE(message_of([&] { (void)parse_wamit_out(thirty, "cut.out"); }).find("has decayed"),
            std::string::npos)
      << message_of([&] { (void)parse_wamit_out(thirty, "cut.out"); });
}

TEST(BemChecks, NegativeDampingIsRefusedBeyondFivePercentAndFlaggedBelow) {
  // sphere.out's own irregular-frequency wiggles (B < 0 above 11.5 rad/s) are flagged.
  ASSERT_FALSE(out().warnings.empty());
  EXPECT_NE(out().warnings.front().find("B(omega) < 0 at"), std::string::npos)
      << out().warnings.front();
  // Block 60 (omega = 3 rad/s): B = -0.2 max B (max Bbar 2e2 -> -4e1 / omega).
  const std::string text = wamit_with_heave(60, "1.0E+02", "-1.5E+01");
  const std::string m = message_of([&] { (void)parse_wamit_out(text, "neg.out"); });
  EXPECT_NE(m.find("neg.out: B(omega) = "), std::string::npos) << m;
  EXPECT_NE(m.find("below zero"), std::string::npos) << m;
  // A small one (0.5 % of max B) is accepted with a warning.
  const HeaveDatabase small = parse_wamit_out(wamit_with_heave(60, "1.0E+02", "-3.0E-01"), "s.out");
  ASSERT_FALSE(small.warnings.empty());
  EXPECT_NE(small.warnings.front().find("B(omega) < 0"), std::string::npos);
}

TEST(BemChecks, NanInfAndAbsurdValuesAreRefusedNamingTheFile) {
  const auto refused = [](const std::string& text, const std::string& what) {
    const std::string m = message_of([&] { (void)parse_wamit_out(text, "bad.out"); });
    EXPECT_EQ(m.rfind("bad.out", 0), 0u) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
  };
  refused(replace_first(slurp_file(kOut), "Wave period (sec) =  6.283186E+01",
                        "Wave period (sec) =  1.000000E-300"),
          "wave period");
  // A_inf of 1e303 (the "Wave period = zero" block's A(3,3)).
  refused(replace_first(slurp_file(kOut), "     3     3   1.308768E+02",
                        "     3     3   1.000000E+303"),
          "A_inf = ");
  refused(wamit_with_heave(5, "1.0E+308", "1.0E+00"), "must be finite");
  refused(replace_first(slurp_file(kOut), "C(3,3),C(3,4),C(3,5):   78.531",
                        "C(3,3),C(3,4),C(3,5):   -78.531"),
          "C33 = ");
  // The fit on a database with NaN, inf or disordered values: refused, never "R^2 1".
  const auto fit_refused = [](const std::function<void(HeaveDatabase&)>& spoil,
                              const std::string& what) {
    HeaveDatabase db = h5();
    spoil(db);
    const std::string m = message_of([&] { (void)fit_radiation(db); });
    EXPECT_NE(m.find(kH5), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  fit_refused([&](HeaveDatabase& d) { d.irf_k[5] = nan; }, "must be finite");
  fit_refused([&](HeaveDatabase& d) { d.irf_k[5] = inf; }, "must be finite");
  fit_refused([&](HeaveDatabase& d) { d.irf_t[5] = nan; }, "must be finite");
  fit_refused([&](HeaveDatabase& d) { std::reverse(d.irf_t.begin(), d.irf_t.end()); }, "K(t)");
  fit_refused([&](HeaveDatabase& d) { std::swap(d.irf_t[3], d.irf_t[4]); }, "not increasing");
  fit_refused([&](HeaveDatabase& d) { d.omega[7] = nan; }, "omega");
  fit_refused([&](HeaveDatabase& d) { std::swap(d.omega[3], d.omega[4]); }, "not increasing");
  fit_refused([&](HeaveDatabase& d) { d.added_mass[3] = nan; }, "must be finite");
  fit_refused([&](HeaveDatabase& d) { d.damping[3] = inf; }, "must be finite");
  fit_refused([&](HeaveDatabase& d) { d.added_mass_inf = 1e303; }, "A_inf = ");
  // K(t) out of scale with B: 1e305 (crashed Eigen's SVD, fuzz_radiation_fit), another body's.
  fit_refused([&](HeaveDatabase& d) { d.irf_k[10] = 1.4e305; }, "more than twice K(0)");
  fit_refused(
      [&](HeaveDatabase& d) {
        for (double& k : d.irf_k) k *= 10.0;
      },
      "are not one body's");
  fit_refused([&](HeaveDatabase& d) { d.added_mass_inf = nan; }, "A_inf = ");
  fit_refused(
      [&](HeaveDatabase& d) { d.omega.resize(2), d.added_mass.resize(2), d.damping.resize(2); },
      "2 frequencies");
  fit_refused([&](HeaveDatabase& d) { d.excitation[0][4] = {nan, 0.0}; }, "excitation");
}

TEST(BemChecks, NonDissipativeRealisationIsNeverChosen) {
  // Every order of the real files is dissipative to the tolerance, and the figure is reported.
  for (const HeaveDatabase* db : {&h5(), &out(), &nc()}) {
    const RadiationFit f = fit_radiation(*db);
    EXPECT_GE(f.min_damping_relative, -BemLimits::negative_damping) << db->source;
  }
  // A kernel with a non-dissipative part (K(t) of B plus a ringing term, sin(2t) so that K(0) is
  // kept, whose transform is negative on one side of 2 rad/s): whatever the order, a chosen fit
  // has B_fit >= -5 % of max B.
  HeaveDatabase db = h5();
  for (std::size_t i = 0; i < db.irf_t.size(); ++i)
    db.irf_k[i] += 0.6 * db.irf_k[0] * std::exp(-0.05 * db.irf_t[i]) * std::sin(2.0 * db.irf_t[i]);
  try {
    const RadiationFit f = fit_radiation(db);
    EXPECT_GE(f.min_damping_relative, -BemLimits::negative_damping);
    std::size_t active = 0;
    for (const RadiationFitCandidate& c : f.candidates) {
      if (c.min_damping_relative < -BemLimits::negative_damping) {
        EXPECT_FALSE(c.met);
        ++active;
      }
    }
    EXPECT_GT(active, 0u);
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("dissipative"), std::string::npos) << e.what();
  }
}

TEST(BemChecks, MultiBodyWamitReportUsesTheFirstBodysVolumeAndStiffness) {
  // A second body's hydrostatics after the first's (WAMIT prints one block per body).
  const std::string text =
      replace_first(slurp_file(kOut), " Center of Gravity  (Xg,Yg,Zg):",
                    " Volumes (VOLX,VOLY,VOLZ):           1.00000      1.00000      1.00000\n"
                    " C(3,3),C(3,4),C(3,5):   3.1416       0.0000       0.0000\n"
                    " Center of Gravity  (Xg,Yg,Zg):");
  const HeaveDatabase db = parse_wamit_out(text, "two.out");
  EXPECT_NEAR(db.volume, 261.724, 1e-9);
  EXPECT_NEAR(db.stiffness, 78.531 * 1000 * 9.81, 1e-6);
  EXPECT_NE(db.note.find("multi-body file (2 bodies: 1, 2): body 1 taken (the default; choose "
                         "another with hydro.bem_body = N"),
            std::string::npos)
      << db.note;
}

TEST(BemChecks, NetcdfRhoGAndDamagedHeaderAreRefusedBeforeAllocating) {
  const std::string copy = scratch("rho0.nc").string();
  fs::copy_file(kNc, copy, fs::copy_options::overwrite_existing);
  {
    int id = 0;
    ASSERT_EQ(nc_open(copy.c_str(), NC_WRITE, &id), NC_NOERR);
    int v = 0;
    ASSERT_EQ(nc_inq_varid(id, "rho", &v), NC_NOERR);
    const double zero = 0.0;
    ASSERT_EQ(nc_put_var_double(id, v, &zero), NC_NOERR);
    nc_close(id);
  }
  std::string m = message_of([&] { (void)read_bem_file(copy); });
  EXPECT_NE(m.find("rho0.nc: variables rho = 0"), std::string::npos) << m;
  // Truncated to half: refused, the file named (it read as rho 0, g 0 before).
  const std::string cut = scratch("half.nc").string();
  {
    const std::string bytes = slurp_file(kNc);
    std::ofstream(cut, std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  m = message_of([&] { (void)read_bem_file(cut); });
  EXPECT_EQ(m.rfind(cut, 0), 0u) << m;
  // One header byte: the omega dimension's length (classic format, big-endian) raised to
  // 0x00ff01a4: the netCDF library allocated 0.9 GB at open for it; the header is walked first.
  std::string bytes = slurp_file(kNc);
  const std::size_t name = bytes.find(std::string("\0\0\0\5omega\0\0\0", 12));
  ASSERT_NE(name, std::string::npos);
  bytes[name + 13] = static_cast<char>(0xff);
  const std::string flipped = scratch("flipped.nc").string();
  std::ofstream(flipped, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  m = message_of([&] { (void)read_bem_file(flipped); });
  EXPECT_EQ(m.rfind(flipped, 0), 0u) << m;
  EXPECT_NE(m.find("damaged NetCDF header: a variable of more than"), std::string::npos) << m;
}

TEST(BemChecks, RealFilesPassWithTheirFigures) {
  // The real databases pass every check; measured figures (docs/model.md §14.2).
  for (const HeaveDatabase* db : {&h5(), &out(), &nc()}) {
    SCOPED_TRACE(db->source);
    HeaveDatabase copy = *db;
    EXPECT_NO_THROW(check_database(copy));
    double bmax = 0.0;
    for (double b : db->damping) bmax = std::max(bmax, b);
    EXPECT_LT(db->damping.back(), BemLimits::damping_at_omega_max * bmax);
    // The body check's figures for the 5 m sphere (docs/model.md §14.2, "The body check"):
    // measured C33 / rho g pi R^2 = 0.99989, 0.99989, 0.99934; A_inf / rho V = 0.49991, 0.49991,
    // 0.50561; max |X| / rho g pi R^2 = 0.99833, 0.99833, 0.99522 (.h5, .out, .nc).
    const double waterplane = db->rho * db->g * std::numbers::pi * 25.0;
    double xmax = 0.0;
    for (const auto& row : db->excitation)
      for (const auto& x : row) xmax = std::max(xmax, std::abs(x));
    const double a_hat = db->added_mass_inf / (db->rho * 2.0 / 3.0 * std::numbers::pi * 125.0);
    EXPECT_NEAR(db->stiffness / waterplane, 1.0, 0.002);
    EXPECT_NEAR(a_hat, 0.5, 0.01);
    EXPECT_LT(xmax / waterplane, 1.01);
    EXPECT_GT(xmax / waterplane, 0.95);
  }
}

}  // namespace
}  // namespace wavebuoy

// Issue #23 §3: a radius whose cube underflows or overflows is refused by the library itself (the
// fit looped on zeros for ever at 1e-300 and took 9.6 GB at 1e-310), wherever it is called from.
TEST(BemHulme, RadiusWithoutNormalCoefficientsIsRefused) {
  for (const double radius : {1e-310, 1e-300, 1e-120, 1e120}) {
    EXPECT_THROW((void)wavebuoy::hulme_hemisphere(radius, 1000.0, 9.81), wavebuoy::ConfigError)
        << radius;
  }
  EXPECT_NO_THROW((void)wavebuoy::hulme_hemisphere(0.5, 1000.0, 9.81));
}
