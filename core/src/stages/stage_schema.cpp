// The configuration schema of everything the pipeline reads: one row per key, with its type, unit,
// default and a one-line doc that says where the default comes from. The YAML loader validates trial
// files against this table and fills in the defaults; stage_config.cpp reads the values into the stages'
// config structs. Defaults are the paper's values (Bimbo et al., "Teleoperation in cluttered
// environments using wearable haptic feedback"), or ours where the paper gives none (said so).
#include "stages/stage_config.hpp"

namespace haptel::stages {

namespace {

constexpr config::SchemaEntry kStageSchema[] = {
    // ---- robot: which URDF links form the chain, and the hand (configuration, not URDF) ----
    {"robot.base_link", HAPTEL_PARAM_STRING, "", "base_link", "URDF link of the base frame B"},
    {"robot.flange_link", HAPTEL_PARAM_STRING, "", "tool0", "URDF link of the tool flange F"},
    {"robot.sensor_link", HAPTEL_PARAM_STRING, "", "ft_sensor",
     "URDF link of the wrist F/T sensor frame S (its measuring origin)"},
    {"robot.tip_link", HAPTEL_PARAM_STRING, "", "hand",
     "URDF link of the end-effector/hand frame E (tip of the chain)"},
    {"robot.hand_mass", HAPTEL_PARAM_NUMBER, "kg", "0.5",
     "hand mass m_H (Eq. 7; Pisa/IIT SoftHand, about 0.5 kg); overrides the URDF's hand inertial", "[0, 50]"},
    {"robot.hand_cog", HAPTEL_PARAM_NUMBER_LIST, "m", "0,0,0.06",
     "hand centre of gravity in E (Eq. 8's r_H follows through T_S_E); ours: 6 cm out along the tool axis", "[-1, 1]"},
    {"robot.gravity", HAPTEL_PARAM_NUMBER_LIST, "m/s^2", "0,0,-9.81",
     "gravity vector g_B in the base frame (base mounted upright)", "[-100, 100]"},

    // ---- control: paper Sec. III-A (Eq. 2, 4-6) ----
    {"control.motion_scaling", HAPTEL_PARAM_NUMBER, "", "1",
     "hand -> robot translation scale about the clutch pose (Eq. 5; the paper uses 1)", "(0, 100]"},
    {"control.ik_lambda", HAPTEL_PARAM_NUMBER, "", "0.001",
     "DLS damping lambda of Eq. 2 (ours: bounds the step near singularities, ~10% slow-down at sigma_min 0.1)",
     "[0, 10]"},
    {"control.ik_kp", HAPTEL_PARAM_NUMBER, "1/s", "10",
     "K_p of qd = K_p * dq (Eq. 2; ours: 0.1 s time constant of pose tracking)", "(0, 1000]"},
    {"control.ik_weights", HAPTEL_PARAM_NUMBER_LIST, "", "1,1,1,1,1,1",
     "weights of the pose error and Jacobian rows x y z (per m), rx ry rz (per rad) (Eq. 2)", "[0, 1000]"},
    {"control.joint_velocity_limit", HAPTEL_PARAM_NUMBER, "rad/s", "3.141592653589793",
     "joint speed limit, uniform scaling (UR5: 180 deg/s, paper Sec. II-B); the URDF's lower limit wins", "(0, 10]"},
    {"control.ee_speed_limit", HAPTEL_PARAM_NUMBER, "m/s", "1",
     "end-effector linear speed limit, uniform scaling (UR5: 1 m/s, paper Sec. II-B)", "(0, 10]"},
    {"control.workspace_min", HAPTEL_PARAM_NUMBER_LIST, "m", "-0.95,-0.95,0",
     "workspace box corner in B, the desired position is clipped into it (ours: UR5 reach, above the table plane z = "
     "0)",
     "[-10, 10]"},
    {"control.workspace_max", HAPTEL_PARAM_NUMBER_LIST, "m", "0.95,0.95,1.1", "opposite workspace box corner in B",
     "[-10, 10]"},

    // ---- estimation: paper Sec. III-B (Eq. 3, 7-13) and the momentum observer ----
    {"estimation.estimator", HAPTEL_PARAM_STRING, "", "static",
     "static (paper Eq. 10, neglects M qdd + C qd) | momentum_observer (De Luca/Haddadin residual) | "
     "momentum_observer2 (ours: second-order momentum observer with the wrist sensor's load in its model)",
     "static|momentum_observer|momentum_observer2"},
    {"estimation.k_tau", HAPTEL_PARAM_NUMBER_LIST, "N·m/A", "13.2,13.2,13.2,9.3,9.3,9.3",
     "torque per motor current K_tau (Eq. 3; paper's linear fit)", "(0, 1000]"},
    {"estimation.friction_L", HAPTEL_PARAM_NUMBER_LIST, "N·m", "7.8,11.0,8.0,2.0,2.0,2.0",
     "sigmoid friction amplitudes L_i (Eq. 12; paper's fit, Fig. 4)", "[0, 1000]"},
    {"estimation.friction_slope", HAPTEL_PARAM_NUMBER, "s/rad", "50", "sigmoid friction slope (Eq. 12; paper: 50)",
     "(0, 1e4]"},
    {"estimation.friction_viscous", HAPTEL_PARAM_NUMBER_LIST, "N·m·s/rad", "0,0,0,0,0,0",
     "viscous friction b_i added to Eq. 12: F_i + b_i qd_i (ours; the paper fits none; `haptel calibrate` identifies "
     "it)",
     "[0, 1000]"},
    {"estimation.arm_wrench_map", HAPTEL_PARAM_STRING, "", "consistent",
     "Eq. 13: consistent (w_k = R^T (J^T)+ tau_k, damped) | paper_literal (R^T J tau_k as printed) | contact_link "
     "(ours: the force at the isolated link's centre of mass) | contact_point (ours: the force at the point of the "
     "isolated link's collision surface that best explains tau_k, in the direction of the best point over that link "
     "and the links beyond it)",
     "consistent|paper_literal|contact_link|contact_point"},
    {"estimation.contact_direction", HAPTEL_PARAM_STRING, "", "best_point",
     "contact_point: the direction rendered: best_point (the force of the best point over the isolated link and the "
     "links beyond it) | evidence_mean (ours: the mean force over the candidates of that point's joint group, each "
     "weighted by how well it explains tau_k)",
     "best_point|evidence_mean"},
    {"estimation.contact_evidence_temperature", HAPTEL_PARAM_NUMBER, "", "10",
     "contact_point, evidence_mean: temperature T flattening the candidates' evidence, weights p(tau_k | point)^(1/T) "
     "(ours)",
     "(0, 1e6]"},
    {"estimation.contact_point_spacing", HAPTEL_PARAM_NUMBER, "m", "0.02",
     "contact_point: distance between candidate points on the URDF collision surfaces (ours)", "(0, 1]"},
    {"estimation.contact_tangential_sigma", HAPTEL_PARAM_NUMBER, "N", "10",
     "contact_point: scale of the tangential (friction) force the fit allows beside the normal push (ours)",
     "(0, 1e4]"},
    {"estimation.contact_force_sigma", HAPTEL_PARAM_NUMBER, "N", "30",
     "contact_point: scale of contact forces, the prior that keeps points next to a joint axis from explaining tau_k "
     "with huge forces (ours)",
     "(0, 1e4]"},
    {"estimation.contact_torque_noise", HAPTEL_PARAM_NUMBER_LIST, "N·m", "0.4,0.4,0.4,0.1,0.1,0.1",
     "contact_point: joint torque noise of tau_k without contact, weighting the fit (ours; ~ the calibrated residual "
     "RMS)",
     "(0, 1000]"},
    {"estimation.arm_wrench_damping", HAPTEL_PARAM_NUMBER, "", "0.0001",
     "damping mu of (J^T)+ = J (J^T J + mu I)^-1 in Eq. 13 consistent (ours)", "[0, 1]"},
    {"estimation.observer_gain", HAPTEL_PARAM_NUMBER, "1/s", "50",
     "momentum observer gain K_O: residual time constant 1/K_O = 20 ms (ours)", "(0, 1e5]"},
    {"estimation.observer_pulse_accel", HAPTEL_PARAM_NUMBER, "rad/s²", "8",
     "momentum observer: a joint whose measured velocity changes faster than this within a period may have been braked "
     "by a torque pulse no current sample shows; that period's unexplained momentum is taken as sampling error, not "
     "contact (ours; 0: off)",
     "[0, 1e4]"},
    {"estimation.observer2_bandwidth", HAPTEL_PARAM_NUMBER_LIST, "rad/s", "120,120,120,120,120,120",
     "momentum_observer2: natural frequency omega per joint of its second-order response L2 / (s^2 + L1 s + L2), L2 = "
     "omega^2 (ours)",
     "(0, 1e5]"},
    {"estimation.observer2_damping", HAPTEL_PARAM_NUMBER, "", "1",
     "momentum_observer2: damping ratio zeta, L1 = 2 zeta omega; >= 1: no overshoot and its sampling band a strict "
     "bound; below 1 a faster rise, the band short by the undershoot exp(-pi zeta / sqrt(1 - zeta^2)) (ours)",
     "[0.5, 100]"},
    {"estimation.observer2_pulse_accel", HAPTEL_PARAM_NUMBER, "rad/s²", "8",
     "momentum_observer2: as observer_pulse_accel, for its sampling band (ours; 0: off)", "[0, 1e4]"},
    {"estimation.isolation_threshold", HAPTEL_PARAM_NUMBER_LIST, "N·m", "2,2,2,0.5,0.5,0.5",
     "|tau_k| above which a joint counts for contact isolation (ours: above friction-model error)", "[0, 1000]"},
    {"estimation.hand_inertia", HAPTEL_PARAM_BOOL, "", "false",
     "Eq. 8 also removes the hand's inertial load -m_H a_cog (ours; the paper: weight only), and discounts m_H |delta "
     "a_cog| of the hand force, so a sudden stop is no hand contact"},
    {"estimation.bias_on_start", HAPTEL_PARAM_BOOL, "", "true",
     "take the F/T sensor bias at start-up (hand unloaded), as Sec. III-B.1 requires"},
    {"estimation.bias_samples", HAPTEL_PARAM_INT, "", "1",
     "the bias is the mean of this many cycles' readings from start-up (or a bias request), the robot still: 1 is "
     "one reading, as the paper; more averages the sensor's noise out (ours)",
     "[1, 10000]"},

    // ---- haptic map: paper Sec. III-B.3, Eq. 14 ----
    {"haptic_map.threshold", HAPTEL_PARAM_NUMBER, "N", "5",
     "a channel vibrates only while its force magnitude exceeds this (paper: 5 N)", "[0, 1e4]"},
    {"haptic_map.scale", HAPTEL_PARAM_NUMBER, "1/N", "15",
     "motor byte per newton of Eq. 14 (paper: 15), clamped to 0..255", "(0, 1e4]"},
    {"haptic_map.forearm_motors", HAPTEL_PARAM_STRING, "", "+x,-x,+y,-y",
     "force axis and sign of forearm motors 1-4, w_w in E (paper's Eq. 14 order)"},
    {"haptic_map.upper_arm_motors", HAPTEL_PARAM_STRING, "", "+x,-x,+y,-y",
     "force axis and sign of upper-arm motors 1-4, w_k in E (paper's Eq. 14 order)"},
    {"haptic_map.direction", HAPTEL_PARAM_STRING, "", "force",
     "upper-arm channel's direction: force (the estimated contact force, Eq. 14) | surface_normal (ours: the same "
     "magnitude along the arm's surface normal at the contact point estimation.arm_wrench_map contact_point "
     "located; the force where none was located)",
     "force|surface_normal"},
    {"haptic_map.hold", HAPTEL_PARAM_STRING, "", "peak_hold",
     "between packets keep peak_hold (peak per motor, so a short impact is felt) | latest", "peak_hold|latest"},

    // ---- safety: paper Sec. IV-D (UR protective stop) ----
    {"safety.ee_force_limit", HAPTEL_PARAM_NUMBER, "N", "150",
     "UR protective stop: end-effector force (paper Sec. IV-D)", "(0, 1e4]"},
    {"safety.joint_torque_limit", HAPTEL_PARAM_NUMBER_LIST, "N·m", "42,42,42,10,10,10",
     "UR protective stop: external joint torque (paper Sec. IV-D)", "(0, 1e4]"},
    {"safety.soft_ee_force_limit", HAPTEL_PARAM_NUMBER, "N", "120",
     "haptel stops the robot above this end-effector force, before the UR would (ours: 80%)", "(0, 1e4]"},
    {"safety.soft_joint_torque_limit", HAPTEL_PARAM_NUMBER_LIST, "N·m", "34,34,34,8,8,8",
     "haptel stops the robot above these external joint torques (ours: 80%)", "(0, 1e4]"},
};

}  // namespace

std::span<const config::SchemaEntry> stage_schema() { return kStageSchema; }

}  // namespace haptel::stages
