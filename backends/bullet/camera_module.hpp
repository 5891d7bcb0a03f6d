// The wrist camera lives in its own module (libbullet_camera.so, in the `bullet/` folder beside the
// plug-in), loaded with dlopen the first time a backend turns the camera on. Why: the camera writes its
// video and PNG with OpenCV, and OpenCV's videoio/imgcodecs pull in ffmpeg, GStreamer, GDAL, ... (~240
// shared libraries, ~190 ms to load on the CI machine). A backend with the camera off, which is every
// benchmark and most trials, never pays for them.
//
// The module and the plug-in are built from this tree by the same compiler, so the table below passes
// C++ types (CameraSettings, Drawable) by pointer; errors come back as text, never as exceptions (the
// two libraries have hidden visibility, so an exception type would not match across them).
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "simulation.hpp"
#include "wrist_camera.hpp"  // CameraSettings, CameraError (no OpenCV in the header)

namespace haptel::bullet {

// The module's function table (version 2: rgb).
struct CameraModuleApi {
  uint32_t struct_size;
  uint32_t version;
  // Returns a camera or nullptr with the reason in `error` (NUL-terminated, truncated to error_len).
  void* (*create)(const CameraSettings* settings, char* error, std::size_t error_len);
  void (*destroy)(void* camera);
  void (*render)(void* camera, const Drawable* scene, std::size_t n, const Eigen::Isometry3d* T_B_C);
  // Writes the PNG and closes the video; 0 on success, else -1 with the reason in `error`.
  int (*finish)(void* camera, char* error, std::size_t error_len);
  int (*frames)(const void* camera);
  double (*render_seconds)(const void* camera);
  double (*encode_seconds)(const void* camera);
  // The last rendered frame, RGB, row 0 at the top, width x height x 3 bytes (WristCamera::rgb).
  const uint8_t* (*rgb)(const void* camera);
};

inline constexpr uint32_t kCameraModuleVersion = 2;
inline constexpr const char* kCameraModuleSymbol = "haptel_bullet_camera_module";
inline constexpr const char* kCameraModuleFile = "bullet/libbullet_camera.so";  // relative to the plug-in's folder

// The plug-in side: a camera made by the module. Same surface as WristCamera.
class LoadedCamera {
 public:
  // Loads the module (once per process; it stays loaded) and creates a camera. Throws CameraError
  // naming the module file when it cannot be loaded, or the camera's own reason.
  explicit LoadedCamera(const CameraSettings& settings);
  ~LoadedCamera();
  LoadedCamera(const LoadedCamera&) = delete;
  LoadedCamera& operator=(const LoadedCamera&) = delete;

  void render(const std::vector<Drawable>& scene, const Eigen::Isometry3d& T_B_C);
  void finish();  // throws CameraError
  int frames() const;
  double render_seconds() const;
  double encode_seconds() const;
  const uint8_t* rgb() const;

  // Where the module is looked for (the plug-in's folder / kCameraModuleFile).
  static std::string module_path();

 private:
  const CameraModuleApi* api_ = nullptr;
  void* camera_ = nullptr;
};

}  // namespace haptel::bullet
