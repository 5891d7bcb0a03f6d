#include "config/trial_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "haptel/sdk/input_bounds.hpp"

namespace haptel::config {

namespace fs = std::filesystem;

namespace {

// Sections of the file that hold plug-in blocks rather than schema keys.
const std::set<std::string> kPluginSections = {"backend", "input", "haptics"};

std::string where(const std::string& file, const YAML::Node& node) {
  const int line = node.Mark().line;
  return line >= 0 ? file + ":" + std::to_string(line + 1) : file + " (--set)";
}

[[noreturn]] void fail(const std::string& file, const YAML::Node& node, const std::string& key,
                       const std::string& what) {
  throw ConfigError(where(file, node) + ": " + key + ": " + what);
}

// yaml-cpp keeps the last of two equal keys without a word: a config that says a thing twice is an error,
// and so is a key that is not a plain word (a list or a map as a key).
void check_keys(const std::string& file, const YAML::Node& node, const std::string& prefix) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) check_keys(file, node[i], prefix + "[" + std::to_string(i) + "]");
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> seen;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar())
      throw ConfigError(where(file, kv.first) + ": " + (prefix.empty() ? "" : prefix + ": ") +
                        "expected a key name, got a " + (kv.first.IsMap() ? "map" : "list"));
    const std::string key = kv.first.Scalar();
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    const int line = kv.first.Mark().line + 1;
    if (const auto it = seen.find(key); it != seen.end())
      throw ConfigError(file + ":" + std::to_string(line) + ": " + path + ": given twice (first at line " +
                        std::to_string(it->second) + ")");
    seen.emplace(key, line);
    check_keys(file, kv.second, path);
  }
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

bool parse_number(const std::string& text, double& out) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  char* end = nullptr;
  out = std::strtod(t.c_str(), &end);
  return end != t.c_str() && *end == '\0' && std::isfinite(out);
}

RawParam raw_of(const std::string& key, const YAML::Node& node) {
  RawParam p;
  p.key = key;
  p.line = node.Mark().line + 1;
  if (node.IsSequence()) {
    p.is_list = true;
    std::string joined;
    for (std::size_t i = 0; i < node.size(); ++i) {
      if (!node[i].IsScalar()) {
        p.is_map = true;  // nested structure: no schema type accepts it
        break;
      }
      if (i) joined += ",";
      joined += node[i].Scalar();
    }
    p.text = joined;
  } else if (node.IsMap()) {
    p.is_map = true;
  } else if (node.IsScalar()) {
    p.text = node.Scalar();
  }
  return p;
}

PluginBlock plugin_block(const std::string& file, const std::string& section, const YAML::Node& node) {
  if (!node.IsMap()) fail(file, node, section, "expected a map with a 'plugin' key");
  PluginBlock block;
  block.section = section;
  block.line = node.Mark().line + 1;
  bool have_plugin = false;
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (key == "plugin") {
      if (!kv.second.IsScalar() || kv.second.Scalar().empty())
        fail(file, kv.second, section + ".plugin", "expected a plug-in name");
      block.plugin = kv.second.Scalar();
      have_plugin = true;
    } else {
      block.params.push_back(raw_of(key, kv.second));
    }
  }
  if (!have_plugin)
    fail(file, node, section, "missing required key 'plugin' (the plug-in's name, see `haptel plugins`)");
  return block;
}

// Applies "a.b.c=value" to the tree. Numeric components index sequences.
void apply_override(YAML::Node root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw ConfigError("--set " + assignment + ": expected key.path=value");
  const std::string path = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + assignment + ": value is not valid YAML: " + e.msg);
  }
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  // yaml-cpp nodes are handles: walking with operator[] on a non-const node creates missing maps.
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node cur = chain.back();
    const std::string& part = parts[i];
    if (cur.IsSequence()) {
      char* end = nullptr;
      const long idx = std::strtol(part.c_str(), &end, 10);
      if (*end != '\0' || idx < 0 || static_cast<std::size_t>(idx) >= cur.size())
        throw ConfigError("--set " + assignment + ": '" + part + "' is not an index of " + parts[i > 0 ? i - 1 : 0]);
      chain.push_back(cur[static_cast<std::size_t>(idx)]);
    } else {
      chain.push_back(cur[part]);
    }
  }
  YAML::Node parent = chain.back();
  parent[parts.back()] = value;
}

// What the type check lets through but the entry's `valid` does not: a string not in its list, a number
// outside its interval.
void check_valid(const std::string& file, const YAML::Node& node, const std::string& path, const SchemaEntry& entry,
                 const std::string& value) {
  if (entry.type == HAPTEL_PARAM_STRING) {
    const std::vector<std::string> allowed = allowed_values(entry);
    if (allowed.empty() || std::find(allowed.begin(), allowed.end(), value) != allowed.end()) return;
    std::string list;
    for (std::size_t i = 0; i < allowed.size(); ++i)
      list += (i == 0 ? "" : i + 1 == allowed.size() ? " or " : ", ") + allowed[i];
    fail(file, node, path, "expected " + list + ", got '" + value + "'");
  }
  const std::optional<Interval> interval = valid_interval(entry);
  if (!interval) return;
  std::stringstream items(value);
  for (std::string item; std::getline(items, item, ',');) {
    double x = 0;
    if (parse_number(trim(item), x) && interval->contains(x)) continue;
    fail(file, node, path,
         std::string("expected ") + (entry.type == HAPTEL_PARAM_NUMBER_LIST ? "each value" : "a value") + " in " +
             entry.valid + ", got '" + value + "'");
  }
}

void collect_schema_values(const std::string& file, const YAML::Node& node, const std::string& prefix,
                           const std::vector<SchemaEntry>& schema, Values& values) {
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    const SchemaEntry* entry = nullptr;
    bool is_prefix = false;
    for (const auto& e : schema) {
      const std::string k = e.key;
      if (k == path) entry = &e;
      if (k.size() > path.size() && k.compare(0, path.size(), path) == 0 && k[path.size()] == '.') is_prefix = true;
    }
    if (entry != nullptr) {
      const RawParam raw = raw_of(path, kv.second);
      if (raw.is_map) fail(file, kv.second, path, std::string("expected ") + type_name(entry->type) + ", got a map");
      try {
        values.set(path, canonical_value(raw.text, raw.is_list, entry->type));
      } catch (const std::invalid_argument& e) {
        fail(file, kv.second, path, e.what());
      }
      check_valid(file, kv.second, path, *entry, values.string(path));
    } else if (is_prefix) {
      if (!kv.second.IsMap()) fail(file, kv.second, path, "expected a map of settings");
      collect_schema_values(file, kv.second, path, schema, values);
    } else {
      fail(file, kv.first, path, "unknown key (see README.md 'Config format' for the keys)");
    }
  }
}

}  // namespace

std::vector<std::string> allowed_values(const SchemaEntry& entry) {
  std::vector<std::string> out;
  if (entry.valid == nullptr || entry.type != HAPTEL_PARAM_STRING) return out;
  std::stringstream ss(entry.valid);
  std::string item;
  while (std::getline(ss, item, '|')) out.push_back(item);
  return out;
}

std::optional<Interval> valid_interval(const SchemaEntry& entry) {
  if (entry.valid == nullptr || entry.type == HAPTEL_PARAM_STRING || entry.type == HAPTEL_PARAM_BOOL)
    return std::nullopt;
  const std::string text = trim(entry.valid);
  const std::size_t comma = text.find(',');
  Interval iv;
  const auto bound = [&](const std::string& t, double& v) {
    const std::string b = trim(t);
    if (b == "inf" || b == "-inf") {
      v = b == "inf" ? HUGE_VAL : -HUGE_VAL;
      return true;
    }
    return parse_number(b, v);
  };
  if (text.size() < 5 || comma == std::string::npos || (text.front() != '[' && text.front() != '(') ||
      (text.back() != ']' && text.back() != ')') || !bound(text.substr(1, comma - 1), iv.lo) ||
      !bound(text.substr(comma + 1, text.size() - comma - 2), iv.hi) || !(iv.lo <= iv.hi))
    throw std::invalid_argument(std::string(entry.key) + ": '" + entry.valid + "' is not an interval");
  iv.lo_open = text.front() == '(';
  iv.hi_open = text.back() == ')';
  return iv;
}

const char* type_name(int32_t type) {
  switch (type) {
    case HAPTEL_PARAM_BOOL:
      return "a boolean (true/false)";
    case HAPTEL_PARAM_INT:
      return "an integer";
    case HAPTEL_PARAM_NUMBER:
      return "a number";
    case HAPTEL_PARAM_STRING:
      return "a string";
    case HAPTEL_PARAM_NUMBER_LIST:
      return "a list of numbers";
    default:
      return "an unknown type";
  }
}

std::string canonical_value(const std::string& text, bool is_list, int32_t type) {
  const std::string t = trim(text);
  switch (type) {
    case HAPTEL_PARAM_BOOL:
      if (!is_list) {
        if (t == "true" || t == "yes" || t == "on" || t == "True") return "true";
        if (t == "false" || t == "no" || t == "off" || t == "False") return "false";
      }
      throw std::invalid_argument(std::string("expected ") + type_name(type) + ", got '" + text + "'");
    case HAPTEL_PARAM_INT: {
      char* end = nullptr;
      errno = 0;
      const long long v = std::strtoll(t.c_str(), &end, 10);
      if (is_list || t.empty() || *end != '\0')
        throw std::invalid_argument(std::string("expected ") + type_name(type) + ", got '" + text + "'");
      if (errno == ERANGE)  // strtoll clamps: say so rather than run with another number
        throw std::invalid_argument(std::string("expected ") + type_name(type) + " of 64 bits, got '" + text + "'");
      return std::to_string(v);
    }
    case HAPTEL_PARAM_NUMBER: {
      double v = 0;
      if (is_list || !parse_number(t, v))
        throw std::invalid_argument(std::string("expected ") + type_name(type) + ", got '" + text + "'");
      return t;
    }
    case HAPTEL_PARAM_STRING:
      if (is_list) throw std::invalid_argument(std::string("expected ") + type_name(type) + ", got a list");
      return text;
    case HAPTEL_PARAM_NUMBER_LIST: {
      std::string out;
      std::stringstream ss(t);
      std::string item;
      int n = 0;
      while (std::getline(ss, item, ',')) {
        double v = 0;
        if (!parse_number(item, v))
          throw std::invalid_argument(std::string("expected ") + type_name(type) + ", got '" + text + "'");
        if (n++) out += ",";
        out += trim(item);
      }
      if (n == 0) throw std::invalid_argument(std::string("expected ") + type_name(type) + ", got an empty value");
      return out;
    }
    default:
      throw std::invalid_argument("schema has an unknown type");
  }
}

std::string resolve_path(const std::string& value, const std::string& config_file, const std::string& asset_dir) {
  if (value.empty()) return "";
  const fs::path p(value);
  std::error_code ec;
  if (p.is_absolute()) return fs::exists(p, ec) ? p.lexically_normal().string() : "";
  const fs::path from_config = fs::absolute(fs::path(config_file).parent_path() / p, ec).lexically_normal();
  if (fs::exists(from_config, ec)) return from_config.string();
  if (!asset_dir.empty()) {
    const fs::path from_assets = (fs::path(asset_dir) / p).lexically_normal();
    if (fs::exists(from_assets, ec)) return from_assets.string();
  }
  return "";
}

std::vector<std::pair<std::string, std::string>> validate_plugin_params(const std::string& file,
                                                                        const PluginBlock& block,
                                                                        std::span<const haptel_param_spec> schema) {
  std::vector<std::pair<std::string, std::string>> out;
  auto at = [&](int line) { return file + ":" + std::to_string(line) + ": " + block.section + "."; };
  for (const auto& raw : block.params) {
    bool known = false;
    for (const auto& s : schema) known = known || (s.key != nullptr && raw.key == s.key);
    if (!known) {
      std::string keys;
      for (const auto& s : schema) keys += std::string(keys.empty() ? "" : ", ") + s.key;
      throw ConfigError(at(raw.line) + raw.key + ": unknown key for plug-in '" + block.plugin +
                        "' (it takes: " + (keys.empty() ? "no parameters" : keys) + ")");
    }
  }
  for (const auto& s : schema) {
    const RawParam* given = nullptr;
    for (const auto& raw : block.params)
      if (raw.key == s.key) given = &raw;
    if (given == nullptr) {
      if (s.default_value == nullptr)
        throw ConfigError(at(block.line) + s.key + ": missing required key (" + type_name(s.type) +
                          (s.unit && *s.unit ? std::string(", ") + s.unit : "") + ": " + (s.doc ? s.doc : "") + ")");
      out.emplace_back(s.key, s.default_value);
      continue;
    }
    if (given->is_map) throw ConfigError(at(given->line) + s.key + ": expected " + type_name(s.type) + ", got a map");
    try {
      out.emplace_back(s.key, canonical_value(given->text, given->is_list, s.type));
    } catch (const std::invalid_argument& e) {
      throw ConfigError(at(given->line) + s.key + ": " + e.what());
    }
  }
  return out;
}

std::vector<SchemaEntry> full_schema(std::span<const SchemaEntry> pipeline_schema) {
  std::vector<SchemaEntry> all;
  for (const auto& e : core_schema()) all.push_back(e);
  for (const auto& e : pipeline_schema) all.push_back(e);
  return all;
}

// A trial config is a page of settings; a megabyte is a mistake (or an attack on the parser's memory).
constexpr std::size_t kMaxConfigBytes = std::size_t{1} << 20;

TrialConfig load_trial_config(const std::string& path, const std::vector<std::string>& overrides,
                              const std::string& asset_dir, std::span<const SchemaEntry> pipeline_schema) {
  TrialConfig cfg;
  cfg.file = path;
  cfg.asset_dir = asset_dir;
  YAML::Node root;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw ConfigError(path + ": is a folder, expected a trial config file (YAML)");
  try {
    const std::string text = sdk::read_text_file(path, kMaxConfigBytes);
    sdk::check_yaml_nesting(text, path);
    root = YAML::Load(text);
  } catch (const sdk::InputBoundsError& e) {
    throw ConfigError(e.what());
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw ConfigError(path + ": expected a YAML map at the top level");
  check_keys(path, root, "");
  for (const auto& o : overrides) apply_override(root, o);

  const std::vector<SchemaEntry> schema = full_schema(pipeline_schema);
  for (const auto& e : schema)
    if (e.default_value != nullptr) cfg.values.set(e.key, e.default_value);

  bool have_backend = false;
  bool have_input = false;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key == "backend") {
      cfg.backend = plugin_block(path, "backend", kv.second);
      have_backend = true;
    } else if (key == "input") {
      cfg.input = plugin_block(path, "input", kv.second);
      have_input = true;
    } else if (key == "haptics") {
      if (!kv.second.IsSequence()) fail(path, kv.second, "haptics", "expected a list of plug-in blocks");
      for (std::size_t i = 0; i < kv.second.size(); ++i)
        cfg.haptics.push_back(plugin_block(path, "haptics[" + std::to_string(i) + "]", kv.second[i]));
    }
  }
  // Validate schema keys with the original nodes so line numbers survive.
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (kPluginSections.count(key) || key == "description") continue;
    YAML::Node single(YAML::NodeType::Map);
    single[kv.first] = kv.second;
    collect_schema_values(path, single, "", schema, cfg.values);
  }
  if (!have_backend) throw ConfigError(path + ": backend: missing required section (e.g. backend: {plugin: bullet})");
  if (!have_input)
    throw ConfigError(path + ": input: missing required section (e.g. input: {plugin: recorded_poses, file: ...})");
  for (const auto& e : schema)
    if (e.default_value == nullptr && !cfg.values.has(e.key))
      throw ConfigError(path + ": " + e.key + ": missing required key (" + (e.doc ? e.doc : "") + ")");

  cfg.urdf_path = resolve_path(cfg.values.string("robot.urdf"), path, asset_dir);
  if (cfg.urdf_path.empty())
    throw ConfigError(path + ": robot.urdf: file '" + cfg.values.string("robot.urdf") +
                      "' not found next to the config nor in the assets (" + asset_dir + ")");
  const std::string scene = cfg.values.string("scene");
  if (!scene.empty()) {
    cfg.scene_path = resolve_path(scene, path, asset_dir);
    if (cfg.scene_path.empty())
      throw ConfigError(path + ": scene: file '" + scene + "' not found next to the config nor in the assets");
  }
  YAML::Emitter emitter;
  emitter << root;
  cfg.effective_yaml = emitter.c_str();
  return cfg;
}

}  // namespace haptel::config
