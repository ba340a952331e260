// `wavebuoy contour`: the environmental contour of an (Hm0, Te) record (docs/guide/loads.md,
// docs/model.md §19.1) and sea states sampled along it for the response runs.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "plot.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/csv_columns.hpp"
#include "wavebuoy/io/files.hpp"
#include "wavebuoy/sea/ndbc.hpp"
#include "wavebuoy/sea/spectra.hpp"
#include "wavebuoy/stats/contour.hpp"

namespace wavebuoy::cli {

namespace {

struct ContourCommandOptions {
  std::string input, ndbc, hm0_column = "Hm0", te_column = "Te", period = "apd";
  double gamma = 1.0;
  double max_hm0 = 20.0;
  std::string method = "pca";
  stats::ContourOptions contour;
  std::size_t samples = 0;
  std::string out, plot;
  bool json = false;
};

struct Record {
  std::vector<double> hm0, te;
  std::size_t rows = 0, nonfinite = 0, large = 0, nonpositive = 0;
  std::string source;
};

Record read_record(const ContourCommandOptions& o) {
  Record r;
  std::vector<double> h, t;
  if (!o.input.empty()) {
    r.source = o.input;
    auto cols = read_csv_numeric_columns(read_text_input_gz(o.input, "--input"), o.input,
                                         {o.hm0_column, o.te_column});
    h = std::move(cols.columns[0]);
    t = std::move(cols.columns[1]);
  } else {
    r.source = o.ndbc;
    const StdmetData d = read_stdmet(o.ndbc, "--ndbc");
    const bool apd = o.period == "apd";
    const double factor = apd ? te_over_tp(o.gamma) / tz_over_tp(o.gamma) : te_over_tp(o.gamma);
    for (const StdmetRecord& rec : d.records) {
      h.push_back(rec.wvht);
      t.push_back((apd ? rec.apd : rec.dpd) * factor);
    }
  }
  r.rows = h.size();
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (!std::isfinite(h[i]) || !std::isfinite(t[i])) {
      ++r.nonfinite;
    } else if (h[i] >= o.max_hm0) {
      ++r.large;
    } else if (h[i] < 0.0 || !(t[i] > 0.0)) {
      ++r.nonpositive;
    } else {
      r.hm0.push_back(h[i]);
      r.te.push_back(t[i]);
    }
  }
  return r;
}

std::string points_csv(const std::vector<double>& h, const std::vector<double>& t) {
  std::string s = "hm0_m,te_s\n";
  for (std::size_t i = 0; i < h.size(); ++i) s += fmt::format("{},{}\n", h[i], t[i]);
  return s;
}

void plot_contour(const Record& r, const stats::Contour& c,
                  const std::vector<stats::SeaState>& samples, const ContourCommandOptions& o) {
  fmt::memory_buffer data;
  for (std::size_t i = 0; i < r.hm0.size(); ++i) {
    fmt::format_to(std::back_inserter(data), "{} {}\n", r.te[i], r.hm0[i]);
  }
  data.append(std::string_view("\n\n"));
  for (std::size_t i = 0; i < c.hm0_m.size(); ++i) {
    fmt::format_to(std::back_inserter(data), "{} {}\n", c.te_s[i], c.hm0_m[i]);
  }
  data.append(std::string_view("\n\n"));
  for (const auto& s : samples)
    fmt::format_to(std::back_inserter(data), "{} {}\n", s.te_s, s.hm0_m);
  if (samples.empty()) data.append(std::string_view("NaN NaN\n"));
  const std::string title = fmt::format(
      "{}: {} contour, {:g}-year return period, {:g} s sea states", r.source,
      stats::contour_method_name(c.method), o.contour.return_period_years, o.contour.sea_state_s);
  const std::string body = fmt::format(
      "set title {} noenhanced\nset grid\nset key top left\n"
      "set xlabel 'energy period Te [s]'\nset ylabel 'significant wave height Hm0 [m]'\n"
      "plot DATA index 0 using 1:2 with dots lc rgb '#9a9a9a' title 'record ({} sea states)',"
      " DATA index 1 using 1:2 with lines lw 2 lc rgb '#1f5fbf' title 'contour',"
      " DATA index 2 using 1:2 with points pt 7 ps 1.2 lc rgb '#d62728' title 'samples'\n",
      gnuplot_quote(title), r.hm0.size());
  run_gnuplot(fmt::to_string(data), body, o.plot);
}

void run_contour(ContourCommandOptions o) {
  if (o.input.empty() == o.ndbc.empty()) {
    throw ConfigError(SourceLocation{"wavebuoy contour"}, "",
                      "give the record as --input FILE.csv[.gz] or --ndbc FILE (one of them)");
  }
  if (o.period != "apd" && o.period != "dpd") {
    throw ConfigError(SourceLocation{"--period " + o.period}, "", "expected apd or dpd");
  }
  if (o.samples > 0 && o.out.empty()) {
    throw ConfigError(SourceLocation{"--samples"}, "", "--samples needs --out FILE.csv");
  }
  o.contour.method = stats::parse_contour_method(o.method);
  check_output("--out", o.out);
  check_output("--plot", o.plot, OutputKind::plot);
  const Record r = read_record(o);
  const stats::Contour c = stats::environmental_contour(r.hm0, r.te, o.contour);
  const std::vector<stats::SeaState> samples =
      o.samples > 0 ? stats::sample_contour(c, o.samples) : std::vector<stats::SeaState>{};
  std::size_t top = 0;
  for (std::size_t i = 0; i < c.hm0_m.size(); ++i) {
    if (c.hm0_m[i] > c.hm0_m[top]) top = i;
  }
  if (!o.out.empty()) {
    if (samples.empty()) {
      write_file_atomic(o.out, points_csv(c.hm0_m, c.te_s));
    } else {
      std::vector<double> h, t;
      for (const auto& s : samples) {
        h.push_back(s.hm0_m);
        t.push_back(s.te_s);
      }
      write_file_atomic(o.out, points_csv(h, t));
    }
  }
  if (!o.plot.empty()) plot_contour(r, c, samples, o);
  if (o.json) {
    nlohmann::json j;
    j["command"] = "contour";
    j["source"] = r.source;
    j["method"] = std::string(stats::contour_method_name(c.method));
    j["return_period_years"] = o.contour.return_period_years;
    j["sea_state_s"] = o.contour.sea_state_s;
    j["points"] = o.contour.points;
    j["bin_size"] = o.contour.bin_size;
    j["rows"] = r.rows;
    j["used"] = r.hm0.size();
    j["dropped"] = {{"non_finite", r.nonfinite},
                    {"hm0_at_or_above_max", r.large},
                    {"max_hm0_m", o.max_hm0},
                    {"negative_hm0_or_nonpositive_te", r.nonpositive}};
    nlohmann::json p = nlohmann::json::object();
    for (const auto& [k, v] : c.parameters) p[k] = v;
    j["parameters"] = p;
    j["largest_hm0"] = {{"hm0_m", c.hm0_m[top]}, {"te_s", c.te_s[top]}};
    j["hm0_m"] = c.hm0_m;
    j["te_s"] = c.te_s;
    if (!samples.empty()) {
      nlohmann::json s = nlohmann::json::array();
      for (const auto& ss : samples) s.push_back({{"hm0_m", ss.hm0_m}, {"te_s", ss.te_s}});
      j["samples"] = s;
    }
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::string text = fmt::format(
      "wavebuoy contour: {} ({} rows; used {}, dropped {} non-finite, {} with Hm0 >= {:g} m, {} "
      "with Hm0 < 0 or Te <= 0)\n"
      "  {} contour, {:g}-year return period, {:g} s sea states: p = {:.6g}, radius {:.6f}\n"
      "  {} points; largest Hm0 {:.4f} m at Te {:.4f} s\n",
      r.source, r.rows, r.hm0.size(), r.nonfinite, r.large, o.max_hm0, r.nonpositive,
      stats::contour_method_name(c.method), o.contour.return_period_years, o.contour.sea_state_s,
      c.parameter("exceedance_probability"), c.parameter("iso_probability_radius"), c.hm0_m.size(),
      c.hm0_m[top], c.te_s[top]);
  for (const auto& [k, v] : c.parameters) {
    if (k == "exceedance_probability" || k == "iso_probability_radius") continue;
    text += fmt::format("  {:<24} {:.10g}\n", k, v);
  }
  for (std::size_t i = 0; i < samples.size(); ++i) {
    text += fmt::format("  sample {:3}: Hm0 {:.4f} m, Te {:.4f} s\n", i, samples[i].hm0_m,
                        samples[i].te_s);
  }
  if (!o.out.empty()) {
    text +=
        fmt::format("  wrote {} ({})\n", o.out, samples.empty() ? "the contour" : "the samples");
  }
  if (!o.plot.empty()) text += fmt::format("  wrote {}\n", o.plot);
  std::cout << text;
}

}  // namespace

void add_contour_command(CLI::App& app) {
  auto o = std::make_shared<ContourCommandOptions>();
  auto* sub = app.add_subcommand(
      "contour",
      "The environmental contour of an (Hm0, Te) record for a return period (MHKiT's PCA, or "
      "I-FORM on a fitted joint distribution), and sea states sampled along it");
  sub->add_option("--input", o->input,
                  "A CSV (.gz accepted) with Hm0 and Te columns, found by header name");
  sub->add_option("--ndbc", o->ndbc, "An NDBC standard meteorological file (WVHT, APD/DPD)");
  sub->add_option("--hm0-column", o->hm0_column, "The Hm0 column of --input [m]")
      ->capture_default_str();
  sub->add_option("--te-column", o->te_column, "The Te column of --input [s]")
      ->capture_default_str();
  sub->add_option("--period", o->period, "--ndbc: Te from APD (zero-crossing) or DPD (peak) period")
      ->capture_default_str();
  sub->add_option("--gamma", o->gamma, "--ndbc: the spectral shape of the period conversion")
      ->capture_default_str();
  sub->add_option("--max-hm0", o->max_hm0,
                  "Rows with Hm0 at or above it are dropped [m] (MHKiT's test keeps Hm0 < 20)")
      ->capture_default_str();
  sub->add_option("--return-period", o->contour.return_period_years, "Return period [years]")
      ->capture_default_str();
  sub->add_option("--sea-state-duration", o->contour.sea_state_s,
                  "The duration one record row stands for [s]")
      ->capture_default_str();
  sub->add_option("--method", o->method, "pca (MHKiT's PCA contour) or iform (Rosenblatt I-FORM)")
      ->capture_default_str();
  sub->add_option("--points", o->contour.points, "Contour points")->capture_default_str();
  sub->add_option("--bin-size", o->contour.bin_size, "PCA: points per bin")->capture_default_str();
  sub->add_option("--samples", o->samples,
                  "Sea states sampled evenly along the contour (written to --out)");
  sub->add_option("--out", o->out, "CSV hm0_m,te_s of the samples (or of the contour)");
  sub->add_option("--plot", o->plot, "The record, the contour and the samples (.png or .svg)");
  sub->add_flag("--json", o->json, "Print the contour (hm0_m, te_s) and its parameters as JSON");
  sub->callback([o] { run_contour(*o); });
}

}  // namespace wavebuoy::cli
