// The view's hand-over from the control loop: the loop copies a Frame into a bounded single-producer,
// single-consumer ring (no allocation, no lock); the view thread pops it, encodes every channel once
// (channels.hpp) and hands the messages to each sink that wants that cycle.
//
// A realtime loop never waits for the view: when the ring is full the frame is dropped and counted. A
// fast (simulated, unpaced) run has no deadline to keep, so it waits for a free slot instead and a
// recording of it is complete (Policy::Wait).
//
// A camera's frames come through an ImageQueue (camera_channel.hpp): the channels are advertised on the
// view thread before its first message, by when a backend with a camera has announced it (in its
// configure()); a frame put into the queue wakes the view thread, which hands its /camera message to
// every sink, so the camera's rate is kept whatever the loop's pace.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "view/channels.hpp"
#include "view/frame.hpp"
#include "view/image_queue.hpp"
#include "view/sink.hpp"

namespace haptel::view {

// A sink and the cycles it gets: every `every_cycles`-th (cycle % every_cycles == 0).
struct SinkSlot {
  std::string name;  // "mcap", "live", ... (summary.json)
  std::string path;  // a file sink's path, "" otherwise
  std::unique_ptr<Sink> sink;
  uint64_t every_cycles = 1;
};

struct SinkCounts {
  std::string name, path;
  uint64_t every_cycles = 1;
  uint64_t dropped = 0;                         // the sink's own (Sink::dropped)
  std::map<std::string, uint64_t> per_channel;  // messages handed to the sink, by topic
};

class Publisher {
 public:
  enum class Policy { Drop, Wait };

  // Starts the view thread, which advertises the channels to every sink before its first message (or at
  // close()). `capacity`: frames the ring holds. `images`: where a camera's frames arrive (none: no
  // /camera channel).
  Publisher(std::unique_ptr<Encoder> encoder, std::vector<SinkSlot> sinks, Policy policy, std::size_t capacity = 64,
            std::shared_ptr<ImageQueue> images = nullptr);
  ~Publisher();  // close() if not yet
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  // Producer side (the loop's thread). wants(): some sink takes this cycle. begin() the slot to fill, or
  // nullptr when the ring is full under Policy::Drop (the frame is counted as dropped); commit() hands
  // the filled slot over.
  bool wants(uint64_t cycle) const;
  // Sink `index` gets every `every_cycles`-th cycle; set before the first begin().
  void set_every_cycles(std::size_t index, uint64_t every_cycles);
  std::size_t sinks() const { return sinks_.size(); }
  Frame* begin();
  void commit();

  // Publishes what is queued, closes every sink, stops the thread. Idempotent.
  void close();

  uint64_t frames() const { return frames_.load(); }
  uint64_t dropped_frames() const { return dropped_.load(); }
  uint64_t dropped_images() const { return images_ ? images_->dropped() : 0; }
  // After close(): what each sink received.
  std::vector<SinkCounts> counts() const;
  // Text of the first exception a sink or the encoder threw ("" none); the view stops publishing then.
  std::string error() const;

 private:
  void run();
  void wake();
  void advertise();
  void publish(const Frame& frame);
  void publish_images();

  std::unique_ptr<Encoder> encoder_;
  std::vector<SinkSlot> sinks_;
  std::vector<Channel> channels_;
  std::vector<std::vector<uint64_t>> counts_;  // [sink][channel index]
  std::shared_ptr<ImageQueue> images_;
  bool advertised_ = false;  // view thread
  bool camera_ = false;      // /camera advertised (its index: the last in channels_)
  std::string camera_frame_id_;
  Image image_;  // the camera frame being encoded (view thread)
  const Policy policy_;
  std::vector<Frame> ring_;
  std::atomic<uint64_t> head_{0};   // frames committed (producer)
  std::atomic<uint64_t> tail_{0};   // frames popped (consumer)
  std::atomic<uint32_t> wake_{0};   // bumped on commit, image and close; the consumer waits on it
  std::atomic<uint32_t> freed_{0};  // bumped on pop, a waiting producer waits on it
  std::atomic<bool> closing_{false};
  std::atomic<uint64_t> frames_{0}, dropped_{0};
  std::atomic<bool> failed_{false};
  std::string error_;
  bool closed_ = false;
  std::thread thread_;
};

}  // namespace haptel::view
