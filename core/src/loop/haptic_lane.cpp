#include "loop/haptic_lane.hpp"

#include <algorithm>
#include <cstdio>

#include "plugin/instances.hpp"

namespace haptel::loop {

Channel channel_of_site(const std::string& site_name) {
  if (site_name == "forearm") return Channel::Forearm;
  if (site_name == "upper_arm") return Channel::UpperArm;
  return Channel::None;
}

HapticLane::HapticLane(std::vector<Site> sites, bool peak_hold) : sites_(std::move(sites)), peak_hold_(peak_hold) {}

void HapticLane::send(Site& site, int64_t t_ns, bool periodic) {
  std::array<double, HAPTEL_MAX_ACTUATORS> intensity{};
  const uint32_t n = std::min<uint32_t>(site.n_actuators, 4);
  for (uint32_t i = 0; i < n; ++i) intensity[i] = std::clamp(site.held[i], 0.0, 255.0) / 255.0;
  if (site.device->write(site.index, t_ns, intensity.data(), site.n_actuators) != HAPTEL_OK) ++site.write_errors;
  if (listener_ != nullptr) {
    haptel_haptic_frame frame{};
    frame.struct_size = sizeof(frame);
    frame.t_ns = t_ns;
    std::snprintf(frame.site, sizeof(frame.site), "%s", site.name.c_str());
    frame.n_actuators = site.n_actuators;
    std::copy(intensity.begin(), intensity.end(), frame.intensity);
    listener_(listener_ctx_, frame);
  }
  site.last_sent = site.held;
  if (site.channel != Channel::None) last_sent_[static_cast<int>(site.channel)] = site.held;
  ++site.frames;
  site.held.fill(0.0);
  // Periodic frames keep their own grid (no drift when the period is not a multiple of the control
  // period); an onset frame restarts the grid from the onset.
  site.next_send_ns = periodic ? site.next_send_ns + site.period_ns : t_ns + site.period_ns;
  if (site.next_send_ns <= t_ns) site.next_send_ns = t_ns + site.period_ns;
}

void HapticLane::update(int64_t t_ns, const stages::HapticChannels& channels) {
  for (auto& site : sites_) {
    if (site.channel == Channel::None) continue;
    const bool forearm = site.channel == Channel::Forearm;
    const auto& motors = forearm ? channels.forearm : channels.upper_arm;
    const bool active = forearm ? channels.forearm_active : channels.upper_arm_active;
    for (std::size_t i = 0; i < 4; ++i) site.held[i] = peak_hold_ ? std::max(site.held[i], motors[i]) : motors[i];
    const bool onset = active && !site.was_active;
    site.was_active = active;
    if (onset) {
      send(site, t_ns, false);
    } else if (t_ns >= site.next_send_ns) {
      send(site, t_ns, true);
    }
  }
}

void HapticLane::zero_all(int64_t t_ns) {
  for (auto& site : sites_) {
    site.held.fill(0.0);
    send(site, t_ns, false);
  }
}

}  // namespace haptel::loop
