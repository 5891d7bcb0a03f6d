// The host services (abi.h, haptel_host) a plug-in instance is created with: the paths it resolves
// files against, the trial's seed and pacing, the runtime clock, and where its messages go. The runtime
// and every tool build theirs here, so plug-ins see one host however they are run.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <ostream>
#include <string>

#include "haptel/abi.h"

namespace haptel::plugin {

// A camera frame a plug-in hands over (haptel_host.publish_image); rgb8 nullptr announces the stream.
// Valid during the call only.
struct HostImage {
  const char* plugin = "";
  const char* frame_id = "";
  int64_t t_ns = 0;
  uint32_t width = 0, height = 0, stride = 0;
  const uint8_t* rgb8 = nullptr;
};
// Called from any plug-in thread; must copy or drop, never block for long.
using ImageHandler = std::function<void(const HostImage&)>;

struct HostSettings {
  std::string urdf_path, scene_path;  // absolute, "" when the config has none
  std::string out_dir;                // the run's output folder, "" when it writes none
  std::string config_dir, asset_dir;  // where relative parameter paths resolve, in this order
  uint64_t seed = 0;
  bool realtime = false;  // paced to the wall clock (a person in the loop)
  // now_ns(): steady time since the host was built; else the time last given to set_now().
  bool wall_clock = false;
  // Messages at or above `print_level` are printed "[level] plugin: message" to `print_to` (none when
  // nullptr); every message also goes to `on_message`, if set. Both under one lock: plug-ins log from
  // their own threads.
  std::ostream* print_to = nullptr;
  int32_t print_level = HAPTEL_LOG_DEBUG;
  std::function<void(int32_t level, const std::string& plugin, const std::string& message)> on_message;
};

class HostServices {
 public:
  explicit HostServices(HostSettings settings);
  HostServices(const HostServices&) = delete;
  HostServices& operator=(const HostServices&) = delete;

  // Valid while this object lives; hand it to every instance of one run.
  const haptel_host* host() const { return &host_; }
  void set_now(int64_t t_ns) { now_ns_.store(t_ns, std::memory_order_relaxed); }
  int64_t now() const;
  // The wall_clock's zero.
  std::chrono::steady_clock::time_point start_time() const { return t0_; }
  // Messages at HAPTEL_LOG_WARN or above so far.
  int warnings() const { return warnings_.load(); }
  // Where publish_image() goes (none: dropped). Set before the plug-ins are configured.
  void set_image_handler(ImageHandler handler);

 private:
  static void log_callback(void* ctx, int32_t level, const char* plugin, const char* message);
  static int64_t now_callback(void* ctx);
  static void image_callback(void* ctx, const char* plugin, const char* frame_id, int64_t t_ns, uint32_t width,
                             uint32_t height, uint32_t stride, const uint8_t* rgb8);

  HostSettings settings_;
  haptel_host host_{};
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  std::atomic<int64_t> now_ns_{0};
  std::atomic<int> warnings_{0};
  std::mutex mutex_;
  std::mutex image_mutex_;  // guards image_handler_ (held only to copy the frame)
  ImageHandler image_handler_;
};

}  // namespace haptel::plugin
