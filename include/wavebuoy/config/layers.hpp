// The layering of a configuration, written once for every front end (the wavebuoy program, the
// Python package): a caller's base, then the configuration (a TOML file, TOML text or a JSON
// object), then shortcuts, then overrides, each on top of the ones before. The library names no
// command-line flag or keyword: every setting carries the label that names it in messages, and
// the caller chooses it ("--dt 0.01", "--set pto.gear_ratio=2", "pto__gear_ratio=2").
#pragma once

#include <exception>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wavebuoy/config/config.hpp"

namespace wavebuoy {

// One setting of a layer.
struct ConfigSetting {
  enum class Form {
    assignment,  // `text` is "section.key=value" (value as TOML or a bare word), as --set reads it
    text,        // `key` set from `text` (TOML or a bare word), as ConfigBuilder::set
    json,        // `key` set from `value` as a JSON configuration {key: value} reads it (a dotted
                 // key; a section name takes an object of its keys)
    failure,     // the caller could not read its own input: `failure` is thrown in this turn, so
                 // that the layers before it report their errors first
  };
  Form form = Form::text;
  std::string key;
  std::string text;
  nlohmann::json value;
  std::string label;  // the location in messages
  std::exception_ptr failure;

  static ConfigSetting assignment(std::string assignment_text, std::string label);
  static ConfigSetting text_value(std::string key, std::string value_text, std::string label);
  static ConfigSetting json_value(std::string key, nlohmann::json json, std::string label);
  static ConfigSetting failed(std::exception_ptr error);
};

// The configuration layer: none, a TOML file, TOML text or a nested JSON object.
struct ConfigSource {
  enum class Form { none, file, toml, json };
  Form form = Form::none;
  std::string text;       // file: the path; toml: the text
  nlohmann::json object;  // json: the object
  std::string origin;     // toml, json: its name in messages ("<toml string>", "config dict");
                          // file: the label of a file that cannot be read ("--config")

  static ConfigSource file(std::string path, std::string label = "configuration file");
  static ConfigSource toml(std::string toml_text, std::string origin);
  static ConfigSource json(nlohmann::json json_object, std::string origin);
};

// The layers of one configuration, in the order they are applied; within a layer, in order. A
// later setting of a key wins, and its label is where the key was set.
struct ConfigLayers {
  std::vector<ConfigSetting> base;       // 1. a caller's starting point (a command's defaults)
  ConfigSource config;                   // 2. the configuration file, text or object
  std::vector<ConfigSetting> shortcuts;  // 3. the program: the sim shortcuts, then a command's own
  std::vector<ConfigSetting> overrides;  // 4. the program: each --set; Python: the overrides dict,
                                         //    then the keywords
};

// A builder with every layer applied. Each setting is checked as it is applied: the first bad one
// throws (ConfigError at its label; IoError for an unreadable file). No cross-key validation yet:
// build() the result, or ask it where a key was set (location_of).
ConfigBuilder layered_builder(const ConfigLayers& layers);
// layered_builder(layers).build(): the validated configuration.
Config layered_config(const ConfigLayers& layers);

}  // namespace wavebuoy
