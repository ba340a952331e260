// Configuration output: the complete configuration as commented TOML and as nested JSON.
#include <cmath>

#include "config_detail.hpp"
#include "wavebuoy/config/config.hpp"

namespace wavebuoy {

using namespace config_detail;

namespace {

nlohmann::json value_json(const Config& config, const Field& f) {
  switch (f.kind) {
    case Kind::real: {
      const double v = f.real_get(config);
      if (std::isnan(v)) return nullptr;  // Range::optional, unset (docs/model.md §14)
      return v;
    }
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

namespace config_detail {

bool written(const Config& config, const Field& f) {
  if (f.chain_only) {
    if (config.pto.chain_stiffness > 0.0) return true;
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

}  // namespace wavebuoy
