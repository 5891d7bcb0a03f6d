// Fixed-size Eigen types shared by the stages. They are the same types as model::Vector6/Matrix6, so
// stages and the robot model exchange them without copies. Fixed size: nothing here touches the heap.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace haptel::stages {

inline constexpr int kJoints = 6;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// Column i of the linear Jacobian of a point r_B away from E's origin, from E's geometric Jacobian
// (linear rows first): z_i × (p − o_i) = z_i × (p_E − o_i) + z_i × (p − p_E).
inline Vector3d point_jacobian_column(const Matrix6& J_B_E, int i, const Vector3d& r_B) {
  return J_B_E.block<3, 1>(0, i) + J_B_E.block<3, 1>(3, i).cross(r_B);
}

// True when every coefficient is finite (no NaN, no inf).
template <typename Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& x) {
  return x.allFinite();
}

}  // namespace haptel::stages
