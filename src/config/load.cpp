// Configuration input: TOML files and text, JSON objects and override text, each value checked
// against its key with the source location remembered (ConfigBuilder).
#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "config_detail.hpp"
#include "wavebuoy/config/config.hpp"
#include "wavebuoy/io/files.hpp"

namespace wavebuoy {

using namespace config_detail;

namespace {

// ---------------------------------------------------------------------------------------------
// A value from any source (TOML node, JSON, override text), before it is checked against the key.

struct Value {
  enum class Type { number, boolean, string, points, other };
  Type type = Type::other;
  double number = 0.0;
  bool flag = false;
  std::string text;
  std::vector<std::array<double, 3>> points;  // Type::points: an array of number triples
  std::string description;                    // for messages: `string "two"`, `integer 3`, `array`
};

// Checks `value` against the key and assigns it; nothing is modified when it throws.
void apply_value(Config& config, const Field& f, const Value& value, const SourceLocation& where) {
  switch (f.kind) {
    case Kind::real: {
      if (f.word_ref != nullptr && value.type == Value::Type::string &&
          value.text == "equilibrium") {
        f.word_ref(config) = true;
        return;
      }
      if (value.type != Value::Type::number && f.range == Range::optional &&
          value.description == "null") {  // JSON's NaN: unset
        f.real_ref(config) = std::numeric_limits<double>::quiet_NaN();
        return;
      }
      if (value.type != Value::Type::number) {
        throw ConfigError(where, f.key,
                          fmt::format("{} must be a number (got {})", f.key, value.description));
      }
      const std::string err = range_error(f, value.number);
      if (!err.empty()) throw ConfigError(where, f.key, err);
      f.real_ref(config) = value.number;
      if (f.word_ref != nullptr) f.word_ref(config) = false;
      return;
    }
    case Kind::integer: {
      // A TOML/JSON integer, or a float with a whole value (3.0: what `wavebuoy config` wrote
      // before integer keys were typed); 3.5 is refused by range_error.
      if (value.type != Value::Type::number) {
        throw ConfigError(
            where, f.key,
            fmt::format("{} must be a whole number (got {})", f.key, value.description));
      }
      if (!range_error(f, value.number).empty()) {
        throw ConfigError(
            where, f.key,
            fmt::format("{} must be {} (got {})", f.key, value_rule(f), value.description));
      }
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
    case Kind::points: {
      if (value.type != Value::Type::points) {
        const bool array = value.description == "array";
        throw ConfigError(
            where, f.key,
            fmt::format("{} must be an array of [z, r_outer, r_inner] number "
                        "triples (got {})",
                        f.key, array ? "an array whose " + value.text : value.description));
      }
      f.points_ref(config) = value.points;
      return;
    }
  }
}

// An array of arrays of 3 numbers as points; otherwise the description says what is wrong.
template <class Array, class Number>
void read_points(Value& v, const Array& rows, Number&& number) {
  std::vector<std::array<double, 3>> out;
  std::size_t i = 0;
  for (const auto& row : rows) {
    ++i;
    std::array<double, 3> p{};
    if (!number(row, p)) {
      v.text = fmt::format("element {} is not an array of 3 numbers", i);
      return;
    }
    out.push_back(p);
  }
  v.type = Value::Type::points;
  v.points = std::move(out);
  v.description = "array";
}

// ---- TOML ----

SourceLocation toml_location(const std::string& origin, const toml::source_region& region) {
  SourceLocation loc;
  loc.origin = origin;
  loc.line = static_cast<int>(region.begin.line);
  loc.column = static_cast<int>(region.begin.column);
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
      read_points(v, *node.as_array(), [](const toml::node& row, std::array<double, 3>& p) {
        const toml::array* a = row.as_array();
        if (a == nullptr || a->size() != 3) return false;
        for (std::size_t j = 0; j < 3; ++j) {
          const toml::node& x = *a->get(j);
          if (x.is_integer()) {
            p[j] = static_cast<double>(x.as_integer()->get());
          } else if (x.is_floating_point()) {
            p[j] = x.as_floating_point()->get();
          } else {
            return false;
          }
        }
        return true;
      });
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
    read_points(v, j, [](const nlohmann::json& row, std::array<double, 3>& p) {
      if (!row.is_array() || row.size() != 3) return false;
      for (std::size_t k = 0; k < 3; ++k) {
        if (!row[k].is_number()) return false;
        p[k] = row[k].get<double>();
      }
      return true;
    });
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
    const toml::table table = toml::parse(std::string_view{doc}, std::string_view{"value"});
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

}  // namespace

// =============================================================================================
// ConfigBuilder

ConfigBuilder::ConfigBuilder() = default;

void ConfigBuilder::load_file(const std::string& path, const std::string& label) {
  // A configuration file is an input like any other (io/files.hpp): a missing or unreadable file
  // or a directory is bad input naming its label; a UTF-8 BOM is skipped.
  load_string(read_text_input(path, label), path);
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

void ConfigBuilder::apply_override(std::string_view assignment, std::string_view label) {
  apply_assignment(assignment, plain_location(std::string(label) + " " + std::string(assignment)));
}

void ConfigBuilder::apply_assignment(std::string_view assignment, const SourceLocation& loc) {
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

}  // namespace wavebuoy
