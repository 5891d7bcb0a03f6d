#include "plugin/host_services.hpp"

#include <utility>

namespace haptel::plugin {

HostServices::HostServices(HostSettings settings) : settings_(std::move(settings)) {
  host_.struct_size = sizeof host_;
  host_.ctx = this;
  host_.log = log_callback;
  host_.now_ns = now_callback;
  host_.urdf_path = settings_.urdf_path.c_str();
  host_.scene_path = settings_.scene_path.c_str();
  host_.out_dir = settings_.out_dir.c_str();
  host_.seed = settings_.seed;
  host_.realtime = settings_.realtime ? 1 : 0;
  host_.config_dir = settings_.config_dir.c_str();
  host_.asset_dir = settings_.asset_dir.c_str();
  host_.publish_image = image_callback;
}

void HostServices::set_image_handler(ImageHandler handler) {
  std::lock_guard lock(image_mutex_);
  image_handler_ = std::move(handler);
}

void HostServices::image_callback(void* ctx, const char* plugin, const char* frame_id, int64_t t_ns, uint32_t width,
                                  uint32_t height, uint32_t stride, const uint8_t* rgb8) {
  auto* self = static_cast<HostServices*>(ctx);
  std::lock_guard lock(self->image_mutex_);
  if (!self->image_handler_) return;  // nothing shows or records the view
  // A frame whose rows would not hold its pixels is a plug-in bug: dropped rather than read past its end.
  if (rgb8 != nullptr && (width == 0 || height == 0 || stride < 3ull * width)) return;
  self->image_handler_(HostImage{plugin ? plugin : "?", frame_id ? frame_id : "", t_ns, width, height, stride, rgb8});
}

int64_t HostServices::now() const {
  if (!settings_.wall_clock) return now_ns_.load(std::memory_order_relaxed);
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0_).count();
}

void HostServices::log_callback(void* ctx, int32_t level, const char* plugin, const char* message) {
  auto* self = static_cast<HostServices*>(ctx);
  static const char* names[] = {"debug", "info", "warn", "error"};
  const std::string who = plugin ? plugin : "?";
  const std::string text = message ? message : "";
  if (level >= HAPTEL_LOG_WARN) ++self->warnings_;
  std::lock_guard lock(self->mutex_);
  if (self->settings_.print_to != nullptr && level >= self->settings_.print_level)
    *self->settings_.print_to << "[" << names[level < 0 || level > 3 ? 3 : level] << "] " << who << ": " << text
                              << std::endl;
  if (self->settings_.on_message) self->settings_.on_message(level, who, text);
}

int64_t HostServices::now_callback(void* ctx) { return static_cast<const HostServices*>(ctx)->now(); }

}  // namespace haptel::plugin
