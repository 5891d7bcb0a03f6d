// The latest camera frame, from a plug-in's thread to the view thread. A camera runs at its own rate
// (~10 Hz), far below the loop's, and the view shows only the newest frame: put() copies the frame
// into the slot, replacing one the view has not taken yet; take() swaps it out. Both hold the lock for
// a copy or a swap only, so a camera thread never waits on the view's JPEG encoding.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace haptel::view {

struct Image {
  int64_t t_ns = 0;  // the runtime time the frame shows
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> rgb;  // width * height * 3, row 0 at the top
};

class ImageSlot {
 public:
  // A plug-in will publish frames of `frame_id` (announced before the view advertises its channels).
  void announce(const std::string& frame_id);
  bool announced() const;
  std::string frame_id() const;
  // Copies one frame (rows `stride` bytes apart). Ignored until announced.
  void put(int64_t t_ns, uint32_t width, uint32_t height, uint32_t stride, const uint8_t* rgb8);
  // Swaps the newest frame not yet taken into `out`; false when there is none.
  bool take(Image& out);

 private:
  mutable std::mutex mutex_;
  bool announced_ = false;
  std::string frame_id_;
  Image latest_;
  bool fresh_ = false;
};

}  // namespace haptel::view
