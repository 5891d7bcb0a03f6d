#include "input_tools/sample_format.hpp"

#include <cstdio>
#include <haptel/sdk/types.hpp>

namespace haptel::input_tools {
namespace {

struct Parts {
  double t_s;
  Eigen::Vector3d p_L_m;
  Eigen::Quaterniond q_L_H;
};

Parts parts(const haptel_hand_sample& s) {
  const Eigen::Isometry3d T_L_H = sdk::T_L_H(s);
  Eigen::Quaterniond q(T_L_H.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // one of the two equal quaternions, always the same one
  return {static_cast<double>(s.t_ns) * 1e-9, T_L_H.translation(), q};
}

}  // namespace

std::string format_sample_text(const haptel_hand_sample& s) {
  const Parts p = parts(s);
  char buf[256];
  std::snprintf(
      buf, sizeof buf,
      "t=%.6f s  p_L=[%+.4f %+.4f %+.4f] m  q_L_H=[%+.4f %+.4f %+.4f %+.4f]  g_h=%.3f rad  tracking=%d  clutch=%d",
      p.t_s, p.p_L_m.x(), p.p_L_m.y(), p.p_L_m.z(), p.q_L_H.x(), p.q_L_H.y(), p.q_L_H.z(), p.q_L_H.w(), s.g_h,
      s.tracking_valid, s.clutch);
  return buf;
}

std::string format_sample_json(const haptel_hand_sample& s) {
  const Parts p = parts(s);
  char buf[384];
  // %.17g round-trips doubles exactly, so scripts and tests see the plug-in's values, not a rounding.
  std::snprintf(buf, sizeof buf,
                "{\"t_ns\":%lld,\"t_s\":%.17g,\"p_L_m\":[%.17g,%.17g,%.17g],\"q_L_H_xyzw\":[%.17g,%.17g,%.17g,%.17g],"
                "\"g_h_rad\":%.17g,\"tracking\":%d,\"clutch\":%d}",
                static_cast<long long>(s.t_ns), p.t_s, p.p_L_m.x(), p.p_L_m.y(), p.p_L_m.z(), p.q_L_H.x(), p.q_L_H.y(),
                p.q_L_H.z(), p.q_L_H.w(), s.g_h, s.tracking_valid, s.clutch);
  return buf;
}

}  // namespace haptel::input_tools
