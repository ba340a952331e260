// Heave hydrodynamic coefficients of a floating body (docs/model.md §14): read from a BEM database
// (WEC-Sim BEMIO .h5, Capytaine NetCDF, WAMIT .out) or built in (Hulme's floating hemisphere), and
// the state-space fit of its radiation impulse response.
#pragma once

#include <complex>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "wavebuoy/model/radiation.hpp"

namespace wavebuoy {

// Heave (dof 3) coefficients, dimensional, at the database's own rho and g.
// Excitation convention: WAMIT's / BEMIO's e^{+i omega t}: for the incident wave
// eta = a cos(omega t) at the origin the force is Re{X a e^{i omega t}} = a |X| cos(omega t + arg
// X).
struct HeaveDatabase {
  std::string source;  // the file's path, or "hulme"
  std::string format;  // "bemio-h5", "capytaine-nc", "wamit-out", "hulme"
  double rho = 1000.0, g = 9.81;
  double depth = 0.0;              // water depth [m]; <= 0: infinite
  std::vector<double> omega;       // ascending [rad/s]
  std::vector<double> added_mass;  // A33(omega) [kg]
  std::vector<double> damping;     // B33(omega) [kg/s]
  double added_mass_inf = std::numeric_limits<double>::quiet_NaN();  // A33(inf) [kg]
  bool added_mass_inf_computed = false;  // not in the file: computed from A(omega) and K(t)
  std::vector<double> irf_t, irf_k;      // K33(t) [N/m] on t >= 0
  bool irf_computed = false;             // not in the file: computed from B(omega)
  double stiffness = std::numeric_limits<double>::quiet_NaN();  // C33 [N/m]
  double volume = std::numeric_limits<double>::quiet_NaN();     // displaced volume [m^3]
  std::vector<double> headings;                                 // wave headings [rad]
  // [heading][omega], [N/m]; empty when the source has none.
  std::vector<std::vector<std::complex<double>>> excitation, froude_krylov, diffraction;
  // docs/model.md §14.8: the body read from the file (1-based, as WEC-Sim numbers them), how many
  // bodies the file holds and the body's name where the file gives one.
  std::size_t body = 1, bodies = 1;
  std::string body_name;
  // The file's producer where it says (e.g. "capytaine 1.4"), and its excitation convention as
  // read ("wamit" for WAMIT and BEMIO; for Capytaine its incoming_waves_convention, "nemoh" or
  // "wamit", or "capytaine" for a 2.x file without the attribute). Every database holds X in
  // WAMIT's e^{+i omega t} convention whatever the file's (docs/model.md §14.8).
  std::string producer, convention;
  std::string note;  // how A_inf / K(t) were obtained when not read (e.g. Hulme's tail), or empty
  // Physical oddities that were accepted (docs/model.md §14.2, "Checks on reading"): e.g. small
  // negative B(omega) at irregular frequencies. Printed by `hydro` and in every --json using it.
  std::vector<std::string> warnings;

  enum class Excitation { total, froude_krylov, diffraction };
  [[nodiscard]] bool has_excitation() const { return !excitation.empty(); }
  // X(omega) at the heading nearest `heading`, interpolated linearly in omega (modulus and
  // unwrapped phase). Throws ConfigError naming the source outside the database's omega range.
  [[nodiscard]] std::complex<double> excitation_at(Excitation kind, double omega,
                                                   double heading = 0.0) const;
  // The same body at another rho, g (A, B, K scale with rho; C33 and X with rho g).
  [[nodiscard]] HeaveDatabase rescaled(double rho, double g) const;
};

// docs/model.md §14.2, "Checks on reading": the limits every database is held to (each reader
// ends with them, and fit_radiation checks its input against them). Each is justified there.
struct BemLimits {
  static constexpr std::size_t min_frequencies = 10;  // distinct finite positive omega
  static constexpr std::size_t max_frequencies = 20000;
  static constexpr double max_omega = 1000.0;  // rad/s (period 6.3 ms)
  // B(omega) >= -negative_damping * max B; a smaller negative is accepted with a warning.
  static constexpr double negative_damping = 0.05;
  // B at the highest frequency at most this fraction of max B: the range has passed B's peak.
  static constexpr double damping_at_omega_max = 0.5;
  // 0 < A_inf <= added_mass_inf_factor * max |A(omega)|.
  static constexpr double added_mass_inf_factor = 10.0;
  // K(t) computed from B: (time samples) x (frequencies) at most this (about a second of work).
  static constexpr double max_kernel_work = 2e8;
  // K(t) samples, read or computed (BEMIO: 10^4 for 100 s at 0.01 s); the fit's residues use at
  // most fit_samples of them (every k-th).
  static constexpr std::size_t max_kernel_samples = 300000;
  static constexpr std::size_t fit_samples = 4000;
  // Values read from a file's header-sized arrays: at most this many (8 bytes each: 256 MiB).
  static constexpr std::size_t max_values = std::size_t{1} << 25;
};

// Checks a database against BemLimits (ConfigError naming db.source and the quantity); appends
// the accepted oddities to db.warnings. The readers call it; call it on a database built by hand.
void check_database(HeaveDatabase& db);

// Reads a BEM database; the format follows from the extension (.h5, .nc, .out). Errors are
// ConfigError naming the file and the dataset. `body` (1-based, hydro.bem_body) picks one body of
// a multi-body file; 0 = not given: body 1, with a note in db.note naming the body taken and the
// key that picks another. A body beyond the file's is refused (ConfigError, key hydro.bem_body).
HeaveDatabase read_bem_file(const std::string& path, std::size_t body = 0);
// The WAMIT .out report from its text; `origin` names it in errors (file:line).
HeaveDatabase parse_wamit_out(const std::string& text, const std::string& origin,
                              std::size_t body = 0);
// Hulme (1982): the floating hemisphere of radius R, deep water, from the built-in table.
HeaveDatabase hulme_hemisphere(double radius, double rho, double g);

// K(t) = 2/pi int_0^inf B(omega) cos(omega t) dt on the grid t = 0, dt, ..., t_end.
std::vector<double> impulse_response(const HeaveDatabase& db, double dt, double t_end);
// A_inf from A(omega) and K(t), as BEMIO computes it when a database has none.
double infinite_frequency_added_mass(const HeaveDatabase& db);

struct RadiationFitOptions {
  std::size_t max_order = 12;
  double max_kernel_error = 0.01;  // largest |K_fit - K| / max |K| accepted
  double min_r2 = 0.999;           // R^2 of K_fit against K
};
// One order tried by fit_radiation.
struct RadiationFitCandidate {
  std::size_t order = 0;  // states of the realisation (after unphysical poles are dropped)
  double r2 = 0.0;
  double max_kernel_relative = 0.0;   // max |K_fit - K| / max |K|
  bool met = false;                   // meets both criteria and is dissipative
  double min_damping_relative = 0.0;  // min B_fit / max B (RadiationFit::min_damping_relative)
};
struct RadiationFit {
  RadiationModel model;
  std::size_t order = 0;
  double r2 = 0.0;
  double max_kernel_error = 0.0;  // max |K_fit - K| [N/m]
  double max_kernel_relative = 0.0;
  std::string method;  // one line naming the method
  // Added (docs/model.md §14.3):
  bool met = false;  // the chosen order meets max_kernel_error and min_r2 (else: the best one)
  std::vector<RadiationFitCandidate> candidates;  // every order tried, ascending
  // The realisation's A(omega), B(omega) against the database's, on its omega grid:
  // max |B_fit - B| / max B and max |A_fit - A| / A_inf.
  double damping_error = 0.0;
  double added_mass_error = 0.0;
  // min over omega in [0, 4 omega_max] of B_fit(omega) / max B: the realisation is dissipative
  // (passive) when it is >= -BemLimits::negative_damping; fit_radiation refuses one that is not.
  double min_damping_relative = 0.0;
};
// Identifies the state space of db's K(t) (the smallest order meeting `options` whose B_fit stays
// dissipative). Refuses (ConfigError naming db.source) a database that fails check_database's
// array checks (sizes, finite values, increasing omega and t, A_inf) and a result that is not
// finite or not dissipative.
RadiationFit fit_radiation(const HeaveDatabase& db, const RadiationFitOptions& options = {});
// Added: max |B_m - B| / max B and max |A_m - A| / A_inf of a realisation m on db's omega grid.
void frequency_errors(const HeaveDatabase& db, const RadiationModel& model, double& damping_error,
                      double& added_mass_error);

}  // namespace wavebuoy
