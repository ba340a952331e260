// `study paper` (docs/model.md §8): the paper's sweeps, its joint grid and the NLopt route.
#include "wavebuoy/study/study.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <map>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/io.hpp"
#include "wavebuoy/study/engine.hpp"
#include "wavebuoy/study/sweep.hpp"

namespace wavebuoy {

namespace {

double power_with(const Config& base, const std::vector<std::string>& keys,
                  const std::vector<double>& values) {
  Config c = base;
  for (std::size_t i = 0; i < keys.size(); ++i) set_number(c, keys[i], values[i]);
  validate(c);
  return simulate(c).summary.mean_electrical_power_w;
}

struct CurveSpec {
  const char* key;
  const char* symbol;
  const char* unit;
  const char* file;
  double paper;
};

const CurveSpec curve_specs[] = {
    {"pto.inertia", "I", "kg m^2", "sweep_inertia.csv", 0.25},
    {"pto.gear_ratio", "GR", "-", "sweep_gear_ratio.csv", 2.0},
    {"control.threshold_rpm", "L", "RPM", "sweep_threshold.csv", 170.0},
};

}  // namespace

const std::vector<std::string>& paper_axes() {
  static const std::vector<std::string> axes = {
      "pto.inertia=0.05:0.5:0.01", "pto.gear_ratio=0.5:5:0.1", "control.threshold_rpm=0:200:5"};
  return axes;
}

std::vector<std::string> paper_study_sweeps(const PaperStudyOptions& o) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  for (const auto& spec : curve_specs) files.push_back((fs::path(o.out_dir) / spec.file).string());
  if (o.joint) files.push_back((fs::path(o.out_dir) / "joint_grid.csv").string());
  return files;
}

PaperStudy run_paper_study(const Config& base, const PaperStudyOptions& o) {
  namespace fs = std::filesystem;
  if (o.out_dir.empty()) throw ConfigError(SourceLocation{"study paper"}, "", "no output folder");
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) throw IoError(fmt::format("cannot create '{}': {}", o.out_dir, ec.message()));
  validate(base);
  PaperStudy st;
  st.threads = effective_threads(o.threads, 1000);
  st.base_power_w = simulate(base).summary.mean_electrical_power_w;
  bool stopped = false;
  auto sweep = [&](const std::string& stage, const Grid& grid, const std::string& path) {
    SweepOptions so;
    so.out = path;
    so.threads = o.threads;
    so.resume = true;  // a study rerun continues where it stopped, or does nothing
    if (o.progress) {
      so.progress = [&](std::size_t done, std::size_t total, std::size_t) {
        return o.progress(stage, done, total);
      };
    }
    const SweepReport r = run_sweep(base, grid, so);
    if (r.interrupted) stopped = true;
    return r;
  };
  for (std::size_t i = 0; i < 3 && !stopped; ++i) {
    const CurveSpec& spec = curve_specs[i];
    StudyCurve c;
    c.key = spec.key;
    c.symbol = spec.symbol;
    c.unit = spec.unit;
    c.spec = paper_axes()[i];
    c.csv = paper_study_sweeps(o)[i];
    c.paper_optimum = spec.paper;
    Grid grid;
    grid.axes.push_back(parse_axis(c.spec));
    const SweepReport r = sweep(spec.symbol, grid, c.csv);
    if (stopped) break;
    c.x = r.table.column(c.key);
    c.power_w = r.table.column("mean_electrical_power_w");
    c.peak_tension_n = r.table.column("peak_tension_n");
    std::size_t best = 0;
    for (std::size_t k = 1; k < c.x.size(); ++k) {
      if (c.power_w[k] > c.power_w[best]) best = k;
    }
    c.best_x = c.x[best];
    c.best_power_w = c.power_w[best];
    c.power_at_paper_optimum = power_with(base, {c.key}, {c.paper_optimum});
    st.curves.push_back(std::move(c));
  }
  if (stopped) throw Interrupted("the paper study was interrupted");

  std::vector<std::string> keys;
  for (const auto& spec : curve_specs) keys.emplace_back(spec.key);
  st.power_at_paper_joint = power_with(base, keys, st.paper_joint);
  if (o.joint) {
    Grid grid;
    for (const auto& a : paper_axes()) grid.axes.push_back(parse_axis(a));
    st.joint_csv = paper_study_sweeps(o).back();
    const SweepReport r = sweep("joint grid", grid, st.joint_csv);
    if (stopped) throw Interrupted("the paper study was interrupted");
    st.joint_cases = r.cases;
    st.joint_wall_s = r.already_complete ? r.manifest.value("wall_s", 0.0) : r.wall_s;
    const std::vector<double> p = r.table.column("mean_electrical_power_w");
    std::size_t best = 0;
    for (std::size_t k = 1; k < p.size(); ++k) {
      if (p[k] > p[best]) best = k;
    }
    st.joint_best = {r.table.at(best, keys[0]), r.table.at(best, keys[1]),
                     r.table.at(best, keys[2])};
    st.joint_best_power_w = p[best];
  }
  std::vector<DesignParameter> params;
  for (const auto& a : paper_axes()) params.push_back(parse_parameter(a));
  const SimulationProblem problem(base, params);
  OptimizeOptions oo;
  oo.method = "nlopt";
  oo.max_evaluations = o.nlopt_evaluations;
  st.nlopt = optimize(problem, oo);
  return st;
}

nlohmann::json paper_study_to_json(const PaperStudy& st, const Config& base, bool run_statistics) {
  nlohmann::json curves = nlohmann::json::array();
  for (const auto& c : st.curves) {
    curves.push_back({{"key", c.key},
                      {"spec", c.spec},
                      {"csv", std::filesystem::path(c.csv).filename().string()},
                      {"best", c.best_x},
                      {"best_power_w", c.best_power_w},
                      {"paper_optimum", c.paper_optimum},
                      {"power_at_paper_optimum_w", c.power_at_paper_optimum}});
  }
  nlohmann::json j = {{"base_power_w", st.base_power_w},
                      {"curves", curves},
                      {"paper_joint", st.paper_joint},
                      {"power_at_paper_joint_w", st.power_at_paper_joint},
                      {"base_config", config_to_json(base)}};
  if (run_statistics) j["threads"] = st.threads;
  if (!st.joint_best.empty()) {
    j["joint_grid"] = {{"csv", std::filesystem::path(st.joint_csv).filename().string()},
                       {"cases", st.joint_cases},
                       {"best", st.joint_best},
                       {"best_power_w", st.joint_best_power_w}};
    if (run_statistics) j["joint_grid"]["wall_s"] = st.joint_wall_s;
  }
  j["nlopt"] = {{"best", st.nlopt.best.x},
                {"best_power_w", st.nlopt.best.objective},
                {"evaluations", st.nlopt.evaluations}};
  if (run_statistics) j["nlopt"]["wall_s"] = st.nlopt.wall_s;
  return j;
}

std::string paper_study_table(const PaperStudy& st) {
  std::string t =
      "| study | paper's optimum | wavebuoy's optimum | wavebuoy power at wavebuoy's optimum | "
      "wavebuoy power at the paper's optimum |\n|---|---|---|---|---|\n";
  for (const auto& c : st.curves) {
    t += fmt::format("| 1-D {} (`{}`) | {} = {:g} {} | {} = {:g} {} | {:.1f} W | {:.1f} W |\n",
                     c.symbol, c.spec, c.symbol, c.paper_optimum, c.unit, c.symbol, c.best_x,
                     c.unit, c.best_power_w, c.power_at_paper_optimum);
  }
  const auto& pj = st.paper_joint;
  if (!st.joint_best.empty()) {
    const auto& b = st.joint_best;
    t += fmt::format(
        "| joint grid ({} cases) | I {:g}, GR {:g}, L {:g} | I {:g}, GR {:g}, L {:g} | {:.1f} W | "
        "{:.1f} W |\n",
        st.joint_cases, pj[0], pj[1], pj[2], b[0], b[1], b[2], st.joint_best_power_w,
        st.power_at_paper_joint);
  }
  const auto& n = st.nlopt.best.x;
  t += fmt::format(
      "| NLopt DIRECT-L + BOBYQA ({} runs) | I {:g}, GR {:g}, L {:g} | I {:.3g}, GR {:.3g}, L "
      "{:.3g} | {:.1f} W | {:.1f} W |\n",
      st.nlopt.evaluations, pj[0], pj[1], pj[2], n[0], n[1], n[2], st.nlopt.best.objective,
      st.power_at_paper_joint);
  t += fmt::format("\nTable 1 as given (I 0.1, GR 1, L 0): {:.1f} W.\n", st.base_power_w);
  return t;
}

}  // namespace wavebuoy
