// Inverse kinematics, one damped-least-squares (Levenberg–Marquardt) step per control cycle (paper
// Sec. II-B, Eq. 2):
//     Δq = (J_wᵀ J_w + λ I)⁻¹ J_wᵀ e_w,   q̇ = K_p · Δq,
// with e = [p_D − p_E; θ u] the translation error and the rotation vector of R_B_D · R_B_Eᵀ, both in the
// base frame B, and J the geometric Jacobian of E in B (linear rows first). The weights W = diag(w) scale
// the error and the Jacobian rows alike (J_w = W J, e_w = W e), as KDL's LMA solver that the paper used
// does; with W = I this is Eq. 2 exactly. Because the robot tracks with q̇ = K_p Δq, the loop is a
// proportional controller on the pose error. Everything is fixed-size: no heap, no iteration.
#pragma once

#include "stages/stage_types.hpp"

namespace haptel::stages {

struct IkDlsConfig {
  double lambda = 1e-3;               // damping λ; > 0 keeps the step bounded near singularities
  double kp = 10.0;                   // K_p, 1/s
  Vector6 weights = Vector6::Ones();  // w_x w_y w_z (1/m·m = per metre) and w_rx w_ry w_rz (per rad)
};

// e of Eq. 2: [p_D − p_E (m); rotation vector of R_B_D R_B_Eᵀ (rad, |θ| ≤ π)], in B.
Vector6 pose_error(const Isometry3d& T_B_E, const Isometry3d& T_B_D);

// Δq of Eq. 2 (weighted). J: geometric Jacobian of E in B.
Vector6 dls_step(const Matrix6& J_B_E, const Vector6& e, const Vector6& weights, double lambda);

// q̇ = K_p Δq, before any limit.
Vector6 ik_velocity(const Matrix6& J_B_E, const Isometry3d& T_B_E, const Isometry3d& T_B_D, const IkDlsConfig& config);

}  // namespace haptel::stages
