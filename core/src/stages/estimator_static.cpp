#include "stages/estimator_static.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

namespace haptel::stages {

Vector6 torques_from_currents(const Vector6& current_A, const Vector6& k_tau) { return k_tau.cwiseProduct(current_A); }

Vector6 hand_gravity_wrench(const Matrix3d& R_B_S, double hand_mass, const Vector3d& r_H_S, const Vector3d& g_B) {
  const Vector3d f_g = R_B_S.transpose() * (hand_mass * g_B);
  Vector6 w_g;
  w_g << f_g, r_H_S.cross(f_g);
  return w_g;
}

Vector6 friction_torque(const Vector6& qd, const Vector6& L, double slope) {
  Vector6 F;
  for (int i = 0; i < kJoints; ++i) F[i] = 2.0 * L[i] / (1.0 + std::exp(-slope * qd[i])) - L[i];
  return F;
}

Vector6 friction_torque(const Vector6& qd, const StaticEstimatorConfig& config) {
  return friction_torque(qd, config.friction_L, config.friction_slope) + config.friction_viscous.cwiseProduct(qd);
}

Vector6 transform_wrench(const Isometry3d& T_C_A, const Vector6& w_A) {
  const Matrix3d R = T_C_A.linear();
  const Vector3d f_C = R * w_A.head<3>();
  Vector6 w_C;
  // Moment about C's origin = moment about A's origin + (p_A − p_C) × f.
  w_C << f_C, R * w_A.tail<3>() + T_C_A.translation().cross(f_C);
  return w_C;
}

Vector6 rotate_wrench(const Matrix3d& R, const Vector6& w) {
  Vector6 out;
  out << R * w.head<3>(), R * w.tail<3>();
  return out;
}

Vector6 arm_wrench(const Matrix6& J_B_E, const Matrix3d& R_B_E, const Vector6& tau_k, ArmWrenchMap map,
                   double damping) {
  Vector6 w_k_B;
  if (map == ArmWrenchMap::PaperLiteral) {
    w_k_B = J_B_E * tau_k;
  } else {
    Matrix6 A = J_B_E.transpose() * J_B_E;
    A.diagonal().array() += damping;
    w_k_B = J_B_E * Eigen::LDLT<Matrix6>(A).solve(tau_k);
  }
  return rotate_wrench(R_B_E.transpose(), w_k_B);
}

Vector6 link_contact_wrench(const Matrix6& J_B_E, const Isometry3d& T_B_E, const Vector3d& c_B, int joint,
                            const Vector6& tau_k, double damping) {
  const Vector3d r = c_B - T_B_E.translation();
  Matrix3d A = Matrix3d::Zero();
  Vector3d b = Vector3d::Zero();
  for (int i = 0; i < joint; ++i) {
    const Vector3d col = point_jacobian_column(J_B_E, i, r);
    A += col * col.transpose();
    b += col * tau_k[i];
  }
  A.diagonal().array() += damping;
  const Vector3d f_B = A.ldlt().solve(b);
  Vector6 w_E;
  w_E << T_B_E.linear().transpose() * f_B, Vector3d::Zero();
  return w_E;
}

void StaticEstimator::capture_bias(const Vector6& w_S, const Matrix3d& R_B_S) {
  bias_S_ = w_S - hand_gravity_wrench(R_B_S, config_.hand_mass, config_.r_H_S, config_.g_B);
}

void StaticEstimator::estimate_hand(const EstimatorInput& in, ContactEstimate& out) const {
  out.tau = torques_from_currents(in.current_A, config_.k_tau);
  const Matrix3d R_B_S = in.T_B_S.linear();
  // With hand_inertia, the hand's weight and its inertial load: the sensor carries m_H (g − a_cog).
  const Vector3d g_eff_B = config_.hand_inertia ? Vector3d(config_.g_B - in.a_cog_B) : config_.g_B;
  out.w_w_S = in.w_S - hand_gravity_wrench(R_B_S, config_.hand_mass, config_.r_H_S, g_eff_B) - bias_S_;
  out.w_w_E = transform_wrench(in.T_B_E.inverse(Eigen::Isometry) * in.T_B_S, out.w_w_S);
  // Eq. 11 with w_w in B, still about S's origin, where J_B_S is taken.
  out.tau_e = in.J_B_S.transpose() * rotate_wrench(R_B_S, out.w_w_S);
}

void StaticEstimator::finish_arm(const EstimatorInput& in, ContactEstimate& out) const {
  // finish_arm runs again on the observer's τ_k: nothing located from an earlier τ_k may remain.
  out.n_k_E.setZero();
  out.p_k_B.setZero();
  out.contact_link = -1;
  out.isolation = most_distal_joint(out.tau_k, config_.isolation_threshold);
  if (config_.arm_wrench_map == ArmWrenchMap::Consistent || config_.arm_wrench_map == ArmWrenchMap::PaperLiteral) {
    out.w_k_E = arm_wrench(in.J_B_E, in.T_B_E.linear(), out.tau_k, config_.arm_wrench_map, config_.pinv_damping);
    return;
  }
  // Below every isolation threshold no joint carries a contact torque beyond the model's error: no arm
  // contact to render.
  const int joint = out.isolation;
  if (joint == 0) {
    out.w_k_E.setZero();
    return;
  }
  if (config_.arm_wrench_map == ArmWrenchMap::ContactPoint) {
    if (!in.locator || !in.T_B_L)
      throw std::logic_error("estimation.arm_wrench_map contact_point: the estimator was given no contact locator");
    const LocatedContacts c = in.locator->locate(joint, *in.T_B_L, in.J_B_E, in.T_B_E.translation(), out.tau_k);
    if (c.on_isolated_link.found) {
      // The isolated link's magnitude (with the display threshold it decides whether the armband buzzes:
      // the larger, conservative reading, for a proximal link's shorter levers need more force), the
      // direction of the best candidate over every link it may be on. Measured on the contact benchmark:
      // the direction agrees with the true normal 3-4 points more often than the isolated link's, with
      // recall, latency and false alarms unchanged; the beyond candidate's magnitude too cut the arm
      // force error by a quarter but lost 0.6 points of recall and doubled the median latency.
      // Or the evidence-weighted mean over the candidates of the beyond candidate's joint group
      // (estimation.contact_direction evidence_mean; measured in contact_locator.hpp).
      const bool mean = config_.contact_direction == ContactDirection::EvidenceMean && c.f_mean_B.norm() > 0.0;
      const Vector3d dir_B = mean ? c.f_mean_B.normalized() : c.beyond.f_B.normalized();
      const Vector3d f_B = c.on_isolated_link.f_B.norm() * dir_B;
      out.w_k_E << in.T_B_E.linear().transpose() * f_B, Vector3d::Zero();
      // The direction's candidate's normal too, for a display that shows the surface, not the force.
      if (c.beyond.n_B.norm() > 0) out.n_k_E = -(in.T_B_E.linear().transpose() * c.beyond.n_B.normalized());
      out.p_k_B = c.beyond.p_B;
      out.contact_link = c.beyond.link;
      return;
    }
  }
  out.w_k_E = link_contact_wrench(in.J_B_E, in.T_B_E, in.c_link_B[static_cast<std::size_t>(joint - 1)], joint,
                                  out.tau_k, config_.link_force_damping);
}

void StaticEstimator::estimate(const EstimatorInput& in, ContactEstimate& out) const {
  estimate_hand(in, out);
  // Eq. 10, contact torques on the robot (see the sign convention in the header).
  out.tau_k = in.g + friction_torque(in.qd, config_) - out.tau - out.tau_e;
  finish_arm(in, out);
}

}  // namespace haptel::stages
