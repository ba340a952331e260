// `wavebuoy report` and the commands' --report FILE (docs/guide/report.md). The pages are opened
// in a real browser by tests/browser/check_reports.py (ctest label browser).
#include <gtest/gtest.h>

#include <string>

#include "cli_harness.hpp"

namespace {

using namespace wavebuoy_test;  // NOLINT(google-build-using-namespace): a test file

// The page's figures, the JSON text of <script id="wb-figures">.
std::string figures(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"wb-figures\">";
  const auto a = html.find(open);
  if (a == std::string::npos) return "";
  return html.substr(a + open.size(), html.find("</script>", a) - a - open.size());
}

TEST(CliReport, SimulateReportEqualsTheReportOfItsFiles) {
  const fs::path d = scratch("report_simulate");
  const CliRun run = wavebuoy_cli("simulate --report a.html --json --timeseries ts.csv", d);
  ASSERT_EQ(run.code, 0) << run.err;
  std::ofstream(d / "s.json") << run.out;
  const CliRun again = wavebuoy_cli("report s.json ts.csv -o b.html", d);
  ASSERT_EQ(again.code, 0) << again.err;
  const std::string a = slurp(d / "a.html");
  const std::string b = slurp(d / "b.html");
  EXPECT_TRUE(contains(a, "<!DOCTYPE html>"));
  EXPECT_TRUE(contains(a, "582.1"));
  EXPECT_FALSE(figures(a).empty());
  EXPECT_EQ(figures(a), figures(b));
  // --title
  ASSERT_EQ(wavebuoy_cli("report s.json ts.csv -o c.html --title 'Buoy A, run 3'", d).code, 0);
  EXPECT_TRUE(contains(slurp(d / "c.html"), "<title>Buoy A, run 3</title>"));
}

TEST(CliReport, SweepAndMatrixReports) {
  const fs::path d = scratch("report_sweep");
  ASSERT_EQ(wavebuoy_cli("sweep --vary pto.gear_ratio=1:2:0.5 -o s.csv --report s.html", d).code,
            0);
  EXPECT_TRUE(contains(slurp(d / "s.html"), "data-wb-kind=\"sweep\""));
  // From the CSV (its manifest is beside it) or from the manifest.
  ASSERT_EQ(wavebuoy_cli("report s.csv -o a.html", d).code, 0);
  ASSERT_EQ(wavebuoy_cli("report s.csv.json -o b.html", d).code, 0);
  EXPECT_EQ(figures(slurp(d / "a.html")), figures(slurp(d / "s.html")));
  EXPECT_EQ(figures(slurp(d / "b.html")), figures(slurp(d / "s.html")));
  const CliRun m =
      wavebuoy_cli("matrix --hs 1,2 --te 6,8 --seeds 1 --duration 120 -o m.csv --report m.html", d);
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_TRUE(contains(figures(slurp(d / "m.html")), "heatmap"));
  // From the matrix's CSV: its JSON beside it brings the configuration, the same page.
  ASSERT_EQ(wavebuoy_cli("report m.csv -o m2.html", d).code, 0);
  EXPECT_EQ(figures(slurp(d / "m2.html")), figures(slurp(d / "m.html")));
  EXPECT_TRUE(contains(slurp(d / "m2.html"), "id=\"configuration\""));
}

TEST(CliReport, BadInputsAndOutputs) {
  const fs::path d = scratch("report_bad");
  // No such file, a file that is no wavebuoy output: exit 2, no page.
  CliRun r = wavebuoy_cli("report missing.json -o r.html", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "missing.json")) << r.err;
  std::ofstream(d / "x.json") << "{\"a\": 1}\n";
  r = wavebuoy_cli("report x.json -o r.html", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "x.json")) << r.err;
  EXPECT_FALSE(fs::exists(d / "r.html"));
  // An output that cannot be written is refused before the run (exit 4), and writes nothing.
  r = wavebuoy_cli("simulate --report no/such/folder/r.html --timeseries ts.csv", d);
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_TRUE(contains(r.err, "--report")) << r.err;
  EXPECT_FALSE(fs::exists(d / "ts.csv"));
}

}  // namespace
