// A camera's frames, from a plug-in's thread to the view thread. A camera runs at its own rate (~10 Hz
// of trial time) and, in a --fast run, renders most of its frames after the loop has raced ahead, so the
// view drains a short FIFO as frames come rather than sampling the newest one with each view frame.
//
// When the FIFO is full, put() either waits for the view (Policy::Wait: a fast run, whose recording keeps
// every frame the camera rendered) or drops the oldest frame (Policy::Drop: a realtime run, whose camera
// thread must not wait on the view's JPEG encoding), counted by dropped(). Buffers are recycled, so after
// the first few frames a put() is a copy under the lock and nothing more.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace haptel::view {

struct Image {
  int64_t t_ns = 0;  // the runtime time the frame shows
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> rgb;  // width * height * 3, row 0 at the top
};

class ImageQueue {
 public:
  enum class Policy { Drop, Wait };
  explicit ImageQueue(Policy policy = Policy::Drop, std::size_t capacity = 8);

  // A plug-in will publish frames of `frame_id` (announced before the view advertises its channels).
  void announce(const std::string& frame_id);
  bool announced() const;
  std::string frame_id() const;

  // Copies one frame (rows `stride` bytes apart). Ignored until announced and after close().
  void put(int64_t t_ns, uint32_t width, uint32_t height, uint32_t stride, const uint8_t* rgb8);
  // Moves the oldest frame into `out` (its old buffer is kept for reuse); false when there is none.
  bool take(Image& out);
  bool empty() const;
  std::size_t size() const;

  // Called (under the queue's lock, so it must only signal) after each put(): the view thread's wake-up.
  void set_on_put(std::function<void()> on_put);
  // No more frames: put() returns at once from now on, and a waiting put() wakes. The consumer calls it
  // when it stops, since the queue is shared with a camera thread that may outlive it.
  void close();
  uint64_t dropped() const;

 private:
  const Policy policy_;
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable space_;
  bool announced_ = false, closed_ = false;
  std::string frame_id_;
  std::deque<Image> queue_;
  std::vector<Image> spare_;  // buffers to reuse
  std::function<void()> on_put_;
  uint64_t dropped_ = 0;
};

}  // namespace haptel::view
