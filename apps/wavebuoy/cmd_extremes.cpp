// `wavebuoy extremes --series FILE --column NAME`: the short-term extreme distribution of a
// response series (docs/guide/loads.md, docs/model.md §19.2), MHKiT's five methods.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "cmd_survival.hpp"
#include "commands.hpp"
#include "stats_input.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/stats/extremes.hpp"

namespace wavebuoy::cli {

namespace {

struct ExtremesOptions {
  std::string series, column, time_column = "t", method;
  double block = 0.0, duration = std::numeric_limits<double>::quiet_NaN();
  double threshold = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> at;
  double quantile = 0.5;
  std::string center = "none";
  bool json = false;
};

std::string convention(stats::ExtremeMethod m) {
  switch (m) {
    case stats::ExtremeMethod::peaks_weibull:
    case stats::ExtremeMethod::peaks_weibull_tail_fit:
      return "peaks: scipy.stats.exponweib(a=1, c, loc=0, scale), F(x) = 1 - exp(-(x/scale)^c); "
             "short-term cdf F^n_short_term";
    case stats::ExtremeMethod::peaks_over_threshold:
      return "peaks above threshold: scipy.stats.genpareto(c, loc=0, scale) of the excesses, "
             "F(x) = 1 - (n_over_threshold/n_peaks)(1 + c (x - threshold)/scale)^(-1/c); "
             "short-term cdf F^n_short_term (0 below the threshold)";
    case stats::ExtremeMethod::block_maxima_gev:
      return "block maximum: scipy.stats.genextreme(c, loc, scale), c = -xi, F(x) = exp(-(1 - c "
             "(x - loc)/scale)^(1/c)); short-term cdf F^blocks_short_term";
    case stats::ExtremeMethod::block_maxima_gumbel:
      return "block maximum: scipy.stats.gumbel_r(loc, scale), F(x) = exp(-exp(-(x - "
             "loc)/scale)); short-term cdf F^blocks_short_term";
  }
  return "";
}

void run_extremes(const ExtremesOptions& o) {
  if (o.series.empty()) throw ConfigError(SourceLocation{"--series"}, "", "a series is required");
  if (o.column.empty()) throw ConfigError(SourceLocation{"--column"}, "", "a column is required");
  if (!std::isfinite(o.duration) || !(o.duration > 0.0)) {
    throw ConfigError(SourceLocation{"--duration"}, "",
                      "the short-term period in seconds is required (e.g. 10800 for 3 hours)");
  }
  if (!(o.quantile > 0.0 && o.quantile < 1.0)) {
    throw ConfigError(SourceLocation{fmt::format("--quantile {}", o.quantile)}, "",
                      "the quantile must lie in (0, 1)");
  }
  const stats::ExtremeMethod method = stats::parse_extreme_method(o.method);
  if (o.center != "none" && o.center != "mean") {
    throw ConfigError(SourceLocation{"--center " + o.center}, "", "expected none or mean");
  }
  Series s = read_series(o.series, o.column, o.time_column, "--series");
  // --center mean: the statistics of x - mean(x) (MHKiT's peaks methods want a zero-centred
  // response: a chain tension is not), reported back in the series' own values
  double offset = 0.0;
  if (o.center == "mean") {
    for (const double v : s.x) offset += v;
    offset /= static_cast<double>(s.x.size());
    for (double& v : s.x) v -= offset;
  }
  const stats::ExtremeDistribution d =
      stats::short_term_extreme(s.t, s.x, method, o.duration, o.block, o.threshold - offset);
  const double mpm = d.most_probable_maximum() + offset;
  const double qv = d.ppf(o.quantile) + offset;
  if (o.json) {
    nlohmann::json j;
    j["command"] = "extremes";
    j["series"] = o.series;
    j["column"] = o.column;
    j["time_column"] = o.time_column;
    j["samples"] = s.x.size();
    j["method"] = std::string(stats::method_name(method));
    j["duration_s"] = o.duration;
    nlohmann::json p = nlohmann::json::object();
    for (const auto& [k, v] : d.parameters) p[k] = v;
    j["parameters"] = p;
    j["parameter_convention"] = convention(method);
    j["center"] = o.center;
    j["offset"] = offset;  // the parameters are those of the series less this
    j["most_probable_maximum"] = mpm;
    j["quantile"] = {{"q", o.quantile}, {"value", qv}};
    nlohmann::json at = nlohmann::json::array();
    for (const double x : o.at) at.push_back({{"x", x}, {"cdf", d.cdf(x - offset)}});
    j["cdf_at"] = at;
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::string text = fmt::format(
      "wavebuoy extremes: {} column {} ({} samples, {:g} s), method {}\n  the largest value in "
      "{:g} s:\n",
      o.series, o.column, s.x.size(), s.t.back() - s.t.front(), stats::method_name(method),
      o.duration);
  for (const auto& [k, v] : d.parameters) text += fmt::format("  {:<18} {:.8g}\n", k, v);
  text += fmt::format("  convention: {}\n", convention(method));
  if (o.center == "mean") {
    text +=
        fmt::format("  (the parameters are those of the series less its mean {:.8g})\n", offset);
  }
  text +=
      fmt::format("  most probable maximum {:.6g}\n  quantile {:g}: {:.6g}\n", mpm, o.quantile, qv);
  for (const double x : o.at) {
    text += fmt::format("  cdf({:g}) = {:.8g}\n", x, d.cdf(x - offset));
  }
  std::cout << text;
}

}  // namespace

void add_extremes_command(CLI::App& app) {
  auto o = std::make_shared<ExtremesOptions>();
  auto* sub = app.add_subcommand(
      "extremes",
      "The short-term extreme distribution of a response series (MHKiT's methods): most probable "
      "maximum, a quantile, the cdf at given values");
  sub->add_option("--series", o->series,
                  "A CSV time series with a header (simulate --timeseries writes one; .gz "
                  "accepted)");
  sub->add_option("--column", o->column, "The response column (e.g. tension)");
  sub->add_option("--time-column", o->time_column, "The time column [s]")->capture_default_str();
  sub->add_option("--method", o->method,
                  "peaks_weibull, peaks_weibull_tail_fit, peaks_over_threshold, block_maxima_gev "
                  "or block_maxima_gumbel (runs mode: default peaks_weibull_tail_fit)");
  sub->add_option("--duration", o->duration,
                  "The short-term period [s] (a sea state: 10800); runs mode: also each run's "
                  "length");
  sub->add_option("--block", o->block,
                  "Block length of the block-maxima methods [s] (default: --duration, as MHKiT)");
  sub->add_option("--threshold", o->threshold,
                  "peaks_over_threshold: the threshold (default: mean + 1.4 std of the peaks)");
  sub->add_option("--at", o->at, "Values at which to give the cdf")->delimiter(',');
  sub->add_option("--quantile", o->quantile, "The quantile to report")->capture_default_str();
  sub->add_option("--center", o->center,
                  "none (as MHKiT: the series is a zero-centred response) or mean (the statistics "
                  "of the series less its mean, reported in its own values: a chain tension)")
      ->capture_default_str();
  sub->add_flag("--json", o->json, "Print the result as JSON on stdout");
  // The runs mode (--config / --seeds, cmd_survival.cpp).
  auto runs = add_extremes_runs_options(*sub);
  sub->callback([o, runs] {
    if (extremes_runs_given(*runs)) {
      if (!o->series.empty()) {
        throw ConfigError(SourceLocation{"--series"}, "",
                          "give --series or --config/--seeds, not both");
      }
      run_extremes_runs(*runs, o->method, o->duration, o->block, o->quantile, o->json);
    } else {
      if (o->method.empty())
        throw ConfigError(SourceLocation{"--method"}, "", "a method is required");
      run_extremes(*o);
    }
  });
}

}  // namespace wavebuoy::cli
