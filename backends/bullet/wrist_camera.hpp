// The wrist camera: renders the simulated scene offscreen with OpenGL on whatever EGL offers (Mesa's
// llvmpipe on a machine without a GPU, a GPU's driver when there is one), writes every frame into a
// video file and the latest one as a PNG. No window, no X server. Built into its own module
// (libbullet_camera.so, camera_module.hpp): the plug-in loads it, and OpenCV with it, only when the
// camera is on.
//
// Camera frame C (OpenCV convention): z = optical axis (forward), x = image right, y = image down.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "simulation.hpp"

namespace haptel::bullet {

struct CameraError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct CameraSettings {
  int width = 320;
  int height = 240;
  double fov_y_deg = 70.0;
  double near_m = 0.01, far_m = 4.0;
  double fps = 10.0;       // of simulated time: the video's frame rate
  std::string video_path;  // "" = no video
  std::string png_path;    // "" = no PNG
};

class WristCamera {
 public:
  explicit WristCamera(const CameraSettings& settings);  // throws CameraError (no EGL, no GL, no writer)
  ~WristCamera();
  WristCamera(const WristCamera&) = delete;
  WristCamera& operator=(const WristCamera&) = delete;

  // Renders `scene` seen from T_B_C into the frame buffer, then hands the frame to the video writer.
  void render(std::span<const Drawable> scene, const Eigen::Isometry3d& T_B_C);
  // The last frame, RGB, row 0 at the top, width × height × 3 bytes.
  const std::vector<uint8_t>& rgb() const { return rgb_; }
  int width() const { return settings_.width; }
  int height() const { return settings_.height; }
  int frames() const { return frames_; }
  // Writes the PNG of the last frame and closes the video. Idempotent.
  void finish();
  double render_seconds() const { return render_s_; }
  double encode_seconds() const { return encode_s_; }

 private:
  struct Gl;
  CameraSettings settings_;
  std::unique_ptr<Gl> gl_;
  std::vector<uint8_t> rgb_;
  int frames_ = 0;
  bool finished_ = false;
  double render_s_ = 0.0, encode_s_ = 0.0;
};

}  // namespace haptel::bullet
