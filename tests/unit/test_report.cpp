// HTML reports (src/report, docs/guide/report.md): the page, its embedded data, the kinds found
// from the documents, the configuration panel, the decimation of long series. The pages are
// opened in a real browser by tests/browser/check_reports.py.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/io.hpp"
#include "wavebuoy/report/report.hpp"
#include "wavebuoy/run/simulate.hpp"
#include "wavebuoy/run/summary.hpp"

namespace wavebuoy {
namespace {

using report::Document;

// The text of the page's figures, the JSON of <script id="wb-figures">.
std::string figures_json(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"wb-figures\">";
  const auto a = html.find(open);
  const auto b = html.find("</script>", a);
  EXPECT_NE(a, std::string::npos);
  return html.substr(a + open.size(), b - a - open.size());
}

std::vector<Document> table1_documents() {
  const Config cfg = ConfigBuilder().build();
  RunOptions options;
  options.record_timeseries = true;
  const Result r = simulate(cfg, options);
  return {Document{"s.json", true, summary_to_json(r.summary, cfg), {}},
          report::parse_document("ts.csv", timeseries_to_csv(r.series))};
}

TEST(Report, SimulatePageIsSelfContainedAndDeterministic) {
  const auto docs = table1_documents();
  const report::Report r = report::build_report(docs);
  EXPECT_EQ(r.kind, "simulate");
  const std::string html = report::to_html(r);
  EXPECT_EQ(html, report::to_html(report::build_report(docs)));  // the same bytes
  // plotly.js is inside the page, and nothing is loaded from elsewhere (what plotly.js's own
  // code holds, such as its MathJax CDN default, is left aside: no page of ours uses it).
  const auto lib = html.find("plotly.js v" + report::plotly_version());
  ASSERT_NE(lib, std::string::npos);
  const auto lib_end = html.find("\n</script>", lib);
  ASSERT_NE(lib_end, std::string::npos);
  const std::string ours = html.substr(0, lib) + html.substr(lib_end);
  EXPECT_EQ(ours.find("<script src"), std::string::npos);
  EXPECT_EQ(ours.find("<link"), std::string::npos);
  EXPECT_EQ(ours.find("http"), std::string::npos);
  // Table 1's power is in the summary table; the time series is a figure of five panels.
  EXPECT_NE(html.find("582.1"), std::string::npos);
  const auto figures = nlohmann::json::parse(figures_json(html));
  ASSERT_GE(figures.size(), 3U);
  EXPECT_EQ(figures[0]["title"], "Time series");
  // eta and z, rpm, tension, p_e, mode: six traces, every one with 3001 points.
  ASSERT_EQ(figures[0]["data"].size(), 6U);
  for (const auto& tr : figures[0]["data"]) EXPECT_EQ(tr["x"].size(), 3001U);
}

TEST(Report, FromFilesEqualsFromMemory) {
  // What `wavebuoy report` reads back from the files the command wrote gives the same figures.
  auto docs = table1_documents();
  const std::string a = figures_json(report::to_html(report::build_report(docs)));
  std::vector<Document> reread = {
      report::parse_document("s.json", docs[0].json.dump(2)),
      report::parse_document("ts.csv", timeseries_to_csv([&] {
                               RunOptions o;
                               o.record_timeseries = true;
                               return simulate(ConfigBuilder().build(), o).series;
                             }()))};
  EXPECT_EQ(a, figures_json(report::to_html(report::build_report(reread))));
}

TEST(Report, TextCannotEndTheScriptElement) {
  report::Report r;
  r.kind = "simulate";
  r.title = "</script><script>alert(1)</script>";
  report::Section s;
  s.title = "<b>bold</b>";
  report::Plot p;
  p.title = "</script><!-- a title -->";
  p.data.push_back({{"type", "scatter"}, {"x", {1, 2}}, {"y", {3, 4}}, {"name", "</SCRIPT>"}});
  s.plots.push_back(p);
  r.sections.push_back(s);
  const std::string html = report::to_html(r);
  const std::string figures = figures_json(html);
  EXPECT_EQ(figures.find('<'), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(figures)[0]["title"], p.title);  // the escape decodes
  EXPECT_NE(html.find("<title>&lt;/script&gt;"), std::string::npos);
  EXPECT_NE(html.find("&lt;b&gt;bold&lt;/b&gt;"), std::string::npos);
}

TEST(Report, ConfigurationPanelIsATomlFileThatLoadsBack) {
  ConfigBuilder b;
  b.apply_override("pto.gear_ratio=2.2");
  b.apply_override("wave.type=jonswap");
  b.apply_override("wave.hs=1.5");
  b.apply_override("wave.tp=7");
  b.apply_override("sim.scheme=rk4");
  const Config cfg = b.build();
  const std::string toml = report::config_json_to_toml(config_to_json(cfg));
  ConfigBuilder back;
  back.load_string(toml, "report.toml");
  EXPECT_EQ(config_to_json(back.build()), config_to_json(cfg));
}

TEST(Report, DecimationKeepsPeaksAndEnds) {
  std::vector<double> y(100000);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = std::sin(0.001 * static_cast<double>(i));
  y[54321] = 7.0;  // a spike
  const auto keep = report::decimate_min_max(y, 2000);
  EXPECT_LE(keep.size(), 2002U);
  EXPECT_EQ(keep.front(), 0U);
  EXPECT_EQ(keep.back(), y.size() - 1);
  EXPECT_TRUE(std::is_sorted(keep.begin(), keep.end()));
  EXPECT_NE(std::find(keep.begin(), keep.end(), 54321U), keep.end());
  // Short series are kept whole.
  EXPECT_EQ(report::decimate_min_max(std::vector<double>(10, 1.0), 2000).size(), 10U);
}

TEST(Report, KindsFromTheirDocuments) {
  nlohmann::json matrix = {{"hs_m", {1.0, 2.0}},
                           {"te_s", {6.0, 8.0}},
                           {"runs", 4},
                           {"seeds", 1},
                           {"bins", nlohmann::json::array()}};
  for (double h : {1.0, 2.0}) {
    for (double t : {6.0, 8.0}) {
      matrix["bins"].push_back({{"hs_m", h},
                                {"te_s", t},
                                {"mean_power_w", 10 * h * t},
                                {"std_power_w", 1.0},
                                {"capture_width_ratio", 0.02}});
    }
  }
  matrix["config"] = config_to_json(ConfigBuilder().build());
  const report::Report m = report::build_report({Document{"m.json", true, matrix, {}}});
  EXPECT_EQ(m.kind, "matrix");
  // Each bin has its own sea: the subtitle names the buoy, not the configuration's first sea.
  EXPECT_EQ(m.subtitle.find("wave A ="), std::string::npos) << m.subtitle;
  EXPECT_NE(m.subtitle.find("buoy R = 0.5 m"), std::string::npos) << m.subtitle;
  // docs/model.md §18: a hull is named by its shape and dimensions.
  ConfigBuilder cyl;
  cyl.apply_override("buoy.shape=cylinder");
  cyl.apply_override("buoy.height=1.2");
  nlohmann::json hull_matrix = matrix;
  hull_matrix["config"] = config_to_json(cyl.build());
  const std::string hs = report::build_report({Document{"c.json", true, hull_matrix, {}}}).subtitle;
  EXPECT_NE(hs.find("buoy cylinder R = 0.5 m, H = 1.2 m, m = 200 kg"), std::string::npos) << hs;
  ConfigBuilder prof;
  prof.apply_override("buoy.shape=profile");
  prof.apply_override("buoy.profile=[[-0.5, 0.2, 0.0], [0.0, 0.5, 0.0], [0.5, 0.5, 0.0]]");
  hull_matrix["config"] = config_to_json(prof.build());
  const std::string ps = report::build_report({Document{"p.json", true, hull_matrix, {}}}).subtitle;
  EXPECT_NE(ps.find("buoy profile of 3 points"), std::string::npos) << ps;
  EXPECT_EQ(ps.find("buoy R = "), std::string::npos) << ps;
  const auto figures = nlohmann::json::parse(figures_json(report::to_html(m)));
  ASSERT_EQ(figures.size(), 2U);
  EXPECT_EQ(figures[0]["data"][0]["type"], "heatmap");
  EXPECT_EQ(figures[0]["data"][0]["z"][1][1], 160.0);  // Hm0 2 m, Te 8 s

  const Document csv =
      report::parse_document("m.csv",
                             "hs_m,te_s,mean_power_w,capture_width_ratio\n"
                             "1,6,60,0.02\n1,8,80,0.02\n2,6,120,0.02\n2,8,160,0.02\n");
  EXPECT_EQ(report::build_report({csv}).kind, "matrix");
}

TEST(Report, AepBinsAddUpToTheAep) {
  // Two of three sea states fall in the bins; the third is outside the matrix (0 W).
  const nlohmann::json aep = {{"aep_kwh", 8.766 * (100.0 * 1 + 300.0 * 1) / 3},
                              {"sea_states", 3.0},
                              {"hs_m", {1.0}},
                              {"te_s", {6.0, 8.0}},
                              {"count", {1.0, 1.0}},
                              {"bin_power_w", {100.0, 300.0}}};
  const report::Report r = report::build_report({Document{"aep.json", true, aep, {}}});
  ASSERT_EQ(r.kind, "aep");
  const auto figures = nlohmann::json::parse(figures_json(report::to_html(r)));
  ASSERT_EQ(figures.size(), 2U);
  const auto& energy = figures[1]["data"][0]["z"][0];
  EXPECT_NEAR(energy[0].get<double>() + energy[1].get<double>(), aep["aep_kwh"].get<double>(),
              1e-4);
}

TEST(Report, StudyControlsHasItsTableCurvesHeatMapAndSeeds) {
  // A study.json of `study controls` (two regular cases, one irregular) and the CSVs it names.
  nlohmann::json study = {
      {"study", "controls"}, {"quick", true}, {"cases", nlohmann::json::array()}};
  auto add_case = [&](const std::string& name, const nlohmann::json& axes,
                      const nlohmann::json& best, double power) {
    study["cases"].push_back({{"name", name},
                              {"title", name + " title"},
                              {"csv", name + ".csv"},
                              {"sea", "regular H 2.5 m, T 9.6664 s"},
                              {"window", "last 10 periods"},
                              {"axes", axes},
                              {"runs", 4},
                              {"best", best},
                              {"best_setting", "Kp = 2"},
                              {"mean_electrical_power_w", power},
                              {"peak_pto_force_n", 1e6}});
  };
  add_case("passive", {{{"key", "pto.damping"}}}, {{"pto.damping", 2.0}}, 141600.0);
  add_case("reactive", {{{"key", "pto.damping"}}, {{"key", "pto.stiffness"}}},
           {{"pto.damping", 2.0}, {"pto.stiffness", -4.0}}, 654321.0);
  add_case("mpc", {{{"key", "wave.seed"}}}, nlohmann::json::object(), 99000.0);
  study["base_config"] = config_to_json(ConfigBuilder().build());
  const std::vector<Document> docs = {
      Document{"study.json", true, study, {}},
      report::parse_document("passive.csv",
                             "pto.damping,mean_electrical_power_w,peak_pto_force_n\n"
                             "1,100000,5e5\n2,141600,1e6\n3,120000,1.2e6\n"),
      report::parse_document("reactive.csv",
                             "pto.damping,pto.stiffness,mean_electrical_power_w\n"
                             "1,-4,500000\n1,-3,400000\n2,-4,654321\n2,-3,600000\n"),
      report::parse_document("mpc.csv", "wave.seed,mean_electrical_power_w\n1,98000\n2,100000\n")};
  const report::Report r = report::build_report(docs);
  EXPECT_EQ(r.kind, "study-controls");
  const std::string html = report::to_html(r);
  EXPECT_NE(html.find("654321"), std::string::npos);  // the reactive row of the table
  EXPECT_NE(html.find("quick mode"), std::string::npos);
  const auto figures = nlohmann::json::parse(figures_json(html));
  ASSERT_EQ(figures.size(), 3U);  // passive curve, reactive heat map, the irregular sea's seeds
  EXPECT_EQ(figures[0]["data"][0]["y"][1], 141600.0);
  EXPECT_EQ(figures[1]["data"][0]["type"], "heatmap");
  EXPECT_EQ(figures[1]["data"][0]["z"][0][1], 654321.0);  // Ki = -4 (row 0), Kp = 2 (column 1)
  EXPECT_EQ(figures[2]["data"][0]["x"].size(), 2U);
  EXPECT_EQ(figures[2]["data"][0]["y"][1], 100000.0);
}

TEST(Report, UnknownDocumentsAreBadInput) {
  EXPECT_THROW(report::build_report({}), ConfigError);
  EXPECT_THROW(report::build_report({Document{"x.json", true, {{"a", 1}}, {}}}), ConfigError);
  // A time series alone: which run it is from is in its summary.
  const auto docs = table1_documents();
  try {
    report::build_report({docs[1]});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("simulate --json"), std::string::npos) << e.what();
  }
  EXPECT_THROW(report::parse_document("bad.json", "{ not json"), ConfigError);
  EXPECT_THROW(report::parse_document("ragged.csv", "a,b\n1,2,3\n"), ConfigError);
  EXPECT_THROW(report::parse_document("empty.csv", "  \n"), ConfigError);
}

}  // namespace
}  // namespace wavebuoy
