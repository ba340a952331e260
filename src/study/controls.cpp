// `study controls` (docs/guide/study.md): WEC-Sim's Controls suite on the OES Task 10 sphere,
// each case a sweep through the study engine.
#include "wavebuoy/study/controls.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>

#include "wavebuoy/bem/database.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/files.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/study/engine.hpp"

namespace wavebuoy {

namespace {

// The suite's numbers (WEC-Sim examples/Controls, the cases' wecSimInputFile.m and mcrCases).
constexpr double kRegularHeight = 2.5, kRegularPeriod = 9.6664;
constexpr double kDeclutchHeight = 1.0, kDeclutchPeriod = 3.5;
constexpr double kIrregularHs = 2.5, kIrregularTp = 8.0;
constexpr double kDuration = 400.0, kQuickDuration = 200.0;
constexpr double kIrregularStart = 100.0;  // the irregular cases average over 100-400 s
constexpr double kQuickIrregularDuration = 100.0, kQuickIrregularStart = 50.0;
constexpr double kPassiveKp = 8.8345e5;                            // the passive sweep's centre
constexpr double kReactiveKp = 4.9181e4, kReactiveKi = -5.7335e5;  // WEC-Sim's PI gains
constexpr double kLatchKp = 4.9181e4;
constexpr double kDeclutchKp = 2.3202e5;

std::string num(double v) {
  return fmt::format("{:.12g}", v);
}

// A list axis of the given values (its spec lists them).
Axis list_axis(const std::string& key, const std::vector<double>& values) {
  std::string spec = key;
  spec += '=';
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) spec += ',';
    spec += num(values[i]);
  }
  return parse_axis(spec, "study controls");
}

// n values from lo to hi, evenly spaced (MATLAB's linspace), 12 significant digits.
std::vector<double> linspace(double lo, double hi, std::size_t n) {
  std::vector<double> v;
  for (std::size_t i = 0; i < n; ++i) {
    const double x =
        n == 1 ? lo : lo + (hi - lo) * static_cast<double>(i) / (static_cast<double>(n) - 1.0);
    v.push_back(std::strtod(num(x).c_str(), nullptr));
  }
  return v;
}

// The values of `all` kept in quick mode: the first, the middle and the last.
std::vector<double> quick_pick(const std::vector<double>& all, bool quick) {
  if (!quick || all.size() <= 3) return all;
  return {all.front(), all[all.size() / 2], all.back()};
}

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  const auto it = std::upper_bound(x.begin(), x.end(), at);
  const std::size_t k = static_cast<std::size_t>(it - x.begin());
  const double w = (at - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + w * (y[k] - y[k - 1]);
}

std::vector<std::string> regular_sea(double height, double period, double duration) {
  return {"wave.type=regular",
          "wave.amplitude=" + num(height / 2),
          "wave.frequency=" + num(1.0 / period),
          "sim.duration=" + num(duration),
          "sim.average_start=" + num(duration - 10.0 * period),
          "sim.average_end=0"};
}

std::vector<std::string> irregular_sea(bool quick) {
  const double duration = quick ? kQuickIrregularDuration : kDuration;
  return {"wave.type=jonswap",
          "wave.hs=" + num(kIrregularHs),
          "wave.tp=" + num(kIrregularTp),
          "sim.duration=" + num(duration),
          "sim.average_start=" + num(quick ? kQuickIrregularStart : kIrregularStart),
          "sim.average_end=0"};
}

std::vector<std::string> joined(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// A TOML basic string.
std::string toml_string(const std::string& text) {
  std::string s = "\"";
  for (const char ch : text) {
    if (ch == '"' || ch == '\\') s += '\\';
    s += ch;
  }
  return s + '"';
}

bool is_seed_axis(const Axis& a) {
  return a.key == "wave.seed";
}

}  // namespace

const std::string& controls_sphere_out() {
  static const std::string text =
#include "sphere_out.inc"
      ;
  return text;
}

std::vector<std::string> controls_base_settings(const std::string& bem_file) {
  return {"buoy.radius=5",
          "buoy.mass=261800",
          "water.density=1000",
          "water.gravity=9.81",
          "hydro.drag_coefficient=0",
          "hydro.radiation=bem",
          "hydro.bem_file=" + toml_string(bem_file),
          "hydro.hydrostatics=linear",
          "hydro.excitation=linear",
          "pto.type=linear",
          "sim.duration=400"};
}

ConjugateGains conjugate_gains(const Config& config, double omega) {
  const HeaveDatabase db =
      read_bem_file(config.hydro.bem_file, static_cast<std::size_t>(config.hydro.bem_body))
          .rescaled(config.water.density, config.water.gravity);
  ConjugateGains g;
  g.omega = omega;
  g.added_mass = interpolate(db.omega, db.added_mass, omega);
  g.radiation_damping = interpolate(db.omega, db.damping, omega);
  g.hydrostatic_stiffness =
      hydrostatic_stiffness(config, cummins_params(config, sea_from_config(config)));
  g.damping = g.radiation_damping;
  g.stiffness = omega * omega * (config.buoy.mass + g.added_mass) - g.hydrostatic_stiffness;
  return g;
}

Config controls_case_config(const Config& base, const ControlCase& c) {
  ConfigBuilder b;
  b.load_string(config_to_toml(base, false), "study controls base");
  for (const std::string& s : c.settings) b.apply_override(s, "study controls case " + c.name);
  return b.build();
}

std::vector<ControlCase> controls_cases(const Config& base, bool quick) {
  const double regular = quick ? kQuickDuration : kDuration;
  const std::string window_regular =
      fmt::format("last 10 periods: {}-{} s", num(regular - 10 * kRegularPeriod), num(regular));
  const std::string sea_regular =
      fmt::format("regular H {} m, T {} s", num(kRegularHeight), num(kRegularPeriod));
  const std::vector<std::string> reg = regular_sea(kRegularHeight, kRegularPeriod, regular);
  std::vector<ControlCase> cases;

  ControlCase passive;
  passive.name = "passive";
  passive.title = "Passive (P): Kp sweep";
  passive.csv = "passive.csv";
  passive.sea = sea_regular;
  passive.window = window_regular;
  passive.settings = joined(reg, {"control.policy=passive", "pto.stiffness=0"});
  // WEC-Sim's mcrCases: linspace(4.8345e5, 12.8345e5, 9), a step of 1e5 around Kp = 8.8345e5.
  const std::vector<double> passive_kp = linspace(kPassiveKp - 4e5, kPassiveKp + 4e5, 9);
  passive.axes = {list_axis("pto.damping", quick_pick(passive_kp, quick))};
  cases.push_back(passive);

  ControlCase reactive;
  reactive.name = "reactive";
  reactive.title = "Reactive (PI): Kp x Ki grid";
  reactive.csv = "reactive.csv";
  reactive.sea = sea_regular;
  reactive.window = window_regular;
  reactive.settings = joined(reg, {"control.policy=passive"});
  // Kp x 0.5 ... 1.5 and Ki x 0.8 ... 1.2, 9 values each: Ki x 1.2 = -6.88e5 N/m keeps
  // C33 + Ki = 0.82e5 N/m > 0 (C33 = 7.70e5 N/m); a wider Ki span would leave the grid's corner
  // statically unstable (refused).
  std::vector<double> kp, ki;
  for (double f : linspace(0.5, 1.5, 9))
    kp.push_back(std::strtod(num(f * kReactiveKp).c_str(), nullptr));
  for (double f : linspace(0.8, 1.2, 9))
    ki.push_back(std::strtod(num(f * kReactiveKi).c_str(), nullptr));
  reactive.axes = {list_axis("pto.damping", quick_pick(kp, quick)),
                   list_axis("pto.stiffness", quick_pick(ki, quick))};
  cases.push_back(reactive);

  ControlCase latch;
  latch.name = "latch";
  latch.title = "Latching: T_L sweep";
  latch.csv = "latch.csv";
  latch.sea = sea_regular;
  latch.window = window_regular;
  latch.settings =
      joined(reg, {"control.policy=latch", "pto.stiffness=0", "pto.damping=" + num(kLatchKp)});
  latch.axes = {list_axis("control.latch_time", quick_pick(linspace(2.0666, 2.9666, 10), quick))};
  cases.push_back(latch);

  const double declutch_duration = regular;
  ControlCase declutch;
  declutch.name = "declutch";
  declutch.title = "Declutching: T_D sweep";
  declutch.csv = "declutch.csv";
  declutch.sea = fmt::format("regular H {} m, T {} s", num(kDeclutchHeight), num(kDeclutchPeriod));
  declutch.window =
      fmt::format("last 10 periods: {}-{} s", num(declutch_duration - 10 * kDeclutchPeriod),
                  num(declutch_duration));
  declutch.settings =
      joined(regular_sea(kDeclutchHeight, kDeclutchPeriod, declutch_duration),
             {"control.policy=declutch", "pto.stiffness=0", "pto.damping=" + num(kDeclutchKp)});
  declutch.axes = {list_axis("control.declutch_time", quick_pick(linspace(0.0, 1.2, 13), quick))};
  cases.push_back(declutch);

  // The irregular sea: JONSWAP Hs 2.5 m, Tp 8 s, three seeds (one in quick mode).
  const std::vector<std::string> irr = irregular_sea(quick);
  const Axis seeds =
      list_axis("wave.seed", quick ? std::vector<double>{1} : std::vector<double>{1, 2, 3});
  const std::string sea_irregular =
      fmt::format("JONSWAP Hs {} m, Tp {} s", num(kIrregularHs), num(kIrregularTp));
  const std::string window_irregular =
      fmt::format("{}-{} s", num(quick ? kQuickIrregularStart : kIrregularStart),
                  num(quick ? kQuickIrregularDuration : kDuration));

  ControlCase pirr;
  pirr.name = "passive_irregular";
  pirr.title = "Passive (P) in the irregular sea: Kp sweep";
  pirr.csv = "passive_irregular.csv";
  pirr.sea = sea_irregular;
  pirr.window = window_irregular;
  pirr.settings = joined(irr, {"control.policy=passive", "pto.stiffness=0"});
  pirr.axes = {list_axis("pto.damping", quick_pick(passive_kp, quick)), seeds};
  cases.push_back(pirr);

  // The reactive comparator of the MPC: the complex-conjugate gains at Tp (the reactive grid's
  // best is tuned to the regular wave's 9.6664 s, not to this sea).
  ControlCase probe;
  probe.name = "reactive_irregular";
  probe.settings = joined(irr, {"control.policy=passive", "pto.stiffness=0", "pto.damping=0"});
  const ConjugateGains g =
      conjugate_gains(controls_case_config(base, probe), 2 * std::numbers::pi / kIrregularTp);
  ControlCase rirr;
  rirr.name = "reactive_irregular";
  rirr.title = "Reactive (PI) in the irregular sea: complex-conjugate gains at Tp";
  rirr.csv = "reactive_irregular.csv";
  rirr.sea = sea_irregular;
  rirr.window = window_irregular;
  rirr.settings = joined(irr, {"control.policy=passive", "pto.damping=" + num(g.damping),
                               "pto.stiffness=" + num(g.stiffness)});
  rirr.axes = {seeds};
  cases.push_back(rirr);

  ControlCase mpc;
  mpc.name = "mpc";
  mpc.title = "MPC: force 2e6 N, rate 1.5e6 N/s, |z| 4 m, |v| 3 m/s, horizon 15 s, step 0.5 s";
  mpc.csv = "mpc.csv";
  mpc.sea = sea_irregular;
  mpc.window = window_irregular;
  mpc.settings =
      joined(irr, {"control.policy=mpc", "pto.damping=0", "pto.stiffness=0", "control.horizon=15",
                   "control.mpc_dt=0.5", "control.max_force=2e6", "control.max_force_rate=1.5e6",
                   "control.max_position=4", "control.max_velocity=3"});
  mpc.axes = {seeds};
  cases.push_back(mpc);
  return cases;
}

const std::vector<std::string>& controls_case_files() {
  static const std::vector<std::string> files = {
      "passive.csv",           "reactive.csv",           "latch.csv", "declutch.csv",
      "passive_irregular.csv", "reactive_irregular.csv", "mpc.csv"};
  return files;
}

std::vector<std::string> controls_study_sweeps(const ControlsStudyOptions& o) {
  std::vector<std::string> files;
  for (const std::string& f : controls_case_files()) {
    files.push_back((std::filesystem::path(o.out_dir) / f).string());
  }
  return files;
}

namespace {

// The best setting of a case: rows grouped by the axes other than wave.seed, averaged over the
// seeds, the largest mean electrical power.
void summarise(ControlCaseResult& r) {
  const SweepTable& t = r.table;
  const auto& axes = r.spec.axes;
  const bool seeded = !axes.empty() && is_seed_axis(axes.back());
  r.seeds = seeded ? axes.back().values.size() : 1;
  const std::size_t groups = t.rows / r.seeds;
  auto mean = [&](std::size_t g, const char* column) {
    double s = 0.0;
    for (std::size_t k = 0; k < r.seeds; ++k) s += t.at(g * r.seeds + k, column);
    return s / static_cast<double>(r.seeds);
  };
  auto peak = [&](std::size_t g, const char* column) {
    double s = 0.0;
    for (std::size_t k = 0; k < r.seeds; ++k) s = std::max(s, t.at(g * r.seeds + k, column));
    return s;
  };
  std::size_t best = 0;
  for (std::size_t g = 1; g < groups; ++g) {
    if (mean(g, "mean_electrical_power_w") > mean(best, "mean_electrical_power_w")) best = g;
  }
  r.best.clear();
  const std::size_t n_axes = seeded ? axes.size() - 1 : axes.size();
  for (std::size_t a = 0; a < n_axes; ++a) r.best.push_back(t.at(best * r.seeds, axes[a].key));
  r.electrical_w = mean(best, "mean_electrical_power_w");
  r.absorbed_w = mean(best, "mean_pto_absorbed_power_w");
  r.returned_w = mean(best, "mean_pto_returned_power_w");
  r.mechanical_w = r.absorbed_w - r.returned_w;
  r.peak_force_n = peak(best, "peak_pto_force_n");
  r.peak_force_rate_n_per_s = peak(best, "peak_pto_force_rate_n_per_s");
  r.peak_excursion_m = peak(best, "peak_excursion_m");
  r.peak_speed_m_per_s = peak(best, "peak_speed_m_per_s");
  r.latched_fraction = mean(best, "latched_fraction");
  r.declutched_fraction = mean(best, "declutched_fraction");
  r.constraint_violation = peak(best, "constraint_violation");
}

std::string setting_text(const ControlCaseResult& r) {
  static const std::map<std::string, std::string> symbols = {{"pto.damping", "Kp"},
                                                             {"pto.stiffness", "Ki"},
                                                             {"control.latch_time", "T_L"},
                                                             {"control.declutch_time", "T_D"}};
  std::string s;
  for (std::size_t a = 0; a < r.best.size(); ++a) {
    const std::string& key = r.spec.axes[a].key;
    const auto it = symbols.find(key);
    s += fmt::format("{}{} = {:.6g}", s.empty() ? "" : ", ", it == symbols.end() ? key : it->second,
                     r.best[a]);
  }
  if (r.spec.name == "reactive_irregular") {
    s = fmt::format("Kp = {:.6g}, Ki = {:.6g}", r.config.pto.damping, r.config.pto.stiffness);
  } else if (r.spec.name == "mpc") {
    s = "horizon 15 s, step 0.5 s";
  }
  return s;
}

}  // namespace

ControlsStudy run_controls_study(const Config& base, const ControlsStudyOptions& o) {
  namespace fs = std::filesystem;
  if (o.out_dir.empty())
    throw ConfigError(SourceLocation{"study controls"}, "", "no output folder");
  validate(base);
  ControlsStudy st;
  st.quick = o.quick;
  const std::vector<ControlCase> cases = controls_cases(base, o.quick);
  // Every case is a valid configuration before anything runs (run_sweep checks each point).
  std::vector<Config> configs;
  for (const ControlCase& c : cases) configs.push_back(controls_case_config(base, c));
  st.regular_gains = conjugate_gains(configs.front(), 2 * std::numbers::pi / kRegularPeriod);
  st.irregular_gains = conjugate_gains(configs.back(), 2 * std::numbers::pi / kIrregularTp);
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) throw IoError(fmt::format("cannot create '{}': {}", o.out_dir, ec.message()));
  st.threads = effective_threads(o.threads, 1000);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    ControlCaseResult r;
    r.spec = cases[i];
    r.config = configs[i];
    Grid grid;
    grid.axes = cases[i].axes;
    SweepOptions so;
    so.out = (fs::path(o.out_dir) / cases[i].csv).string();
    so.threads = o.threads;
    so.resume = true;  // a rerun continues where it stopped, or does nothing
    if (o.progress) {
      const std::string stage = cases[i].name;
      so.progress = [&o, stage](std::size_t done, std::size_t total, std::size_t) {
        return o.progress(stage, done, total);
      };
    }
    SweepReport rep = run_sweep(r.config, grid, so);
    if (rep.interrupted) throw Interrupted("the controls study was interrupted");
    r.wall_s = rep.already_complete ? rep.manifest.value("wall_s", 0.0) : rep.wall_s;
    r.table = std::move(rep.table);
    summarise(r);
    st.cases.push_back(std::move(r));
  }
  return st;
}

nlohmann::json controls_study_to_json(const ControlsStudy& st, const Config& base,
                                      bool run_statistics) {
  auto gains = [](const ConjugateGains& g) {
    return nlohmann::json{{"omega_rad_per_s", g.omega},
                          {"period_s", 2 * std::numbers::pi / g.omega},
                          {"kp_n_s_per_m", g.damping},
                          {"ki_n_per_m", g.stiffness},
                          {"added_mass_kg", g.added_mass},
                          {"radiation_damping_n_s_per_m", g.radiation_damping},
                          {"hydrostatic_stiffness_n_per_m", g.hydrostatic_stiffness}};
  };
  nlohmann::json cases = nlohmann::json::array();
  for (const ControlCaseResult& r : st.cases) {
    nlohmann::json axes = nlohmann::json::array();
    for (const Axis& a : r.spec.axes) axes.push_back({{"key", a.key}, {"values", a.values}});
    nlohmann::json best = nlohmann::json::object();
    for (std::size_t a = 0; a < r.best.size(); ++a) best[r.spec.axes[a].key] = r.best[a];
    nlohmann::json c = {{"name", r.spec.name},
                        {"title", r.spec.title},
                        {"csv", r.spec.csv},
                        {"sea", r.spec.sea},
                        {"window", r.spec.window},
                        {"settings", r.spec.settings},
                        {"axes", axes},
                        {"runs", r.table.rows},
                        {"seeds", r.seeds},
                        {"best", best},
                        {"best_setting", setting_text(r)},
                        {"mean_electrical_power_w", r.electrical_w},
                        {"mean_mechanical_power_w", r.mechanical_w},
                        {"mean_pto_absorbed_power_w", r.absorbed_w},
                        {"mean_pto_returned_power_w", r.returned_w},
                        {"peak_pto_force_n", r.peak_force_n},
                        {"peak_pto_force_rate_n_per_s", r.peak_force_rate_n_per_s},
                        {"peak_excursion_m", r.peak_excursion_m},
                        {"peak_speed_m_per_s", r.peak_speed_m_per_s},
                        {"latched_fraction", r.latched_fraction},
                        {"declutched_fraction", r.declutched_fraction},
                        {"constraint_violation", r.constraint_violation}};
    if (run_statistics) c["wall_s"] = r.wall_s;
    cases.push_back(c);
  }
  nlohmann::json j = {
      {"study", "controls"},
      {"quick", st.quick},
      {"cases", cases},
      {"conjugate_gains_regular", gains(st.regular_gains)},
      {"conjugate_gains_irregular", gains(st.irregular_gains)},
      {"wecsim_reactive_gains", {{"kp_n_s_per_m", kReactiveKp}, {"ki_n_per_m", kReactiveKi}}},
      {"base_config", config_to_json(base)}};
  if (run_statistics) j["threads"] = st.threads;
  return j;
}

std::string controls_study_table(const ControlsStudy& st) {
  std::string t =
      "| case | sea | runs | best setting | P electrical [kW] | P mechanical [kW] | returned "
      "[kW] | peak force [kN] | peak force rate [kN/s] | peak abs(z) [m] | peak abs(v) [m/s] | "
      "latched / declutched | constraint violation |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ControlCaseResult& r : st.cases) {
    const bool differ = std::abs(r.mechanical_w - r.electrical_w) > 1e-9 * std::abs(r.mechanical_w);
    std::string held = "-";
    if (r.spec.name == "latch") held = fmt::format("{:.3f} latched", r.latched_fraction);
    if (r.spec.name == "declutch") held = fmt::format("{:.3f} declutched", r.declutched_fraction);
    t += fmt::format(
        "| {} | {} | {}{} | {} | {:.2f} | {} | {:.2f} | {:.0f} | {:.0f} | {:.3f} | {:.3f} | {} | "
        "{} |\n",
        r.spec.name, r.spec.sea, r.table.rows,
        r.seeds > 1 ? fmt::format(" ({} seeds)", r.seeds) : "", setting_text(r),
        r.electrical_w / 1e3, differ ? fmt::format("{:.2f}", r.mechanical_w / 1e3) : "same",
        r.returned_w / 1e3, r.peak_force_n / 1e3, r.peak_force_rate_n_per_s / 1e3,
        r.peak_excursion_m, r.peak_speed_m_per_s, held,
        r.spec.name == "mpc" ? fmt::format("{:.3g}", r.constraint_violation) : "-");
  }
  const auto& g = st.regular_gains;
  const auto& h = st.irregular_gains;
  t += fmt::format(
      "\nComplex-conjugate gains of the BEM database: at T = {} s, Kp = {:.5g} N s/m, Ki = {:.5g} "
      "N/m (WEC-Sim's: Kp = {:.5g}, Ki = {:.5g}); at Tp = {} s (reactive_irregular), Kp = {:.5g}, "
      "Ki = {:.5g}. C33 = {:.5g} N/m.\n",
      num(kRegularPeriod), g.damping, g.stiffness, kReactiveKp, kReactiveKi, num(kIrregularTp),
      h.damping, h.stiffness, g.hydrostatic_stiffness);
  if (st.quick)
    t += "Quick mode (--quick): fewer points and shorter runs; not the suite's numbers.\n";
  return t;
}

std::string write_controls_sphere(const std::string& out_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw IoError(fmt::format("cannot create '{}': {}", out_dir, ec.message()));
  const std::string path = (fs::path(out_dir) / "sphere.out").string();
  if (!fs::is_regular_file(path, ec) || read_file(path) != controls_sphere_out()) {
    write_file_atomic(path, controls_sphere_out());
  }
  return path;
}

void write_controls_study_files(const ControlsStudy& st, const Config& base,
                                const std::string& out_dir, const std::vector<std::string>& plots) {
  namespace fs = std::filesystem;
  write_file_atomic((fs::path(out_dir) / "table.md").string(), controls_study_table(st));
  nlohmann::json results = controls_study_to_json(st, base, false);
  results["plots"] = plots;
  write_file_atomic((fs::path(out_dir) / "study.json").string(), results.dump(2) + "\n");
}

}  // namespace wavebuoy
