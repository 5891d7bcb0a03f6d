#include "async_camera.hpp"

#include <chrono>

namespace haptel::bullet {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

AsyncCamera::AsyncCamera(const CameraSettings& settings, std::size_t max_drawables, FrameSink on_frame)
    : on_frame_(std::move(on_frame)) {
  for (auto& s : slots_) s.scene.reserve(max_drawables);
  worker_ = std::thread([this, settings] { run(settings); });
}

AsyncCamera::~AsyncCamera() {
  try {
    if (!finished_) finish();
  } catch (...) {
  }
}

void AsyncCamera::submit(const std::vector<Drawable>& scene, const Eigen::Isometry3d& T_B_C, int64_t t_ns) {
  const auto t0 = Clock::now();
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [&] { return head_ - tail_ < kSlots || !error_.empty(); });
  if (!error_.empty()) throw CameraError(error_);
  Slot& slot = slots_[head_ % kSlots];
  slot.scene.assign(scene.begin(), scene.end());  // within the reserved capacity: no allocation
  slot.T_B_C = T_B_C;
  slot.t_ns = t_ns;
  ++head_;
  lock.unlock();
  cv_.notify_all();
  wait_s_ += since(t0);
}

void AsyncCamera::run(CameraSettings settings) {
  std::unique_ptr<LoadedCamera> camera;
  try {
    camera = std::make_unique<LoadedCamera>(settings);
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = e.what();
    cv_.notify_all();
    return;
  }
  for (;;) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return head_ != tail_ || closing_; });
    if (head_ == tail_) break;  // closing and drained
    Slot& slot = slots_[tail_ % kSlots];
    lock.unlock();
    // The slot stays ours until tail_ moves on: the producer never writes a slot that is not free.
    camera->render(slot.scene, slot.T_B_C);
    // No pixels yet when the first render failed (the module skips a frame it cannot draw).
    if (const uint8_t* rgb = camera->rgb(); on_frame_ && rgb != nullptr)
      on_frame_(slot.t_ns, settings.width, settings.height, rgb);
    lock.lock();
    ++tail_;
    lock.unlock();
    cv_.notify_all();
  }
  std::string failure;
  try {
    camera->finish();
  } catch (const std::exception& e) {
    failure = e.what();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  frames_ = camera->frames();
  render_s_ = camera->render_seconds();
  encode_s_ = camera->encode_seconds();
  if (!failure.empty()) error_ = failure;
}

void AsyncCamera::finish() {
  if (finished_) return;
  finished_ = true;
  const auto t0 = Clock::now();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  cv_.notify_all();
  if (worker_.joinable()) worker_.join();
  wait_s_ += since(t0);
  if (!error_.empty()) throw CameraError(error_);
}

}  // namespace haptel::bullet
