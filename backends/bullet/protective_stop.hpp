// The UR's protective stop (paper Sec. IV-D) on the simulation's TRUE contact forces: the end-effector
// contact force above 150 N, or an external joint torque above 42 N·m (joints 1–3) / 10 N·m (joints
// 4–6), trips it. The true values are low-pass filtered first (time constant `filter_s`), as the real
// controller judges filtered estimates, so a single 1 ms impulse spike of a hard impact does not trip it
// on its own while a sustained push does.
#pragma once

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

namespace haptel::bullet {

class ProtectiveStopMonitor {
 public:
  struct Limits {
    double ee_force = 150.0;                                     // N
    std::array<double, 6> joint_torque{42, 42, 42, 10, 10, 10};  // N·m
    double filter_s = 0.004;                                     // s
  };

  explicit ProtectiveStopMonitor(const Limits& limits) : limits_(limits) {}

  // One physics step of length dt. Returns true on the step the stop trips (once); detail() says why.
  bool update(double dt, double ee_force, const std::array<double, 6>& tau_ext) {
    const double a = limits_.filter_s > 0.0 ? dt / (limits_.filter_s + dt) : 1.0;
    ee_f_ += a * (ee_force - ee_f_);
    for (std::size_t j = 0; j < 6; ++j) tau_f_[j] += a * (tau_ext[j] - tau_f_[j]);
    if (tripped_) return false;
    if (ee_f_ > limits_.ee_force) {
      std::snprintf(detail_, sizeof detail_, "end-effector force %.1f N > %.0f", ee_f_, limits_.ee_force);
      tripped_ = true;
    }
    for (std::size_t j = 0; j < 6 && !tripped_; ++j) {
      if (std::abs(tau_f_[j]) > limits_.joint_torque[j]) {
        std::snprintf(detail_, sizeof detail_, "joint %zu torque %.1f N·m > %.0f", j + 1, std::abs(tau_f_[j]),
                      limits_.joint_torque[j]);
        tripped_ = true;
      }
    }
    return tripped_;
  }

  bool tripped() const { return tripped_; }
  const char* detail() const { return detail_; }
  double filtered_ee_force() const { return ee_f_; }
  const std::array<double, 6>& filtered_torques() const { return tau_f_; }

 private:
  Limits limits_;
  double ee_f_ = 0.0;
  std::array<double, 6> tau_f_{};
  bool tripped_ = false;
  char detail_[64] = "";
};

}  // namespace haptel::bullet
