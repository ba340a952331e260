// Configuration schema, TOML/JSON loading with source locations, overrides, validation and output.
#include "wavebuoy/config/config.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <sstream>
#include <utility>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "wavebuoy/sea/spectra.hpp"

namespace wavebuoy {
namespace {

using Kind = KeySpec::Kind;
using WhereMap = std::map<std::string, SourceLocation, std::less<>>;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------------------------
// The schema table: every key with its accessors.

enum class Range { positive, non_negative, any, rtol };

struct Field {
  std::string key;      // "pto.gear_ratio"
  std::string section;  // "pto"
  std::string name;     // "gear_ratio"
  Kind kind = Kind::real;
  std::string unit;
  std::string doc;
  Range range = Range::any;
  std::vector<std::string> choices;
  double& (*real_ref)(Config&) = nullptr;
  double (*real_get)(const Config&) = nullptr;
  bool& (*bool_ref)(Config&) = nullptr;
  bool (*bool_get)(const Config&) = nullptr;
  std::size_t (*choice_get)(const Config&) = nullptr;
  void (*choice_set)(Config&, std::size_t) = nullptr;
  std::string& (*text_ref)(Config&) = nullptr;
  const std::string& (*text_get)(const Config&) = nullptr;
};

Field make_field(const char* section, const char* name, Kind kind, const char* unit,
                 const char* doc) {
  Field f;
  f.section = section;
  f.name = name;
  f.key = f.section + "." + f.name;
  f.kind = kind;
  f.unit = unit;
  f.doc = doc;
  return f;
}

Field real_field(const char* section, const char* name, const char* unit, Range range,
                 const char* doc, double& (*ref)(Config&), double (*get)(const Config&)) {
  Field f = make_field(section, name, Kind::real, unit, doc);
  f.range = range;
  f.real_ref = ref;
  f.real_get = get;
  return f;
}

Field bool_field(const char* section, const char* name, const char* doc, bool& (*ref)(Config&),
                 bool (*get)(const Config&)) {
  Field f = make_field(section, name, Kind::boolean, "-", doc);
  f.bool_ref = ref;
  f.bool_get = get;
  return f;
}

Field choice_field(const char* section, const char* name, const char* doc,
                   std::vector<std::string> choices, std::size_t (*get)(const Config&),
                   void (*set)(Config&, std::size_t)) {
  Field f = make_field(section, name, Kind::choice, "-", doc);
  f.choices = std::move(choices);
  f.choice_get = get;
  f.choice_set = set;
  return f;
}

Field text_field(const char* section, const char* name, const char* doc,
                 std::string& (*ref)(Config&), const std::string& (*get)(const Config&)) {
  Field f = make_field(section, name, Kind::text, "path", doc);
  f.text_ref = ref;
  f.text_get = get;
  return f;
}

#define WB_REAL(sec, nm, unit, range, doc)                                        \
  real_field(                                                                     \
      #sec, #nm, unit, range, doc, [](Config& c) -> double& { return c.sec.nm; }, \
      [](const Config& c) -> double { return c.sec.nm; })

const std::vector<Field>& fields() {
  static const std::vector<Field> table = [] {
    using R = Range;
    std::vector<Field> v;
    v.push_back(WB_REAL(wave, amplitude, "m", R::non_negative, "Wave amplitude A"));
    v.push_back(WB_REAL(wave, frequency, "Hz", R::positive, "Wave frequency F"));
    v.push_back(WB_REAL(wave, depth, "m", R::non_negative, "Water depth h; 0 = deep water"));
    v.push_back(WB_REAL(wave, phase, "rad", R::any,
                        "Wave phase: surface elevation eta = A sin(2 pi F t + phase)"));
    v.push_back(WB_REAL(wave, ramp, "s", R::non_negative,
                        "Start-up ramp time t_ramp of the wave amplitude; 0 = no ramp"));
    v.push_back(choice_field(
        "wave", "type",
        "Sea: regular = the paper's wave (amplitude, frequency); pm = Pierson-Moskowitz / "
        "Bretschneider and jonswap = JONSWAP spectra (IEC TS 62600-2; hs with tp or te), "
        "random-phase synthesis; spectrum = a measured NDBC swden spectrum; record = a measured "
        "elevation record (CSV t, eta)",
        {"regular", "pm", "jonswap", "spectrum", "record"},
        [](const Config& c) { return static_cast<std::size_t>(c.wave.type); },
        [](Config& c, std::size_t i) { c.wave.type = static_cast<WaveType>(i); }));
    v.push_back(WB_REAL(wave, hs, "m", R::positive,
                        "Significant wave height Hm0 = 4 sqrt(m0) of the spectrum (pm, jonswap)"));
    v.push_back(WB_REAL(wave, tp, "s", R::non_negative,
                        "Peak period Tp of the spectrum; 0 = derived from wave.te (give one)"));
    v.push_back(WB_REAL(wave, te, "s", R::non_negative,
                        "Energy period Te = m-1/m0 of the spectrum; 0 = derived from wave.tp"));
    v.push_back(
        WB_REAL(wave, gamma, "-", R::positive,
                "JONSWAP peak enhancement factor gamma, in [1, 20] (1 = Pierson-Moskowitz)"));
    v.push_back(WB_REAL(wave, seed, "-", R::non_negative,
                        "Random-phase seed (a whole number): same seed, same sea"));
    v.push_back(WB_REAL(wave, components, "-", R::positive,
                        "Number of synthesised wave components (a whole number)"));
    v.push_back(choice_field(
        "wave", "frequency_grid",
        "Synthesis frequency grid: fixed = equal spacing over [f_min, f_max] (the sea repeats "
        "after 1/df); equal_energy = the same m0 share per component (no repetition)",
        {"fixed", "equal_energy"},
        [](const Config& c) { return static_cast<std::size_t>(c.wave.frequency_grid); },
        [](Config& c, std::size_t i) { c.wave.frequency_grid = static_cast<FrequencyGrid>(i); }));
    v.push_back(WB_REAL(wave, f_min, "Hz", R::non_negative,
                        "Lowest synthesised frequency; 0 = automatic (0.5 fp, or the file's)"));
    v.push_back(WB_REAL(wave, f_max, "Hz", R::non_negative,
                        "Highest synthesised frequency; 0 = automatic (4 fp, or the file's)"));
    v.push_back(text_field(
        "wave", "spectrum_file",
        "NDBC spectral density (swden) file for wave.type = spectrum; relative to the "
        "configuration file",
        [](Config& c) -> std::string& { return c.wave.spectrum_file; },
        [](const Config& c) -> const std::string& { return c.wave.spectrum_file; }));
    v.push_back(WB_REAL(wave, spectrum_row, "-", R::non_negative,
                        "Which spectrum of wave.spectrum_file (0-based data row, a whole number)"));
    v.push_back(text_field(
        "wave", "record_file",
        "Measured surface elevation record, CSV columns t [s], eta [m], for wave.type = record; "
        "relative to the configuration file",
        [](Config& c) -> std::string& { return c.wave.record_file; },
        [](const Config& c) -> const std::string& { return c.wave.record_file; }));
    v.push_back(WB_REAL(buoy, radius, "m", R::positive, "Radius R of the spherical buoy"));
    v.push_back(WB_REAL(buoy, mass, "kg", R::positive, "Buoy mass m"));
    v.push_back(WB_REAL(water, density, "kg/m^3", R::positive, "Water density rho"));
    v.push_back(WB_REAL(water, viscosity, "kg/(m s)", R::positive,
                        "Dynamic viscosity mu of the water (Reynolds number only)"));
    v.push_back(WB_REAL(water, gravity, "m/s^2", R::positive, "Gravitational acceleration g"));
    v.push_back(WB_REAL(hydro, drag_coefficient, "-", R::non_negative, "Drag coefficient C_d"));
    v.push_back(choice_field(
        "hydro", "drag_model",
        "Drag model: absolute = drag on buoy velocity (paper); relative = on velocity relative to "
        "the water's vertical particle velocity",
        {"absolute", "relative"},
        [](const Config& c) { return static_cast<std::size_t>(c.hydro.drag_model); },
        [](Config& c, std::size_t i) { c.hydro.drag_model = static_cast<DragModel>(i); }));
    v.push_back(bool_field(
        "hydro", "froude_krylov", "Include the Froude-Krylov dynamic pressure force",
        [](Config& c) -> bool& { return c.hydro.froude_krylov; },
        [](const Config& c) -> bool { return c.hydro.froude_krylov; }));
    v.push_back(WB_REAL(pto, spool_tension, "N", R::non_negative,
                        "Spool (return spring) tension T0 on the chain"));
    v.push_back(WB_REAL(pto, sprocket_radius, "m", R::positive,
                        "Driving sprocket radius r. Transmission is G = n*GR/r"));
    v.push_back(
        WB_REAL(pto, gear_ratio, "-", R::positive,
                "Gear ratio GR from sprocket shaft to generator. Transmission is G = n*GR/r"));
    v.push_back(
        WB_REAL(pto, chain_ratio, "-", R::positive,
                "Chain velocity ratio n at the driving sprocket (the prototype's double loop "
                "gives 4)"));
    v.push_back(WB_REAL(pto, inertia, "kg m^2", R::positive,
                        "Rotational inertia I of the drivetrain on the generator shaft"));
    v.push_back(WB_REAL(pto, friction, "N m s", R::non_negative,
                        "Viscous friction coefficient beta of the drivetrain"));
    v.push_back(WB_REAL(generator, back_torque, "N m s", R::non_negative,
                        "Generator back-torque coefficient C_gen: load torque = C_gen * omega"));
    v.push_back(WB_REAL(generator, start_torque, "N m", R::non_negative,
                        "Generator starting torque T_start"));
    v.push_back(WB_REAL(generator, power_constant, "RPM^2/W", R::positive,
                        "Generator power constant K_P: electrical power P = RPM^2 / K_P"));
    v.push_back(WB_REAL(control, threshold_rpm, "RPM", R::non_negative,
                        "Load-control threshold L: load on iff shaft RPM >= L (0 = always on)"));
    v.push_back(
        WB_REAL(control, hysteresis_rpm, "RPM", R::non_negative,
                "Load-control hysteresis: once on, the load goes off below L - hysteresis"));
    v.push_back(choice_field(
        "control", "policy",
        "Load relay policy: threshold = load on iff RPM >= L; threshold_upstroke = RPM >= L and "
        "the platform moving up (the prototype's relay; bench only); always = load always on "
        "(bench only)",
        {"threshold", "threshold_upstroke", "always"},
        [](const Config& c) { return static_cast<std::size_t>(c.control.policy); },
        [](Config& c, std::size_t i) { c.control.policy = static_cast<LoadPolicy>(i); }));
    v.push_back(WB_REAL(sim, duration, "s", R::positive, "Simulated duration T_end"));
    v.push_back(WB_REAL(sim, dt, "s", R::positive,
                        "Fixed step of the rk4 scheme (at most a tenth of the wave period)"));
    v.push_back(choice_field(
        "sim", "scheme",
        "Integration scheme: rk4 = the paper's fixed-step RK4; adaptive = Dormand-Prince with "
        "every "
        "clutch/load switching instant located as an event",
        {"rk4", "adaptive"}, [](const Config& c) { return static_cast<std::size_t>(c.sim.scheme); },
        [](Config& c, std::size_t i) { c.sim.scheme = static_cast<Scheme>(i); }));
    v.push_back(WB_REAL(sim, rtol, "-", R::rtol, "Relative tolerance of the adaptive scheme"));
    v.push_back(WB_REAL(sim, atol, "-", R::positive, "Absolute tolerance of the adaptive scheme"));
    v.push_back(WB_REAL(sim, max_step, "s", R::non_negative,
                        "Largest adaptive step; 0 = a twentieth of the wave period"));
    v.push_back(
        WB_REAL(sim, output_dt, "s", R::non_negative, "Time-series sampling interval; 0 = sim.dt"));
    v.push_back(WB_REAL(sim, average_start, "s", R::non_negative,
                        "Start of the time-averaging window of the mean power"));
    v.push_back(WB_REAL(sim, average_end, "s", R::non_negative,
                        "End of the time-averaging window; 0 = sim.duration"));
    v.push_back(WB_REAL(bench, amplitude, "m", R::positive,
                        "Bench platform amplitude a: z(t) = a sin(2 pi f t) (wavebuoy bench)"));
    v.push_back(WB_REAL(bench, frequency, "Hz", R::positive,
                        "Bench platform frequency f (wavebuoy bench; sim.dt <= a tenth of 1/f)"));
    v.push_back(choice_field(
        "bench", "rectifier",
        "Bench motion rectifier: both = two reversed one-way clutches drive the shaft on both "
        "strokes (the prototype); single = up-stroke only",
        {"both", "single"},
        [](const Config& c) { return static_cast<std::size_t>(c.bench.rectifier); },
        [](Config& c, std::size_t i) { c.bench.rectifier = static_cast<Rectifier>(i); }));
    return v;
  }();
  return table;
}

#undef WB_REAL

const std::vector<std::string>& section_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const Field& f : fields()) {
      if (std::find(v.begin(), v.end(), f.section) == v.end()) v.push_back(f.section);
    }
    return v;
  }();
  return names;
}

bool is_section(std::string_view name) {
  const auto& s = section_names();
  return std::find(s.begin(), s.end(), name) != s.end();
}

const Field* find_field(std::string_view key) {
  for (const Field& f : fields()) {
    if (f.key == key) return &f;
  }
  return nullptr;
}

// ---------------------------------------------------------------------------------------------
// Small text helpers.

std::string trim(std::string_view s) {
  const auto is_space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  std::size_t b = 0;
  std::size_t e = s.size();
  while (b < e && is_space(s[b])) ++b;
  while (e > b && is_space(s[e - 1])) --e;
  return std::string(s.substr(b, e - b));
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Shortest text that round-trips ("0.1", "60", "1e-09", "inf").
std::string format_real(double v) {
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

// Shortest round-trip text that TOML reads as a float ("60.0", "0.1", "1e-09").
std::string toml_real(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string s = format_real(v);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

std::string quote(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out += fmt::format("\\u{:04X}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        } else {
          out += c;
        }
    }
  }
  out += '"';
  return out;
}

std::string join(const std::vector<std::string>& items, std::string_view sep) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += sep;
    out += items[i];
  }
  return out;
}

// Optimal string alignment distance (Levenshtein plus adjacent transpositions), case-insensitive.
std::size_t edit_distance(std::string_view a_in, std::string_view b_in) {
  const std::string a = lower(a_in);
  const std::string b = lower(b_in);
  const std::size_t n = a.size();
  const std::size_t m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

// The nearest dotted key and its distance score.
std::pair<std::string, std::size_t> nearest_key(std::string_view unknown) {
  // No key is longer than 64 characters: a longer input (garbage) is compared by its start only,
  // which keeps the quadratic edit distance cheap.
  const std::string in = trim(unknown.substr(0, 64));
  const auto dot = in.find('.');
  const std::string in_section = dot == std::string::npos ? std::string() : in.substr(0, dot);
  const std::string in_field = dot == std::string::npos ? in : in.substr(dot + 1);
  std::string best;
  std::size_t best_score = std::numeric_limits<std::size_t>::max();
  for (const Field& f : fields()) {
    std::size_t score = edit_distance(in, f.key);
    const std::size_t penalty = (in_section.empty() || lower(in_section) == f.section) ? 0 : 1;
    score = std::min(score, edit_distance(in_field, f.name) + penalty);
    if (score < best_score) {
      best_score = score;
      best = f.key;
    }
  }
  return {best, best_score};
}

std::string unknown_key_message(std::string_view key) {
  return fmt::format("unknown key '{}' (did you mean '{}'?)", key, suggest_key(key));
}

std::string unknown_section_message(std::string_view name) {
  std::string best_section;
  std::size_t best = std::numeric_limits<std::size_t>::max();
  const std::string lname = lower(name);
  for (const std::string& s : section_names()) {
    std::size_t d = edit_distance(name, s);
    // "simulation" for "sim", "waves" for "wave": a prefix counts as one edit.
    if (lname.size() > s.size() ? lname.starts_with(s) : s.starts_with(lname)) {
      d = std::min<std::size_t>(d, 1);
    }
    if (d < best) {
      best = d;
      best_section = s;
    }
  }
  const auto [key, key_score] = nearest_key(name);
  const std::string& suggestion = key_score < best ? key : best_section;
  return fmt::format("unknown section '{}' (did you mean '{}'?)", name, suggestion);
}

// ---------------------------------------------------------------------------------------------
// A value from any source (TOML node, JSON, override text), before it is checked against the key.

struct Value {
  enum class Type { number, boolean, string, other };
  Type type = Type::other;
  double number = 0.0;
  bool flag = false;
  std::string text;
  std::string description;  // for messages: `string "two"`, `integer 3`, `array`
};

std::string range_rule(Range r) {
  switch (r) {
    case Range::positive:
      return "> 0";
    case Range::non_negative:
      return ">= 0";
    case Range::rtol:
      return "in (0, 0.01]";
    case Range::any:
      break;
  }
  return "";
}

// The per-key range violation message for a real value, or empty if the value is valid.
std::string range_error(const Field& f, double v) {
  if (!std::isfinite(v)) return fmt::format("{} must be finite (got {})", f.key, format_real(v));
  bool ok = true;
  switch (f.range) {
    case Range::positive:
      ok = v > 0.0;
      break;
    case Range::non_negative:
      ok = v >= 0.0;
      break;
    case Range::rtol:
      ok = v > 0.0 && v <= 0.01;
      break;
    case Range::any:
      break;
  }
  if (ok) return {};
  return fmt::format("{} must be {} (got {})", f.key, range_rule(f.range), format_real(v));
}

// Checks `value` against the key and assigns it; nothing is modified when it throws.
void apply_value(Config& config, const Field& f, const Value& value, const SourceLocation& where) {
  switch (f.kind) {
    case Kind::real: {
      if (value.type != Value::Type::number) {
        throw ConfigError(where, f.key,
                          fmt::format("{} must be a number (got {})", f.key, value.description));
      }
      const std::string err = range_error(f, value.number);
      if (!err.empty()) throw ConfigError(where, f.key, err);
      f.real_ref(config) = value.number;
      return;
    }
    case Kind::boolean: {
      if (value.type != Value::Type::boolean) {
        throw ConfigError(
            where, f.key,
            fmt::format("{} must be true or false (got {})", f.key, value.description));
      }
      f.bool_ref(config) = value.flag;
      return;
    }
    case Kind::choice: {
      if (value.type == Value::Type::string) {
        const auto it = std::find(f.choices.begin(), f.choices.end(), value.text);
        if (it != f.choices.end()) {
          f.choice_set(config, static_cast<std::size_t>(it - f.choices.begin()));
          return;
        }
        throw ConfigError(where, f.key,
                          fmt::format("{} must be one of {} (got {})", f.key, join(f.choices, ", "),
                                      quote(value.text)));
      }
      throw ConfigError(where, f.key,
                        fmt::format("{} must be one of {} (got {})", f.key, join(f.choices, ", "),
                                    value.description));
    }
    case Kind::text: {
      if (value.type != Value::Type::string) {
        throw ConfigError(where, f.key,
                          fmt::format("{} must be a string (got {})", f.key, value.description));
      }
      f.text_ref(config) = value.text;
      return;
    }
  }
}

// ---- TOML ----

SourceLocation toml_location(const std::string& origin, const toml::source_region& region) {
  SourceLocation loc;
  loc.origin = origin;
  loc.line = static_cast<int>(region.begin.line);
  loc.column = static_cast<int>(region.begin.column);
  return loc;
}

SourceLocation plain_location(std::string origin) {
  SourceLocation loc;
  loc.origin = std::move(origin);
  return loc;
}

template <typename T>
std::string stream_text(const T& v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

Value from_toml(const toml::node& node) {
  Value v;
  switch (node.type()) {
    case toml::node_type::integer: {
      const std::int64_t i = node.as_integer()->get();
      v.type = Value::Type::number;
      v.number = static_cast<double>(i);
      v.description = "integer " + std::to_string(i);
      break;
    }
    case toml::node_type::floating_point:
      v.type = Value::Type::number;
      v.number = node.as_floating_point()->get();
      v.description = "float " + format_real(v.number);
      break;
    case toml::node_type::boolean:
      v.type = Value::Type::boolean;
      v.flag = node.as_boolean()->get();
      v.description = v.flag ? "boolean true" : "boolean false";
      break;
    case toml::node_type::string:
      v.type = Value::Type::string;
      v.text = node.as_string()->get();
      v.description = "string " + quote(v.text);
      break;
    case toml::node_type::table:
      v.description = "table";
      break;
    case toml::node_type::array:
      v.description = "array";
      break;
    case toml::node_type::date:
      v.description = "date " + stream_text(node.as_date()->get());
      break;
    case toml::node_type::time:
      v.description = "time " + stream_text(node.as_time()->get());
      break;
    case toml::node_type::date_time:
      v.description = "date-time " + stream_text(node.as_date_time()->get());
      break;
    case toml::node_type::none:
      v.description = "nothing";
      break;
  }
  return v;
}

// The entries of a table in document order (toml::table iterates by key name).
std::vector<std::pair<const toml::key*, const toml::node*>> in_document_order(
    const toml::table& table) {
  std::vector<std::pair<const toml::key*, const toml::node*>> entries;
  for (auto&& [k, node] : table) entries.emplace_back(&k, &node);
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    const auto& pa = a.first->source().begin;
    const auto& pb = b.first->source().begin;
    return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
  });
  return entries;
}

void walk_toml(const toml::table& root, const std::string& origin, Config& config,
               WhereMap& where) {
  for (const auto& [key, node] : in_document_order(root)) {
    const std::string name(key->str());
    if (!is_section(name)) {
      const SourceLocation loc = toml_location(origin, key->source());
      if (node->is_table()) throw ConfigError(loc, name, unknown_section_message(name));
      throw ConfigError(loc, name, unknown_key_message(name));
    }
    const toml::table* section = node->as_table();
    if (section == nullptr) {
      throw ConfigError(toml_location(origin, node->source()), name,
                        fmt::format("'{}' must be a table of keys [{}] (got {})", name, name,
                                    from_toml(*node).description));
    }
    for (const auto& [fkey, fnode] : in_document_order(*section)) {
      const std::string dotted = name + "." + std::string(fkey->str());
      const Field* f = find_field(dotted);
      if (f == nullptr) {
        throw ConfigError(toml_location(origin, fkey->source()), dotted,
                          unknown_key_message(dotted));
      }
      const SourceLocation loc = toml_location(origin, fnode->source());
      Value value = from_toml(*fnode);
      if (f->kind == Kind::text && value.type == Value::Type::string && !value.text.empty()) {
        // A file named in a configuration file is relative to that file's folder.
        const std::filesystem::path path(value.text);
        const std::filesystem::path folder = std::filesystem::path(origin).parent_path();
        if (path.is_relative() && !folder.empty()) value.text = (folder / path).string();
      }
      apply_value(config, *f, value, loc);
      where[dotted] = loc;
    }
  }
}

// ---- JSON ----

Value from_json(const nlohmann::json& j) {
  Value v;
  if (j.is_number()) {
    v.type = Value::Type::number;
    v.number = j.get<double>();
    v.description = "number " + j.dump();
  } else if (j.is_boolean()) {
    v.type = Value::Type::boolean;
    v.flag = j.get<bool>();
    v.description = v.flag ? "boolean true" : "boolean false";
  } else if (j.is_string()) {
    v.type = Value::Type::string;
    v.text = j.get<std::string>();
    v.description = "string " + quote(v.text);
  } else if (j.is_object()) {
    v.description = "object";
  } else if (j.is_array()) {
    v.description = "array";
  } else if (j.is_null()) {
    v.description = "null";
  } else {
    v.description = std::string(j.type_name());
  }
  return v;
}

void set_json_key(Config& config, WhereMap& where, const std::string& dotted,
                  const nlohmann::json& value, const SourceLocation& loc) {
  const Field* f = find_field(dotted);
  if (f == nullptr) throw ConfigError(loc, dotted, unknown_key_message(dotted));
  apply_value(config, *f, from_json(value), loc);
  where[dotted] = loc;
}

// ---- override text ----

// Parses the text of one value as TOML; text that is no TOML value becomes a bare word (a string
// that only choice keys accept).
Value parse_value_text(const std::string& text) {
  try {
    const std::string doc = "v = " + text + "\n";
    const toml::table table = toml::parse(std::string_view{doc}, std::string_view{"--set"});
    if (table.size() == 1) {
      if (const toml::node* node = table.get("v")) return from_toml(*node);
    }
  } catch (const toml::parse_error&) {
    // not a TOML value: a bare word
  }
  Value v;
  v.type = Value::Type::string;
  v.text = text;
  v.description = quote(text);
  return v;
}

// ---- validation ----

SourceLocation locate(const WhereMap& where, std::initializer_list<std::string_view> keys) {
  for (std::string_view k : keys) {
    const auto it = where.find(k);
    if (it != where.end()) return it->second;
  }
  return plain_location("default");
}

[[noreturn]] void fail(const WhereMap& where, std::initializer_list<std::string_view> keys,
                       const std::string& message) {
  throw ConfigError(locate(where, keys), std::string(*keys.begin()), message);
}

std::string value_text(const Config& config, const Field& f) {
  switch (f.kind) {
    case Kind::real:
      return toml_real(f.real_get(config));
    case Kind::boolean:
      return f.bool_get(config) ? "true" : "false";
    case Kind::choice:
      return quote(f.choices.at(f.choice_get(config)));
    case Kind::text:
      return quote(f.text_get(config));
  }
  return {};
}

nlohmann::json value_json(const Config& config, const Field& f) {
  switch (f.kind) {
    case Kind::real:
      return f.real_get(config);
    case Kind::boolean:
      return f.bool_get(config);
    case Kind::choice:
      return f.choices.at(f.choice_get(config));
    case Kind::text:
      return f.text_get(config);
  }
  return {};
}

std::string constraint_text(const Field& f) {
  switch (f.kind) {
    case Kind::real: {
      const std::string rule = range_rule(f.range);
      return rule.empty() ? std::string() : " (" + rule + ")";
    }
    case Kind::boolean:
      return " (true or false)";
    case Kind::choice:
      return " (one of: " + join(f.choices, ", ") + ")";
    case Kind::text:
      return " (a file path; empty = none)";
  }
  return {};
}

}  // namespace

// =============================================================================================
// Schema

const std::vector<KeySpec>& config_schema() {
  static const std::vector<KeySpec> schema = [] {
    std::vector<KeySpec> out;
    out.reserve(fields().size());
    for (const Field& f : fields()) {
      KeySpec s{};
      s.key = f.key;
      s.kind = f.kind;
      s.unit = f.unit;
      s.doc = f.doc;
      s.choices = f.choices;
      s.min = kNaN;
      s.max = kNaN;
      if (f.kind == Kind::real) {
        switch (f.range) {
          case Range::positive:
            s.has_min = true;
            s.min = 0.0;
            s.min_inclusive = false;
            break;
          case Range::non_negative:
            s.has_min = true;
            s.min = 0.0;
            s.min_inclusive = true;
            break;
          case Range::rtol:
            s.has_min = true;
            s.min = 0.0;
            s.min_inclusive = false;
            s.has_max = true;
            s.max = 0.01;
            s.max_inclusive = true;
            break;
          case Range::any:
            break;
        }
      }
      out.push_back(std::move(s));
    }
    return out;
  }();
  return schema;
}

const KeySpec* find_key(std::string_view dotted_key) {
  const auto& schema = config_schema();
  for (const KeySpec& s : schema) {
    if (s.key == dotted_key) return &s;
  }
  return nullptr;
}

std::string suggest_key(std::string_view unknown_key) {
  return nearest_key(unknown_key).first;
}

// =============================================================================================
// Access by key

double get_number(const Config& config, std::string_view dotted_key) {
  const Field* f = find_field(dotted_key);
  const SourceLocation loc = plain_location("get_number");
  if (f == nullptr) {
    throw ConfigError(loc, std::string(dotted_key), unknown_key_message(dotted_key));
  }
  if (f->kind != Kind::real) {
    throw ConfigError(loc, f->key, fmt::format("{} is not a numeric key", f->key));
  }
  return f->real_get(config);
}

void set_number(Config& config, std::string_view dotted_key, double value) {
  const Field* f = find_field(dotted_key);
  const SourceLocation loc = plain_location("set_number");
  if (f == nullptr) {
    throw ConfigError(loc, std::string(dotted_key), unknown_key_message(dotted_key));
  }
  if (f->kind != Kind::real) {
    throw ConfigError(loc, f->key, fmt::format("{} is not a numeric key", f->key));
  }
  const std::string err = range_error(*f, value);
  if (!err.empty()) throw ConfigError(loc, f->key, err);
  f->real_ref(config) = value;
}

std::string get_text(const Config& config, std::string_view dotted_key) {
  const Field* f = find_field(dotted_key);
  if (f == nullptr) {
    throw ConfigError(plain_location("get_text"), std::string(dotted_key),
                      unknown_key_message(dotted_key));
  }
  return value_text(config, *f);
}

// =============================================================================================
// ConfigBuilder

ConfigBuilder::ConfigBuilder() = default;

void ConfigBuilder::load_file(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) {
    const int err = errno;
    throw IoError(fmt::format("cannot read configuration file '{}': {}", path, std::strerror(err)));
  }
  std::string text;
  std::array<char, 8192> buf{};
  for (;;) {
    const std::size_t n = std::fread(buf.data(), 1, buf.size(), file);
    text.append(buf.data(), n);
    if (n < buf.size()) break;
  }
  const bool failed = std::ferror(file) != 0;
  const int err = errno;
  std::fclose(file);
  if (failed) {
    throw IoError(fmt::format("cannot read configuration file '{}': {}", path, std::strerror(err)));
  }
  load_string(text, path);
}

void ConfigBuilder::load_string(std::string_view toml_text, const std::string& origin) {
  toml::table root;
  try {
    root = toml::parse(toml_text, std::string_view{origin});
  } catch (const toml::parse_error& err) {
    throw ConfigError(toml_location(origin, err.source()), "", std::string(err.description()));
  }
  Config next = config_;
  WhereMap next_where = where_;
  walk_toml(root, origin, next, next_where);
  config_ = next;
  where_ = std::move(next_where);
}

void ConfigBuilder::load_json(const nlohmann::json& object, const std::string& origin) {
  const SourceLocation loc = plain_location(origin);
  if (!object.is_object()) {
    throw ConfigError(
        loc, "",
        fmt::format("configuration must be a JSON object (got {})", from_json(object).description));
  }
  Config next = config_;
  WhereMap next_where = where_;
  for (const auto& [name, value] : object.items()) {
    if (name.find('.') != std::string::npos) {
      set_json_key(next, next_where, name, value, loc);
      continue;
    }
    if (!is_section(name)) {
      if (value.is_object()) throw ConfigError(loc, name, unknown_section_message(name));
      throw ConfigError(loc, name, unknown_key_message(name));
    }
    if (!value.is_object()) {
      throw ConfigError(loc, name,
                        fmt::format("'{}' must be an object of keys (got {})", name,
                                    from_json(value).description));
    }
    for (const auto& [field, field_value] : value.items()) {
      set_json_key(next, next_where, name + "." + field, field_value, loc);
    }
  }
  config_ = next;
  where_ = std::move(next_where);
}

void ConfigBuilder::apply_override(std::string_view assignment) {
  const SourceLocation loc = plain_location("--set " + std::string(assignment));
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos) {
    throw ConfigError(loc, "", "expected section.key=value");
  }
  const std::string key = trim(assignment.substr(0, eq));
  if (key.empty())
    throw ConfigError(loc, "", "missing key before '=' (expected section.key=value)");
  set(key, assignment.substr(eq + 1), loc);
}

void ConfigBuilder::set(std::string_view dotted_key, std::string_view value_text_in,
                        const SourceLocation& where) {
  const std::string key = trim(dotted_key);
  const Field* f = find_field(key);
  if (f == nullptr) throw ConfigError(where, key, unknown_key_message(key));
  const std::string text = trim(value_text_in);
  if (text.empty()) throw ConfigError(where, key, fmt::format("{} has no value", key));
  apply_value(config_, *f, parse_value_text(text), where);
  where_[key] = where;
}

Config ConfigBuilder::build() const {
  validate(config_, where_);
  return config_;
}

SourceLocation ConfigBuilder::location_of(std::string_view dotted_key) const {
  const auto it = where_.find(dotted_key);
  if (it != where_.end()) return it->second;
  return plain_location("default");
}

// =============================================================================================
// Validation

void validate(const Config& c, const std::map<std::string, SourceLocation, std::less<>>& where) {
  // Per-key ranges (a Config may have been filled in code, not through the loaders).
  for (const Field& f : fields()) {
    if (f.kind != Kind::real) continue;
    const std::string err = range_error(f, f.real_get(c));
    if (!err.empty()) throw ConfigError(locate(where, {f.key}), f.key, err);
  }

  // 1. The buoy floats: weight + spool tension below the buoyancy of the submerged sphere.
  const double g = c.water.gravity;
  const double weight = c.buoy.mass * g + c.pto.spool_tension;
  const double R = c.buoy.radius;
  const double buoyancy = c.water.density * g * (4.0 / 3.0) * std::numbers::pi * R * R * R;
  if (!(weight < buoyancy)) {
    fail(where, {"buoy.mass", "pto.spool_tension", "buoy.radius", "water.density", "water.gravity"},
         fmt::format("buoy too heavy to float: weight + spool tension = {:.1f} N exceeds the "
                     "buoyancy of the fully submerged sphere ({:.1f} N)",
                     weight, buoyancy));
  }

  // 2. Time step: at most a tenth of the wave period, and not longer than the run.
  const double tenth = 0.1 / c.wave.frequency;
  constexpr double kRel = 1e-12;  // tolerance for values that equal the bound up to rounding
  if (c.sim.dt > tenth * (1.0 + kRel)) {
    fail(where, {"sim.dt", "wave.frequency"},
         fmt::format("sim.dt = {} s is above a tenth of the wave period ({} s)",
                     format_real(c.sim.dt), format_real(tenth)));
  }
  if (c.sim.dt > c.sim.duration) {
    fail(where, {"sim.dt", "sim.duration"},
         fmt::format("sim.dt = {} s exceeds sim.duration = {} s", format_real(c.sim.dt),
                     format_real(c.sim.duration)));
  }

  // 3. Finite depth must leave room for the buoy's excursion.
  const bool spectral = c.wave.type == WaveType::pm || c.wave.type == WaveType::jonswap;
  const double excursion = c.wave.type == WaveType::regular ? c.wave.amplitude
                           : spectral                       ? c.wave.hs
                                                            : 0.0;
  const double min_depth = 2.0 * (c.buoy.radius + excursion);
  if (c.wave.depth != 0.0 && !(c.wave.depth > min_depth)) {
    fail(where, {"wave.depth", "buoy.radius", spectral ? "wave.hs" : "wave.amplitude"},
         fmt::format("wave.depth = {} m must be 0 (deep water) or greater than "
                     "2*(buoy.radius + {}) = {} m",
                     format_real(c.wave.depth), spectral ? "wave.hs" : "wave.amplitude",
                     format_real(min_depth)));
  }

  // 4. Hysteresis band inside [0, L].
  if (c.control.hysteresis_rpm > c.control.threshold_rpm) {
    fail(where, {"control.hysteresis_rpm", "control.threshold_rpm"},
         fmt::format("control.hysteresis_rpm = {} RPM exceeds control.threshold_rpm = {} RPM",
                     format_real(c.control.hysteresis_rpm), format_real(c.control.threshold_rpm)));
  }

  // 5. Averaging window.
  const double end = c.sim.average_end > 0.0 ? c.sim.average_end : c.sim.duration;
  if (!(c.sim.average_start < end)) {
    fail(where, {"sim.average_start", "sim.average_end", "sim.duration"},
         fmt::format("sim.average_start = {} s must be before the end of the averaging window "
                     "({} s)",
                     format_real(c.sim.average_start), format_real(end)));
  }
  if (end > c.sim.duration) {
    fail(where, {"sim.average_end", "sim.duration"},
         fmt::format("sim.average_end = {} s exceeds sim.duration = {} s", format_real(end),
                     format_real(c.sim.duration)));
  }

  // 6. Output interval and largest step within the run.
  if (c.sim.output_dt > c.sim.duration) {
    fail(where, {"sim.output_dt", "sim.duration"},
         fmt::format("sim.output_dt = {} s exceeds sim.duration = {} s",
                     format_real(c.sim.output_dt), format_real(c.sim.duration)));
  }
  if (c.sim.max_step > c.sim.duration) {
    fail(where, {"sim.max_step", "sim.duration"},
         fmt::format("sim.max_step = {} s exceeds sim.duration = {} s", format_real(c.sim.max_step),
                     format_real(c.sim.duration)));
  }

  // 7. Irregular seas (docs/model.md §2, IEC TS 62600-2).
  const auto whole = [&](std::string_view key, double v, double hi) {
    if (v != std::floor(v) || v > hi) {
      fail(where, {key},
           fmt::format("{} = {} must be a whole number no larger than {}", key, format_real(v),
                       format_real(hi)));
    }
  };
  whole("wave.seed", c.wave.seed, 9007199254740992.0);  // 2^53: exact in a double
  whole("wave.components", c.wave.components, 100000.0);
  whole("wave.spectrum_row", c.wave.spectrum_row, 1e9);
  if (c.wave.gamma < 1.0 || c.wave.gamma > 20.0) {
    fail(where, {"wave.gamma"},
         fmt::format("wave.gamma = {} must be in [1, 20]", format_real(c.wave.gamma)));
  }
  if (c.wave.f_max > 0.0 && !(c.wave.f_min < c.wave.f_max)) {
    fail(where, {"wave.f_min", "wave.f_max"},
         fmt::format("wave.f_min = {} Hz must be below wave.f_max = {} Hz",
                     format_real(c.wave.f_min), format_real(c.wave.f_max)));
  }
  const std::string type_name =
      lower(find_field("wave.type")->choices.at(static_cast<std::size_t>(c.wave.type)));
  if (spectral) {
    if (c.wave.tp > 0.0 && c.wave.te > 0.0) {
      fail(where, {"wave.te", "wave.tp"},
           fmt::format("give wave.tp or wave.te, not both (got wave.tp = {} s, wave.te = {} s): "
                       "the other follows from the spectral shape",
                       format_real(c.wave.tp), format_real(c.wave.te)));
    }
    if (!(c.wave.tp > 0.0) && !(c.wave.te > 0.0)) {
      fail(where, {"wave.type", "wave.tp", "wave.te"},
           fmt::format("wave.type = \"{}\" needs wave.tp or wave.te (> 0)", type_name));
    }
    const double gamma = c.wave.type == WaveType::pm ? 1.0 : c.wave.gamma;
    const double tp = c.wave.tp > 0.0 ? c.wave.tp : c.wave.te / te_over_tp(gamma);
    const double f_hi = c.wave.f_max > 0.0 ? c.wave.f_max : auto_f_max(1.0 / tp);
    if (c.wave.f_min >= f_hi) {
      fail(where, {"wave.f_min"},
           fmt::format("wave.f_min = {} Hz must be below the highest frequency {} Hz",
                       format_real(c.wave.f_min), format_real(f_hi)));
    }
    if (c.sim.dt > 0.1 / f_hi * (1.0 + kRel)) {
      fail(where, {"sim.dt", "wave.f_max", "wave.tp", "wave.te"},
           fmt::format("sim.dt = {} s is above a tenth of the shortest synthesised wave period "
                       "({} s at {} Hz)",
                       format_real(c.sim.dt), format_real(1.0 / f_hi), format_real(f_hi)));
    }
  }
  if (c.wave.type == WaveType::spectrum && c.wave.spectrum_file.empty()) {
    fail(where, {"wave.spectrum_file", "wave.type"},
         "wave.type = \"spectrum\" needs wave.spectrum_file (an NDBC swden file)");
  }
  if (c.wave.type == WaveType::record && c.wave.record_file.empty()) {
    fail(where, {"wave.record_file", "wave.type"},
         "wave.type = \"record\" needs wave.record_file (a CSV of t, eta)");
  }
}

// =============================================================================================
// Output

std::string config_to_toml(const Config& config, bool with_comments) {
  std::string out = "# wavebuoy configuration. Defaults are the paper's Table 1. SI units.\n";
  if (with_comments) {
    out += "# Every key is optional: a missing key keeps its default.\n";
  }
  std::string section;
  for (const Field& f : fields()) {
    if (f.section != section) {
      section = f.section;
      out += "\n[" + section + "]\n";
    }
    if (with_comments) {
      out += "# " + f.doc + " [" + f.unit + "]" + constraint_text(f) + "\n";
    }
    out += f.name + " = " + value_text(config, f) + "\n";
  }
  return out;
}

nlohmann::json config_to_json(const Config& config) {
  nlohmann::json out = nlohmann::json::object();
  for (const Field& f : fields()) out[f.section][f.name] = value_json(config, f);
  return out;
}

}  // namespace wavebuoy
