// Power matrix and annual energy production (IEC TS 62600-100): mean electrical power per
// Hm0 x Te sea state (over random-phase seeds), capture width, and the annual energy at a site
// from its scatter table.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/sea/ndbc.hpp"
#include "wavebuoy/study/sweep.hpp"

namespace wavebuoy {

// IEC TS 62600-100 omnidirectional energy flux of the sea state of a configuration [W/m]:
// deep water rho g^2 Hm0^2 Te / (64 pi) (docs/model.md §9); finite depth by quadrature of the
// spectrum with the group velocity at the depth. Uses wave.hs, wave.te (or tp), wave.gamma.
double sea_state_flux(const Config& config);

// The configuration of one matrix cell's runs: a spectral sea (jonswap unless the design asks for
// pm), given by wave.hs and wave.te (wave.tp = 0), lasting `duration`.
Config sea_state_config(const Config& design, double hs, double te, double seed, double duration);

struct MatrixOptions {
  std::vector<double> hs, te;  // bin centres [m], [s]
  int seeds = 3;               // random-phase realisations per bin: wave.seed + 0 .. seeds - 1
  double duration = 1200.0;    // [s] per run
  unsigned threads = 0;        // 0 = all cores
  // The per-run CSV (the sweep of wave.hs x wave.te x wave.seed; journal out + ".partial",
  // manifest out + ".json"): every run is kept, and an interrupted matrix resumes from it.
  std::string runs_out;
  bool resume = false;
  std::function<bool(std::size_t, std::size_t, std::size_t)> progress;
  // Several processes (MPI ranks) share the runs, as in run_sweep; only the root aggregates.
  SweepTransport* transport = nullptr;
};

struct PowerMatrix {
  std::vector<double> hs, te;  // bin centres
  int seeds = 0;
  double width = 1.0;  // characteristic width of the device (sphere diameter) [m]
  // Per bin, hs-major (index i * te.size() + j):
  std::vector<double> power;    // mean electrical power over the seeds [W]
  std::vector<double> spread;   // sample standard deviation over the seeds [W] (0 for 1 seed)
  std::vector<double> flux;     // energy flux J [W/m]
  std::vector<double> capture;  // capture width P / J [m]
  [[nodiscard]] std::size_t index(std::size_t i, std::size_t j) const { return i * te.size() + j; }
};

struct MatrixReport {
  bool root = true;  // false on the other ranks of a shared matrix: no matrix, nothing written
  PowerMatrix matrix;
  std::size_t runs = 0, computed = 0;
  double wall_s = 0.0;
  unsigned threads = 0;
};

// A matrix (and an `aep` that simulates) runs spectral seas, each bin's JONSWAP (or PM) sea:
// ConfigError (at `type_given`) for a wave.type that would be replaced: spectrum or record, and
// regular when it was given (`type_given`: where wave.type was set; empty or "default" for the
// default regular wave, which is replaced by JONSWAP as documented).
void check_matrix_sea(const Config& design, const SourceLocation& type_given);

// Runs the matrix through run_sweep (threads, journal, resume) and aggregates the seeds.
// ConfigError for a bin centre given twice, a wave.type check_matrix_sea refuses, or more than
// kMaxGridCases runs.
MatrixReport run_power_matrix(const Config& design, const MatrixOptions& options);

// Long-format CSV: hs_m, te_s, mean_power_w, std_power_w, energy_flux_w_per_m, capture_width_m,
// capture_width_ratio, seeds. The JSON has the same per bin plus the axes.
std::string power_matrix_csv(const PowerMatrix& m);
nlohmann::json power_matrix_json(const PowerMatrix& m);
// Reads power_matrix_csv's output back (a UTF-8 BOM is skipped). Throws ConfigError
// (file:line:column) for a malformed row, a non-finite number, a bin centre or seed count <= 0, a
// negative power, spread, flux or width, a duplicate bin, or an incomplete Hm0 x Te grid;
// read_power_matrix throws "LABEL PATH: ..." for a directory or an unreadable file.
PowerMatrix parse_power_matrix_csv(const std::string& text, const std::string& origin);
PowerMatrix read_power_matrix(const std::string& path, const std::string& label = "");

// IEC TS 62600-100 annual energy production: AEP = 8766 h x sum P_ij f_ij.
struct AepResult {
  double aep_kwh = 0.0;
  double mean_power_w = 0.0;         // sum P_ij f_ij (sea states outside the matrix count as 0)
  double mean_flux_w_per_m = 0.0;    // mean J over every sea state of the record
  double capture_width_ratio = 0.0;  // mean power / (mean J x width)
  double outside_share = 0.0;        // share of the sea states (hours) outside the matrix
  double records = 0.0;
  std::vector<double> bin_power;  // P per bin of the scatter table [W] (hs-major)
  // From the runs of a design (annual_energy of a Config): every summary output at the site, by
  // its summary name: a peak_* output is the largest over the runs, any other the
  // occurrence-weighted mean over the occupied bins. Empty for the annual energy of a matrix.
  std::vector<std::pair<std::string, double>> outputs;
};
inline constexpr double kHoursPerYear = 8766.0;

// AEP from a power matrix: the scatter table must be on the matrix's bins (same centres).
AepResult annual_energy(const PowerMatrix& matrix, const ScatterTable& site, const Config& design);

struct AepOptions {
  int seeds = 1;             // realisations per occupied bin
  double duration = 1200.0;  // [s] per run
  unsigned threads = 0;      // 0 = all cores; 1 = in the calling thread (for nested parallelism)
  // A study's seas (each sea state's synthesis done once over many designs); nullptr: none.
  SeaCache* seas = nullptr;
  // How the caller names `duration` and `seeds` in messages (the program: "--aep-duration 60").
  std::string duration_label = "aep duration", seeds_label = "aep seeds";
};
// The handover for `optimize --objective aep`: the annual energy of a design at a site, running
// the occupied bins of the scatter table only (in parallel, deterministic for any thread count).
AepResult annual_energy(const Config& design, const ScatterTable& site, const AepOptions& options);
// What annual_energy checks before it runs (ConfigError): seeds >= 1, at most kMaxGridCases runs,
// each sea state's run a valid configuration (named by options' labels and the sea state).
void check_aep_options(const Config& design, const ScatterTable& site, const AepOptions& options);

// How a site's records become the design's sea states: the period conversion of the spectral
// shape the runs use (Pierson-Moskowitz for wave.type = pm, else JONSWAP wave.gamma).
ScatterOptions site_scatter_options(const Config& design, PeriodSource period);

// Load control scheduled on the sea state (docs/model.md §4's relay, its threshold L chosen per sea
// state, as a controller that knows the hourly Hm0 and Te would): per occupied bin, the candidate
// L with the highest mean power on *selection* seeds (wave.seed + 1000 + s), then the annual
// energy of that schedule and of the design's fixed L on the *evaluation* seeds (wave.seed + s),
// so that the comparison is out of sample.
struct ScheduledAep {
  std::vector<double> candidates;
  std::vector<double> threshold;  // per scatter bin (hs-major); NaN where the site has no record
  AepResult fixed;                // the design's own control.threshold_rpm
  AepResult scheduled;
};
ScheduledAep scheduled_threshold_aep(const Config& design, const ScatterTable& site,
                                     const std::vector<double>& candidates,
                                     const AepOptions& options);

// Mean J of the sea states of a scatter table (each bin at its centre), for a design's water.
double mean_site_flux(const ScatterTable& site, const Config& design);

}  // namespace wavebuoy
