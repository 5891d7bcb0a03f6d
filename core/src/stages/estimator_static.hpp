// The paper's static contact estimator (Sec. III-B, Eq. 3, 7-8, 10-13).
//
// SIGN CONVENTION (one for every estimate here and in the momentum observer, as in De Luca and Haddadin's
// τ_ext): contact quantities are what the environment exerts ON the robot.
//  - w_S, the raw sensor reading, is the load the hand side applies to the sensor: at rest with nothing
//    touching, its force is the hand's weight m_H·g_B expressed in S (ATI's convention; this is what makes
//    Eq. 7, f_g = R_B_Sᵀ (m_H g_B) with g_B = (0, 0, −9.81) m/s², the hand's weight in S).
//  - w_w = w_S − w_g − bias (Eq. 8) is then the wrench the environment applies to the hand/wrist,
//    expressed in S about S's origin.
//  - τ_e = J_Sᵀ w_w (Eq. 11, w_w in B at S's origin) and τ_k are the joint torques these contacts cause.
//  - Joint torques from currents (Eq. 3) are the motors' torques, so the manipulator equation reads
//    M q̈ + C q̇ + g(q) + F(q̇) = τ + τ_e + τ_k, and Eq. 10 (q̇, q̈ small) becomes
//        τ_k ≈ g(q) + F(q̇) − τ − τ_e.
//    The paper's Eq. 9 puts τ_e and τ_k on the motor side (the torques that balance the contacts), which
//    flips the sign of both; the magnitudes, the thresholds and Fig. 6 are unchanged.
//  - w_k (Eq. 13) is the contact wrench on the arm, mapped to the end effector, in E.
//
// Eq. 12, friction: F_i(q̇_i) = 2 L_i / (1 + e^(−k q̇_i)) − L_i (k = 50 s/rad in the paper).
// Eq. 13, two forms (estimation.arm_wrench_map):
//  - consistent:    w_k = diag(R_B_Eᵀ, R_B_Eᵀ) · (J_Eᵀ)⁺ τ_k, the end-effector wrench whose joint torques
//                   are τ_k (least squares), with the damped pseudo-inverse (J_Eᵀ)⁺ = J_E (J_EᵀJ_E + μI)⁻¹
//                   so it stays bounded near singularities;
//  - paper_literal: w_k = diag(R_B_Eᵀ, R_B_Eᵀ) · J_E · τ_k, as printed (not dimensionally a wrench; kept
//                   so the two can be compared).
//  - contact_link (ours, beyond the paper): the force on the link the contact is isolated to, not its
//                   end-effector equivalent. A push near the shoulder barely loads the end effector, so
//                   its end-effector-equivalent force is small and points anywhere; what the operator
//                   should feel is the push itself. With j the most distal joint with significant τ_k
//                   (isolation) and c_j a point on link j (its centre of mass, from the URDF), f is the
//                   force at c_j whose torques on joints 1..j are τ_k,1..j (damped least squares):
//                       f = (J_c J_cᵀ + μ I)⁻¹ J_c τ_k,1..j,   J_c = linear Jacobian of c_j, columns 1..j,
//                   and w_k = [R_B_Eᵀ f; 0] (Eq. 14 reads the force, in E); w_k = 0 while no joint is
//                   above its isolation threshold (nothing beyond the model's error to render).
//  - contact_point (ours): as contact_link, but the force at the point of link j's collision surface
//                   that best explains τ_k (stages/contact_locator.hpp), so its magnitude does not
//                   depend on where the centre of mass happens to be, turned to the direction of the
//                   best point over link j and the links beyond it (isolation bounds the link from
//                   below only); contact_link's force where no candidate explains τ_k with a pushing
//                   force.
// Bias: captured with the hand unloaded (at start-up and on demand): bias = w_S − w_g at that pose, so
// sensor offsets and the hand model's error at that pose vanish.
#pragma once

#include <array>
#include <vector>

#include "stages/contact_locator.hpp"
#include "stages/isolation.hpp"
#include "stages/stage_types.hpp"

namespace haptel::stages {

enum class ArmWrenchMap { Consistent, PaperLiteral, ContactLink, ContactPoint };
// contact_point's direction: the best candidate's force (the default), or the evidence-weighted mean
// force over the candidates of its joint group (contact_locator.hpp).
enum class ContactDirection { BestPoint, EvidenceMean };

struct StaticEstimatorConfig {
  Vector6 k_tau = (Vector6() << 13.2, 13.2, 13.2, 9.3, 9.3, 9.3).finished();     // N·m/A (Eq. 3)
  Vector6 friction_L = (Vector6() << 7.8, 11.0, 8.0, 2.0, 2.0, 2.0).finished();  // N·m (Eq. 12)
  double friction_slope = 50.0;                                                  // s/rad (Eq. 12)
  // Viscous friction b_i q̇_i added to Eq. 12 (ours; the paper's fit has none, so the default is zero):
  // the UR's gearboxes show it at speed, and `haptel calibrate` identifies it with K_τ and L.
  Vector6 friction_viscous = Vector6::Zero();  // N·m·s/rad
  double hand_mass = 0.5;                      // kg (Eq. 7)
  Vector3d r_H_S = Vector3d(0.0, 0.0, 0.06);   // m, sensor origin -> hand CoG, in S (Eq. 8)
  Vector3d g_B = Vector3d(0.0, 0.0, -9.81);    // m/s², gravity in B
  ArmWrenchMap arm_wrench_map = ArmWrenchMap::Consistent;
  ContactDirection contact_direction = ContactDirection::BestPoint;
  double pinv_damping = 1e-4;          // μ of the damped pseudo-inverse (Eq. 13, consistent)
  double link_force_damping = 2.5e-3;  // m², μ of contact_link: levers under ~5 cm are not trusted
  // Eq. 8 beyond gravity (ours; the paper compensates the weight only): the load the hand's own inertia
  // puts on the sensor, −m_H a_cog, is taken out too, so a sudden stop does not read as a hand contact.
  bool hand_inertia = false;
  Vector6 isolation_threshold = (Vector6() << 2.0, 2.0, 2.0, 0.5, 0.5, 0.5).finished();  // N·m
};

// What the estimators need from one robot state; the pipeline computes the kinematics once per cycle.
struct EstimatorInput {
  Vector6 q = Vector6::Zero();          // rad
  Vector6 qd = Vector6::Zero();         // rad/s
  Vector6 current_A = Vector6::Zero();  // A
  Vector6 w_S = Vector6::Zero();        // raw sensor wrench, S, about S's origin: N, N·m
  Isometry3d T_B_E = Isometry3d::Identity();
  Isometry3d T_B_S = Isometry3d::Identity();
  Matrix6 J_B_E = Matrix6::Zero();      // geometric Jacobian of E's origin, in B, linear rows first
  Matrix6 J_B_S = Matrix6::Zero();      // same for S's origin
  Vector6 g = Vector6::Zero();          // g(q), N·m: torques that hold the arm still
  Vector3d a_cog_B = Vector3d::Zero();  // m/s², the hand CoG's linear acceleration (hand_inertia)
  // Per joint i, a point on the link joint i moves (its centre of mass), in B (contact_link map).
  std::array<Vector3d, 6> c_link_B{};
  // The contact_point map's locator and every link's pose (RobotModel::link_poses() order).
  const ContactLocator* locator = nullptr;
  const std::vector<Isometry3d>* T_B_L = nullptr;
};

struct ContactEstimate {
  Vector6 tau = Vector6::Zero();    // N·m, motor torques from currents (Eq. 3)
  Vector6 w_w_S = Vector6::Zero();  // hand/wrist contact wrench (Eq. 8), S, about S's origin
  Vector6 w_w_E = Vector6::Zero();  // the same wrench in E, about E's origin
  Vector6 tau_e = Vector6::Zero();  // N·m, joint torques of w_w (Eq. 11)
  Vector6 tau_k = Vector6::Zero();  // N·m, joint torques of arm contacts (Eq. 10, or the observer)
  Vector6 w_k_E = Vector6::Zero();  // arm contact wrench at E, in E (Eq. 13)
  int isolation = 0;                // most distal joint with significant τ_k (1..6), 0 none
  // The located arm contact's surface normal pointing into the arm (unit, E), the direction a
  // frictionless push there would have; zero when no point was located (any map but contact_point).
  Vector3d n_k_E = Vector3d::Zero();
  // The located arm contact point (B) and its link (RobotModel::link_names() index); -1 none.
  Vector3d p_k_B = Vector3d::Zero();
  int contact_link = -1;
};

// Eq. 3: τ_i = K_τi I_i.
Vector6 torques_from_currents(const Vector6& current_A, const Vector6& k_tau);
// Eq. 7-8: w_g = [f_g; r_H × f_g] with f_g = R_B_Sᵀ (m_H g_B): the hand's weight as the sensor reads it.
Vector6 hand_gravity_wrench(const Matrix3d& R_B_S, double hand_mass, const Vector3d& r_H_S, const Vector3d& g_B);
// Eq. 12.
Vector6 friction_torque(const Vector6& qd, const Vector6& L, double slope);
// Eq. 12 plus the viscous term: F_i = Eq. 12 + b_i q̇_i (the joint friction model every estimator uses).
Vector6 friction_torque(const Vector6& qd, const StaticEstimatorConfig& config);
// A wrench in frame A about A's origin, re-expressed in frame C about C's origin, given T_C_A.
Vector6 transform_wrench(const Isometry3d& T_C_A, const Vector6& w_A);
// Rotate both halves of a wrench (same reference point): [R f; R m].
Vector6 rotate_wrench(const Matrix3d& R, const Vector6& w);
// The contact_link map: force at c_B on link `joint` (1..6) from τ_k, as [R_B_Eᵀ f; 0].
Vector6 link_contact_wrench(const Matrix6& J_B_E, const Isometry3d& T_B_E, const Vector3d& c_B, int joint,
                            const Vector6& tau_k, double damping);
// Eq. 13 in the chosen form (Consistent or PaperLiteral).
Vector6 arm_wrench(const Matrix6& J_B_E, const Matrix3d& R_B_E, const Vector6& tau_k, ArmWrenchMap map, double damping);

class StaticEstimator {
 public:
  explicit StaticEstimator(const StaticEstimatorConfig& config) : config_(config) {}

  // bias = w_S − w_g at the current pose; call with the hand unloaded.
  void capture_bias(const Vector6& w_S, const Matrix3d& R_B_S);
  void set_bias(const Vector6& bias_S) { bias_S_ = bias_S; }
  const Vector6& bias() const { return bias_S_; }

  // Fills every field of `out` (τ_k by Eq. 10).
  void estimate(const EstimatorInput& in, ContactEstimate& out) const;
  // The parts shared with the momentum observer: τ (Eq. 3), w_w (Eq. 7-8), τ_e (Eq. 11).
  void estimate_hand(const EstimatorInput& in, ContactEstimate& out) const;
  // Eq. 13 and isolation from out.tau_k.
  void finish_arm(const EstimatorInput& in, ContactEstimate& out) const;

  const StaticEstimatorConfig& config() const { return config_; }

 private:
  StaticEstimatorConfig config_;
  Vector6 bias_S_ = Vector6::Zero();
};

}  // namespace haptel::stages
