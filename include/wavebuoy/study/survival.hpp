// Loads and survival (docs/model.md §19.4-19.6): the short-term extremes of a run's responses
// (chain tension, shaft speed and torque, buoy excursion and speed) over seeds of long irregular
// runs, the long-term extreme at a site by the environmental-contour or the full-sea-state method
// (`wavebuoy survival`), and the site's fatigue: lifetime damage-equivalent loads and Miner's sum
// of the chain tension and the shaft torque over the scatter diagram (`wavebuoy loads --ndbc`).
// The statistics are the stats library's (it knows no model); the runs go through run_sweep
// (threads, MPI ranks, journal and resume, the same bytes for any thread or rank count).
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/run/responses.hpp"
#include "wavebuoy/sea/ndbc.hpp"
#include "wavebuoy/stats/extremes.hpp"
#include "wavebuoy/study/sweep.hpp"

namespace wavebuoy {

// ---- §19.4 responses from runs ----

// How one run's series becomes a short-term extreme.
struct ShortTermOptions {
  // The stats library's method: peaks_weibull, peaks_weibull_tail_fit (default),
  // peaks_over_threshold, block_maxima_gev, block_maxima_gumbel.
  std::string method = "peaks_weibull_tail_fit";
  double short_term_s = 10800.0;  // the period whose maximum is sought [s]
  double block_s = 600.0;         // block maxima: the block [s]
  // 0: the most probable maximum; in (0, 1): that quantile of the short-term extreme distribution.
  double quantile = 0.0;
};
// ConfigError (naming `label`'s options) for an unknown method, a period or block <= 0, a quantile
// outside [0, 1).
void check_short_term_options(const ShortTermOptions& options, std::string_view label = "extremes");

// The short-term extreme of one response of one run: the stats library's distribution of the
// maximum over options.short_term_s, fitted to x - mean(x) (the peaks methods count the peaks
// between zero up-crossings: a tension never crosses 0, its fluctuation does) and shifted back.
struct ResponseExtreme {
  double maximum = 0.0;                     // the largest value of the series
  double mpm = 0.0;                         // most probable maximum over short_term_s
  double value = 0.0;                       // the design value: mpm, or the quantile of the options
  stats::ExtremeDistribution distribution;  // of the response (the fluctuation's, shifted)
};
// The distribution of y + by when d is that of y: its location (and a threshold) moved by `by`.
stats::ExtremeDistribution shifted(stats::ExtremeDistribution d, double by);
// A distribution as numbers (its parameters in the stats library's order, zero-padded to 7: how a
// run's row keeps it) and back.
std::vector<double> extreme_values(const stats::ExtremeDistribution& d);
stats::ExtremeDistribution extreme_from_values(stats::ExtremeMethod method,
                                               std::span<const double> values);

ResponseExtreme response_extreme(const std::vector<double>& t, const std::vector<double>& x,
                                 const ShortTermOptions& options);

// `wavebuoy extremes --config`: `seeds` runs of the configuration's irregular sea (wave.seed + 0,
// 1, ...), each `duration` seconds, their responses' short-term extremes.
struct RunExtremesOptions {
  int seeds = 10;
  double duration = 10800.0;
  ShortTermOptions extreme;
  unsigned threads = 0;  // 0 = all cores
};
struct RunExtremes {
  std::array<std::vector<ResponseExtreme>, kResponses> per_seed;
  // Over the seeds: the mean design value, its sample standard deviation, the largest maximum.
  std::array<double, kResponses> value{}, spread{}, maximum{};
};
RunExtremes extremes_from_runs(const Config& config, const RunExtremesOptions& options);
nlohmann::json run_extremes_json(const RunExtremes& r, const RunExtremesOptions& options);

// ---- §19.5 long-term extremes ----

enum class SurvivalMethod { contour, full_sea_state };
SurvivalMethod parse_survival_method(std::string_view name);  // "contour", "full-sea-state"
const char* survival_method_name(SurvivalMethod m);

struct SurvivalOptions {
  SurvivalMethod method = SurvivalMethod::contour;
  double return_period_years = 50.0;
  double sea_state_duration_s = 3600.0;  // the contour's sea state; the short-term period
  int points = 20;                       // contour: sea states sampled along it
  int seeds = 10;                        // realisations per sea state
  double duration = 10800.0;             // [s] per run
  ShortTermOptions extreme;              // its short_term_s is replaced by sea_state_duration_s
  unsigned threads = 0;
  // The per-run CSV (journal runs_out + ".partial", manifest runs_out + ".json"), as a sweep's.
  std::string runs_out;
  bool resume = false;
  std::function<bool(std::size_t, std::size_t, std::size_t)> progress;
  SweepTransport* transport = nullptr;
};
void check_survival_options(const SurvivalOptions& options);

// One sea state of the study: a contour point (contour method) or an occupied scatter bin
// (full-sea-state method, `weight` its frequency).
struct SurvivalPoint {
  double hm0 = 0.0, te = 0.0, weight = 0.0;
  // Per response, over the seeds: the mean design value, its standard deviation, the largest
  // maximum seen.
  std::array<double, kResponses> value{}, spread{}, maximum{};
};

struct SurvivalResult {
  bool root = true;  // false on the other ranks
  SurvivalMethod method = SurvivalMethod::contour;
  SurvivalOptions options;
  std::vector<double> contour_hm0, contour_te;  // the whole contour (contour method)
  std::vector<SurvivalPoint> points;
  // Per response: the design value (contour: the largest point's; full sea state: the level
  // exceeded once in the return period) and the sea state that gives it (contour: its point;
  // full sea state: the bin contributing most to the exceedance at the design value).
  std::array<double, kResponses> design{};
  std::array<std::size_t, kResponses> design_point{};
  std::size_t runs = 0, computed = 0;
  double wall_s = 0.0;
  unsigned threads = 0;
};

// The site's sea states as `aep` reads them (read_stdmet, Te by site_scatter_options).
SiteSeaStates read_site_sea_states(const std::string& ndbc_path, const Config& design,
                                   PeriodSource period, const std::string& label = "--ndbc");

// The contour method over a site's record: the stats library's PCA contour of (hm0, te) for the
// return period and sea-state duration, options.points sampled along it, each run with the seeds.
// The full-sea-state method: every occupied bin of `site` (weight = frequency).
SurvivalResult run_survival(const Config& design, const SiteSeaStates& record,
                            const ScatterTable& site, const SurvivalOptions& options);
// The contour method on a given contour (a CSV with hm0 and te columns: `--contour FILE.csv`).
SurvivalResult run_survival_on_contour(const Config& design, const std::vector<double>& hm0,
                                       const std::vector<double>& te,
                                       const SurvivalOptions& options);
nlohmann::json survival_json(const SurvivalResult& r);

// ---- §19.6 site fatigue ----

// An S-N curve N(S) = K S^-m: K given, or a reference point (S, N) on it (K = N S^m).
struct SnCurve {
  double k = 0.0;
  double s = 0.0, n = 0.0;
  [[nodiscard]] double constant(double m) const;  // K (0: none given)
};

struct SiteLoadsOptions {
  double m = 4.0;            // Wöhler (S-N) slope
  double life_years = 20.0;  // design life
  int bins = 100;            // rainflow range bins of the DEL (MHKiT's default)
  // The S-N curves N(S) = K S^-m of the chain (S in N) and of the shaft (S in N m); none given:
  // no Miner damage.
  SnCurve sn_tension, sn_torque;
  int seeds = 1;
  double duration = 1200.0;  // [s] per run
  unsigned threads = 0;
  std::string runs_out;
  bool resume = false;
  std::function<bool(std::size_t, std::size_t, std::size_t)> progress;
  SweepTransport* transport = nullptr;
};
void check_site_loads_options(const SiteLoadsOptions& options);

struct SiteLoadsResult {
  bool root = true;
  SiteLoadsOptions options;
  ScatterTable site;
  // Per occupied bin (hs-major order of the table): centre, frequency, the 1 Hz DEL of the chain
  // tension [N] and of the shaft torque [N m] (seeds combined: (mean DEL_s^m)^(1/m)).
  std::vector<double> hm0, te, weight, del_tension, del_torque;
  double lifetime_del_tension = 0.0, lifetime_del_torque = 0.0;  // (sum f DEL^m / sum f)^(1/m)
  double damage_tension = 0.0, damage_torque = 0.0;              // Miner: f_eq T_life DEL^m / K
  double sn_k_tension = 0.0, sn_k_torque = 0.0;                  // K of each (0: none given)
  std::size_t runs = 0, computed = 0;
  double wall_s = 0.0;
  unsigned threads = 0;
};
SiteLoadsResult run_site_loads(const Config& design, const ScatterTable& site,
                               const SiteLoadsOptions& options);
nlohmann::json site_loads_json(const SiteLoadsResult& r);

}  // namespace wavebuoy
