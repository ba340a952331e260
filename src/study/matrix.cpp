// IEC TS 62600-100 power matrix and annual energy production.
#include "wavebuoy/study/matrix.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/io.hpp"
#include "wavebuoy/run/simulate.hpp"
#include "wavebuoy/sea/spectra.hpp"
#include "wavebuoy/study/engine.hpp"
#include "wavebuoy/study/problem.hpp"
#include "wavebuoy/study/sweep.hpp"

namespace wavebuoy {

namespace {

bool to_double(std::string_view s, double& v) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.remove_suffix(1);
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size() && !s.empty();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string::npos ? text.size() : nl;
    out.emplace_back(text.substr(pos, end - pos));
    pos = end + 1;
  }
  return out;
}

void fill_derived(PowerMatrix& m, const Config& design) {
  m.width = buoy_width(design);
  m.flux.assign(m.power.size(), 0.0);
  m.capture.assign(m.power.size(), 0.0);
  for (std::size_t i = 0; i < m.hs.size(); ++i) {
    for (std::size_t j = 0; j < m.te.size(); ++j) {
      const std::size_t k = m.index(i, j);
      m.flux[k] = sea_state_flux(sea_state_config(design, m.hs[i], m.te[j], 0.0, 1.0));
      m.capture[k] = m.flux[k] > 0.0 ? m.power[k] / m.flux[k] : 0.0;
    }
  }
}

// Mean and sample standard deviation.
std::pair<double, double> mean_spread(const std::vector<double>& v) {
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  const double sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  return {mean, sd};
}

}  // namespace

// IEC TS 62600-100 / docs/model.md §9 irregular-sea energy flux.
double sea_state_flux(const Config& c) {
  const double rho = c.water.density, g = c.water.gravity;
  const double gamma = c.wave.type == WaveType::pm ? 1.0 : c.wave.gamma;
  const double te = c.wave.te > 0.0 ? c.wave.te : c.wave.tp * te_over_tp(gamma);
  if (c.wave.depth <= 0.0) {
    return rho * g * g * c.wave.hs * c.wave.hs * te / (64.0 * std::numbers::pi);
  }
  const double tp = te / te_over_tp(gamma);
  const double fp = 1.0 / tp, hs = c.wave.hs;
  const DiscreteSpectrum s = discretize([=](double f) { return jonswap(f, hs, tp, gamma); },
                                        0.2 * fp, 50.0 * fp, 20000, FrequencyGrid::fixed);
  return energy_flux(s, rho, g, c.wave.depth);
}

Config sea_state_config(const Config& design, double hs, double te, double seed, double duration) {
  Config c = design;
  if (c.wave.type != WaveType::pm) c.wave.type = WaveType::jonswap;
  c.wave.hs = hs;
  c.wave.te = te;
  c.wave.tp = 0.0;
  c.wave.seed = seed;
  c.sim.duration = duration;
  if (c.sim.average_end > duration) c.sim.average_end = 0.0;
  return c;
}

void check_matrix_sea(const Config& design, const SourceLocation& type_given) {
  const bool regular = design.wave.type == WaveType::regular;
  // The default regular wave is the design's: replaced by each bin's JONSWAP sea as documented.
  if (regular && (type_given.origin.empty() || type_given.origin == "default")) return;
  if (design.wave.type != WaveType::jonswap && design.wave.type != WaveType::pm) {
    throw ConfigError(type_given.origin.empty() ? SourceLocation{"wave.type"} : type_given,
                      "wave.type",
                      fmt::format("a power matrix runs spectral seas given by Hm0 and Te: "
                                  "wave.type must be jonswap or pm, not {}",
                                  get_text(design, "wave.type")));
  }
}

MatrixReport run_power_matrix(const Config& design, const MatrixOptions& o) {
  if (o.hs.empty() || o.te.empty()) {
    throw ConfigError(SourceLocation{"matrix"}, "", "the matrix needs Hm0 and Te bins");
  }
  if (o.seeds < 1) throw ConfigError(SourceLocation{"matrix"}, "", "the seeds must be >= 1");
  const double runs = static_cast<double>(o.hs.size()) * static_cast<double>(o.te.size()) *
                      static_cast<double>(o.seeds);
  if (runs > kMaxGridCases) {
    throw ConfigError(SourceLocation{"matrix"}, "",
                      fmt::format("{} x {} bins x {} seeds = {:.4g} runs exceed the limit of "
                                  "{:.0e} runs of one study",
                                  o.hs.size(), o.te.size(), o.seeds, runs, kMaxGridCases));
  }
  // A bin given twice would be written twice, and a matrix file has one row per bin (its reader
  // refuses the duplicate): refused here, so that every matrix written can be read back.
  for (const auto& [name, axis] : {std::pair{"wave.hs", &o.hs}, std::pair{"wave.te", &o.te}}) {
    std::vector<double> sorted = *axis;
    std::sort(sorted.begin(), sorted.end());
    const auto twice = std::adjacent_find(sorted.begin(), sorted.end());
    if (twice != sorted.end()) {
      throw ConfigError(SourceLocation{"matrix"}, name,
                        fmt::format("the {} bin centre {} is given twice", name, *twice));
    }
  }
  check_matrix_sea(design, {});
  const Config base =
      sea_state_config(design, o.hs.front(), o.te.front(), design.wave.seed, o.duration);
  Grid grid;
  grid.axes.push_back({"wave.hs", o.hs, "wave.hs"});
  grid.axes.push_back({"wave.te", o.te, "wave.te"});
  std::vector<double> seeds;
  for (int s = 0; s < o.seeds; ++s) seeds.push_back(design.wave.seed + s);
  grid.axes.push_back({"wave.seed", seeds, "wave.seed"});
  SweepOptions so;
  so.threads = o.threads;
  so.out = o.runs_out;
  so.resume = o.resume;
  so.progress = o.progress;
  so.transport = o.transport;
  const SweepReport sr = run_sweep(base, grid, so);
  if (!sr.root) {
    MatrixReport other;
    other.root = false;
    return other;
  }
  if (sr.interrupted) throw Interrupted("the matrix was interrupted: run it again to resume");

  // Aggregate the runs (grid order: hs, te, seed).
  const std::vector<double> power = sr.table.column("mean_electrical_power_w");
  MatrixReport r;
  PowerMatrix& m = r.matrix;
  m.hs = o.hs;
  m.te = o.te;
  m.seeds = o.seeds;
  const std::size_t cells = o.hs.size() * o.te.size();
  m.power.assign(cells, 0.0);
  m.spread.assign(cells, 0.0);
  for (std::size_t k = 0; k < cells; ++k) {
    const auto first = power.begin() + static_cast<std::ptrdiff_t>(k * seeds.size());
    std::tie(m.power[k], m.spread[k]) =
        mean_spread({first, first + static_cast<std::ptrdiff_t>(seeds.size())});
  }
  fill_derived(m, design);
  r.runs = sr.cases;
  r.computed = sr.computed;
  r.wall_s = sr.wall_s;
  r.threads = sr.threads;
  return r;
}

std::string power_matrix_csv(const PowerMatrix& m) {
  std::string out =
      "hs_m,te_s,mean_power_w,std_power_w,energy_flux_w_per_m,capture_width_m,"
      "capture_width_ratio,seeds\n";
  for (std::size_t i = 0; i < m.hs.size(); ++i) {
    for (std::size_t j = 0; j < m.te.size(); ++j) {
      const std::size_t k = m.index(i, j);
      out += fmt::format("{},{},{},{},{},{},{},{}\n", m.hs[i], m.te[j], m.power[k], m.spread[k],
                         m.flux[k], m.capture[k], m.capture[k] / m.width, m.seeds);
    }
  }
  return out;
}

nlohmann::json power_matrix_json(const PowerMatrix& m) {
  nlohmann::json bins = nlohmann::json::array();
  for (std::size_t i = 0; i < m.hs.size(); ++i) {
    for (std::size_t j = 0; j < m.te.size(); ++j) {
      const std::size_t k = m.index(i, j);
      bins.push_back({{"hs_m", m.hs[i]},
                      {"te_s", m.te[j]},
                      {"mean_power_w", m.power[k]},
                      {"std_power_w", m.spread[k]},
                      {"energy_flux_w_per_m", m.flux[k]},
                      {"capture_width_m", m.capture[k]},
                      {"capture_width_ratio", m.capture[k] / m.width}});
    }
  }
  return {{"hs_m", m.hs}, {"te_s", m.te}, {"seeds", m.seeds}, {"width_m", m.width}, {"bins", bins}};
}

PowerMatrix parse_power_matrix_csv(const std::string& input, const std::string& origin) {
  const std::string text(without_bom(input));
  const std::vector<std::string> lines = lines_of(text);
  if (lines.empty() || !lines.front().starts_with("hs_m,te_s,mean_power_w")) {
    throw ConfigError(SourceLocation{origin, 1, 1}, "",
                      "not a power matrix (expected the header of `wavebuoy matrix --out`)");
  }
  static constexpr const char* kNames[8] = {"hs_m",
                                            "te_s",
                                            "mean_power_w",
                                            "std_power_w",
                                            "energy_flux_w_per_m",
                                            "capture_width_m",
                                            "capture_width_ratio",
                                            "seeds"};
  struct Bin {
    double power = 0.0, spread = 0.0;
    int line = 0;
  };
  std::map<double, std::map<double, Bin>> cells;
  PowerMatrix m;
  for (std::size_t n = 1; n < lines.size(); ++n) {
    std::string_view line = lines[n];
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
    if (line.empty()) continue;
    const int line_no = static_cast<int>(n + 1);
    // The cells and their columns.
    std::vector<std::pair<std::string_view, int>> f;
    for (std::size_t start = 0;;) {
      const std::size_t comma = line.find(',', start);
      const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
      f.emplace_back(line.substr(start, end - start), static_cast<int>(start) + 1);
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (f.size() != 8) {
      throw ConfigError(SourceLocation{origin, line_no, 1}, "",
                        fmt::format("expected 8 numbers as in the header, got {} cells", f.size()));
    }
    std::array<double, 8> v{};
    for (std::size_t i = 0; i < 8; ++i) {
      const SourceLocation at{origin, line_no, f[i].second};
      if (!to_double(f[i].first, v[i]) || !std::isfinite(v[i])) {
        throw ConfigError(
            at, "",
            fmt::format("{}: '{}' is not a finite number", kNames[i], std::string(f[i].first)));
      }
      // Bin centres and seeds are positive; powers, fluxes and widths are not negative.
      const bool bad = i < 2 || i == 7 ? !(v[i] > 0.0) : v[i] < 0.0;
      if (bad || (i == 7 && v[i] != std::floor(v[i]))) {
        throw ConfigError(at, "",
                          fmt::format("{} = {} must be {}", kNames[i], std::string(f[i].first),
                                      i == 7  ? "a whole number >= 1"
                                      : i < 2 ? "> 0"
                                              : ">= 0"));
      }
    }
    const auto [it, fresh] = cells[v[0]].emplace(v[1], Bin{v[2], v[3], line_no});
    if (!fresh) {
      throw ConfigError(SourceLocation{origin, line_no, 1}, "",
                        fmt::format("duplicate bin hs = {} m, te = {} s (first at line {})", v[0],
                                    v[1], it->second.line));
    }
    m.seeds = v[7] < 1e9 ? static_cast<int>(v[7]) : 1000000000;
    m.width = v[6] > 0.0 ? v[5] / v[6] : m.width;
  }
  if (cells.empty()) throw ConfigError(SourceLocation{origin}, "", "the matrix has no bins");
  std::map<double, int> te_axis;  // every te of the file, with a line that has it
  for (const auto& [h, row] : cells) {
    for (const auto& [t, bin] : row) te_axis.emplace(t, bin.line);
  }
  for (const auto& [t, _] : te_axis) m.te.push_back(t);
  for (const auto& [h, row] : cells) {
    m.hs.push_back(h);
    for (double t : m.te) {
      const auto it = row.find(t);
      if (it == row.end()) {
        throw ConfigError(SourceLocation{origin}, "",
                          fmt::format("the matrix is not a full Hm0 x Te grid: no bin hs = {} m, "
                                      "te = {} s",
                                      h, t));
      }
      m.power.push_back(it->second.power);
      m.spread.push_back(it->second.spread);
    }
  }
  return m;
}

PowerMatrix read_power_matrix(const std::string& path, const std::string& label) {
  return parse_power_matrix_csv(read_text_input(path, label), path);
}

double mean_site_flux(const ScatterTable& site, const Config& design) {
  double j = 0.0, covered = 0.0;
  for (std::size_t a = 0; a < site.hs.size(); ++a) {
    for (std::size_t b = 0; b < site.te.size(); ++b) {
      const double f = site.frequency(a, b);
      if (f <= 0.0) continue;
      j += f * sea_state_flux(sea_state_config(design, site.hs[a], site.te[b], 0.0, 1.0));
      covered += f;
    }
  }
  return covered > 0.0 ? j / covered : 0.0;
}

namespace {

AepResult finish_aep(const ScatterTable& site, const Config& design, std::vector<double> power) {
  AepResult r;
  r.records = site.records;
  r.outside_share = site.records > 0.0 ? site.outside / site.records : 0.0;
  for (std::size_t a = 0; a < site.hs.size(); ++a) {
    for (std::size_t b = 0; b < site.te.size(); ++b) {
      r.mean_power_w += power[a * site.te.size() + b] * site.frequency(a, b);
    }
  }
  r.aep_kwh = kHoursPerYear * r.mean_power_w / 1000.0;
  r.mean_flux_w_per_m = mean_site_flux(site, design);
  const double covered = 1.0 - r.outside_share;
  r.capture_width_ratio =
      r.mean_flux_w_per_m > 0.0 && covered > 0.0
          ? r.mean_power_w / covered / (r.mean_flux_w_per_m * buoy_width(design))
          : 0.0;
  r.bin_power = std::move(power);
  return r;
}

}  // namespace

AepResult annual_energy(const PowerMatrix& m, const ScatterTable& site, const Config& design) {
  std::vector<double> power(site.hs.size() * site.te.size(), 0.0);
  for (std::size_t a = 0; a < site.hs.size(); ++a) {
    for (std::size_t b = 0; b < site.te.size(); ++b) {
      if (site.count[a * site.te.size() + b] <= 0.0) continue;
      const auto i = std::find_if(m.hs.begin(), m.hs.end(),
                                  [&](double h) { return std::abs(h - site.hs[a]) < 1e-9; });
      const auto j = std::find_if(m.te.begin(), m.te.end(),
                                  [&](double t) { return std::abs(t - site.te[b]) < 1e-9; });
      if (i == m.hs.end() || j == m.te.end()) {
        throw ConfigError(SourceLocation{"power matrix"}, "",
                          fmt::format("the scatter bin Hm0 = {} m, Te = {} s is not in the matrix",
                                      site.hs[a], site.te[b]));
      }
      power[a * site.te.size() + b] = m.power[m.index(static_cast<std::size_t>(i - m.hs.begin()),
                                                      static_cast<std::size_t>(j - m.te.begin()))];
    }
  }
  return finish_aep(site, design, std::move(power));
}

namespace {

struct AepJob {
  std::size_t bin;
  double hs, te, seed;
};

// The runs of annual_energy: every occupied bin of the site, `seeds` times.
std::vector<AepJob> aep_jobs(const Config& design, const ScatterTable& site, const AepOptions& o) {
  check_aep_options(design, site, o);
  std::vector<AepJob> jobs;
  for (std::size_t a = 0; a < site.hs.size(); ++a) {
    for (std::size_t b = 0; b < site.te.size(); ++b) {
      if (site.count[a * site.te.size() + b] <= 0.0) continue;
      for (int s = 0; s < o.seeds; ++s) {
        jobs.push_back({a * site.te.size() + b, site.hs[a], site.te[b], design.wave.seed + s});
      }
    }
  }
  return jobs;
}

}  // namespace

void check_aep_options(const Config& design, const ScatterTable& site, const AepOptions& o) {
  if (o.seeds < 1) {
    throw ConfigError(SourceLocation{o.seeds_label}, "",
                      fmt::format("the seeds per sea state must be >= 1 (got {})", o.seeds));
  }
  const double runs = static_cast<double>(site.hs.size()) * static_cast<double>(site.te.size()) *
                      static_cast<double>(o.seeds);
  if (runs > kMaxGridCases) {
    throw ConfigError(SourceLocation{o.seeds_label}, "",
                      fmt::format("{} seeds for each of up to {} bins exceed the limit of {:.0e} "
                                  "runs of one study",
                                  o.seeds, site.hs.size() * site.te.size(), kMaxGridCases));
  }
  // Each sea state's run, named by what the caller set (not the base configuration's
  // "default:"): the duration's rules by the duration's option, any other by the sea state.
  for (std::size_t a = 0; a < site.hs.size(); ++a) {
    for (std::size_t b = 0; b < site.te.size(); ++b) {
      if (site.count[a * site.te.size() + b] <= 0.0) continue;
      try {
        validate(sea_state_config(design, site.hs[a], site.te[b], design.wave.seed, o.duration));
      } catch (const ConfigError& e) {
        const bool timing = e.key().starts_with("sim.");
        throw ConfigError(SourceLocation{fmt::format("{}{}sea state hs = {} m, te = {} s",
                                                     timing ? o.duration_label : "",
                                                     timing ? ", " : "", site.hs[a], site.te[b])},
                          e.key(), e.message());
      }
    }
  }
}

AepResult annual_energy(const Config& design, const ScatterTable& site, const AepOptions& o) {
  const std::vector<AepJob> jobs = aep_jobs(design, site, o);
  using Job = AepJob;
  std::vector<Summary> result(jobs.size());
  parallel_for(jobs.size(), o.threads, [&](std::size_t k) {
    const Job& j = jobs[k];
    const Config c = sea_state_config(design, j.hs, j.te, j.seed, o.duration);
    result[k] = (o.seas ? simulate(c, *o.seas->get(c)) : simulate(c)).summary;
  });
  std::vector<double> power(site.hs.size() * site.te.size(), 0.0);
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    power[jobs[k].bin] += result[k].mean_electrical_power_w / o.seeds;
  }
  AepResult r = finish_aep(site, design, std::move(power));
  // The site's value of every summary output (for constraints): a peak is the largest of the
  // runs', any other output the occurrence-weighted mean over the occupied bins (each bin's
  // seeds averaged).
  double weight = 0.0;
  std::vector<double> w(jobs.size());
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    const std::size_t a = jobs[k].bin / site.te.size(), b = jobs[k].bin % site.te.size();
    w[k] = site.frequency(a, b) / o.seeds;
    weight += w[k];
  }
  for (const auto& out : summary_outputs()) {
    const bool peak = std::string_view(out.name).substr(0, 5) == "peak_";
    double v = peak ? -std::numeric_limits<double>::infinity() : 0.0;
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      const double x = out.get(result[k]);
      v = peak ? std::max(v, x) : v + w[k] * x;
    }
    if (!peak) v = weight > 0.0 ? v / weight : 0.0;
    if (jobs.empty()) v = 0.0;
    r.outputs.emplace_back(out.name, v);
  }
  return r;
}

ScatterOptions site_scatter_options(const Config& design, PeriodSource period) {
  ScatterOptions so;
  so.period = period;
  so.gamma = design.wave.type == WaveType::pm ? 1.0 : design.wave.gamma;
  return so;
}

ScheduledAep scheduled_threshold_aep(const Config& design, const ScatterTable& site,
                                     const std::vector<double>& candidates,
                                     const AepOptions& options) {
  if (candidates.empty()) {
    throw ConfigError(SourceLocation{"scheduled threshold"}, "control.threshold_rpm",
                      "no candidate thresholds");
  }
  auto with_threshold = [&](double L, double seed_offset) {
    Config c = design;
    c.control.threshold_rpm = L;
    c.control.hysteresis_rpm = std::min(design.control.hysteresis_rpm, L);
    c.wave.seed = design.wave.seed + seed_offset;
    validate(c);
    return c;
  };
  const std::size_t bins = site.hs.size() * site.te.size();
  ScheduledAep r;
  r.candidates = candidates;
  // Selection, on seeds the evaluation does not use.
  std::vector<double> best(bins, -1.0);
  r.threshold.assign(bins, std::numeric_limits<double>::quiet_NaN());
  for (double L : candidates) {
    const AepResult a = annual_energy(with_threshold(L, 1000.0), site, options);
    for (std::size_t b = 0; b < bins; ++b) {
      if (site.count[b] <= 0.0) continue;
      if (a.bin_power[b] > best[b]) {  // ties keep the lower threshold
        best[b] = a.bin_power[b];
        r.threshold[b] = L;
      }
    }
  }
  // Evaluation: the fixed threshold, and each candidate on the bins that chose it.
  r.fixed = annual_energy(design, site, options);
  std::vector<double> power(bins, 0.0);
  for (double L : candidates) {
    ScatterTable part = site;
    bool any = false;
    for (std::size_t b = 0; b < bins; ++b) {
      const bool mine = site.count[b] > 0.0 && r.threshold[b] == L;
      if (!mine) part.count[b] = 0.0;
      any = any || mine;
    }
    if (!any) continue;
    const AepResult a = annual_energy(with_threshold(L, 0.0), part, options);
    for (std::size_t b = 0; b < bins; ++b) {
      if (part.count[b] > 0.0) power[b] = a.bin_power[b];
    }
  }
  r.scheduled = finish_aep(site, design, std::move(power));
  return r;
}

}  // namespace wavebuoy
