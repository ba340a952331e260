// `wavebuoy hydro` (docs/model.md §14): a BEM file and Hulme's hemisphere, their outputs, and a
// bad file (exit code 2, the file named).
#include <gtest/gtest.h>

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

}  // namespace
