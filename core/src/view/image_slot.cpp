#include "view/image_slot.hpp"

#include <cstring>
#include <utility>

namespace haptel::view {

void ImageSlot::announce(const std::string& frame_id) {
  std::lock_guard lock(mutex_);
  announced_ = true;
  frame_id_ = frame_id;
}

bool ImageSlot::announced() const {
  std::lock_guard lock(mutex_);
  return announced_;
}

std::string ImageSlot::frame_id() const {
  std::lock_guard lock(mutex_);
  return frame_id_;
}

void ImageSlot::put(int64_t t_ns, uint32_t width, uint32_t height, uint32_t stride, const uint8_t* rgb8) {
  const std::size_t row = 3u * static_cast<std::size_t>(width);
  std::lock_guard lock(mutex_);
  if (!announced_) return;
  latest_.t_ns = t_ns;
  latest_.width = width;
  latest_.height = height;
  latest_.rgb.resize(row * height);  // after the first frame the buffers (swapped back and forth) fit
  for (uint32_t y = 0; y < height; ++y)
    std::memcpy(latest_.rgb.data() + y * row, rgb8 + static_cast<std::size_t>(y) * stride, row);
  fresh_ = true;
}

bool ImageSlot::take(Image& out) {
  std::lock_guard lock(mutex_);
  if (!fresh_) return false;
  std::swap(out, latest_);
  fresh_ = false;
  return true;
}

}  // namespace haptel::view
