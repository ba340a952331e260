// The layering of a configuration: base, configuration, shortcuts, overrides (layers.hpp).
#include "wavebuoy/config/layers.hpp"

#include <utility>

namespace wavebuoy {

namespace {

void apply(ConfigBuilder& builder, const ConfigSetting& setting) {
  switch (setting.form) {
    case ConfigSetting::Form::assignment:
      builder.apply_assignment(setting.text, SourceLocation{setting.label});
      return;
    case ConfigSetting::Form::text:
      builder.set(setting.key, setting.text, SourceLocation{setting.label});
      return;
    case ConfigSetting::Form::json: {
      nlohmann::json object = nlohmann::json::object();
      object[setting.key] = setting.value;
      builder.load_json(object, setting.label);
      return;
    }
    case ConfigSetting::Form::failure:
      std::rethrow_exception(setting.failure);
  }
}

}  // namespace

ConfigSetting ConfigSetting::assignment(std::string assignment_text, std::string label) {
  return {Form::assignment, {}, std::move(assignment_text), {}, std::move(label), {}};
}

ConfigSetting ConfigSetting::text_value(std::string key, std::string value_text,
                                        std::string label) {
  return {Form::text, std::move(key), std::move(value_text), {}, std::move(label), {}};
}

ConfigSetting ConfigSetting::json_value(std::string key, nlohmann::json json, std::string label) {
  return {Form::json, std::move(key), {}, std::move(json), std::move(label), {}};
}

ConfigSetting ConfigSetting::failed(std::exception_ptr error) {
  return {Form::failure, {}, {}, {}, {}, std::move(error)};
}

ConfigSource ConfigSource::file(std::string path, std::string label) {
  return {Form::file, std::move(path), {}, std::move(label)};
}

ConfigSource ConfigSource::toml(std::string toml_text, std::string origin) {
  return {Form::toml, std::move(toml_text), {}, std::move(origin)};
}

ConfigSource ConfigSource::json(nlohmann::json json_object, std::string origin) {
  return {Form::json, {}, std::move(json_object), std::move(origin)};
}

ConfigBuilder layered_builder(const ConfigLayers& layers) {
  ConfigBuilder builder;
  for (const ConfigSetting& s : layers.base) apply(builder, s);
  const ConfigSource& config = layers.config;
  switch (config.form) {
    case ConfigSource::Form::none:
      break;
    case ConfigSource::Form::file:
      builder.load_file(config.text, config.origin);
      break;
    case ConfigSource::Form::toml:
      builder.load_string(config.text, config.origin);
      break;
    case ConfigSource::Form::json:
      builder.load_json(config.object, config.origin);
      break;
  }
  for (const ConfigSetting& s : layers.shortcuts) apply(builder, s);
  for (const ConfigSetting& s : layers.overrides) apply(builder, s);
  return builder;
}

Config layered_config(const ConfigLayers& layers) {
  return layered_builder(layers).build();
}

}  // namespace wavebuoy
