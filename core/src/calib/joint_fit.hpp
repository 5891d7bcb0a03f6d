// Least-squares identification of the joint model the estimators use, from a contact-free motion:
//     K_τi I_i = [M_a(q) q̈ + C_a(q, q̇) q̇ + g_a(q) − J_Sᵀ w_load]_i + F_i(q̇_i),
//     F_i = L_i tanh(k q̇_i / 2) + b_i q̇_i
// (Eq. 3, the manipulator equation without contacts, Eq. 12's sigmoid written as a tanh, plus the
// viscous term). As in the momentum observer, the rigid-body model is the arm up to the wrist sensor
// (subscript a: the URDF model with the hand's mass taken out) and the hand's load comes from the sensor
// (w_load = R_B_S (w_S − offset), on the arm at S, offset from fit_hand_payload), so a hand that differs from its
// nominal model, swings on its soft wrist or carries fingers does not bias K_τ. A dynamic excitation takes
// the hand from the payload the sensor weighed instead (JointFitSettings::hand_from_payload: sampled once
// a period, the sensor's inertial part aliases). Per joint the unknowns (K_τi, L_i, b_i)
// enter linearly: one small least-squares problem per joint. q̈ is the central difference of the measured q̇ over ±h
// samples (offline, so it need not be causal). For a dynamic excitation (excitation_design.hpp) a rotor
// inertia J_ri q̈_i joins the unknowns and every column and the current are low-passed alike, zero phase
// (JointFitSettings).
//
// What makes the problem well posed is the motion (excitation.hpp): gravity and inertia torques that
// vary, and both directions at a range of speeds. A joint whose regressors are (nearly) collinear is
// reported, not fitted.
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/robot_model.hpp"

namespace haptel::calib {

using Vector6 = model::Vector6;

struct CalibrationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct CalibrationSample {
  double t_s = 0.0;
  Vector6 q = Vector6::Zero();          // rad
  Vector6 qd = Vector6::Zero();         // rad/s
  Vector6 current_A = Vector6::Zero();  // A
  Vector6 w_S = Vector6::Zero();        // wrist sensor, S, about S's origin: N, N·m
};

struct JointFitSettings {
  double friction_slope = 50.0;   // s/rad, Eq. 12's k (kept fixed: the paper's)
  int derivative_half_width = 2;  // h of the q̈ central difference, samples
  // > 0: q̇ is low-passed first, forward and backward (zero phase, offline) through a 2nd-order
  // Butterworth filter at this corner, so the difference's noise (qd_noise / (h dt) per sample) does not
  // drown the inertial torques a dynamic excitation makes; 0: the raw q̇ (the sine excitation's default).
  double qdd_filter_hz = 0.0;
  // Fit a rotor inertia per joint beside K_τ, L and b (a term ∝ q̈_i the URDF does not hold): the
  // identification literature's base parameter that, left out, biases K_τ where inertia dominates.
  bool fit_rotor_inertia = false;
  // > 0: every regressor column and the current low-passed alike, zero phase, at this corner (Hz) before
  // the least squares; 0: the raw samples.
  double signal_filter_hz = 0.0;
  // The current a sample carries is the mean over the control period that ended at the sample (what a
  // drive's current measurement integrates, and what the Bullet backend reports), not the value at the
  // sample's instant. Then the rigid-body regressor is the mean of the period's two ends (∝ the velocity
  // change over it, wherever in the period it happened), and the friction regressors are the period
  // end's: the servo reaches each period's new velocity command within a millisecond and holds it
  // (Bullet's does; averaging them over a linear velocity ramp instead reads as a rotor inertia of
  // 0.1 kg·m² on joints 1-3 that the simulation does not have). false: the instantaneous current.
  bool current_is_period_mean = true;
  // Where the hand's load on the arm comes from. false: the wrist sensor's reading, sample by sample
  // (J_Sᵀ w_load; robust to a hand unlike its model). true: the rigid-body dynamics of the payload the
  // sensor identified (fit_hand_payload's mass and CoG, the URDF hand's inertia scaled to that mass),
  // from the same smooth q, q̇, q̈ as the arm. A dynamic excitation needs the latter: a soft wrist rings
  // after every control period's velocity step, and the sensor sampled once a period sees that ringing
  // at the same phase each time, so its inertial part aliases into the band (∝ q̈: up to 25 % of joint
  // 1's inertia, depending on the wrist's stiffness) while the current averages it over the period.
  bool hand_from_payload = false;
  // A joint whose rigid-body torque is too small to pin K_τ down (the last wrist joint turns the hand
  // about its own axis: no gravity torque, almost no inertia) keeps this K_τ and gets only its friction
  // fitted, in the torque units that K_τ gives. "Too small": K_τ's standard error above max_k_tau_se.
  Vector6 k_tau_nominal = (Vector6() << 13.2, 13.2, 13.2, 9.3, 9.3, 9.3).finished();  // N·m/A
  double max_k_tau_se = 0.005;                                                        // relative
};

struct JointFit {
  Vector6 k_tau = Vector6::Zero();                // N·m/A
  Vector6 friction_L = Vector6::Zero();           // N·m
  Vector6 friction_viscous = Vector6::Zero();     // N·m·s/rad
  Vector6 residual_rms_Nm = Vector6::Zero();      // of the fitted torque balance
  Vector6 torque_rms_Nm = Vector6::Zero();        // of the motor torque K_τ I it explains, for scale
  Vector6 k_tau_se = Vector6::Zero();             // relative standard error of K_τ (of the full fit)
  Vector6 friction_L_se = Vector6::Zero();        // N·m, standard error of L (of the fit kept)
  Vector6 friction_viscous_se = Vector6::Zero();  // N·m·s/rad, standard error of b (of the fit kept)
  Vector6 rotor_inertia = Vector6::Zero();        // kg·m², where fitted (JointFitSettings::fit_rotor_inertia)
  std::array<bool, 6> k_tau_fitted{};             // false: the nominal K_τ was kept (see JointFitSettings)
  int samples = 0;
};

// The wrist sensor's own offset and the hand's weight, from the same motion (the wrist turns through
// many orientations): w_S = offset + [f_g; c × f_g], f_g = R_B_Sᵀ m g_B, c the hand's CoG in S, a linear
// least-squares problem in (offset, m, m·c). The hand's inertial loads are left out, so only samples where
// they are small should enter: with `max_accel`, those where S's acceleration (the model's kinematics on
// the measured q, q̇) stays below it. The sensor's own samples cannot give the inertial loads instead: a
// soft wrist rings after every control period's velocity step and a reading once a period sees that
// ringing at the same phase each time (joint_fit's hand_from_payload). The sensor sees what is beyond
// its measuring face: the hand, fingers included.
struct HandPayloadSettings {
  // > 0: only samples where |a_S| + 0.1 m · (|α| + |ω|²) is at most this (m/s²) are fitted; 0: all.
  double max_accel = 0.0;
  // > 0: every column and the reading low-passed alike, zero phase, at this corner (Hz) (and S's
  // velocity before it is differentiated); 0: the raw samples.
  double filter_hz = 0.0;
};

struct HandPayload {
  Vector6 offset_S = Vector6::Zero();  // N, N·m
  double mass_kg = 0.0;
  Eigen::Vector3d cog_S = Eigen::Vector3d::Zero();  // m, in S
  double residual_rms_N = 0.0;                      // of the force rows
  // Standard errors (from the residuals, counting filtered samples as correlated over 1 / (2 f_c)).
  Vector6 offset_se = Vector6::Zero();  // N, N·m
  double mass_se_kg = 0.0;
  Eigen::Vector3d cog_se_m = Eigen::Vector3d::Zero();
};
HandPayload fit_hand_payload(const model::RobotModel& model, const std::vector<CalibrationSample>& samples,
                             const HandPayloadSettings& settings);
HandPayload fit_hand_payload(const model::RobotModel& model, const std::vector<CalibrationSample>& samples);

// `model` is the estimators' model (hand included); offset_S the sensor's own offset (fit_hand_payload). Throws
// CalibrationError (too few samples, a joint not excited).
JointFit fit_joint_model(const model::RobotModel& model, const Vector6& offset_S,
                         const std::vector<CalibrationSample>& samples, const JointFitSettings& settings);
// The same with the identified hand (its offset for the sensor's reading; its mass and CoG where
// settings.hand_from_payload).
JointFit fit_joint_model(const model::RobotModel& model, const HandPayload& hand,
                         const std::vector<CalibrationSample>& samples, const JointFitSettings& settings);

}  // namespace haptel::calib
