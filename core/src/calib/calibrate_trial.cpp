#include "calib/calibrate_trial.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include "config/trial_config.hpp"
#include "haptel/sdk/input_bounds.hpp"
#include "plugin/host_services.hpp"
#include "plugin/instances.hpp"
#include "plugin/loader.hpp"
#include "stages/stage_config.hpp"
#include "truth/ground_truth.hpp"

namespace haptel::calib {

namespace fs = std::filesystem;

CalibrationResult calibrate_trial_backend(const std::string& config_path, const std::vector<std::string>& overrides,
                                          const std::string& asset_dir, const CalibrationOptions& options,
                                          std::string& backend_name) {
  std::vector<config::SchemaEntry> schema(stages::stage_schema().begin(), stages::stage_schema().end());
  schema.insert(schema.end(), truth::truth_schema().begin(), truth::truth_schema().end());
  const config::TrialConfig cfg = config::load_trial_config(config_path, overrides, asset_dir, schema);
  const model::RobotModel model(stages::model_spec_from_config(cfg.values, cfg.urdf_path));
  truth::GroundTruth truth(model, cfg.urdf_path, cfg.scene_path, cfg.values);

  plugin::HostSettings settings;
  settings.urdf_path = cfg.urdf_path;
  settings.scene_path = cfg.scene_path;
  settings.config_dir = fs::absolute(cfg.file).parent_path().string();
  settings.asset_dir = cfg.asset_dir;
  settings.seed = static_cast<uint64_t>(cfg.values.integer("run.seed"));
  settings.realtime = false;  // a real robot keeps its own clock; a simulation may run as fast as it can
  settings.print_to = &std::cerr;
  settings.print_level = HAPTEL_LOG_WARN;
  const plugin::HostServices host(std::move(settings));

  plugin::Registry registry;
  const auto resolved = plugin::resolve_plugin(registry, cfg.file, cfg.backend, HAPTEL_KIND_BACKEND);
  backend_name = resolved.info->name();
  plugin::BackendInstance backend(*resolved.info, host.host(), resolved.params);
  haptel_backend_info info{};
  backend.configure(info);
  if (info.n_joints != 6)
    throw CalibrationError("backend '" + backend_name + "' has " + std::to_string(info.n_joints) + " joints, not 6");
  backend.activate();
  CalibrationOptions o = options;
  o.fit.k_tau_nominal =
      stages::read_pipeline_config(cfg.values).estimation.k_tau;  // kept where K_τ is not identifiable
  const CalibrationResult result = calibrate(backend, static_cast<double>(info.period_ns) * 1e-9, model, truth, o);
  backend.deactivate();
  return result;
}

std::vector<std::string> calibration_overrides_from_file(const std::string& path) {
  YAML::Node root;
  try {
    const std::string text = sdk::read_text_file(path);  // within yaml-cpp's size and nesting
    sdk::check_yaml_nesting(text, path);
    root = YAML::Load(text);
  } catch (const sdk::InputBoundsError& e) {
    throw CalibrationError(std::string(e.what()) + " (the calibration file)");
  } catch (const YAML::Exception& e) {
    throw CalibrationError(path + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  const std::set<std::string> allowed = {"k_tau", "friction_L", "friction_viscous"};
  auto line_of = [&](const YAML::Node& n) { return path + ":" + std::to_string(n.Mark().line + 1); };
  if (!root.IsMap() || !root["estimation"] || !root["estimation"].IsMap())
    throw CalibrationError(line_of(root) + ": expected one 'estimation:' block (what `haptel calibrate` writes)");
  for (const auto& kv : root) {
    const std::string block = kv.first.as<std::string>();
    if (block != "estimation" && block != "robot")
      throw CalibrationError(line_of(kv.first) + ": unknown block '" + block +
                             "' (expected estimation and optionally robot)");
  }
  auto numbers = [&](const YAML::Node& list, const std::string& where) {
    std::string out;
    for (const auto& x : list) {
      try {
        out += (out.empty() ? "" : ",") + std::to_string(x.as<double>());
      } catch (const YAML::Exception&) {
        throw CalibrationError(where + ": expected numbers, got '" + x.as<std::string>() + "'");
      }
    }
    return out;
  };
  std::vector<std::string> out;
  for (const auto& kv : root["estimation"]) {
    const std::string key = kv.first.as<std::string>();
    const std::string where = line_of(kv.first) + ": estimation." + key;
    if (!allowed.contains(key))
      throw CalibrationError(where + ": unknown key (expected k_tau, friction_L or friction_viscous)");
    if (!kv.second.IsSequence() || kv.second.size() != 6)
      throw CalibrationError(where + ": expected a list of 6 numbers");
    out.push_back("estimation." + key + "=" + numbers(kv.second, where));
  }
  if (const YAML::Node robot = root["robot"]) {
    if (!robot.IsMap()) throw CalibrationError(line_of(robot) + ": robot: expected hand_mass and hand_cog");
    for (const auto& kv : robot) {
      const std::string key = kv.first.as<std::string>();
      const std::string where = line_of(kv.first) + ": robot." + key;
      if (key == "hand_mass") {
        if (!kv.second.IsScalar()) throw CalibrationError(where + ": expected a number");
        YAML::Node one(YAML::NodeType::Sequence);
        one.push_back(kv.second);
        out.push_back("robot.hand_mass=" + numbers(one, where));
      } else if (key == "hand_cog") {
        if (!kv.second.IsSequence() || kv.second.size() != 3)
          throw CalibrationError(where + ": expected a list of 3 numbers");
        out.push_back("robot.hand_cog=" + numbers(kv.second, where));
      } else {
        throw CalibrationError(where + ": unknown key (expected hand_mass or hand_cog)");
      }
    }
  }
  return out;
}

}  // namespace haptel::calib
