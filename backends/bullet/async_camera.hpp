// The wrist camera on its own thread. Rendering (llvmpipe, no GPU), encoding and above all loading the
// camera module (OpenCV + Mesa: ~250 shared libraries, a third of a second) do not depend on the
// physics, only on the poses at each frame time, so the simulation thread hands over a copy of the
// scene's drawables and carries on: on the CI machine's two cores the camera then costs the
// simulation little more than that copy.
//
// Frames are queued in a fixed ring (no allocation: every slot is reserved for the scene's size); a
// full ring makes submit() wait, so no frame is dropped and the video is the same as a synchronous one.
// A camera that fails (module missing, no EGL) reports it at the next submit() or at finish().
// Each rendered frame also goes to an optional FrameSink, on the camera's thread (the view's /camera).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "camera_module.hpp"

namespace haptel::bullet {

class AsyncCamera {
 public:
  // A rendered frame: the time it shows, RGB pixels (row 0 at the top), valid during the call only.
  using FrameSink = std::function<void(int64_t t_ns, int width, int height, const uint8_t* rgb)>;

  // Starts the thread, which loads the module and creates the camera. `max_drawables` sizes the slots.
  AsyncCamera(const CameraSettings& settings, std::size_t max_drawables, FrameSink on_frame = nullptr);
  ~AsyncCamera();  // finishes if finish() was not called (errors then dropped)
  AsyncCamera(const AsyncCamera&) = delete;
  AsyncCamera& operator=(const AsyncCamera&) = delete;

  // Queues one frame, the scene at time t_ns. Throws CameraError if the camera has failed.
  void submit(const std::vector<Drawable>& scene, const Eigen::Isometry3d& T_B_C, int64_t t_ns = 0);
  // Renders what is queued, writes the PNG, closes the video, stops the thread. Throws CameraError.
  void finish();

  // After finish(): the camera's own figures, and how long the caller waited in submit()/finish().
  int frames() const { return frames_; }
  double render_seconds() const { return render_s_; }
  double encode_seconds() const { return encode_s_; }
  double wait_seconds() const { return wait_s_; }

 private:
  // Enough frames to cover the module's load (~0.3 s wall) at a --fast trial's pace (~50x real time, so
  // ~150 frames at 10 Hz) without making the simulation wait.
  static constexpr std::size_t kSlots = 256;
  struct Slot {
    std::vector<Drawable> scene;
    Eigen::Isometry3d T_B_C = Eigen::Isometry3d::Identity();
    int64_t t_ns = 0;
  };
  void run(CameraSettings settings);

  FrameSink on_frame_;
  std::vector<Slot> slots_ = std::vector<Slot>(kSlots);
  std::size_t head_ = 0, tail_ = 0;  // producer writes head, worker reads tail (guarded by mutex_)
  bool closing_ = false;
  std::string error_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::thread worker_;
  bool finished_ = false;
  int frames_ = 0;
  double render_s_ = 0.0, encode_s_ = 0.0, wait_s_ = 0.0;
};

}  // namespace haptel::bullet
