// Decides when each haptic site gets a frame and what it holds (paper Sec. II-A: a 4-byte packet every
// 200 ms). A site is sent a frame at its own period, and at once when its channel goes from silent to
// active, so the onset of a collision is never delayed by up to a period. Between frames it keeps the
// peak of each motor since the last frame (default: a 20 ms impact between two 200 ms packets would
// otherwise never be felt) or just the latest value (`haptic_map.hold: latest`).
// The device's write() is non-blocking by contract, so this runs inside the control cycle, on the
// runtime's clock: simulated time in --fast runs, which keeps them deterministic.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "haptel/haptic_abi.h"
#include "haptel/input_abi.h"
#include "stages/pipeline.hpp"

namespace haptel::plugin {
class HapticInstance;
}

namespace haptel::loop {

enum class Channel { Forearm = 0, UpperArm = 1, None = 2 };

// Which channel a site name is fed from: "forearm" <- hand/wrist (w_w), "upper_arm" <- arm (w_k).
Channel channel_of_site(const std::string& site_name);

class HapticLane {
 public:
  struct Site {
    plugin::HapticInstance* device = nullptr;
    uint32_t index = 0;
    std::string name;
    uint32_t n_actuators = 0;
    int64_t period_ns = 0;
    Channel channel = Channel::None;
    // scheduling state
    int64_t next_send_ns = 0;
    bool was_active = false;
    std::array<double, 4> held{};       // peak (or latest) motor values since the last frame, 0..255
    std::array<double, 4> last_sent{};  // what the last frame carried, 0..255
    uint64_t frames = 0;
    uint64_t write_errors = 0;
  };

  HapticLane(std::vector<Site> sites, bool peak_hold);

  // Called with every frame sent, after the device got it (the operator wearing the armbands feels it).
  using FrameListener = void (*)(void* ctx, const haptel_haptic_frame& frame);
  void set_listener(FrameListener listener, void* ctx) {
    listener_ = listener;
    listener_ctx_ = ctx;
  }

  // Once per control cycle, after the haptic map. Allocation-free.
  void update(int64_t t_ns, const stages::HapticChannels& channels);
  // All sites to zero now (stop path; devices also zero themselves on stop()).
  void zero_all(int64_t t_ns);

  // Motor values last sent on a channel (0..255), for the log; zeros if no site is on that channel.
  const std::array<double, 4>& last_sent(Channel c) const { return last_sent_[static_cast<int>(c)]; }
  const std::vector<Site>& sites() const { return sites_; }

 private:
  void send(Site& site, int64_t t_ns, bool periodic);

  std::vector<Site> sites_;
  bool peak_hold_;
  FrameListener listener_ = nullptr;
  void* listener_ctx_ = nullptr;
  std::array<std::array<double, 4>, 3> last_sent_{};
};

}  // namespace haptel::loop
