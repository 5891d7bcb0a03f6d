#include "stages/hand_inertia.hpp"

namespace haptel::stages {

void HandInertia::reset() {
  have_v_cog_ = false;
  have_a_cog_ = false;
}

HandInertiaSample HandInertia::update(const Matrix6& J_B_S, const Matrix3d& R_B_S, const Vector6& qd, double dt) {
  HandInertiaSample out;
  const Vector3d r_B = R_B_S * r_H_S_;
  const Vector3d w = J_B_S.bottomRows<3>() * qd;
  const Vector3d v_cog = J_B_S.topRows<3>() * qd + w.cross(r_B);
  out.a_cog_B = have_v_cog_ && dt > 0.0 ? Vector3d((v_cog - v_cog_prev_) / dt) : Vector3d::Zero();
  out.band_N = have_a_cog_ ? hand_mass_ * (out.a_cog_B - a_cog_prev_).norm() : 0.0;
  a_cog_prev_ = out.a_cog_B;
  have_a_cog_ = have_v_cog_;
  v_cog_prev_ = v_cog;
  have_v_cog_ = qd.allFinite();
  return out;
}

void discount_hand_force(double band_N, ContactEstimate& estimate) {
  if (!(band_N > 0.0)) return;
  const double f = estimate.w_w_S.head<3>().norm();
  const double keep = f > band_N ? (f - band_N) / f : 0.0;
  estimate.w_w_S.head<3>() *= keep;
  estimate.w_w_E.head<3>() *= keep;
}

}  // namespace haptel::stages
