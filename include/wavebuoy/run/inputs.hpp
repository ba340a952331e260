// The inputs of a run derived from its configuration (docs/model.md §1, §2), above the model: the
// model (model/, sea/) knows no configuration, and the configuration's files (spectra, records)
// are read here. A study loads each distinct sea once and shares it, immutable (SeaCache).
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

#include "wavebuoy/bem/database.hpp"
#include "wavebuoy/config/config.hpp"
#include "wavebuoy/model/bench_system.hpp"
#include "wavebuoy/model/buoy_system.hpp"
#include "wavebuoy/model/hull.hpp"
#include "wavebuoy/sea/spectra.hpp"

namespace wavebuoy {

// docs/model.md §1, §4: the drivetrain constants and the load relay of a configuration (buoy and
// bench alike).
Drivetrain drivetrain_params(const Config& config);
LoadRelay relay_params(const Config& config);

// docs/model.md §1: the buoy's physical parameters, with a sea already loaded.
BuoyParams buoy_params(const Config& config, const Sea& sea);
// Same, loading the configuration's sea (sea_from_config).
BuoyParams buoy_params(const Config& config);
// docs/model.md §14: whether a configuration asks for any of the Cummins dynamics' options
// (radiation, a hydrostatics or excitation variant, a linear PTO or none, an initial state): such
// a run takes a Cummins system (and not the SIMD batch).
bool cummins_active(const Config& config);
// docs/model.md §14: the options of the Cummins dynamics for the configuration and its sea: the
// radiation realisation (fitted once per database and shared: cummins_hydro), C33, the linear
// excitation per component, the PTO, the initial state. Throws ConfigError naming the keys.
CumminsParams cummins_params(const Config& config, const Sea& sea);
// docs/model.md §14, §17: the hydrostatic stiffness C33 [N/m] of the run: the linear
// hydrostatics' (p.stiffness), else the sphere's waterplane rho g pi (R^2 - z_eq^2) at the static
// equilibrium.
double hydrostatic_stiffness(const Config& config, const CumminsParams& p);
// docs/model.md §14.2, "The body check", and §14.8: the tolerances by which a BEM database must
// describe the buoy: its hull at the draft of the run (hull_draft).
struct BodyCheck {
  static constexpr double volume = 0.03;     // |V_file - V_hull(draft)| <= 3 % of V_hull
  static constexpr double stiffness = 0.05;  // |C33 - rho g A_wp(draft)| <= 5 % of it
  // The sphere: A_inf / (rho (2/3) pi R^3) (the hemisphere's is 0.5).
  static constexpr double added_mass_inf_lo = 0.25, added_mass_inf_hi = 1.0;
  // Any other hull: A_inf / (rho (4/3) r_max^3), the floating disk of its largest radius's
  // infinite-frequency added mass (the WEC-Sim cylinder's 1.46, the WaveBot's 0.90, RM3's float
  // 0.92, the hemisphere's 0.79).
  static constexpr double added_mass_inf_disk_lo = 0.25, added_mass_inf_disk_hi = 4.0;
  static constexpr double excitation = 0.25;  // |X| <= 1.25 rho g A_max (pi R^2 for the sphere)
};
// docs/model.md §14.8: the draft at which a configuration's hull meets the water, for the body
// check and `wavebuoy hull`: buoy.draft when given, else the static equilibrium of buoy.mass (or
// rho V at buoy.draft) with the spool tension T0.
struct HullDraft {
  double water_level = 0.0;    // still water in body coordinates (the reference point at -this)
  double draft = 0.0;          // keel depth [m]
  double z_equilibrium = 0.0;  // the reference point's height at the static equilibrium [m]
  std::string origin;          // how it was found, naming the keys
};
HullDraft hull_draft(const Config& config, const hull::Hull& hull);
// docs/model.md §14.2, §14.8: the body check of a database (at the configuration's rho, g)
// against the configuration's hull at hull_draft: volume, C33, A_inf, |X| within BodyCheck.
// Throws ConfigError (key hydro.bem_file) naming the numbers and keys.
void check_bem_body(const Config& config, const HeaveDatabase& db);
// docs/model.md §14: reads, checks (BodyCheck; the fit's criteria unless hydro.accept_poor_fit)
// and fits the configuration's database or Hulme's table, as cummins_params does; a ConfigError
// names hydro.bem_file. Nothing to do without radiation or a database. Studies call it for every
// case before they run one.
void check_hydro_inputs(const Config& config);
// docs/model.md §14.5: the radiation fit a configuration uses, for the --json outputs: source,
// order, r2, the errors, met, accepted_poor_fit, warnings; null without radiation.
nlohmann::json radiation_fit_json(const Config& config);
// docs/model.md §7: the bench's parameters.
BenchParams bench_params(const Config& config);

// The spectrum a configuration asks for (pm, jonswap: on the synthesis grid; spectrum: the
// measured bins within [f_min, f_max], read from its swden file); empty for regular and record
// seas.
DiscreteSpectrum config_spectrum(const Config& config);
// The sea of any configuration (docs/model.md §2): regular wave, synthesis or record. Throws
// ConfigError / IoError for files that cannot be used.
Sea sea_from_config(const Config& config);

// The seas of a study: each distinct sea (same wave section and gravity) is loaded from its files
// and synthesised once, then shared, immutable, by every case that has it. Thread-safe.
class SeaCache {
 public:
  // The sea of `config` (sea_from_config), computed on the first request.
  [[nodiscard]] std::shared_ptr<const Sea> get(const Config& config);
  [[nodiscard]] std::size_t size() const;
  // A study with more distinct seas than this (a large power matrix) starts the cache afresh.
  static constexpr std::size_t max_entries = 4096;

 private:
  mutable std::mutex mu_;
  std::map<std::string, std::shared_ptr<const Sea>, std::less<>> seas_;
};

}  // namespace wavebuoy
