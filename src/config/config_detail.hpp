// What the files of the configuration layer share (src/config/): the schema table of every key
// with its accessors, the small text helpers, per-key ranges and the "did you mean" messages.
// Private to the library.
#pragma once

#include <array>
#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/errors.hpp"

namespace wavebuoy::config_detail {

using Kind = KeySpec::Kind;
using WhereMap = std::map<std::string, SourceLocation, std::less<>>;

// ---------------------------------------------------------------------------------------------
// The schema table (schema.cpp): every key with its accessors.

// optional: any finite value, or NaN = unset (written `nan` in TOML, null in JSON).
enum class Range { positive, non_negative, any, rtol, optional };

struct Field {
  std::string key;      // "pto.gear_ratio"
  std::string section;  // "pto"
  std::string name;     // "gear_ratio"
  Kind kind = Kind::real;
  std::string unit;
  std::string doc;
  Range range = Range::any;
  // Kind::integer: the largest value (a whole number; the smallest follows from the range).
  double integer_max = 0.0;
  std::vector<std::string> choices;
  double& (*real_ref)(Config&) = nullptr;
  double (*real_get)(const Config&) = nullptr;
  bool& (*bool_ref)(Config&) = nullptr;
  bool (*bool_get)(const Config&) = nullptr;
  std::size_t (*choice_get)(const Config&) = nullptr;
  void (*choice_set)(Config&, std::size_t) = nullptr;
  std::string& (*text_ref)(Config&) = nullptr;
  const std::string& (*text_get)(const Config&) = nullptr;
  std::vector<std::array<double, 3>>& (*points_ref)(Config&) = nullptr;
  const std::vector<std::array<double, 3>>& (*points_get)(const Config&) = nullptr;
  // A real key that also takes the word "equilibrium" (buoy.mass), held in this flag.
  bool& (*word_ref)(Config&) = nullptr;
  bool (*word_get)(const Config&) = nullptr;
  // docs/model.md §18: written only when buoy.shape is not the sphere (or not the default).
  bool hull_only = false;
  // Not written for buoy.shape = profile, which refuses it (buoy.radius).
  bool not_for_profile = false;
  // Written (config_to_toml, config_to_json) only when generator.model = circuit or the value is
  // not the default: the circuit generator's keys (docs/model.md §15), so that the configuration
  // of a paper run (and a sweep's fingerprint) reads as before they existed.
  bool circuit_only = false;
  // Likewise the compliant chain's keys (docs/model.md §16): written only when
  // pto.chain_stiffness > 0 or the value is not the default.
  bool chain_only = false;
  // docs/model.md §17: written only when control.policy is one of §17's (or not the default).
  bool control_only = false;
};

// Whether config_to_toml / config_to_json write the field.
bool written(const Config& config, const Field& f);

// Every key, in the order `wavebuoy config` prints them.
const std::vector<Field>& fields();
// The section names in table order ("wave", "buoy", ...).
const std::vector<std::string>& section_names();
bool is_section(std::string_view name);
// The field of a dotted key, or nullptr.
const Field* find_field(std::string_view key);

// The rule of a range for messages ("> 0"), empty for Range::any.
std::string range_rule(Range r);
// The rule of a numeric field for messages: range_rule for a real key, "a whole number >= 1, at
// most 100000" for an integer key.
std::string value_rule(const Field& f);
// The per-key range violation message for a real or integer value (an integer key: a whole
// number in its range), or empty if the value is valid.
std::string range_error(const Field& f, double v);
// An integer key's value as text without a decimal point ("200"); other values as format_real.
std::string integer_text(double v);

// A location without line and column ("default", "--set ...", a dict's origin).
SourceLocation plain_location(std::string origin);

// A key's value as TOML text ("0.1", "true", "\"rk4\"").
std::string value_text(const Config& config, const Field& f);

// ---------------------------------------------------------------------------------------------
// Small text helpers (text.cpp).

std::string trim(std::string_view s);
std::string lower(std::string_view s);
// Shortest text that round-trips ("0.1", "60", "1e-09", "inf").
std::string format_real(double v);
// Shortest round-trip text that TOML reads as a float ("60.0", "0.1", "1e-09").
std::string toml_real(double v);
std::string quote(std::string_view s);
std::string join(const std::vector<std::string>& items, std::string_view sep);

// ---------------------------------------------------------------------------------------------
// Suggestions (suggest.cpp).

// The nearest dotted key and its distance score.
std::pair<std::string, std::size_t> nearest_key(std::string_view unknown);
std::string unknown_key_message(std::string_view key);
std::string unknown_section_message(std::string_view name);

}  // namespace wavebuoy::config_detail
