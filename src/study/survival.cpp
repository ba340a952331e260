// Loads and survival (docs/model.md §19.4-19.6): runs through run_sweep's custom cases, their
// responses reduced by the stats library.
#include "wavebuoy/study/survival.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/stats/contour.hpp"
#include "wavebuoy/stats/extremes.hpp"
#include "wavebuoy/stats/fatigue.hpp"
#include "wavebuoy/study/engine.hpp"
#include "wavebuoy/study/matrix.hpp"
#include "wavebuoy/study/site.hpp"
#include "wavebuoy/version.hpp"

namespace wavebuoy {

namespace {

std::pair<double, double> mean_sd(const std::vector<double>& v) {
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return {mean, v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0};
}

// The parameters of each method's distribution, in the stats library's order (extremes.hpp).
const std::vector<std::string>& parameter_names(stats::ExtremeMethod m) {
  static const std::vector<std::string> peaks = {"c", "loc", "scale", "n_peaks", "n_short_term"};
  static const std::vector<std::string> pot = {
      "c", "loc", "scale", "threshold", "n_peaks", "n_over_threshold", "n_short_term"};
  static const std::vector<std::string> gev = {"c",        "loc",     "scale",
                                               "n_blocks", "block_s", "blocks_short_term"};
  static const std::vector<std::string> gumbel = {"loc", "scale", "n_blocks", "block_s",
                                                  "blocks_short_term"};
  switch (m) {
    case stats::ExtremeMethod::peaks_weibull:
    case stats::ExtremeMethod::peaks_weibull_tail_fit:
      return peaks;
    case stats::ExtremeMethod::peaks_over_threshold:
      return pot;
    case stats::ExtremeMethod::block_maxima_gev:
      return gev;
    case stats::ExtremeMethod::block_maxima_gumbel:
      return gumbel;
  }
  return peaks;
}
constexpr std::size_t kMaxParameters = 7;

}  // namespace

double SnCurve::constant(double m) const {
  if (k > 0.0) return k;
  return s > 0.0 && n > 0.0 ? n * std::pow(s, m) : 0.0;
}

stats::ExtremeDistribution shifted(stats::ExtremeDistribution d, double by) {
  // The threshold of peaks over it (its excesses' loc stays 0), else the location.
  const char* moved = d.method == stats::ExtremeMethod::peaks_over_threshold ? "threshold" : "loc";
  for (auto& [name, value] : d.parameters) {
    if (name == moved) value += by;
  }
  return d;
}

stats::ExtremeDistribution extreme_from_values(stats::ExtremeMethod method,
                                               std::span<const double> values) {
  stats::ExtremeDistribution d;
  d.method = method;
  const auto& names = parameter_names(method);
  for (std::size_t k = 0; k < names.size(); ++k) d.parameters.emplace_back(names[k], values[k]);
  return d;
}

std::vector<double> extreme_values(const stats::ExtremeDistribution& d) {
  std::vector<double> v(kMaxParameters, 0.0);
  const auto& names = parameter_names(d.method);
  for (std::size_t k = 0; k < names.size(); ++k) v[k] = d.parameter(names[k]);
  return v;
}

namespace {

// The stats library's distribution of the maximum of x - mean(x) over the short-term period,
// shifted back by the mean.
stats::ExtremeDistribution fluctuation_extreme(const std::vector<double>& t,
                                               const std::vector<double>& x, double mean,
                                               const ShortTermOptions& o) {
  std::vector<double> y(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) y[i] = x[i] - mean;
  return shifted(stats::short_term_extreme(t, y, stats::parse_extreme_method(o.method),
                                           o.short_term_s, o.block_s),
                 mean);
}

}  // namespace

void check_short_term_options(const ShortTermOptions& o, std::string_view label) {
  const SourceLocation where{std::string(label)};
  try {
    (void)stats::parse_extreme_method(o.method);
  } catch (const ConfigError& e) {
    throw ConfigError(where, "method", e.message());
  }
  if (!(o.short_term_s > 0.0) || !std::isfinite(o.short_term_s)) {
    throw ConfigError(where, "", "the short-term period must be > 0 s");
  }
  if (!(o.block_s > 0.0) || !std::isfinite(o.block_s)) {
    throw ConfigError(where, "", "the block must be > 0 s");
  }
  if (!(o.quantile >= 0.0 && o.quantile < 1.0)) {
    throw ConfigError(where, "",
                      fmt::format("the quantile must be in [0, 1) (0: the most probable "
                                  "maximum), not {}",
                                  o.quantile));
  }
}

ResponseExtreme response_extreme(const std::vector<double>& t, const std::vector<double>& x,
                                 const ShortTermOptions& o) {
  if (x.size() < 2 || t.size() != x.size()) {
    throw NumericalError(t.empty() ? 0.0 : t.back(), "a response series needs two samples");
  }
  ResponseExtreme r;
  r.maximum = *std::max_element(x.begin(), x.end());
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  r.distribution = fluctuation_extreme(t, x, mean, o);
  r.mpm = r.distribution.most_probable_maximum();
  r.value = o.quantile > 0.0 ? r.distribution.ppf(o.quantile) : r.mpm;
  if (!std::isfinite(r.mpm) || !std::isfinite(r.value)) {
    throw NumericalError(t.back(),
                         fmt::format("the {} fit of a response gave no finite extreme", o.method));
  }
  return r;
}

RunExtremes extremes_from_runs(const Config& config, const RunExtremesOptions& o) {
  if (o.seeds < 1) throw ConfigError(SourceLocation{"extremes"}, "", "--seeds must be >= 1");
  if (!(o.duration > 0.0))
    throw ConfigError(SourceLocation{"extremes"}, "", "--duration must be > 0");
  check_short_term_options(o.extreme);
  if (config.wave.type == WaveType::regular) {
    throw ConfigError(SourceLocation{"extremes"}, "wave.type",
                      "the extremes of runs need an irregular sea (wave.type jonswap, pm, "
                      "spectrum or record)");
  }
  std::vector<Config> cases;
  for (int s = 0; s < o.seeds; ++s) {
    Config c = config;
    c.wave.seed = config.wave.seed + s;
    c.sim.duration = o.duration;
    if (c.sim.average_end > o.duration) c.sim.average_end = 0.0;
    validate(c);
    cases.push_back(c);
  }
  RunExtremes r;
  for (auto& v : r.per_seed) v.resize(cases.size());
  parallel_for(cases.size(), o.threads, [&](std::size_t s) {
    const ResponseSeries rs = run_responses(cases[s]);
    for (std::size_t k = 0; k < kResponses; ++k) {
      r.per_seed[k][s] = response_extreme(rs.t, rs.x[k], o.extreme);
    }
  });
  for (std::size_t k = 0; k < kResponses; ++k) {
    std::vector<double> v;
    r.maximum[k] = -std::numeric_limits<double>::infinity();
    for (const auto& e : r.per_seed[k]) {
      v.push_back(e.value);
      r.maximum[k] = std::max(r.maximum[k], e.maximum);
    }
    std::tie(r.value[k], r.spread[k]) = mean_sd(v);
  }
  return r;
}

nlohmann::json run_extremes_json(const RunExtremes& r, const RunExtremesOptions& o) {
  nlohmann::json responses = nlohmann::json::object();
  for (std::size_t k = 0; k < kResponses; ++k) {
    nlohmann::json seeds = nlohmann::json::array();
    for (const auto& e : r.per_seed[k]) {
      seeds.push_back({{"maximum", e.maximum}, {"mpm", e.mpm}, {"value", e.value}});
    }
    responses[std::string(response_name(all_responses[k]))] = {{"value", r.value[k]},
                                                               {"spread", r.spread[k]},
                                                               {"maximum", r.maximum[k]},
                                                               {"seeds", seeds}};
  }
  return {{"version", version_string},
          {"method", o.extreme.method},
          {"short_term_s", o.extreme.short_term_s},
          {"quantile", o.extreme.quantile},
          {"block_s", o.extreme.block_s},
          {"seeds", o.seeds},
          {"duration_s", o.duration},
          {"responses", responses}};
}

// ---- §19.5 ----

SurvivalMethod parse_survival_method(std::string_view name) {
  if (name == "contour") return SurvivalMethod::contour;
  if (name == "full-sea-state" || name == "full_sea_state") return SurvivalMethod::full_sea_state;
  throw ConfigError(SourceLocation{"--method"}, "",
                    fmt::format("unknown survival method '{}' (contour, full-sea-state)", name));
}

const char* survival_method_name(SurvivalMethod m) {
  return m == SurvivalMethod::contour ? "contour" : "full-sea-state";
}

void check_survival_options(const SurvivalOptions& o) {
  const SourceLocation where{"survival"};
  if (!(o.return_period_years > 0.0) || !std::isfinite(o.return_period_years)) {
    throw ConfigError(where, "", "--return-period must be > 0 years");
  }
  if (!(o.sea_state_duration_s > 0.0) || !std::isfinite(o.sea_state_duration_s)) {
    throw ConfigError(where, "", "--sea-state-duration must be > 0 s");
  }
  if (o.sea_state_duration_s >= o.return_period_years * kHoursPerYear * 3600.0) {
    throw ConfigError(where, "", "the sea-state duration must be shorter than the return period");
  }
  if (o.points < 1) throw ConfigError(where, "", "--points must be >= 1");
  if (o.seeds < 1) throw ConfigError(where, "", "--seeds must be >= 1");
  if (!(o.duration > 0.0) || !std::isfinite(o.duration)) {
    throw ConfigError(where, "", "--duration must be > 0 s");
  }
  ShortTermOptions e = o.extreme;
  e.short_term_s = o.sea_state_duration_s;
  check_short_term_options(e, "survival");
}

SiteSeaStates read_site_sea_states(const std::string& ndbc_path, const Config& design,
                                   PeriodSource period, const std::string& label) {
  return site_sea_states(read_stdmet(ndbc_path, label), site_scatter_options(design, period));
}

namespace {

// The per-run study of a list of sea states x seeds through run_sweep's custom cases: row
// (point, seed) -> `columns` computed by `reduce` from the run's responses.
struct SeaStateRuns {
  std::vector<double> hm0, te;
  int seeds = 1;
  double duration = 0.0;
  std::vector<std::string> columns;
  std::function<std::vector<double>(const ResponseSeries&)> reduce;
  std::string identity;
};

SweepReport run_sea_states(
    const Config& design, const SeaStateRuns& s, unsigned threads, const std::string& out,
    bool resume, const std::function<bool(std::size_t, std::size_t, std::size_t)>& progress,
    SweepTransport* transport, const char* what) {
  check_matrix_sea(design, {});
  if (design.pto.type != PtoKind::chain) {
    throw ConfigError(SourceLocation{what}, "pto.type",
                      "the loads of the chain drive need pto.type = chain");
  }
  std::vector<Config> cases;
  for (std::size_t k = 0; k < s.hm0.size(); ++k) {
    const Config c = sea_state_config(design, s.hm0[k], s.te[k], design.wave.seed, s.duration);
    try {
      validate(c);
    } catch (const ConfigError& e) {
      throw ConfigError(SourceLocation{fmt::format("{} sea state Hm0 = {} m, Te = {} s", what,
                                                   s.hm0[k], s.te[k])},
                        e.key(), e.message());
    }
    cases.push_back(c);
  }
  Grid grid;
  std::vector<double> idx(s.hm0.size()), seeds;
  std::iota(idx.begin(), idx.end(), 0.0);
  for (int k = 0; k < s.seeds; ++k) seeds.push_back(k);
  grid.axes.push_back({"point", idx, "point"});
  grid.axes.push_back({"seed", seeds, "seed"});
  CaseEvaluator ev;
  ev.columns = s.columns;
  ev.identity = s.identity;
  for (std::size_t k = 0; k < s.hm0.size(); ++k) {
    ev.identity += fmt::format("\n{},{}", s.hm0[k], s.te[k]);
  }
  ev.evaluate = [&](const std::vector<double>& x) {
    Config c = cases[static_cast<std::size_t>(x[0])];
    c.wave.seed = design.wave.seed + x[1];
    return s.reduce(run_responses(c));
  };
  SweepOptions so;
  so.evaluator = &ev;
  so.threads = threads;
  so.out = out;
  so.resume = resume;
  so.progress = progress;
  so.transport = transport;
  const Config base =
      sea_state_config(design, s.hm0.front(), s.te.front(), design.wave.seed, s.duration);
  SweepReport r = run_sweep(base, grid, so);
  if (r.root && r.interrupted) {
    throw Interrupted(
        fmt::format("the {} study was interrupted: run it again with --resume", what));
  }
  return r;
}

// Per response: the run's maximum, most probable maximum, design value, then the distribution's
// parameters (extreme_values).
constexpr std::size_t kPerResponse = 3 + kMaxParameters;

std::vector<std::string> extreme_columns() {
  std::vector<std::string> c;
  for (Response r : all_responses) {
    for (const char* part : {"max", "mpm", "value"}) {
      c.push_back(fmt::format("{}_{}", response_name(r), part));
    }
    for (std::size_t k = 0; k < kMaxParameters; ++k) {
      c.push_back(fmt::format("{}_p{}", response_name(r), k));
    }
  }
  return c;
}

SurvivalResult survival_from_points(const Config& design, const std::vector<double>& hm0,
                                    const std::vector<double>& te,
                                    const std::vector<double>& weight,
                                    const SurvivalOptions& o_in) {
  check_survival_options(o_in);
  SurvivalOptions o = o_in;
  o.extreme.short_term_s = o.sea_state_duration_s;
  SeaStateRuns s;
  s.hm0 = hm0;
  s.te = te;
  s.seeds = o.seeds;
  s.duration = o.duration;
  s.columns = extreme_columns();
  s.identity = fmt::format("survival {} {} {} {}", o.extreme.method, o.extreme.short_term_s,
                           o.extreme.block_s, o.extreme.quantile);
  const ShortTermOptions ext = o.extreme;
  s.reduce = [ext](const ResponseSeries& rs) {
    std::vector<double> v;
    for (std::size_t k = 0; k < kResponses; ++k) {
      const ResponseExtreme e = response_extreme(rs.t, rs.x[k], ext);
      v.insert(v.end(), {e.maximum, e.mpm, e.value});
      const std::vector<double> p = extreme_values(e.distribution);
      v.insert(v.end(), p.begin(), p.end());
    }
    return v;
  };
  const SweepReport sr = run_sea_states(design, s, o.threads, o.runs_out, o.resume, o.progress,
                                        o.transport, "survival");
  SurvivalResult r;
  r.root = sr.root;
  r.method = o.method;
  r.options = o;
  if (!sr.root) return r;
  r.runs = sr.cases;
  r.computed = sr.computed;
  r.wall_s = sr.wall_s;
  r.threads = sr.threads;
  const std::size_t n = static_cast<std::size_t>(o.seeds);
  const stats::ExtremeMethod method = stats::parse_extreme_method(o.extreme.method);
  // Per response, every run's distribution and its weight (full sea state: the bin's frequency
  // shared by its seeds).
  std::array<std::vector<stats::ExtremeDistribution>, kResponses> parts;
  std::vector<double> part_weight;
  for (std::size_t p = 0; p < hm0.size(); ++p) {
    SurvivalPoint pt;
    pt.hm0 = hm0[p];
    pt.te = te[p];
    pt.weight = weight[p];
    for (std::size_t sd = 0; sd < n; ++sd)
      part_weight.push_back(weight[p] / static_cast<double>(n));
    for (std::size_t k = 0; k < kResponses; ++k) {
      std::vector<double> v;
      pt.maximum[k] = -std::numeric_limits<double>::infinity();
      for (std::size_t sd = 0; sd < n; ++sd) {
        // The row: point, seed, then kPerResponse numbers per response.
        const std::span<const double> row =
            sr.table.row(p * n + sd).subspan(2 + kPerResponse * k, kPerResponse);
        pt.maximum[k] = std::max(pt.maximum[k], row[0]);
        v.push_back(row[2]);
        if (o.method == SurvivalMethod::full_sea_state) {
          parts[k].push_back(extreme_from_values(method, row.subspan(3)));
        }
      }
      std::tie(pt.value[k], pt.spread[k]) = mean_sd(v);
    }
    r.points.push_back(pt);
  }
  if (o.method == SurvivalMethod::contour) {
    for (std::size_t k = 0; k < kResponses; ++k) {
      std::size_t best = 0;
      for (std::size_t p = 1; p < r.points.size(); ++p) {
        if (r.points[p].value[k] > r.points[best].value[k]) best = p;
      }
      r.design[k] = r.points[best].value[k];
      r.design_point[k] = best;
    }
    return r;
  }
  // Full sea state: the level whose exceedance in one sea state of the mixture is
  // sea-state duration / return period; its sea state: the bin contributing most to it.
  const double p_exceed = o.sea_state_duration_s / (o.return_period_years * kHoursPerYear * 3600.0);
  for (std::size_t k = 0; k < kResponses; ++k) {
    const stats::LongTermExtreme lt = stats::long_term_extreme(parts[k], part_weight);
    r.design[k] = lt.ppf(1.0 - p_exceed);
    double top = -1.0;
    for (std::size_t p = 0; p < r.points.size(); ++p) {
      double e = 0.0;
      for (std::size_t sd = 0; sd < n; ++sd) {
        e += part_weight[p * n + sd] * (1.0 - parts[k][p * n + sd].cdf(r.design[k]));
      }
      if (e > top) {
        top = e;
        r.design_point[k] = p;
      }
    }
  }
  return r;
}

}  // namespace

SurvivalResult run_survival_on_contour(const Config& design, const std::vector<double>& hm0,
                                       const std::vector<double>& te,
                                       const SurvivalOptions& options) {
  if (hm0.size() < 2 || hm0.size() != te.size()) {
    throw ConfigError(SourceLocation{"--contour"}, "",
                      "the contour needs at least two (Hm0, Te) points");
  }
  SurvivalOptions o = options;
  o.method = SurvivalMethod::contour;
  check_survival_options(o);
  stats::Contour c;
  c.hm0_m = hm0;
  c.te_s = te;
  // The points of a contour clipped at Hm0 = 0 (docs/model.md §19.1) are calm: not run.
  std::vector<double> ph, pt;
  for (const stats::SeaState& st : stats::sample_contour(c, static_cast<std::size_t>(o.points))) {
    if (!(st.hm0_m > 0.0)) continue;
    ph.push_back(st.hm0_m);
    pt.push_back(st.te_s);
  }
  if (ph.empty()) throw ConfigError(SourceLocation{"survival"}, "", "the contour has no sea state");
  SurvivalResult r = survival_from_points(design, ph, pt, std::vector<double>(ph.size(), 0.0), o);
  r.contour_hm0 = hm0;
  r.contour_te = te;
  return r;
}

SurvivalResult run_survival(const Config& design, const SiteSeaStates& record,
                            const ScatterTable& site, const SurvivalOptions& options) {
  check_survival_options(options);
  if (options.method == SurvivalMethod::contour) {
    stats::ContourOptions co;
    co.return_period_years = options.return_period_years;
    co.sea_state_s = options.sea_state_duration_s;
    const stats::Contour c = stats::environmental_contour(record.hm0, record.te, co);
    return run_survival_on_contour(design, c.hm0_m, c.te_s, options);
  }
  std::vector<double> hm0, te, w;
  for (std::size_t i = 0; i < site.hs.size(); ++i) {
    for (std::size_t j = 0; j < site.te.size(); ++j) {
      if (site.count[i * site.te.size() + j] > 0.0) {
        hm0.push_back(site.hs[i]);
        te.push_back(site.te[j]);
        w.push_back(site.frequency(i, j));
      }
    }
  }
  if (hm0.empty()) throw ConfigError(SourceLocation{"survival"}, "", "the site has no sea state");
  return survival_from_points(design, hm0, te, w, options);
}

nlohmann::json survival_json(const SurvivalResult& r) {
  nlohmann::json pts = nlohmann::json::array();
  for (const auto& p : r.points) {
    nlohmann::json resp = nlohmann::json::object();
    for (std::size_t k = 0; k < kResponses; ++k) {
      resp[std::string(response_name(all_responses[k]))] = {
          {"value", p.value[k]}, {"spread", p.spread[k]}, {"maximum", p.maximum[k]}};
    }
    nlohmann::json jp = {{"hm0_m", p.hm0}, {"te_s", p.te}, {"responses", resp}};
    if (r.method == SurvivalMethod::full_sea_state) jp["frequency"] = p.weight;
    pts.push_back(jp);
  }
  nlohmann::json design = nlohmann::json::object();
  for (std::size_t k = 0; k < kResponses; ++k) {
    const SurvivalPoint& p = r.points.at(r.design_point[k]);
    design[std::string(response_name(all_responses[k]))] = {
        {"value", r.design[k]}, {"point", r.design_point[k]}, {"hm0_m", p.hm0}, {"te_s", p.te}};
  }
  const SurvivalOptions& o = r.options;
  return {{"version", version_string},
          {"method", survival_method_name(r.method)},
          {"return_period_years", o.return_period_years},
          {"sea_state_duration_s", o.sea_state_duration_s},
          {"seeds", o.seeds},
          {"duration_s", o.duration},
          {"extreme_method", o.extreme.method},
          {"quantile", o.extreme.quantile},
          {"block_s", o.extreme.block_s},
          {"contour", {{"hm0_m", r.contour_hm0}, {"te_s", r.contour_te}}},
          {"points", pts},
          {"design", design},
          {"runs", r.runs}};
}

// ---- §19.6 ----

void check_site_loads_options(const SiteLoadsOptions& o) {
  const SourceLocation where{"loads"};
  if (!(o.m > 0.0) || !std::isfinite(o.m)) throw ConfigError(where, "", "--m must be > 0");
  if (!(o.life_years > 0.0) || !std::isfinite(o.life_years)) {
    throw ConfigError(where, "", "--life-years must be > 0");
  }
  if (o.bins < 1) throw ConfigError(where, "", "--bins must be >= 1");
  for (const SnCurve* c : {&o.sn_tension, &o.sn_torque}) {
    if (c->k < 0.0 || !std::isfinite(c->k)) throw ConfigError(where, "", "an S-N K must be > 0");
    if (c->k == 0.0 && (c->s != 0.0 || c->n != 0.0) &&
        !(c->s > 0.0 && c->n > 0.0 && std::isfinite(c->s) && std::isfinite(c->n))) {
      throw ConfigError(where, "", "an S-N reference S,N needs S > 0 and N > 0");
    }
  }
  if (o.seeds < 1) throw ConfigError(where, "", "--seeds must be >= 1");
  if (!(o.duration > 0.0) || !std::isfinite(o.duration)) {
    throw ConfigError(where, "", "--duration must be > 0 s");
  }
}

SiteLoadsResult run_site_loads(const Config& design, const ScatterTable& site,
                               const SiteLoadsOptions& o) {
  check_site_loads_options(o);
  SeaStateRuns s;
  std::vector<double> w;
  for (std::size_t i = 0; i < site.hs.size(); ++i) {
    for (std::size_t j = 0; j < site.te.size(); ++j) {
      if (site.count[i * site.te.size() + j] > 0.0) {
        s.hm0.push_back(site.hs[i]);
        s.te.push_back(site.te[j]);
        w.push_back(site.frequency(i, j));
      }
    }
  }
  if (s.hm0.empty()) throw ConfigError(SourceLocation{"loads"}, "", "the site has no sea state");
  s.seeds = o.seeds;
  s.duration = o.duration;
  s.columns = {"del_tension_n", "del_torque_nm"};
  s.identity = fmt::format("loads {} {}", o.m, o.bins);
  const double m = o.m;
  const int bins = o.bins;
  s.reduce = [m, bins](const ResponseSeries& rs) {
    const double length = rs.t.back() - rs.t.front();
    std::vector<double> v;
    for (Response r : {Response::tension, Response::torque}) {
      v.push_back(
          stats::damage_equivalent_load(rs[r], m, static_cast<std::size_t>(bins), length, 1.0));
    }
    return v;
  };
  const SweepReport sr =
      run_sea_states(design, s, o.threads, o.runs_out, o.resume, o.progress, o.transport, "loads");
  SiteLoadsResult r;
  r.root = sr.root;
  r.options = o;
  r.site = site;
  if (!sr.root) return r;
  r.runs = sr.cases;
  r.computed = sr.computed;
  r.wall_s = sr.wall_s;
  r.threads = sr.threads;
  const std::size_t n = static_cast<std::size_t>(o.seeds);
  double sum_t = 0.0, sum_q = 0.0, sum_w = 0.0;
  for (std::size_t p = 0; p < s.hm0.size(); ++p) {
    double dt = 0.0, dq = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::span<const double> row = sr.table.row(p * n + k);
      dt += std::pow(row[2], m);
      dq += std::pow(row[3], m);
    }
    dt /= static_cast<double>(n);
    dq /= static_cast<double>(n);
    r.hm0.push_back(s.hm0[p]);
    r.te.push_back(s.te[p]);
    r.weight.push_back(w[p]);
    r.del_tension.push_back(std::pow(dt, 1.0 / m));
    r.del_torque.push_back(std::pow(dq, 1.0 / m));
    sum_t += w[p] * dt;
    sum_q += w[p] * dq;
    sum_w += w[p];
  }
  // The occupied bins' frequencies sum to 1 - the share outside every bin (none with the default
  // bins): normalised over the simulated sea states.
  r.lifetime_del_tension = std::pow(sum_t / sum_w, 1.0 / m);
  r.lifetime_del_torque = std::pow(sum_q / sum_w, 1.0 / m);
  // Miner over the life: f_eq T_life cycles of the lifetime DEL (f_eq = 1 Hz).
  const double cycles = o.life_years * kHoursPerYear * 3600.0;
  r.sn_k_tension = o.sn_tension.constant(m);
  r.sn_k_torque = o.sn_torque.constant(m);
  if (r.sn_k_tension > 0.0) {
    r.damage_tension = cycles * std::pow(r.lifetime_del_tension, m) / r.sn_k_tension;
  }
  if (r.sn_k_torque > 0.0) {
    r.damage_torque = cycles * std::pow(r.lifetime_del_torque, m) / r.sn_k_torque;
  }
  return r;
}

nlohmann::json site_loads_json(const SiteLoadsResult& r) {
  const SiteLoadsOptions& o = r.options;
  nlohmann::json j = {{"version", version_string},
                      {"m", o.m},
                      {"life_years", o.life_years},
                      {"bins", o.bins},
                      {"seeds", o.seeds},
                      {"duration_s", o.duration},
                      {"f_eq_hz", 1.0},
                      {"hm0_m", r.hm0},
                      {"te_s", r.te},
                      {"frequency", r.weight},
                      {"del_tension_n", r.del_tension},
                      {"del_torque_nm", r.del_torque},
                      {"lifetime_del_tension_n", r.lifetime_del_tension},
                      {"lifetime_del_torque_nm", r.lifetime_del_torque},
                      {"runs", r.runs}};
  auto opt = [](double k, double v) { return k > 0.0 ? nlohmann::json(v) : nlohmann::json(); };
  j["sn_k_tension"] = opt(r.sn_k_tension, r.sn_k_tension);
  j["sn_k_torque"] = opt(r.sn_k_torque, r.sn_k_torque);
  j["miner_damage_tension"] = opt(r.sn_k_tension, r.damage_tension);
  j["miner_damage_torque"] = opt(r.sn_k_torque, r.damage_torque);
  return j;
}

}  // namespace wavebuoy
