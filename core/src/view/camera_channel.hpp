// The /camera channel: a plug-in's camera frames (image_queue.hpp) as foxglove.CompressedImage messages,
// JPEG-encoded on the view thread. Advertised only in a trial whose backend announced a camera
// (haptel_host.publish_image with no pixels, from configure()); its messages follow the camera's rate,
// not the log's, each stamped (MCAP log time and `timestamp`) with the time the frame shows.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "view/image_queue.hpp"
#include "view/sink.hpp"

namespace haptel::view {

inline constexpr uint32_t kCameraChannel = 11;  // after the trial channels (channels.hpp), none of theirs
inline constexpr int kJpegQuality = 80;

Channel camera_channel();
// Baseline JPEG of an RGB image; throws std::runtime_error when the encoder fails.
std::vector<uint8_t> encode_jpeg(const Image& image, int quality = kJpegQuality);
// The foxglove.CompressedImage JSON of `image`.
std::string camera_message(const Image& image, const std::string& frame_id);

}  // namespace haptel::view
