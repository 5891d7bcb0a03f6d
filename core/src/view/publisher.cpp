#include "view/publisher.hpp"

#include "view/camera_channel.hpp"

namespace haptel::view {

Publisher::Publisher(std::unique_ptr<Encoder> encoder, std::vector<SinkSlot> sinks, Policy policy, std::size_t capacity,
                     std::shared_ptr<ImageQueue> images)
    : encoder_(std::move(encoder)),
      sinks_(std::move(sinks)),
      channels_(trial_channels()),
      counts_(sinks_.size(), std::vector<uint64_t>(channels_.size(), 0)),
      images_(std::move(images)),
      policy_(policy),
      ring_(std::max<std::size_t>(2, capacity)) {
  for (SinkSlot& s : sinks_)
    if (s.every_cycles == 0) s.every_cycles = 1;
  if (images_) images_->set_on_put([this] { wake(); });
  thread_ = std::thread([this] { run(); });
}

// On the view thread, before the first message: a backend announces its camera in configure(), which
// comes before the first frame is committed (and so before this runs for it).
void Publisher::advertise() {
  advertised_ = true;
  camera_ = images_ && images_->announced();
  if (camera_) {
    channels_.push_back(camera_channel());
    camera_frame_id_ = images_->frame_id();
  }
  counts_.assign(sinks_.size(), std::vector<uint64_t>(channels_.size(), 0));
  try {
    for (SinkSlot& s : sinks_) s.sink->advertise(channels_);
  } catch (const std::exception& e) {
    error_ = std::string("view: ") + e.what();
    failed_.store(true);
  }
}

Publisher::~Publisher() {
  try {
    close();
  } catch (...) {  // a sink failing at close: nothing left to tell from a destructor
  }
}

bool Publisher::wants(uint64_t cycle) const {
  if (failed_.load(std::memory_order_relaxed)) return false;
  for (const SinkSlot& s : sinks_)
    if (cycle % s.every_cycles == 0) return true;
  return false;
}

void Publisher::set_every_cycles(std::size_t index, uint64_t every_cycles) {
  sinks_.at(index).every_cycles = std::max<uint64_t>(1, every_cycles);
}

Frame* Publisher::begin() {
  const uint64_t head = head_.load(std::memory_order_relaxed);
  for (;;) {
    const uint32_t freed = freed_.load(std::memory_order_acquire);
    if (head - tail_.load(std::memory_order_acquire) < ring_.size()) return &ring_[head % ring_.size()];
    if (policy_ == Policy::Drop || failed_.load()) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return nullptr;
    }
    freed_.wait(freed, std::memory_order_acquire);
  }
}

void Publisher::commit() {
  head_.store(head_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  wake();
}

void Publisher::wake() {
  wake_.fetch_add(1, std::memory_order_release);
  wake_.notify_one();
}

void Publisher::run() {
  for (;;) {
    const uint32_t wake = wake_.load(std::memory_order_acquire);
    const uint64_t tail = tail_.load(std::memory_order_relaxed);
    const bool idle = tail == head_.load(std::memory_order_acquire);
    const bool closing = closing_.load(std::memory_order_acquire);
    if (!advertised_ && (!idle || closing || (images_ && !images_->empty()))) advertise();
    if (camera_) publish_images();
    if (idle) {
      if (closing) {
        if (images_) images_->close();
        return;
      }
      wake_.wait(wake, std::memory_order_acquire);
      continue;
    }
    if (!failed_.load()) publish(ring_[tail % ring_.size()]);
    tail_.store(tail + 1, std::memory_order_release);
    freed_.fetch_add(1, std::memory_order_release);
    freed_.notify_one();
  }
}

void Publisher::publish(const Frame& frame) {
  try {
    const auto log_time_ns = static_cast<uint64_t>(std::max<int64_t>(0, frame.t_ns));
    for (std::size_t c = 0; c < channels_.size() - (camera_ ? 1 : 0); ++c) {
      const std::string json = encoder_->encode(channels_[c].id, frame);
      for (std::size_t s = 0; s < sinks_.size(); ++s) {
        if (frame.cycle % sinks_[s].every_cycles != 0) continue;
        sinks_[s].sink->publish(channels_[c].id, log_time_ns, json);
        ++counts_[s][c];
      }
    }
    frames_.fetch_add(1, std::memory_order_relaxed);
  } catch (const std::exception& e) {
    error_ = std::string("view: ") + e.what();
    failed_.store(true);
  }
}

// Every camera frame queued, to every sink: its rate is the camera's, whatever cycles a sink takes.
// Stamped with the time the frame shows, so a player shows it with the robot's pose of that moment
// (in a --fast run that is before the view frames already written; MCAP's indexes order them).
void Publisher::publish_images() {
  try {
    const std::size_t c = channels_.size() - 1;
    while (!failed_.load() && images_->take(image_)) {
      const std::string json = camera_message(image_, camera_frame_id_);
      const auto log_time_ns = static_cast<uint64_t>(std::max<int64_t>(0, image_.t_ns));
      for (std::size_t s = 0; s < sinks_.size(); ++s) {
        sinks_[s].sink->publish(channels_[c].id, log_time_ns, json);
        ++counts_[s][c];
      }
    }
  } catch (const std::exception& e) {
    error_ = std::string("view: ") + e.what();
    failed_.store(true);
  }
  if (failed_.load()) images_->close();  // a camera thread must not wait on a view that stopped
}

void Publisher::close() {
  if (closed_) return;
  closed_ = true;
  closing_.store(true, std::memory_order_release);
  wake();
  if (thread_.joinable()) thread_.join();
  for (SinkSlot& s : sinks_) {
    try {
      s.sink->close();
    } catch (const std::exception& e) {
      if (error_.empty()) error_ = std::string("view: ") + s.name + ": " + e.what();
      failed_.store(true);
    }
  }
}

std::vector<SinkCounts> Publisher::counts() const {
  std::vector<SinkCounts> out;
  for (std::size_t s = 0; s < sinks_.size(); ++s) {
    SinkCounts c{sinks_[s].name, sinks_[s].path, sinks_[s].every_cycles, sinks_[s].sink->dropped(), {}};
    for (std::size_t i = 0; i < channels_.size(); ++i) c.per_channel[channels_[i].topic] = counts_[s][i];
    out.push_back(std::move(c));
  }
  return out;
}

std::string Publisher::error() const { return closed_ || failed_.load() ? error_ : std::string(); }

}  // namespace haptel::view
