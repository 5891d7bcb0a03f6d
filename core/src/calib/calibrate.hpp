// Runs the calibration motion (excitation.hpp) on a backend plug-in and fits the joint model
// (joint_fit.hpp): the same routine against the simulation and the real UR5, since both take joint
// velocity commands and report q, q̇ and motor currents.
//
// Safety first, as everywhere in haptel: before anything moves, the whole reference motion is checked
// against the scene with the ground truth's FCL world (every link at least `clearance_m` from every
// object, the table included); while moving, a protective stop, a true contact (simulation) or a
// tracking error above `max_tracking_error_rad` stops the robot first and then reports why.
#pragma once

#include <ostream>
#include <string>

#include "calib/excitation.hpp"
#include "calib/joint_fit.hpp"
#include "plugin/instances.hpp"
#include "truth/ground_truth.hpp"

namespace haptel::calib {

struct CalibrationOptions {
  ExcitationSettings excitation;
  JointFitSettings fit;
  double clearance_m = 0.02;             // minimum link-to-scene distance of the planned motion (the
                                         // UR5 upper arm stands 2.9 cm above its table when upright)
  double max_tracking_error_rad = 0.05;  // per joint, while moving
};

struct CalibrationResult {
  JointFit fit;
  HandPayload hand;
  int cycles = 0;
  double min_clearance_m = 0.0;         // of the planned motion
  double max_tracking_error_rad = 0.0;  // measured
};

// The smallest link-to-scene distance along the planned motion (sampled every step_s). `truth` holds
// the scene; its links are placed by the model's forward kinematics.
struct Clearance {
  double distance_m = 0.0;
  std::string link, object;  // the closest pair
  double t_s = 0.0;          // when along the motion
};
Clearance planned_clearance(truth::GroundTruth& truth, const Excitation& motion, double step_s);

// Drives an activated backend (period period_s) through the motion and fits. Throws CalibrationError;
// the backend is stopped before any throw.
CalibrationResult calibrate(plugin::BackendInstance& backend, double period_s, const model::RobotModel& model,
                            truth::GroundTruth& truth, const CalibrationOptions& options);

// The fit as a trial-config fragment (estimation.k_tau, .friction_L, .friction_viscous) with the fit's
// figures as comments; `source` says where it came from.
std::string calibration_yaml(const CalibrationResult& result, const std::string& source);
// The same values as `--set` overrides (key=value), e.g. for a pipeline's config::Values.
std::vector<std::pair<std::string, std::string>> calibration_values(const JointFit& fit);

}  // namespace haptel::calib
