// The site mode of `wavebuoy loads` (`--ndbc`, docs/guide/survival.md), which cmd_loads.cpp adds
// beside its series mode and dispatches to.
#pragma once

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

#include "cli_common.hpp"
#include "cmd_loads.hpp"
#include "wavebuoy/study/survival.hpp"

namespace wavebuoy::cli {

struct LoadsSiteOptions {
  ConfigOptions config;
  std::string ndbc, period = "apd";
  SiteLoadsOptions run;
  std::string sn_reference, sn_reference_torque;
  std::string out = "site-loads";
  bool json = false;
  std::string report;
};

// The site options (and the configuration's) on `loads`.
std::shared_ptr<LoadsSiteOptions> add_loads_site_options(CLI::App& loads);
[[nodiscard]] bool loads_site_given(const LoadsSiteOptions& o);
// The site study, with the series mode's --m, --bins and --sn-k (the chain's K).
void run_loads_site(const LoadsSiteOptions& site, const LoadsSeriesOptions& series, bool json);

// The runs mode of `wavebuoy extremes` (`--config FILE --seeds N --duration S`): N seeds of the
// configuration's irregular sea, each S seconds, the five responses' short-term extremes over S
// (extremes_from_runs, docs/model.md §19.4).
struct ExtremesRunsOptions {
  ConfigOptions config;
  int seeds = 0;  // 0: not given
  unsigned threads = 0;
};
std::shared_ptr<ExtremesRunsOptions> add_extremes_runs_options(CLI::App& extremes);
[[nodiscard]] bool extremes_runs_given(const ExtremesRunsOptions& o);
void run_extremes_runs(const ExtremesRunsOptions& o, const std::string& method, double duration,
                       double block, double quantile, bool json);

}  // namespace wavebuoy::cli
