// `wavebuoy study paper`: the paper's §System Optimization in one command (docs/model.md §8): the
// three 1-D sweeps, the joint grid, the NLopt route, a table beside the paper's optima, CSVs and
// the curves as PNG/SVG.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include "cli_common.hpp"
#include "commands.hpp"
#include "plot.hpp"
#include "wavebuoy/io/io.hpp"
#include "wavebuoy/report/report.hpp"
#include "wavebuoy/study/controls.hpp"
#include "wavebuoy/study/study.hpp"

namespace wavebuoy::cli {

namespace {

struct StudyCommandOptions {
  ConfigOptions config;
  std::string out_dir;
  std::string format = "both";
  unsigned threads = 0;
  std::size_t evaluations = 500;
  bool no_joint = false;
  bool json = false;
  std::string report;
};

// One 1-D curve: mean power (left axis) and peak tension (right axis) vs the varied key, with the
// paper's optimum and this model's optimum marked.
void plot_curve(const StudyCurve& c, const Config& base, const std::string& path) {
  std::string data;
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    data += fmt::format("{} {} {}\n", c.x[i], c.power_w[i], c.peak_tension_n[i]);
  }
  const std::string title = fmt::format(
      "Mean electrical power vs {} ({}), the paper's 1-D sweep {}\nTable 1 otherwise: wave A = "
      "{:g} m, F = {:g} Hz, rk4 dt = {:g} s, {:g} s\nwavebuoy optimum {} = {:g} ({:.1f} W); the "
      "paper's {:g} gives {:.1f} W here",
      c.symbol, c.key, c.spec, base.wave.amplitude, base.wave.frequency, base.sim.dt,
      base.sim.duration, c.symbol, c.best_x, c.best_power_w, c.paper_optimum,
      c.power_at_paper_optimum);
  const std::string body = fmt::format(
      "set title {} noenhanced\nset grid\nset key bottom right\n"
      "set xlabel {} noenhanced\nset ylabel 'mean electrical power [W]'\n"
      "set y2label 'peak chain tension [N]'\nset y2tics\nset ytics nomirror\n"
      "set arrow from {},graph 0 to {},graph 1 nohead dt 2 lw 1.5 lc rgb '#cc0000'\n"
      "set label 'paper optimum' at {},graph 0.05 offset 0.5,0 tc rgb '#cc0000'\n"
      "plot DATA using 1:2 with linespoints pt 7 ps 0.8 lw 2 title 'mean electrical power' axes "
      "x1y1, DATA using 1:3 with lines dt 3 lw 1.5 title 'peak tension' axes x1y2, '+' using "
      "({}):({}) with points pt 6 ps 3 lw 2 title 'wavebuoy optimum' axes x1y1\n",
      gnuplot_text(title), gnuplot_quote(fmt::format("{} {} [{}]", c.key, c.symbol, c.unit)),
      c.paper_optimum, c.paper_optimum, c.paper_optimum, c.best_x, c.best_power_w);
  run_gnuplot(data, body, path);
}

class StageProgress {
 public:
  StageProgress() : tty_(::isatty(2) != 0) {}
  bool operator()(const std::string& stage, std::size_t done, std::size_t total) {
    if (!tty_) return true;
    std::fprintf(stderr, "\r%-12s %zu/%zu cases ", stage.c_str(), done, total);
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
    return true;
  }

 private:
  bool tty_;
};

void run_study_command(const StudyCommandOptions& o) {
  check_output("--out-dir", o.out_dir, OutputKind::folder);
  check_output("--report", o.report);
  const Config base = o.config.build();
  PaperStudyOptions so;
  so.out_dir = o.out_dir;
  so.threads = o.threads;
  so.nlopt_evaluations = o.evaluations;
  so.joint = !o.no_joint;
  namespace fs = std::filesystem;
  static const char* names[] = {"power_vs_inertia", "power_vs_gear_ratio", "power_vs_threshold"};
  auto plot_path = [&](std::size_t i, const char* ext) {
    return (fs::path(o.out_dir) / (std::string(names[i]) + ext)).string();
  };
  // Every file the study writes in the folder, checked before it runs (in a folder still to be
  // made, there is none yet).
  if (fs::is_directory(o.out_dir)) {
    for (const std::string& csv : paper_study_sweeps(so)) {
      for (const char* suffix : {"", ".partial", ".json"}) {
        check_output("--out-dir", csv + suffix, OutputKind::journaled);
      }
    }
    for (const char* file : {"table.md", "study.json"}) {
      check_output("--out-dir", (fs::path(o.out_dir) / file).string());
    }
    for (std::size_t i = 0; i < 3; ++i) {
      for (const char* ext : {".png", ".svg"}) {
        if (o.format != "both" && o.format != std::string(ext + 1)) continue;
        check_output("--out-dir", plot_path(i, ext), OutputKind::plot);
      }
    }
  }
  auto bar = std::make_shared<StageProgress>();
  so.progress = [bar](const std::string& s, std::size_t d, std::size_t t) {
    return (*bar)(s, d, t);
  };
  const PaperStudy st = run_paper_study(base, so);
  std::vector<std::string> plots;
  for (std::size_t i = 0; i < st.curves.size(); ++i) {
    for (const char* ext : {".png", ".svg"}) {
      if (o.format != "both" && o.format != std::string(ext + 1)) continue;
      const std::string path = plot_path(i, ext);
      plot_curve(st.curves[i], base, path);
      plots.push_back(path);
    }
  }
  const std::string table = paper_study_table(st);
  write_file_atomic((fs::path(o.out_dir) / "table.md").string(), table);
  nlohmann::json results = paper_study_to_json(st, base, false);
  results["plots"] = plots;
  write_file_atomic((fs::path(o.out_dir) / "study.json").string(), results.dump(2) + "\n");
  if (!o.report.empty()) (void)report::write_report(o.report, report::read_documents(o.out_dir));
  if (o.json) {
    nlohmann::json j = paper_study_to_json(st, base);
    j["plots"] = plots;
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::cout << "wavebuoy study paper: the paper's System Optimization (docs/model.md §8)\n\n"
            << table << "\nfiles in " << o.out_dir
            << ": sweep_*.csv, joint_grid.csv, table.md, study.json";
  for (const auto& p : plots) std::cout << ", " << fs::path(p).filename().string();
  std::cout << '\n';
}

struct ControlsCommandOptions {
  ConfigOptions config;
  std::string out_dir;
  std::string bem;
  unsigned threads = 0;
  bool quick = false;
  bool json = false;
  std::string report;
};

// The figures of `study controls`: each case's sweep but the seed-only ones (their runs are in
// the table and the CSV), drawn by plot_sweep.
std::vector<std::string> controls_plot_names() {
  return {"passive", "reactive", "latch", "declutch", "passive_irregular"};
}

void plot_controls_case(const ControlCaseResult& r, const std::string& path) {
  SweepPlot p;
  static const std::map<std::string, std::string> labels = {
      {"pto.damping", "PTO damping Kp [N s/m]"},
      {"pto.stiffness", "PTO stiffness Ki [N/m]"},
      {"control.latch_time", "latch time T_L [s]"},
      {"control.declutch_time", "declutch time T_D [s]"},
      {"wave.seed", "wave.seed"}};
  for (const Axis& a : r.spec.axes) {
    p.axes.push_back(a.key);
    p.axis_labels.push_back(labels.count(a.key) ? labels.at(a.key) : a.key);
  }
  p.heatmap = r.spec.name == "reactive";
  if (p.heatmap) {
    p.y = {"mean_electrical_power_w"};
    p.y_labels = {"mean electrical power [W]"};
  } else {
    p.y = {"mean_electrical_power_w", "peak_pto_force_n", "peak_excursion_m"};
    p.y_labels = {"mean electrical power [W]", "peak PTO force [N]", "peak excursion |z| [m]"};
  }
  p.title = fmt::format("wavebuoy study controls: {}\n{}, averaged over {}", r.spec.title,
                        r.spec.sea, r.spec.window);
  plot_sweep(r.table, p, path);
}

void run_controls_command(ControlsCommandOptions o) {
  namespace fs = std::filesystem;
  check_output("--out-dir", o.out_dir, OutputKind::folder);
  check_output("--report", o.report);
  const bool builtin_bem = o.bem.empty();
  const std::string bem = builtin_bem ? (fs::path(o.out_dir) / "sphere.out").string() : o.bem;
  ControlsStudyOptions so;
  so.out_dir = o.out_dir;
  so.threads = o.threads;
  so.quick = o.quick;
  auto plot_path = [&](const std::string& name) {
    return (fs::path(o.out_dir) / (name + ".png")).string();
  };
  // Every file the study writes in the folder, checked before it runs.
  if (fs::is_directory(o.out_dir)) {
    for (const std::string& csv : controls_study_sweeps(so)) {
      for (const char* suffix : {"", ".partial", ".json"}) {
        check_output("--out-dir", csv + suffix, OutputKind::journaled);
      }
    }
    for (const char* file : {"table.md", "study.json"}) {
      check_output("--out-dir", (fs::path(o.out_dir) / file).string());
    }
    if (builtin_bem) check_output("--out-dir", bem);
    for (const std::string& name : controls_plot_names()) {
      check_output("--out-dir", plot_path(name), OutputKind::plot);
    }
  }
  // The sphere's case, then --config and --set (validated before anything is written).
  o.config.base_overrides = controls_base_settings(bem);
  const Config base = o.config.build();  // validated without reading the database
  // The compiled-in sphere.out (data/README.md), written once: a rerun finds the same bytes.
  if (builtin_bem) (void)write_controls_sphere(o.out_dir);
  auto bar = std::make_shared<StageProgress>();
  so.progress = [bar](const std::string& s, std::size_t d, std::size_t t) {
    return (*bar)(s, d, t);
  };
  const ControlsStudy st = run_controls_study(base, so);
  std::vector<std::string> plots;
  for (const ControlCaseResult& r : st.cases) {
    const auto names = controls_plot_names();
    if (std::find(names.begin(), names.end(), r.spec.name) == names.end()) continue;
    const std::string path = plot_path(r.spec.name);
    plot_controls_case(r, path);
    plots.push_back(path);
  }
  write_controls_study_files(st, base, o.out_dir, plots);
  if (!o.report.empty()) (void)report::write_report(o.report, report::read_documents(o.out_dir));
  const std::string table = controls_study_table(st);
  if (o.json) {
    nlohmann::json j = controls_study_to_json(st, base);
    j["plots"] = plots;
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::cout << "wavebuoy study controls: WEC-Sim's Controls suite on the OES Task 10 sphere\n\n"
            << table << "\nfiles in " << o.out_dir << ":";
  for (const std::string& f : controls_case_files()) std::cout << ' ' << f;
  std::cout << " table.md study.json";
  if (builtin_bem) std::cout << " sphere.out";
  for (const auto& p : plots) std::cout << ' ' << fs::path(p).filename().string();
  std::cout << '\n';
}

}  // namespace

void add_study_command(CLI::App& app) {
  auto* study = app.add_subcommand("study", "Reproduce a published study in one command");
  study->require_subcommand(1);
  auto o = std::make_shared<StudyCommandOptions>();
  auto* sub = study->add_subcommand(
      "paper",
      "The paper's System Optimization: 1-D sweeps of I, GR and L, the joint grid, NLopt, "
      "the table beside the paper's optima, CSVs and plots");
  // The paper's scheme: RK4, dt = 0.02 s (Table 1); --scheme / --set override it.
  o->config.base_overrides = {"sim.scheme=rk4"};
  o->config.add_to(*sub);
  sub->add_option("--out-dir", o->out_dir, "Folder for the CSVs, table, JSON and plots")
      ->required();
  sub->add_option("--format", o->format, "Plot format: png, svg or both")
      ->check(CLI::IsMember({"png", "svg", "both"}))
      ->capture_default_str();
  sub->add_option("-j,--threads", o->threads, "Worker threads (0 = all cores)")
      ->capture_default_str();
  sub->add_option("--max-evals", o->evaluations, "Simulation budget of the NLopt route")
      ->capture_default_str();
  sub->add_flag("--no-joint", o->no_joint, "Skip the 86,756-case joint grid");
  sub->add_flag("--json", o->json, "Print the study as JSON (also written to study.json)");
  sub->add_option("--report", o->report,
                  "Write an HTML report (the table, the interactive curves and the joint grid's "
                  "heat map, the configuration)");
  sub->callback([o] { run_study_command(*o); });

  auto c = std::make_shared<ControlsCommandOptions>();
  auto* ctl = study->add_subcommand(
      "controls",
      "WEC-Sim's Controls suite on the OES Task 10 sphere: passive, reactive, latching, "
      "declutching and MPC, the table of the best settings, CSVs and plots");
  c->config.add_to(*ctl);
  ctl->add_option("--out-dir", c->out_dir, "Folder for the CSVs, table, JSON and plots")
      ->required();
  ctl->add_option("--bem", c->bem,
                  "BEM database of the sphere (.out, .h5, .nc; default: the built-in WAMIT "
                  "sphere.out, written into --out-dir)");
  ctl->add_option("-j,--threads", c->threads, "Worker threads (0 = all cores)")
      ->capture_default_str();
  ctl->add_flag("--quick", c->quick, "Fewer points and shorter runs (a check, not the suite)");
  ctl->add_flag("--json", c->json, "Print the study as JSON (also written to study.json)");
  ctl->add_option("--report", c->report,
                  "Write an HTML report (the table, each case's curves or heat map, the "
                  "configuration)");
  ctl->callback([c] { run_controls_command(*c); });
}

}  // namespace wavebuoy::cli
