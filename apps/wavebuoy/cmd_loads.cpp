// `wavebuoy loads`: fatigue of load series (docs/guide/loads.md). The series mode
// (`--series FILE --column NAME`): rainflow counts, MHKiT's damage-equivalent load and, given an
// S-N constant, Miner's damage. The site mode (`--ndbc`) is added beside it in its own option
// group (docs/guide/survival.md) and dispatched by add_loads_command's callback.
#include "cmd_loads.hpp"
#include "cmd_survival.hpp"

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "commands.hpp"
#include "stats_input.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/files.hpp"
#include "wavebuoy/stats/fatigue.hpp"

namespace wavebuoy::cli {

LoadsSeriesResult loads_of_series(const LoadsSeriesOptions& o) {
  if (std::isnan(o.m)) {
    throw ConfigError(SourceLocation{"--m"}, "", "the S-N slope m is required with --series");
  }
  if (!std::isfinite(o.data_length_s)) {
    throw ConfigError(SourceLocation{"--data-length"}, "",
                      "the length of the record in seconds is required with --series");
  }
  const std::vector<double> x = read_series_column(o.series, o.column, "--series");
  LoadsSeriesResult r;
  r.samples = x.size();
  r.del = stats::damage_equivalent_load(x, o.m, o.bins, o.data_length_s, o.equivalent_frequency_hz);
  r.cycles = stats::rainflow(x);
  for (const stats::Cycle& c : r.cycles) {
    r.cycle_count += c.count;
    r.max_range = std::max(r.max_range, c.range);
  }
  if (std::isfinite(o.sn_k)) r.miner = stats::miner_damage(r.cycles, o.m, o.sn_k);
  return r;
}

nlohmann::json loads_series_json(const LoadsSeriesOptions& o, const LoadsSeriesResult& r) {
  nlohmann::json j;
  j["command"] = "loads";
  j["mode"] = "series";
  j["series"] = o.series;
  j["column"] = o.column;
  j["samples"] = r.samples;
  j["m"] = o.m;
  j["bins"] = o.bins;
  j["data_length_s"] = o.data_length_s;
  j["equivalent_frequency_hz"] = o.equivalent_frequency_hz;
  j["del"] = r.del;
  j["cycles"] = r.cycle_count;
  j["max_range"] = r.max_range;
  j["rainflow"] =
      "ASTM E1049 four-point, residue repeated (fatpack, MHKiT); DEL with 256 load "
      "classes";
  if (std::isfinite(o.sn_k)) {
    j["sn_k"] = o.sn_k;
    j["miner_damage"] = r.miner;
  }
  return j;
}

void add_loads_series_options(CLI::Option_group& g, LoadsSeriesOptions& o) {
  g.add_option("--series", o.series,
               "A CSV time series with a header (simulate --timeseries writes one; .gz accepted)");
  g.add_option("--column", o.column, "The load column of --series (e.g. tension)");
  g.add_option("--m", o.m, "The S-N slope m (DEL = (sum N_i S_i^m / (f_eq T))^(1/m))");
  g.add_option("--bins", o.bins, "Range bins of the rainflow histogram (MHKiT's bin_num)")
      ->capture_default_str();
  g.add_option("--data-length", o.data_length_s, "The length T of the record [s]");
  g.add_option("--equivalent-frequency", o.equivalent_frequency_hz,
               "The DEL's equivalent frequency f_eq [Hz] (MHKiT: 1)")
      ->capture_default_str();
  g.add_option("--sn-k", o.sn_k,
               "The S-N constant k of N(S) = k S^-m (units of the column^m): adds Miner's damage");
}

namespace {

void run_loads(const LoadsSeriesOptions& o, bool json) {
  if (o.series.empty()) {
    throw ConfigError(SourceLocation{"wavebuoy loads"}, "",
                      "give --series FILE --column NAME --m M --data-length S");
  }
  if (o.column.empty()) {
    throw ConfigError(SourceLocation{"--column"}, "", "the load column of --series is required");
  }
  const LoadsSeriesResult r = loads_of_series(o);
  if (json) {
    std::cout << loads_series_json(o, r).dump(2) << '\n';
    return;
  }
  std::cout << fmt::format(
      "wavebuoy loads: {} column {} ({} samples, {:g} s)\n"
      "  rainflow: {:g} cycles (ASTM E1049 four-point, residue repeated as fatpack), largest "
      "range {:.6g}\n"
      "  DEL (m = {:g}, {} bins, f_eq = {:g} Hz): {:.6g}\n",
      o.series, o.column, r.samples, o.data_length_s, r.cycle_count, r.max_range, o.m, o.bins,
      o.equivalent_frequency_hz, r.del);
  if (std::isfinite(o.sn_k)) {
    std::cout << fmt::format("  Miner damage (N(S) = {:g} S^-{:g}): {:.6g}\n", o.sn_k, o.m,
                             r.miner);
  }
}

}  // namespace

void add_loads_command(CLI::App& app) {
  auto o = std::make_shared<LoadsSeriesOptions>();
  auto json = std::make_shared<bool>(false);
  auto* sub = app.add_subcommand(
      "loads",
      "Fatigue loads: rainflow counts, damage-equivalent load (MHKiT's) and Miner's sum "
      "of a load series");
  auto* series = sub->add_option_group("series", "One load series (a CSV column)");
  add_loads_series_options(*series, *o);
  sub->add_flag("--json", *json, "Print the result as JSON on stdout");
  // The site mode (--ndbc, cmd_survival.cpp).
  auto site = add_loads_site_options(*sub);
  sub->callback([o, json, site] {
    if (loads_site_given(*site)) {
      run_loads_site(*site, *o, *json);
    } else {
      run_loads(*o, *json);
    }
  });
}

}  // namespace wavebuoy::cli
