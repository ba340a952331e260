// `study paper`: the paper's §System Optimization (docs/model.md §8) in one call — the three 1-D
// sweeps with the paper's ranges and steps, the joint brute-force grid, the NLopt route, and the
// paper's optima evaluated in this model.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/study/optimize.hpp"

namespace wavebuoy {

// One 1-D sweep around the base design.
struct StudyCurve {
  std::string key;     // e.g. "pto.gear_ratio"
  std::string symbol;  // "GR"
  std::string unit;    // "-"
  std::string spec;    // "pto.gear_ratio=0.5:5:0.1"
  std::string csv;     // the sweep's CSV file
  std::vector<double> x, power_w, peak_tension_n;
  double best_x = 0.0, best_power_w = 0.0;
  double paper_optimum = 0.0;           // the paper's 1-D optimum
  double power_at_paper_optimum = 0.0;  // this model's power there
};

struct PaperStudy {
  std::vector<StudyCurve> curves;  // I, GR, L
  // The joint grid (the product of the three ranges).
  std::string joint_csv;
  std::size_t joint_cases = 0;
  double joint_wall_s = 0.0;
  std::vector<double> joint_best;  // I, GR, L
  double joint_best_power_w = 0.0;
  std::vector<double> paper_joint = {0.18, 2.2, 190.0};
  double power_at_paper_joint = 0.0;
  double base_power_w = 0.0;  // Table 1
  // The NLopt route on the same bounds.
  OptimizeResult nlopt;
  unsigned threads = 1;
};

struct PaperStudyOptions {
  std::string out_dir;  // where the CSVs go (created if missing)
  unsigned threads = 0;
  std::size_t nlopt_evaluations = 500;
  bool joint = true;  // run the 86,756-case joint grid
  // Called with (stage, done, total); returning false stops (the sweeps' journals remain).
  std::function<bool(const std::string&, std::size_t, std::size_t)> progress;
};

// The ranges of the paper (docs/model.md §8): I 0.05:0.5:0.01, GR 0.5:5:0.1, L 0:200:5.
const std::vector<std::string>& paper_axes();

PaperStudy run_paper_study(const Config& base, const PaperStudyOptions& options);
// The sweep CSVs run_paper_study writes in options.out_dir (each with its journal "<csv>.partial"
// and manifest "<csv>.json"), for checking them before the study runs.
std::vector<std::string> paper_study_sweeps(const PaperStudyOptions& options);
// The study's results; with `run_statistics`, also the thread count and wall times (the
// program's --json on stdout has them; the study.json file holds results only, so that a study
// resumed writes the same bytes).
nlohmann::json paper_study_to_json(const PaperStudy& study, const Config& base,
                                   bool run_statistics = true);
// The table of optima, wavebuoy beside the paper, as Markdown.
std::string paper_study_table(const PaperStudy& study);

}  // namespace wavebuoy
