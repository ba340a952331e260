// Configuration output: the complete configuration as commented TOML and as nested JSON.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "config_detail.hpp"
#include "wavebuoy/config/config.hpp"

namespace wavebuoy {

using namespace config_detail;

namespace {

nlohmann::json value_json(const Config& config, const Field& f) {
  switch (f.kind) {
    case Kind::real: {
      if (f.word_get != nullptr && f.word_get(config)) return "equilibrium";
      const double v = f.real_get(config);
      if (std::isnan(v)) return nullptr;  // Range::optional, unset (docs/model.md §14)
      return v;
    }
    case Kind::integer: {
      const double v = f.real_get(config);
      // A whole number (validated: at most 2^53) as a JSON integer; anything else as it is.
      if (v == std::floor(v) && std::fabs(v) < 9.2e18) return static_cast<std::int64_t>(v);
      return v;
    }
    case Kind::boolean:
      return f.bool_get(config);
    case Kind::choice:
      return f.choices.at(f.choice_get(config));
    case Kind::text:
      return f.text_get(config);
    case Kind::points: {
      nlohmann::json rows = nlohmann::json::array();
      for (const auto& p : f.points_get(config)) rows.push_back({p[0], p[1], p[2]});
      return rows;
    }
  }
  return {};
}

std::string constraint_text(const Field& f) {
  switch (f.kind) {
    case Kind::real:
    case Kind::integer: {
      const std::string rule = value_rule(f);
      return rule.empty() ? std::string() : " (" + rule + ")";
    }
    case Kind::boolean:
      return " (true or false)";
    case Kind::choice:
      return " (one of: " + join(f.choices, ", ") + ")";
    case Kind::text:
      return " (a file path; empty = none)";
    case Kind::points:
      return " (an array of [z, r_outer, r_inner]; empty = none)";
  }
  return {};
}

// ---- the Markdown reference ----

// The TOML type a key takes.
std::string toml_type(const Field& f) {
  switch (f.kind) {
    case Kind::real:
      return "float";
    case Kind::integer:
      return "integer";
    case Kind::boolean:
      return "boolean";
    case Kind::choice:
      return "string (choice)";
    case Kind::text:
      return "string (path)";
    case Kind::points:
      return "array of [z, r\\_outer, r\\_inner]";
  }
  return {};
}

// Text in a Markdown table cell: '|' ends the cell, '*', '_' and '\\' would be markup.
std::string md_cell(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '|' || c == '*' || c == '_' || c == '\\' || c == '`') out += '\\';
    out += c;
  }
  return out;
}

std::string md_allowed(const Field& f) {
  switch (f.kind) {
    case Kind::real: {
      const std::string rule = range_rule(f.range);
      return rule.empty() ? "any finite number" : md_cell(rule);
    }
    case Kind::integer:
      return md_cell(value_rule(f));
    case Kind::boolean:
      return "`true`, `false`";
    case Kind::choice: {
      std::vector<std::string> items;
      for (const auto& c : f.choices) items.push_back("`" + c + "`");
      return join(items, ", ");
    }
    case Kind::text:
      return "a file path; empty = none";
    case Kind::points:
      return "at least 2 points, z non-decreasing, 0 <= r\\_inner <= r\\_outer; empty = none";
  }
  return {};
}

}  // namespace

namespace config_detail {

bool written(const Config& config, const Field& f) {
  if (f.not_for_profile && config.buoy.shape == hull::Shape::profile) return false;
  if (f.hull_only) {
    if (config.buoy.shape != hull::Shape::sphere) return true;
  } else if (f.chain_only) {
    if (config.pto.chain_stiffness > 0.0) return true;
  } else if (f.control_only) {
    const LoadPolicy p = config.control.policy;
    if (p != LoadPolicy::threshold && p != LoadPolicy::threshold_upstroke &&
        p != LoadPolicy::always) {
      return true;
    }
  } else if (!f.circuit_only || config.generator.model == GeneratorModel::circuit) {
    return true;
  }
  static const Config defaults;
  return value_json(config, f) != value_json(defaults, f);
}

}  // namespace config_detail

// =============================================================================================
// Output

std::string config_to_toml(const Config& config, bool with_comments) {
  std::string out = "# wavebuoy configuration. Defaults are the paper's Table 1. SI units.\n";
  if (with_comments) {
    out += "# Every key is optional: a missing key keeps its default.\n";
  }
  std::string section;
  for (const Field& f : fields()) {
    if (!written(config, f)) continue;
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
  for (const Field& f : fields()) {
    if (written(config, f)) out[f.section][f.name] = value_json(config, f);
  }
  return out;
}

std::string config_reference_markdown() {
  const Config defaults;
  std::string out =
      "# Configuration reference\n\n"
      "<!-- Generated by `wavebuoy config --markdown` from the schema (src/config/schema.cpp). "
      "Do not edit by hand. -->\n\n"
      "A configuration is a TOML file of tables (`[wave]`, `[buoy]`, ...) of keys. Every key is "
      "optional: a missing key keeps its default, and the defaults are the paper's Table 1. "
      "Units are SI unless the unit column says otherwise (`-`: dimensionless). "
      "`wavebuoy config` prints the complete configuration as a commented file; "
      "`--set section.key=value` overrides one key on the command line.\n\n"
      "An integer key takes a TOML integer (`seed = 3`); a float with a whole value "
      "(`seed = 3.0`) is accepted too, and any other value is refused.\n";
  std::string section;
  for (const Field& f : fields()) {
    if (f.section != section) {
      section = f.section;
      out += "\n## [" + section + "]\n\n";
      out += "| Key | Type | Default | Unit | Allowed | Description |\n";
      out += "|---|---|---|---|---|---|\n";
    }
    std::string doc = md_cell(f.doc);
    if (f.circuit_only) {
      doc +=
          " (written by `wavebuoy config` only when generator.model = circuit or the value is "
          "not the default)";
    } else if (f.hull_only) {
      doc +=
          " (written by `wavebuoy config` only when buoy.shape is not the sphere or the value "
          "is not the default)";
    } else if (f.chain_only) {
      doc +=
          " (written by `wavebuoy config` only when pto.chain\\_stiffness > 0 or the value is "
          "not the default)";
    }
    out += "| `" + f.key + "` | " + toml_type(f) + " | `" + value_text(defaults, f) + "` | " +
           md_cell(f.unit) + " | " + md_allowed(f) + " | " + doc + " |\n";
  }
  return out;
}

}  // namespace wavebuoy
