// The complete run configuration (docs/model.md §1 parameters, §2–§5 options), its schema
// (key, type, unit, meaning, range), TOML loading with source locations, overrides and validation.
#pragma once

#include <array>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/model/cummins.hpp"
#include "wavebuoy/model/drivetrain.hpp"
#include "wavebuoy/model/hull.hpp"
#include "wavebuoy/sea/spectra.hpp"

namespace wavebuoy {

enum class Scheme { rk4, adaptive };
enum class DragModel { absolute, relative };
// Bench motion rectifier (docs/model.md §7): both = two reversed one-way clutches (the prototype),
// single = up-stroke only.
enum class Rectifier { both, single };
// docs/model.md §14: the radiation of the buoy: none (the paper's), Hulme's floating hemisphere, or
// a BEM database (hydro.bem_file).
enum class Radiation { none, hulme, bem };

// docs/model.md §2 sea: the paper's regular wave, an IEC TS 62600-2 spectrum (Pierson-Moskowitz /
// Bretschneider, JONSWAP) by random-phase synthesis, a measured NDBC spectrum, or a measured
// elevation record.
enum class WaveType { regular, pm, jonswap, spectrum, record };

struct WaveConfig {
  double amplitude = 1.0;  // A [m]
  double frequency = 0.2;  // F [Hz]
  double depth = 0.0;      // h [m]; 0 = deep water
  double phase = 0.0;      // [rad]; eta = A sin(2 pi F t + phase)
  double ramp = 0.0;       // t_ramp [s]; 0 = no ramp
  // Irregular seas (wave.type != regular).
  WaveType type = WaveType::regular;
  double hs = 1.0;     // Hm0 [m] (pm, jonswap)
  double tp = 0.0;     // peak period [s]; 0 = from te
  double te = 0.0;     // energy period m-1/m0 [s]; 0 = from tp
  double gamma = 3.3;  // JONSWAP peak enhancement [-]
  // Integer keys (KeySpec::Kind::integer), held as doubles: exact whole numbers up to 2^53.
  double seed = 0.0;        // random-phase seed (a whole number)
  double components = 200;  // number of synthesised components (a whole number)
  FrequencyGrid frequency_grid = FrequencyGrid::equal_energy;
  double f_min = 0.0;         // [Hz]; 0 = automatic
  double f_max = 0.0;         // [Hz]; 0 = automatic
  std::string spectrum_file;  // NDBC swden file (type = spectrum)
  double spectrum_row = 0.0;  // which spectrum of the file (0-based, a whole number)
  std::string record_file;    // CSV t, eta (type = record)
};

struct BuoyConfig {
  double radius = 0.5;  // R [m] (sphere, cylinder)
  double mass = 200.0;  // m [kg]
  // docs/model.md §18: the hull (written by `wavebuoy config` only when buoy.shape is not the
  // sphere or the value is not the default).
  hull::Shape shape = hull::Shape::sphere;
  double height = 0.0;                         // cylinder height H [m]; 0 = not given
  std::vector<std::array<double, 3>> profile;  // inline [z, r_outer, r_inner] points, keel up
  std::string profile_file;                    // CSV z,r_outer,r_inner (buoy.shape = profile)
  double draft = 0.0;  // design draft (keel depth) for buoy.mass = "equilibrium" [m]; 0 = none
  // buoy.mass = "equilibrium": the mass is rho V at buoy.draft (buoy_mass), like WEC-Sim's
  // mass = 'equilibrium'; `mass` then holds nothing.
  bool mass_equilibrium = false;
};

struct WaterConfig {
  double density = 997.0;    // rho [kg/m^3]
  double viscosity = 0.001;  // mu [kg/(m s)], Reynolds number only
  double gravity = 9.81;     // g [m/s^2]
};

struct HydroConfig {
  double drag_coefficient = 0.45;  // C_d [-]
  DragModel drag_model = DragModel::absolute;
  bool froude_krylov = true;  // include the Froude-Krylov residual force
  // docs/model.md §18.3: the incident pressure on the axis (the paper's long-wave
  // approximation) or the ring average of linear theory (the J0(k r) factor).
  hull::FkPressure fk_pressure = hull::FkPressure::axis;
  // docs/model.md §14.
  Radiation radiation = Radiation::none;
  std::string bem_file;  // BEM database (.h5, .nc, .out)
  // Which body of a multi-body hydro.bem_file (1-based, WEC-Sim's numbering; a whole number);
  // 0 = not given: body 1, with a note naming it (docs/model.md §14.8).
  double bem_body = 0.0;
  // docs/model.md §14.5: use a radiation fit that misses its criteria (else refused).
  bool accept_poor_fit = false;
  ExcitationModel excitation = ExcitationModel::froude_krylov;
  Hydrostatics hydrostatics = Hydrostatics::nonlinear;
};

struct PtoConfig {
  double spool_tension = 100.0;   // T0 [N]
  double sprocket_radius = 0.05;  // r [m]
  double gear_ratio = 1.0;        // GR [-]
  double chain_ratio = 1.0;       // n [-]
  double inertia = 0.1;           // I [kg m^2]
  double friction = 0.5;          // beta [N m s]
  // docs/model.md §14: chain = the mechanical PTO; linear = spring-damper; none.
  PtoKind type = PtoKind::chain;
  double damping = 0.0;    // linear PTO c [N s/m]
  double stiffness = 0.0;  // linear PTO k [N/m]
  // docs/model.md §16: the compliant chain between the buoy (or the bench platform) and the
  // sprocket, a spring-damper; stiffness 0 = rigid (the paper's model).
  double chain_stiffness = 0.0;  // k_c [N/m]
  double chain_damping = 0.0;    // c_c [N s/m]
};

struct GeneratorConfig {
  double back_torque = 6.36;     // C_gen [N m s]
  double start_torque = 5.0;     // T_start [N m]
  double power_constant = 16.6;  // K_P [RPM^2/W]
  // docs/model.md §15: the circuit generator, given directly (ke > 0) or by a rated point
  // (rated_power > 0); 0 = not given.
  GeneratorModel model = GeneratorModel::paper;
  double ke = 0.0;                  // k_e [V s/rad]
  double pole_pairs = 4.0;          // p [-]
  double winding_resistance = 0.0;  // R_w [ohm]
  double winding_inductance = 0.0;  // L_w [H]
  double load_resistance = 10.0;    // R_L [ohm]
  double rated_power = 0.0;         // P_r [W], electrical
  double rated_rpm = 0.0;           // [RPM]
  double rated_efficiency = 0.0;    // P_el / shaft input at the rated point [-]
  double corner_rpm = 0.0;          // corner speed (R_w + R_L)/(p L_w) [RPM]; 0 = from L_w
};

struct ControlConfig {
  double threshold_rpm = 0.0;   // L [RPM]; load on iff RPM >= L
  double hysteresis_rpm = 0.0;  // load goes off below L - hysteresis
  LoadPolicy policy = LoadPolicy::threshold;
  // docs/model.md §17 (written by `wavebuoy config` only when control.policy is one of §17's
  // or the value is not the default).
  double latch_time = 0.0;      // T_L [s]
  double declutch_time = 0.0;   // T_D [s]
  double dt = 0.0;              // tick of the discrete-time controllers [s]; 0 = their default
  double horizon = 15.0;        // MPC horizon [s]
  double mpc_dt = 0.5;          // MPC prediction step [s]
  double max_force = 0.0;       // [N]; 0 = no bound
  double max_force_rate = 0.0;  // [N/s]; 0 = no bound
  double max_position = 0.0;    // [m]; 0 = no bound
  double max_velocity = 0.0;    // [m/s]; 0 = no bound
  double efficiency = 1.0;      // linear PTO's conversion efficiency, both ways [-]
  std::string load_table;       // chain drive: CSV rpm,load of c(RPM) (policy table)
  double mppt_step = 10.0;      // chain drive: perturb-and-observe step of the threshold [RPM]
  double mppt_period = 60.0;    // chain drive: its observation period [s]
};

struct SimConfig {
  double duration = 60.0;  // T_end [s]
  double dt = 0.02;        // fixed step of rk4 [s]
  Scheme scheme = Scheme::adaptive;
  double rtol = 1e-6;
  double atol = 1e-8;
  double max_step = 0.0;       // adaptive: largest step [s]; 0 = a twentieth of the wave period
  double output_dt = 0.0;      // time-series sampling interval [s]; 0 = dt
  double average_start = 0.0;  // averaging window start [s]
  double average_end = 0.0;    // averaging window end [s]; 0 = duration
  // docs/model.md §14: initial centre height [m] (NaN = the static equilibrium) and speed [m/s].
  double initial_z = std::numeric_limits<double>::quiet_NaN();
  double initial_zdot = 0.0;
};

// docs/model.md §7: the prototype bench, platform z(t) = amplitude sin(2 pi frequency t).
struct BenchConfig {
  double amplitude = 0.10;  // a [m]
  double frequency = 0.3;   // f [Hz]
  Rectifier rectifier = Rectifier::both;
};

struct Config {
  WaveConfig wave;
  BuoyConfig buoy;
  WaterConfig water;
  HydroConfig hydro;
  PtoConfig pto;
  GeneratorConfig generator;
  ControlConfig control;
  SimConfig sim;
  BenchConfig bench;
};

// One configuration key of the schema.
struct KeySpec {
  // integer: a whole number (wave.seed, wave.components, ...), held in Config as a double (exact
  // up to 2^53), written without a decimal point (TOML integer, JSON integer, Python int); a
  // float with a whole value (3.0) is accepted on input. text: a file path.
  // points: an array of [z, r_outer, r_inner] triples (buoy.profile).
  enum class Kind { real, integer, boolean, choice, text, points };
  std::string key;  // dotted, e.g. "pto.gear_ratio"
  Kind kind = Kind::real;
  std::string unit;                  // "m", "kg m^2", "-" ...
  std::string doc;                   // one-line meaning
  std::vector<std::string> choices;  // for Kind::choice
  // Range for Kind::real and Kind::integer; NaN bound = unbounded.
  double min = 0.0, max = 0.0;
  bool min_inclusive = true, max_inclusive = true;
  bool has_min = false, has_max = false;
};

// All keys, in the order `wavebuoy config` prints them.
const std::vector<KeySpec>& config_schema();
// The spec of a dotted key, or nullptr.
const KeySpec* find_key(std::string_view dotted_key);
// The nearest valid dotted key (edit distance), for "did you mean" messages.
std::string suggest_key(std::string_view unknown_key);

// The kind's name: "real", "integer", "boolean", "choice", "text".
std::string_view kind_name(KeySpec::Kind kind);
// Whether set_number/get_number take the key: Kind::real or Kind::integer.
inline bool is_numeric(KeySpec::Kind kind) {
  return kind == KeySpec::Kind::real || kind == KeySpec::Kind::integer;
}

// Numeric access by dotted key (sweeps and optimizers vary keys by name).
// Throws ConfigError for unknown or non-numeric keys, and (set_number) for a value out of the
// key's range (a whole number for an integer key).
double get_number(const Config& config, std::string_view dotted_key);
void set_number(Config& config, std::string_view dotted_key, double value);
// Any key as its TOML text representation ("0.1", "true", "\"rk4\"").
std::string get_text(const Config& config, std::string_view dotted_key);

// Builds a Config from layers: defaults, then files/strings, then overrides. Remembers where each
// key was last set so that validation errors point at the right file:line:column.
class ConfigBuilder {
 public:
  ConfigBuilder();
  // Loads a TOML file on top of the current values. Throws ConfigError (file:line:column) on a
  // syntax error, unknown key (with a suggestion), wrong type, or a per-key range violation, and
  // ConfigError "LABEL PATH: cannot read: ..." / "is a directory" if it cannot be read.
  void load_file(const std::string& path, const std::string& label = "configuration file");
  // Same, for TOML text; `origin` names it in messages.
  void load_string(std::string_view toml, const std::string& origin);
  // Loads a nested JSON object with the same structure as the TOML file (Python dict configs).
  void load_json(const nlohmann::json& object, const std::string& origin);
  // "section.key=value"; value is TOML (2.2, true, "rk4") or a bare word for choice keys (rk4);
  // located at "LABEL section.key=value" (the program's layering passes "--set").
  void apply_override(std::string_view assignment, std::string_view label = "set");
  // The same, recording `where` as its location.
  void apply_assignment(std::string_view assignment, const SourceLocation& where);
  // Sets one key from TOML-ish text, recording `where` as its location.
  void set(std::string_view dotted_key, std::string_view value_text, const SourceLocation& where);
  // Cross-key validation (floating buoy, dt vs wave period, window, hysteresis <= threshold ...),
  // then returns the effective configuration. Throws ConfigError at the offending key's location.
  [[nodiscard]] Config build() const;
  // The configuration so far, without cross-key validation.
  [[nodiscard]] const Config& current() const { return config_; }
  [[nodiscard]] SourceLocation location_of(std::string_view dotted_key) const;

 private:
  Config config_;
  std::map<std::string, SourceLocation, std::less<>> where_;
};

// Validates a complete Config (the checks of ConfigBuilder::build); `where` may give locations.
void validate(const Config& config,
              const std::map<std::string, SourceLocation, std::less<>>& where = {});

// The complete configuration as TOML. With comments: every key with its unit and meaning, so the
// output is a commented starting file that loads back to the same Config.
std::string config_to_toml(const Config& config, bool with_comments = true);
// Nested JSON object {section: {key: value}}, same structure as the TOML; integer keys are JSON
// integers.
nlohmann::json config_to_json(const Config& config);
// The configuration reference as Markdown, generated from the schema (`wavebuoy config
// --markdown`): one section per table, each key with its type, default, unit, allowed values and
// meaning, in the order `wavebuoy config` prints them.
std::string config_reference_markdown();

// docs/model.md §18: the hull's profile points: buoy.profile, else the CSV buoy.profile_file
// (header z,r_outer,r_inner; ConfigError at file:line:column), for buoy.shape = profile; a
// cylinder's two points for buoy.shape = cylinder; empty for the sphere.
hull::Profile buoy_profile(const Config& config);
// CSV text of a profile (header naming z, r_outer and r_inner; one point a row, from the keel up;
// blank lines skipped), checked as hull::validate does; errors are ConfigError at
// origin:line:column of the offending cell, key buoy.profile_file.
hull::Profile parse_profile_csv(std::string_view text, const std::string& origin);
// The hull of a configuration: Hull::sphere(buoy.radius) (the closed forms) for the sphere,
// else the cylinder or the profile. Throws ConfigError for a bad profile.
std::shared_ptr<const hull::Hull> buoy_hull(const Config& config);
// The buoy's mass: buoy.mass, or rho V at buoy.draft for buoy.mass = "equilibrium".
double buoy_mass(const Config& config);
// The buoy's width (capture width ratio, Reynolds number): 2 buoy.radius for the sphere, twice the
// largest outer radius of a hull.
double buoy_width(const Config& config);

// docs/model.md §15: the circuit generator of a (validated) configuration with
// generator.model = circuit, from its direct keys or its rated point.
GeneratorCircuit generator_circuit(const Config& config);

}  // namespace wavebuoy
