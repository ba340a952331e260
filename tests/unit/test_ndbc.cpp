// NDBC readers and the scatter table, on the real files of tests/data/ndbc (README there).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/sea/ndbc.hpp"
#include "wavebuoy/sea/spectra.hpp"

namespace {

using namespace wavebuoy;

const std::string kDir = std::string(WAVEBUOY_TEST_DATA_DIR) + "/ndbc/";

// Expected values: computed once with an independent plain-Python script (tests/data/ndbc).
TEST(Ndbc, Stdmet41009RecordCountsAndRanges) {
  const StdmetData d = read_stdmet(kDir + "41009h2021.txt");
  EXPECT_EQ(d.records.size(), 11993u);
  EXPECT_EQ(d.valid_waves(), 1986u);
  double lo = 1e9, hi = 0.0, sum = 0.0, dpd = 0.0, apd = 0.0;
  for (const auto& r : d.records) {
    if (!std::isfinite(r.wvht)) continue;
    lo = std::min(lo, r.wvht);
    hi = std::max(hi, r.wvht);
    sum += r.wvht;
    dpd += r.dpd;
    apd += r.apd;
  }
  EXPECT_DOUBLE_EQ(lo, 0.32);
  EXPECT_DOUBLE_EQ(hi, 3.47);
  EXPECT_NEAR(sum / 1986.0, 1.177130, 1e-6);
  EXPECT_NEAR(dpd / 1986.0, 8.008102, 1e-6);
  EXPECT_NEAR(apd / 1986.0, 5.103766, 1e-6);
  EXPECT_EQ(d.records.front().time.year, 2021);
  EXPECT_EQ(d.records.front().time.month, 1);
  EXPECT_EQ(d.records.back().time.month, 3);
  EXPECT_EQ(d.records.back().time.day, 31);
  EXPECT_EQ(d.records.back().time.minute, 50);
}

TEST(Ndbc, StdmetOfficialFormatAndMissingCodes) {
  const std::string text =
      "#YY  MM DD hh mm WDIR WSPD GST  WVHT   DPD   APD MWD   PRES  ATMP  WTMP  DEWP  VIS  TIDE\n"
      "#yr  mo dy hr mn degT m/s  m/s     m   sec   sec degT   hPa  degC  degC  degC  nmi    ft\n"
      "2021 01 01 00 40 130  9.6 11.6  1.41  7.69  5.22 104 1019.3  23.8  22.6  21.3 99.0 99.00\n"
      "2021 01 01 01 40 130  9.6 11.6    MM    MM    MM  MM 1019.3  23.8  22.6  21.3   MM    MM\n"
      "2021 01 01 02 40 130  9.6 11.6 99.00 99.00 99.00 999 1019.3  23.8  22.6  21.3 99.0 99.00\n"
      "21 1 1 3 40 130  9.6 11.6 0.9 9999.0 4.0 999 1019.3  23.8  22.6  21.3 99.0 99.00\n";
  const StdmetData d = parse_stdmet(text, "x.txt");
  ASSERT_EQ(d.records.size(), 4u);
  EXPECT_EQ(d.records[0].wvht, 1.41);
  EXPECT_EQ(d.records[0].dpd, 7.69);
  EXPECT_EQ(d.records[0].apd, 5.22);
  EXPECT_TRUE(std::isnan(d.records[1].wvht));
  EXPECT_TRUE(std::isnan(d.records[2].apd));
  EXPECT_TRUE(std::isnan(d.records[3].dpd));
  EXPECT_EQ(d.records[3].time.year, 1921);  // two-digit years of the old files
  EXPECT_EQ(d.records[3].time.minute, 40);
  EXPECT_EQ(d.valid_waves(), 1u);
  try {
    (void)parse_stdmet("#YY MM DD hh mm WVHT DPD APD\n2021 1 1 0 0 1.0 8.0\n", "short.txt");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("short.txt:2:1"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)parse_stdmet("#YY MM DD hh mm WSPD\n", "nowaves.txt"), ConfigError);
}

TEST(Ndbc, SwdenMomentsOfRealSpectra) {
  const SwdenData d = read_swden(kDir + "41010w2019_first48.txt");
  ASSERT_EQ(d.frequency.size(), 47u);
  EXPECT_EQ(d.density.size(), 48u);
  EXPECT_DOUBLE_EQ(d.frequency.front(), 0.02);
  EXPECT_DOUBLE_EQ(d.frequency.back(), 0.485);
  const auto df = ndbc_bandwidths(d.frequency);
  EXPECT_NEAR(df[0], 0.0125, 1e-15);
  EXPECT_NEAR(df[2], 0.005, 1e-15);
  EXPECT_NEAR(df.back(), 0.02, 1e-15);
  const SpectralMoments m0 = spectral_moments(swden_spectrum(d, 0));
  EXPECT_NEAR(m0.hm0, 1.902262, 1e-6);
  EXPECT_NEAR(m0.te, 8.035249, 1e-6);
  const SpectralMoments m1 = spectral_moments(swden_spectrum(d, 1));
  EXPECT_NEAR(m1.hm0, 1.985044, 1e-6);
  EXPECT_NEAR(m1.te, 8.230294, 1e-6);
  EXPECT_EQ(d.time[1].hour, 1);
  EXPECT_EQ(d.time[1].minute, 40);
}

TEST(Ndbc, MeasuredSpectrumDrivesTheSynthesis) {
  ConfigBuilder b;
  b.load_string("[wave]\ntype = \"spectrum\"\nspectrum_file = \"41010w2019_first48.txt\"\n",
                kDir + "case.toml");
  const Config c = b.build();
  const SpectralMoments m = spectral_moments(config_spectrum(c));
  // Interpolated onto 200 equal-energy bins: Hm0 and Te of the measured bins within ~2 %.
  EXPECT_NEAR(m.hm0, 1.902262, 0.04);
  EXPECT_NEAR(m.te, 8.035249, 0.2);
  EXPECT_EQ(sea_from_config(c).components.size(), 200u);
  Config bad = c;
  bad.wave.spectrum_row = 48;
  EXPECT_THROW((void)sea_from_config(bad), ConfigError);
}

TEST(Ndbc, ScatterTableOnIecBins) {
  const StdmetData d = read_stdmet(kDir + "41009h2021.txt");
  std::vector<double> hs, te;
  for (int i = 0; i < 8; ++i) hs.push_back(0.25 + 0.5 * i);
  for (int j = 0; j < 10; ++j) te.push_back(3.5 + j);
  const ScatterTable t = scatter_table(d, hs, te);  // Te = APD (Te/Tz of PM) = 1.2067 APD
  EXPECT_EQ(t.records, 1986.0);
  EXPECT_EQ(t.outside, 0.0);
  EXPECT_EQ(t.skipped, 11993.0 - 1986.0);
  EXPECT_EQ(t.count[2 * 10 + 2], 350.0);  // Hm0 1.25 m, Te 5.5 s: the most frequent bin
  EXPECT_EQ(t.count[1 * 10 + 2], 306.0);
  EXPECT_EQ(t.count[2 * 10 + 3], 169.0);
  double total = 0.0;
  for (std::size_t i = 0; i < hs.size(); ++i) {
    for (std::size_t j = 0; j < te.size(); ++j) total += t.frequency(i, j);
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
  // Smaller bins leave records outside; automatic bins cover everything.
  const ScatterTable small = scatter_table(d, {0.25, 0.75}, {4.5, 5.5});
  EXPECT_GT(small.outside, 0.0);
  const ScatterTable autob = scatter_table(d, {}, {});
  EXPECT_EQ(autob.outside, 0.0);
  EXPECT_EQ(autob.hs.front(), 0.25);
  EXPECT_EQ(autob.hs.back(), 3.25);
  // DPD-based periods move the sea states to longer Te.
  const ScatterTable dpd = scatter_table(d, hs, te, {PeriodSource::dpd, 1.0});
  EXPECT_NE(dpd.count[2 * 10 + 2], t.count[2 * 10 + 2]);
}

// Issue #11 §5: what an NDBC reader refuses, located at the offending cell; a record without a
// valid sea state is an error naming its file when the scatter table is built.
TEST(Ndbc, BadTimesDuplicatesAndNegativeValuesAreLocatedErrors) {
  const auto error = [](const std::string& rows, bool swden = false) -> std::string {
    try {
      if (swden) {
        (void)parse_swden("#YY MM DD hh mm .05 .10\n" + rows, "s.txt");
      } else {
        (void)parse_stdmet("#YY MM DD hh mm WVHT DPD APD\n" + rows, "s.txt");
      }
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(error("2021 13 1 0 0 1.0 8.0 6.0\n"), "s.txt:2:6: month 13 is outside 1..12");
  EXPECT_EQ(error("2021 0 1 0 0 1.0 8.0 6.0\n"), "s.txt:2:6: month 0 is outside 1..12");
  EXPECT_EQ(error("2021 1 32 0 0 1.0 8.0 6.0\n"), "s.txt:2:8: day 32 is outside 1..31");
  EXPECT_EQ(error("2021 1 1 24 0 1.0 8.0 6.0\n"), "s.txt:2:10: hour 24 is outside 0..23");
  EXPECT_EQ(error("2021 1 1 0 60 1.0 8.0 6.0\n"), "s.txt:2:12: minute 60 is outside 0..59");
  EXPECT_EQ(error("2021 1 1 0 0 1.0 8.0 6.0\n2021 1 1 1 0 1.0 8.0 6.0\n2021 01 01 00 00 1 8 6\n"),
            "s.txt:4:1: duplicate time stamp 2021-01-01 00:00 (first at line 2)");
  EXPECT_EQ(error("2021 1 1 0 0 -0.5 8.0 6.0\n"),
            "s.txt:2:14: negative WVHT value -0.5 (missing values are 99, 999, 9999 or MM)");
  EXPECT_EQ(error("2021 1 1 0 0 1.0 nan 6.0\n"),
            "s.txt:2:18: bad DPD value 'nan' (expected a number or MM)");
  EXPECT_EQ(error("2021 1 1 0 0 1e300000 8 6\n"),
            "s.txt:2:14: bad WVHT value '1e300000' (expected a number or MM)");
  EXPECT_EQ(error("2019 2 6 0 0 1.0 -2.0\n", true),
            "s.txt:2:18: negative spectral density -2.0 (missing values are 999)");
  EXPECT_EQ(error("2019 2 6 0 0 1.0 2.0\n2019 2 6 0 0 1.0 2.0\n", true),
            "s.txt:3:1: duplicate time stamp 2019-02-06 00:00 (first at line 2)");
  EXPECT_EQ(error("2019 2 0 0 0 1.0 2.0\n", true), "s.txt:2:8: day 0 is outside 1..31");
  // The missing codes stay missing; a record with none valid has no sea state.
  const StdmetData calm = parse_stdmet(
      "#YY MM DD hh mm WVHT DPD APD\n2021 1 1 0 0 99.0 99.0 99.0\n2021 1 1 1 0 MM MM MM\n",
      "calm.txt");
  EXPECT_EQ(calm.records.size(), 2u);
  EXPECT_EQ(calm.valid_waves(), 0u);
  try {
    (void)scatter_table(calm, {}, {});
    FAIL() << "a record without a sea state gave a scatter table";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "calm.txt: no valid sea state: none of the 2 data rows has both WVHT and APD");
  }
  // Issue #23 §5: a record without APD but with DPD names the option that uses DPD.
  const StdmetData dpd_only = parse_stdmet(
      "#YY MM DD hh mm WVHT DPD APD\n2021 1 1 0 0 1.2 8.0 MM\n2021 1 1 1 0 1.3 9.0 MM\n",
      "dpd.txt");
  try {
    (void)scatter_table(dpd_only, {}, {});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("2 have WVHT and DPD: use that period, --period dpd"),
              std::string::npos)
        << e.what();
  }
  ScatterOptions so;
  so.period = PeriodSource::dpd;
  EXPECT_NO_THROW((void)scatter_table(dpd_only, {}, {}, so));
}

}  // namespace
