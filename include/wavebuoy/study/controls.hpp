// `study controls`: WEC-Sim's Controls suite (examples/Controls: passive, reactive, latching,
// declutching, MPC) on the IEA OES Task 10 sphere in one call (docs/guide/study.md). Every case is
// a sweep through the study engine (run_sweep: parallel, the same bytes for any thread count, its
// CSV resumable), on the linear PTO's control policies (docs/model.md §17).
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/study/sweep.hpp"

namespace wavebuoy {

// The WAMIT report of the OES Task 10 sphere (data/sphere.out, compiled in; data/README.md gives
// its origin): the study's default BEM database.
const std::string& controls_sphere_out();

// The sphere's case (R 5 m, m 261 800 kg, rho 1000, g 9.81, no drag, BEM radiation from
// `bem_file`, linear hydrostatics and excitation, the linear PTO, 400 s) as "key=value" settings,
// applied on top of the defaults before the caller's configuration.
std::vector<std::string> controls_base_settings(const std::string& bem_file);

// The complex-conjugate (reactive) gains of the configuration's buoy at angular frequency omega:
// Kp = B(omega), Ki = omega^2 (m + A(omega)) - C33 (pto.damping, pto.stiffness), from its BEM
// database (A, B interpolated linearly in omega) and the run's C33.
struct ConjugateGains {
  double omega = 0.0;
  double damping = 0.0;    // Kp [N s/m]
  double stiffness = 0.0;  // Ki [N/m]
  double added_mass = 0.0, radiation_damping = 0.0, hydrostatic_stiffness = 0.0;
};
ConjugateGains conjugate_gains(const Config& config, double omega);

// One case of the suite: a sweep of `axes` on the base with `settings` applied.
struct ControlCase {
  std::string name;    // "passive"
  std::string title;   // "Passive (P): Kp sweep"
  std::string csv;     // "passive.csv" in the output folder
  std::string sea;     // "regular H 2.5 m, T 9.6664 s"
  std::string window;  // "last 10 periods: 303.336-400 s"
  // key=value on top of the base (the sea, the policy, the fixed gains, the window).
  std::vector<std::string> settings;
  std::vector<Axis> axes;  // the last may be wave.seed (results are then averaged over seeds)
};

struct ControlsStudyOptions {
  std::string out_dir;  // where the CSVs go (created if missing)
  unsigned threads = 0;
  bool quick = false;  // fewer points and shorter runs (tests)
  // Called with (case, done, total); returning false stops (the sweeps' journals remain).
  std::function<bool(const std::string&, std::size_t, std::size_t)> progress;
};

// The cases: passive, reactive, latch, declutch, then in the JONSWAP sea passive_irregular,
// reactive_irregular (the complex-conjugate gains at Tp) and mpc. `base` is the sphere's
// validated configuration (it gives the BEM database of the conjugate gains).
std::vector<ControlCase> controls_cases(const Config& base, bool quick);
// The configuration of a case before its axes are applied (ConfigError located at the case).
Config controls_case_config(const Config& base, const ControlCase& c);

// A case's results: the sweep's table and its best setting (by mean electrical power, averaged
// over the seeds when the last axis is wave.seed).
struct ControlCaseResult {
  ControlCase spec;
  Config config;  // controls_case_config
  SweepTable table;
  std::vector<double> best;  // the best setting: one value per axis other than wave.seed
  std::size_t seeds = 1;
  // At the best setting (means over the seeds; peaks and violation: the largest).
  double electrical_w = 0.0, mechanical_w = 0.0, absorbed_w = 0.0, returned_w = 0.0;
  double peak_force_n = 0.0, peak_force_rate_n_per_s = 0.0, peak_excursion_m = 0.0,
         peak_speed_m_per_s = 0.0, latched_fraction = 0.0, declutched_fraction = 0.0,
         constraint_violation = 0.0;
  double wall_s = 0.0;
};

struct ControlsStudy {
  std::vector<ControlCaseResult> cases;
  ConjugateGains regular_gains;    // at the regular wave's period (beside WEC-Sim's Kp, Ki)
  ConjugateGains irregular_gains;  // at Tp (the reactive_irregular case's gains)
  bool quick = false;
  unsigned threads = 1;
};

ControlsStudy run_controls_study(const Config& base, const ControlsStudyOptions& options);
// The sweep CSVs run_controls_study writes in options.out_dir (each with "<csv>.partial" and
// "<csv>.json"), for checking them before the study runs.
std::vector<std::string> controls_study_sweeps(const ControlsStudyOptions& options);
// The cases' CSV names, in the order of controls_cases.
const std::vector<std::string>& controls_case_files();
// The study's results (with `run_statistics`, the threads and wall times too: study.json has
// results only, so that a rerun writes the same bytes).
nlohmann::json controls_study_to_json(const ControlsStudy& study, const Config& base,
                                      bool run_statistics = true);
// The table of the cases' best settings, as Markdown.
std::string controls_study_table(const ControlsStudy& study);

// The study's default database: controls_sphere_out() as "<out_dir>/sphere.out" (the folder
// created if missing), written atomically unless the same bytes are there; returns its path.
std::string write_controls_sphere(const std::string& out_dir);
// table.md and study.json (controls_study_to_json without run statistics, with `plots`) in
// out_dir, atomically.
void write_controls_study_files(const ControlsStudy& study, const Config& base,
                                const std::string& out_dir, const std::vector<std::string>& plots);

}  // namespace wavebuoy
