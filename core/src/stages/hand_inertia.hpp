// The hand's own inertia on the wrist sensor (estimation.hand_inertia, ours; the paper compensates the
// hand's weight only). The sensor reads the hand's load −m_H a_cog as well as its weight; the estimator
// takes it out (Eq. 8 extended), so a sudden stop does not read as a hand contact.
//
// a_cog is not measured: the CoG's velocity comes from this cycle's Jacobian, v_cog = J_v q̇ + ω × r_B,
// and its acceleration from a backward difference, the period's mean acceleration. The sensor reads the
// load at the sample, so where the acceleration itself changes from one period to the next (a brake
// begins or ends between two samples, and the soft wrist swings with it) the two differ by up to that
// change: m_H |Δa| is the compensation's own error, the band within which a hand force is not vouched for.
#pragma once

#include "stages/estimator_static.hpp"
#include "stages/stage_types.hpp"

namespace haptel::stages {

struct HandInertiaSample {
  Vector3d a_cog_B = Vector3d::Zero();  // m/s², the hand CoG's acceleration over the last period
  double band_N = 0.0;                  // N, m_H |Δa_cog|: the compensation's error bound this cycle
};

class HandInertia {
 public:
  // hand_mass kg; r_H_S: sensor origin -> hand CoG, in S.
  HandInertia(double hand_mass, const Vector3d& r_H_S) : hand_mass_(hand_mass), r_H_S_(r_H_S) {}

  // Forgets the previous samples (the first two cycles after this give no acceleration, no band).
  void reset();
  // One sample: J_B_S the sensor origin's geometric Jacobian in B, R_B_S its orientation, dt s since the
  // previous sample.
  HandInertiaSample update(const Matrix6& J_B_S, const Matrix3d& R_B_S, const Vector6& qd, double dt);

 private:
  double hand_mass_;
  Vector3d r_H_S_;
  Vector3d v_cog_prev_ = Vector3d::Zero();
  Vector3d a_cog_prev_ = Vector3d::Zero();
  bool have_v_cog_ = false;
  bool have_a_cog_ = false;
};

// Shrinks the hand contact force of `estimate` (w_w in S and E) by band_N, to zero if it is smaller: what
// the inertia compensation cannot vouch for is not rendered as a contact. The torques stay as they are.
void discount_hand_force(double band_N, ContactEstimate& estimate);

}  // namespace haptel::stages
