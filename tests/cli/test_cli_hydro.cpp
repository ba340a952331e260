// `wavebuoy hydro` (docs/model.md §14): a BEM file and Hulme's hemisphere, their outputs, and a
// bad file (exit code 2, the file named).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_harness.hpp"

namespace {

using namespace wavebuoy_test;
const std::string kData = std::string(WAVEBUOY_SOURCE_DIR) + "/tests/data/bem/";

TEST(CliHydro, BemioFilePrintsDatabaseAndFit) {
  const fs::path d = scratch("hydro_h5");
  const CliRun r = wavebuoy_cli("hydro '" + kData + "sphere.h5' --csv ab.csv --json fit.json", d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "(bemio-h5)"));
  EXPECT_TRUE(contains(r.out, "A_inf 130877 kg (from the file)"));
  EXPECT_TRUE(contains(r.out, "C33 770389 N/m"));
  EXPECT_TRUE(contains(r.out, "<- chosen"));
  EXPECT_TRUE(contains(r.out, "chosen order 5:"));
  const std::string csv = slurp(d / "ab.csv");
  EXPECT_EQ(csv.rfind("omega,A,B,A_fit,B_fit\n", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 241);
  const nlohmann::json j = nlohmann::json::parse(slurp(d / "fit.json"));
  EXPECT_EQ(j["format"], "bemio-h5");
  EXPECT_EQ(j["fit"]["order"], 5);
  EXPECT_TRUE(j["fit"]["met"].get<bool>());
  EXPECT_LE(j["fit"]["max_kernel_relative"].get<double>(), 0.01);
}

TEST(CliHydro, HulmeJsonOnStdoutAndRescaling) {
  const fs::path d = scratch("hydro_hulme");
  const CliRun r = wavebuoy_cli("hydro hulme --radius 5 --density 1025 --json -", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "hulme");
  EXPECT_DOUBLE_EQ(j["rho"].get<double>(), 1025.0);
  EXPECT_NEAR(j["added_mass_inf"].get<double>(), 0.5 * 1025 * 2.0 / 3.0 * M_PI * 125.0, 1e-6);
  EXPECT_TRUE(j["fit"]["met"].get<bool>());
  const CliRun small = wavebuoy_cli("hydro hulme", d);
  ASSERT_EQ(small.code, 0) << small.err;
  EXPECT_TRUE(contains(small.out, "C33 7704.76 N/m"));  // R = 0.5 m: rho g pi R^2
}

TEST(CliHydro, BadFileExitsTwoNamingIt) {
  const fs::path d = scratch("hydro_bad");
  { std::ofstream(d / "broken.h5") << "not hdf5\n"; }
  const CliRun r = wavebuoy_cli("hydro broken.h5", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "broken.h5: not an HDF5 file")) << r.err;
  EXPECT_TRUE(r.out.empty());
  const CliRun m = wavebuoy_cli("hydro missing.nc --csv out.csv", d);
  EXPECT_EQ(m.code, 2);
  EXPECT_TRUE(contains(m.err, "missing.nc: cannot open")) << m.err;
  EXPECT_FALSE(fs::exists(d / "out.csv"));
}

// ---- issue #23: a database must describe this body and be physical (docs/model.md §14.2) ----

const std::string kNc = kData + "wecsim_capytaine_sphere_hydrodynamics.nc";
// The 5 m sphere floating at its hemisphere's draft, with a linear PTO (its own body).
const std::string kBigBuoy =
    "--set buoy.radius=5 --set buoy.mass=261800 --set pto.type=linear --set pto.damping=300000 "
    "--set sim.duration=20 --set hydro.radiation=bem ";

std::string bem(const std::string& path) {
  return "--set hydro.bem_file='\"" + path + "\"' ";
}

// sphere.out with B33 of every period block times f(omega), A33 and the rest unchanged.
void write_wamit_with_damping(const fs::path& to, double (*f)(double)) {
  std::istringstream in(slurp(kData + "sphere.out"));
  std::ofstream out(to);
  std::string line;
  double omega = 0.0;
  while (std::getline(in, line)) {
    const std::size_t at = line.find("Wave period (sec) =");
    if (at != std::string::npos) omega = 2.0 * M_PI / std::stod(line.substr(at + 19));
    std::istringstream s(line);
    int i = 0, j = 0;
    double a = 0.0, b = 0.0;
    if (omega > 0.0 && line.rfind("     3     3 ", 0) == 0 && (s >> i >> j >> a >> b)) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "     3     3   %.6E   %.6E", a, b * f(omega));
      line = buf;
    }
    out << line << '\n';
  }
}

TEST(CliHydro, AnotherBodysDatabaseIsRefusedWithExitTwo) {
  const fs::path d = scratch("hydro_body");
  // The Capytaine file has no displaced volume: its C33 (the 5 m sphere's) is compared with the
  // 0.5 m buoy's waterplane.
  CliRun r = wavebuoy_cli("simulate --set hydro.radiation=bem " + bem(kNc), d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "wecsim_capytaine_sphere_hydrodynamics.nc: C33 = ")) << r.err;
  EXPECT_TRUE(contains(r.err, "rho g pi R^2 = ")) << r.err;
  EXPECT_TRUE(contains(r.err, "another body")) << r.err;
  EXPECT_TRUE(r.out.empty());
  // Without C33 either (linear excitation only, the file's A_inf): A_inf against rho V.
  // The real files with their own body pass: the Capytaine, WAMIT and BEMIO spheres at R = 5 m.
  for (const char* f : {"wecsim_capytaine_sphere_hydrodynamics.nc", "sphere.out", "sphere.h5"}) {
    r = wavebuoy_cli("simulate " + kBigBuoy + bem(kData + f) + "--json", d);
    ASSERT_EQ(r.code, 0) << f << ": " << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j["radiation_fit"]["met"].get<bool>()) << f;
    EXPECT_GE(j["radiation_fit"]["order"].get<int>(), 4) << f;
    EXPECT_GT(j["radiation_fit"]["r2"].get<double>(), 0.999) << f;
    EXPECT_TRUE(j["radiation_fit"].contains("max_kernel_relative"));
    EXPECT_TRUE(j["radiation_fit"].contains("damping_error"));
  }
  // A 4.8 m buoy: the 5 m sphere's C33 is 8.5 % above its waterplane's.
  r = wavebuoy_cli("simulate " + kBigBuoy + bem(kNc) + "--set buoy.radius=4.8", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "C33 = ")) << r.err;
}

TEST(CliHydro, BadBemCaseOfASweepIsNamed) {
  const fs::path d = scratch("hydro_sweep");
  const CliRun r = wavebuoy_cli(
      "sweep " + kBigBuoy + bem(kNc) + "--vary buoy.radius=4.8,5 --out s.csv --duration 5", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "sweep case buoy.radius=4.8")) << r.err;
  EXPECT_TRUE(contains(r.err, "C33 = ")) << r.err;
  EXPECT_FALSE(fs::exists(d / "s.csv"));
}

TEST(CliHydro, FitThatMissesItsCriteriaIsRefusedUnlessAccepted) {
  const fs::path d = scratch("hydro_poor");
  // B rippled by 90 % at a period of 0.25 rad/s: K(t) rings for 25 s, no order <= 12 fits it.
  write_wamit_with_damping(d / "poor.out", [](double w) { return 1.0 + 0.9 * std::sin(25.0 * w); });
  CliRun r = wavebuoy_cli("hydro poor.out", d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "CRITERIA NOT MET")) << r.out;
  r = wavebuoy_cli("simulate " + kBigBuoy + bem("poor.out"), d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "CRITERIA NOT MET")) << r.err;
  EXPECT_TRUE(contains(r.err, "hydro.accept_poor_fit = true")) << r.err;
  r = wavebuoy_cli(
      "simulate " + kBigBuoy + bem("poor.out") + "--set hydro.accept_poor_fit=true --json", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["radiation_fit"]["met"].get<bool>());
  EXPECT_TRUE(j["radiation_fit"]["accepted_poor_fit"].get<bool>());
  EXPECT_LT(j["radiation_fit"]["r2"].get<double>(), 0.999);
}

TEST(CliHydro, UnphysicalDatabasesAreInputErrorsNamingTheFile) {
  const fs::path d = scratch("hydro_unphysical");
  // Negative damping beyond 5 % of max B: refused (the decay would grow).
  write_wamit_with_damping(d / "negative.out",
                           [](double w) { return w > 2.0 && w < 2.5 ? -0.5 : 1.0; });
  CliRun r = wavebuoy_cli("simulate " + kBigBuoy + bem("negative.out"), d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "negative.out: B(omega) = ")) << r.err;
  r = wavebuoy_cli("hydro negative.out", d);
  EXPECT_EQ(r.code, 2) << r.err;
  // Negative C33 and A_inf < -m: input errors (exit 2), not numerical failures (exit 3).
  std::string text = slurp(kData + "sphere.out");
  text.replace(text.find("C(3,3),C(3,4),C(3,5):   78.531"), 30, "C(3,3),C(3,4),C(3,5):  -78.531");
  std::ofstream(d / "c33.out") << text;
  r = wavebuoy_cli("simulate " + kBigBuoy + bem("c33.out") + "--set hydro.hydrostatics=linear", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "c33.out: C33 = ")) << r.err;
  text = slurp(kData + "sphere.out");
  text.replace(text.find("     3     3   1.308768E+02"), 27, "     3     3  -3.000000E+02");
  std::ofstream(d / "ainf.out") << text;
  r = wavebuoy_cli("simulate " + kBigBuoy + bem("ainf.out"), d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "ainf.out: A_inf = -300000 kg")) << r.err;
  // A truncated NetCDF (read as rho 0, g 0 before): exit 2 naming the file, for hydro too.
  const std::string nc = slurp(kNc);
  std::ofstream(d / "half.nc", std::ios::binary)
      .write(nc.data(), static_cast<std::streamsize>(nc.size() / 2));
  r = wavebuoy_cli("hydro half.nc", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "half.nc: ")) << r.err;
  r = wavebuoy_cli("simulate " + kBigBuoy + bem("half.nc"), d);
  EXPECT_EQ(r.code, 2) << r.err;
}

// ---- issue #25: multi-body files and `wavebuoy hull` (docs/model.md §14.8, §18.6) ----

TEST(CliHydro, MultiBodyFileNamesTheBodyTakenAndRefusesOneBeyond) {
  const fs::path d = scratch("hydro_rm3");
  CliRun r = wavebuoy_cli("hydro '" + kData + "rm3.out'", d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "body 1 of 2")) << r.out;
  EXPECT_TRUE(contains(r.out, "body 1 taken (the default; choose another with hydro.bem_body"))
      << r.out;
  r = wavebuoy_cli("hydro '" + kData + "rm3.out' --body 3", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "hydro.bem_body = 3, but the file holds 2 bodies")) << r.err;
  r = wavebuoy_cli("hydro '" + kData + "wecopttool_wavebot_bem.nc'", d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "written by capytaine 1.4; excitation convention 'nemoh'")) << r.out;
}

TEST(CliHull, PrintsTheHullAndWritesItsMeshes) {
  const fs::path d = scratch("hull_meshes");
  CliRun r = wavebuoy_cli("hull --stl m.stl --gdf m.gdf --nemoh m.dat --panels 800", d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "equilibrium: draft 0.434728 m")) << r.out;
  EXPECT_TRUE(contains(r.out, "open only at the waterline: yes")) << r.out;
  for (const char* f : {"m.stl", "m.gdf", "m.dat"}) EXPECT_TRUE(fs::exists(d / f)) << f;
  EXPECT_NE(slurp((d / "m.gdf").string()).find("ULEN GRAV"), std::string::npos);
  r = wavebuoy_cli("hull --json -", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["volume_m3"].get<double>(), 0.210826, 1e-6);
  EXPECT_EQ(j["shape"], "sphere");
  // A bad draft writes nothing.
  r = wavebuoy_cli("hull --draft 2 --stl bad.stl --gdf bad.gdf", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "--draft = 2 m")) << r.err;
  EXPECT_FALSE(fs::exists(d / "bad.stl"));
  EXPECT_FALSE(fs::exists(d / "bad.gdf"));
  // A cylinder with its WAMIT file: the natural period with A_inf and the body check.
  r = wavebuoy_cli(
      "hull --set buoy.shape='\"cylinder\"' --set buoy.radius=0.35 --set buoy.height=1.26 "
      "--set buoy.mass='\"equilibrium\"' --set buoy.draft=0.63 --set pto.type='\"none\"' "
      "--set water.density=1000 --set hydro.radiation='\"bem\"' " +
          bem(kData + "cyl.out"),
      d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "with A_inf = 83.5652 kg")) << r.out;
  EXPECT_TRUE(contains(r.out, "BEM body check: passed")) << r.out;
  // Hulme's table is the hemisphere's: refused for a cylinder.
  r = wavebuoy_cli(
      "simulate --set buoy.shape='\"cylinder\"' --set buoy.height=1 "
      "--set hydro.radiation='\"hulme\"'",
      d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "Hulme's floating hemisphere")) << r.err;
}

}  // namespace
