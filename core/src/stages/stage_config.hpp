// Reads the pipeline's configuration (the keys of stage_schema.cpp) into the stages' config structs,
// checking what the YAML loader's type check cannot: list lengths, ranges, enumerations. Errors are
// config::ConfigError "key: expected ..., got ...".
#pragma once

#include <string>

#include "config/values.hpp"
#include "model/robot_model.hpp"
#include "stages/contact_locator.hpp"
#include "stages/estimator_static.hpp"
#include "stages/haptic_map.hpp"
#include "stages/ik_dls.hpp"
#include "stages/limits.hpp"
#include "stages/momentum_observer.hpp"
#include "stages/safety_monitor.hpp"

namespace haptel::stages {

enum class EstimatorKind { Static, MomentumObserver };
enum class HapticHold { PeakHold, Latest };

struct PipelineConfig {
  double motion_scaling = 1.0;
  IkDlsConfig ik;
  double joint_velocity_limit = 3.141592653589793;  // rad/s
  double ee_speed_limit = 1.0;                      // m/s
  WorkspaceBox workspace;
  EstimatorKind estimator = EstimatorKind::Static;
  StaticEstimatorConfig estimation;
  MomentumObserverConfig observer;
  ContactLocatorConfig locator;  // the contact_point map
  bool bias_on_start = true;
  HapticMapConfig haptic;
  HapticHold hold = HapticHold::PeakHold;
  SafetyConfig safety;
  Vector3d hand_cog_E = Vector3d(0.0, 0.0, 0.06);
};

// Every key of stage_schema() must be present in `values` (the loader fills defaults).
PipelineConfig read_pipeline_config(const config::Values& values);

// The robot model's spec from robot.* (the URDF path is the core's robot.urdf, already resolved).
model::ModelSpec model_spec_from_config(const config::Values& values, const std::string& urdf_path);

// A Values holding every stage_schema() default (tests, benchmarks).
config::Values default_stage_values();

}  // namespace haptel::stages
