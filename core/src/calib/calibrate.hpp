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
#include <vector>

#include "calib/excitation.hpp"
#include "calib/excitation_design.hpp"
#include "calib/joint_fit.hpp"
#include "plugin/instances.hpp"
#include "truth/ground_truth.hpp"

namespace haptel::calib {

// The motion: a sine per joint (joints 2-4's K_τ from gravity's torque; the others keep the config's), or
// a Fourier series per joint designed for the regressors' condition (excitation_design.hpp: K_τ from the
// full rigid-body dynamics wherever the inertial torques can be seen).
enum class ExcitationKind { Sines, Fourier };

struct CalibrationOptions {
  ExcitationKind kind = ExcitationKind::Sines;
  ExcitationSettings excitation;
  FourierSettings fourier;
  JointFitSettings fit;
  HandPayloadSettings payload;
  double clearance_m = 0.02;             // minimum link-to-scene distance of the planned motion (the
                                         // UR5 upper arm stands 2.9 cm above its table when upright)
  double max_tracking_error_rad = 0.05;  // per joint, while moving
};

struct CalibrationResult {
  ExcitationKind kind = ExcitationKind::Sines;
  Vector6 excitation_condition = Vector6::Zero();  // Fourier: the chosen series' per-joint condition numbers
  JointFit fit;
  HandPayload hand;
  Eigen::Vector3d hand_cog_E = Eigen::Vector3d::Zero();  // hand.cog_S in the model's hand frame E
  int cycles = 0;
  double min_clearance_m = 0.0;            // of the planned motion
  double max_tracking_error_rad = 0.0;     // measured
  std::vector<CalibrationSample> samples;  // the swinging phase's, as the fits got them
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
// The options of the dynamic identification (ExcitationKind::Fourier) with its own defaults: a longer
// motion, the q̈ filter on; `base` gives the rest (home, clearance, nominal K_τ).
CalibrationOptions dynamic_identification(CalibrationOptions base);

CalibrationResult calibrate(plugin::BackendInstance& backend, double period_s, const model::RobotModel& model,
                            truth::GroundTruth& truth, const CalibrationOptions& options);

// The fit as a trial-config fragment (estimation.k_tau, .friction_L, .friction_viscous) with the fit's
// figures as comments; `source` says where it came from.
std::string calibration_yaml(const CalibrationResult& result, const std::string& source);
// The same values as `--set` overrides (key=value), e.g. for a pipeline's config::Values.
std::vector<std::pair<std::string, std::string>> calibration_values(const JointFit& fit);
// The identified hand as overrides (robot.hand_mass, robot.hand_cog in E): the gravity compensation's
// and the model's hand.
std::vector<std::pair<std::string, std::string>> payload_values(const CalibrationResult& result);

}  // namespace haptel::calib
