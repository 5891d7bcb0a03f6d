// The trial configuration file (YAML): which plug-ins to load with which parameters, the core and
// pipeline parameters, the scene. Everything is validated on load against the schema tables, and every
// error names the file, the line and the key, and what was expected. See README.md "Config format".
#pragma once

#include <span>
#include <string>
#include <vector>

#include "config/values.hpp"

namespace haptel::config {

// A parameter as written in a plug-in's block, before the plug-in's schema has been seen.
struct RawParam {
  std::string key;
  std::string text;  // scalar text, or list items joined by ','
  bool is_list = false;
  bool is_map = false;
  int line = 0;  // 1-based line in the config file
};

struct PluginBlock {
  std::string section;  // "backend", "input", "haptics[0]", ...
  std::string plugin;   // descriptor name
  int line = 0;
  std::vector<RawParam> params;
};

struct TrialConfig {
  std::string file;       // the config file as given
  std::string asset_dir;  // where relative paths fall back to
  PluginBlock backend;
  PluginBlock input;
  std::vector<PluginBlock> haptics;
  Values values;               // core + pipeline schema values, defaults filled in
  std::string urdf_path;       // resolved, absolute
  std::string scene_path;      // resolved, absolute ("" if none)
  std::string effective_yaml;  // the file after --set overrides, for summary.json
};

// The core's own keys (core_schema.cpp): scene, robot.urdf, run.*.
std::span<const SchemaEntry> core_schema();
// The core's keys followed by the pipeline's (stages::stage_schema(), passed in by the runtime).
std::vector<SchemaEntry> full_schema(std::span<const SchemaEntry> pipeline_schema);

// Loads and validates `path`, after applying `overrides` ("key.path=value", value parsed as YAML).
// Throws ConfigError("file:line: key: ...").
TrialConfig load_trial_config(const std::string& path, const std::vector<std::string>& overrides,
                              const std::string& asset_dir, std::span<const SchemaEntry> pipeline_schema);

// Checks a plug-in block against the plug-in's declared schema and returns (key, canonical text) for
// every declared parameter, defaults filled in. Throws ConfigError naming file, line, key.
std::vector<std::pair<std::string, std::string>> validate_plugin_params(const std::string& file,
                                                                        const PluginBlock& block,
                                                                        std::span<const haptel_param_spec> schema);

// Canonical text of a value for a type; throws std::invalid_argument with "expected ..." on mismatch.
std::string canonical_value(const std::string& text, bool is_list, int32_t type);

// Resolves a path from the config: absolute as is; relative against the config's folder, else the
// asset folder. Returns "" when it exists in neither.
std::string resolve_path(const std::string& value, const std::string& config_file, const std::string& asset_dir);

const char* type_name(int32_t type);

}  // namespace haptel::config
