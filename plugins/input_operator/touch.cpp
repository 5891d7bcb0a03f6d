#include "touch.hpp"

#include <algorithm>
#include <cstring>

namespace haptel::op {

Confusion paper_confusion(double correct) {
  Confusion c{};
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) c[i][j] = i == j ? correct : (1.0 - correct) / 7.0;
  return c;
}

Touch::Touch(double detection_threshold, double reaction_s, const Confusion& confusion,
             std::array<Eigen::Vector2d, 4> motor_dirs_E, uint64_t seed)
    : threshold_(detection_threshold), reaction_s_(reaction_s), dirs_(motor_dirs_E), rng_(seed) {
  for (int i = 0; i < 8; ++i) {
    double sum = 0;
    for (int j = 0; j < 8; ++j) sum += confusion[i][j];
    double run = 0;
    for (int j = 0; j < 8; ++j) cumulative_[i][j] = (run += confusion[i][j] / sum);
  }
}

int Touch::perceived_motor(int true_motor) {
  const double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng_);
  const auto& row = cumulative_[static_cast<std::size_t>(true_motor)];
  for (int j = 0; j < 8; ++j)
    if (u <= row[static_cast<std::size_t>(j)]) return j;
  return true_motor;
}

void Touch::feel(const haptel_haptic_frame& frame) {
  int site;
  if (std::strncmp(frame.site, "forearm", sizeof frame.site) == 0)
    site = kForearm;
  else if (std::strncmp(frame.site, "upper_arm", sizeof frame.site) == 0)
    site = kUpperArm;
  else
    return;  // a band the operator does not wear
  const double t = static_cast<double>(frame.t_ns) * 1e-9;
  std::array<TouchPercept, 2> by_site;
  for (int s = 0; s < 2; ++s) {
    by_site[s].site = s;
    by_site[s].t_s = t + reaction_s_;
    by_site[s].frame_t_s = t;
  }
  std::array<Eigen::Vector2d, 2> sum{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  const uint32_t n = std::min<uint32_t>(frame.n_actuators, 4);
  for (uint32_t m = 0; m < n; ++m) {
    const double v = frame.intensity[m];
    if (!(v >= threshold_)) continue;
    const int named = perceived_motor(site * 4 + static_cast<int>(m));
    TouchPercept& p = by_site[static_cast<std::size_t>(named / 4)];
    p.felt = true;
    p.intensity = std::max(p.intensity, v);
    sum[static_cast<std::size_t>(named / 4)] += v * dirs_[static_cast<std::size_t>(named % 4)];
  }
  for (int s = 0; s < 2; ++s) {
    TouchPercept& p = by_site[static_cast<std::size_t>(s)];
    if (p.felt && sum[static_cast<std::size_t>(s)].norm() > 1e-9)
      p.push_E = sum[static_cast<std::size_t>(s)].normalized();
    // The frame's own band always reports (felt or quiet); the other one only if a motor was misplaced there.
    if (s == site || p.felt) due_.push_back(p);
  }
}

bool Touch::next(double t_s, TouchPercept& out) {
  if (due_.empty() || due_.front().t_s > t_s) return false;
  out = due_.front();
  due_.pop_front();
  return true;
}

}  // namespace haptel::op
