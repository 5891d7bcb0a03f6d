// The pipeline's parameters as plain structs, one per stage; stage_config.hpp reads them from a trial
// config, tests and tools may fill them directly.
#pragma once

#include "stages/contact_locator.hpp"
#include "stages/estimator_static.hpp"
#include "stages/haptic_map.hpp"
#include "stages/ik_dls.hpp"
#include "stages/limits.hpp"
#include "stages/momentum_observer.hpp"
#include "stages/momentum_observer2.hpp"
#include "stages/safety_monitor.hpp"

namespace haptel::stages {

enum class EstimatorKind { Static, MomentumObserver, MomentumObserver2 };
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
  MomentumObserver2Config observer2;
  ContactLocatorConfig locator;  // the contact_point map
  bool bias_on_start = true;
  int bias_samples = 1;  // the bias: the mean of this many readings
  HapticMapConfig haptic;
  HapticHold hold = HapticHold::PeakHold;
  SafetyConfig safety;
  Vector3d hand_cog_E = Vector3d(0.0, 0.0, 0.06);
};

}  // namespace haptel::stages
