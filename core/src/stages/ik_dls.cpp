#include "stages/ik_dls.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace haptel::stages {

Vector6 pose_error(const Isometry3d& T_B_E, const Isometry3d& T_B_D) {
  Vector6 e;
  e.head<3>() = T_B_D.translation() - T_B_E.translation();
  // Rotation that takes E's orientation onto D's, in B; its shortest rotation vector.
  Eigen::Quaterniond q(T_B_D.linear() * T_B_E.linear().transpose());
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // shortest way round: angle in [0, π]
  const double s = q.vec().norm();
  // angle = 2 atan2(s, w); near zero, angle/s -> 2, which keeps the error smooth through identity.
  const double angle = 2.0 * std::atan2(s, q.w());
  const double factor = s > 1e-12 ? angle / s : 2.0;
  e.tail<3>() = factor * q.vec();
  return e;
}

Vector6 dls_step(const Matrix6& J_B_E, const Vector6& e, const Vector6& weights, double lambda) {
  const Matrix6 Jw = weights.asDiagonal() * J_B_E;
  const Vector6 ew = weights.cwiseProduct(e);
  Matrix6 A = Jw.transpose() * Jw;
  A.diagonal().array() += lambda;
  // A is symmetric positive (semi)definite; LDLT copes with λ = 0 at a regular configuration.
  return Eigen::LDLT<Matrix6>(A).solve(Jw.transpose() * ew);
}

Vector6 ik_velocity(const Matrix6& J_B_E, const Isometry3d& T_B_E, const Isometry3d& T_B_D, const IkDlsConfig& config) {
  return config.kp * dls_step(J_B_E, pose_error(T_B_E, T_B_D), config.weights, config.lambda);
}

}  // namespace haptel::stages
