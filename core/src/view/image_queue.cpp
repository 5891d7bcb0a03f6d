#include "view/image_queue.hpp"

#include <algorithm>
#include <cstring>
#include <utility>

namespace haptel::view {

ImageQueue::ImageQueue(Policy policy, std::size_t capacity)
    : policy_(policy), capacity_(std::max<std::size_t>(1, capacity)) {}

void ImageQueue::announce(const std::string& frame_id) {
  std::lock_guard lock(mutex_);
  announced_ = true;
  frame_id_ = frame_id;
}

bool ImageQueue::announced() const {
  std::lock_guard lock(mutex_);
  return announced_;
}

std::string ImageQueue::frame_id() const {
  std::lock_guard lock(mutex_);
  return frame_id_;
}

void ImageQueue::put(int64_t t_ns, uint32_t width, uint32_t height, uint32_t stride, const uint8_t* rgb8) {
  const std::size_t row = 3u * static_cast<std::size_t>(width);
  std::unique_lock lock(mutex_);
  if (!announced_ || closed_) return;
  if (policy_ == Policy::Wait) space_.wait(lock, [this] { return closed_ || queue_.size() < capacity_; });
  if (closed_) return;
  Image image;
  if (queue_.size() >= capacity_) {
    image = std::move(queue_.front());
    queue_.pop_front();
    ++dropped_;
  } else if (!spare_.empty()) {
    image = std::move(spare_.back());
    spare_.pop_back();
  }
  image.t_ns = t_ns;
  image.width = width;
  image.height = height;
  image.rgb.resize(row * height);
  for (uint32_t y = 0; y < height; ++y)
    std::memcpy(image.rgb.data() + y * row, rgb8 + static_cast<std::size_t>(y) * stride, row);
  queue_.push_back(std::move(image));
  if (on_put_) on_put_();
}

bool ImageQueue::take(Image& out) {
  {
    std::lock_guard lock(mutex_);
    if (queue_.empty()) return false;
    if (!out.rgb.empty() && spare_.size() < capacity_) spare_.push_back(std::move(out));
    out = std::move(queue_.front());
    queue_.pop_front();
  }
  space_.notify_one();
  return true;
}

bool ImageQueue::empty() const {
  std::lock_guard lock(mutex_);
  return queue_.empty();
}

std::size_t ImageQueue::size() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

void ImageQueue::set_on_put(std::function<void()> on_put) {
  std::lock_guard lock(mutex_);
  on_put_ = std::move(on_put);
}

void ImageQueue::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
    on_put_ = nullptr;
  }
  space_.notify_all();
}

uint64_t ImageQueue::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

}  // namespace haptel::view
