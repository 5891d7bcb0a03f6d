// Module side of the camera module (libbullet_camera.so): WristCamera behind the C function table of
// camera_module.hpp. Every exception stops here and comes back as text.
#include <cstdio>
#include <exception>
#include <span>

#include "camera_module.hpp"

namespace haptel::bullet {
namespace {

void put_error(char* out, std::size_t len, const char* what) {
  if (out && len > 0) std::snprintf(out, len, "%s", what);
}

struct Camera {
  explicit Camera(const CameraSettings& s) : camera(s) {}
  WristCamera camera;
};

void* create(const CameraSettings* settings, char* error, std::size_t error_len) {
  try {
    return new Camera(*settings);
  } catch (const std::exception& e) {
    put_error(error, error_len, e.what());
  } catch (...) {
    put_error(error, error_len, "unknown error");
  }
  return nullptr;
}

void destroy(void* camera) { delete static_cast<Camera*>(camera); }

void render(void* camera, const Drawable* scene, std::size_t n, const Eigen::Isometry3d* T_B_C) {
  try {
    static_cast<Camera*>(camera)->camera.render(std::span<const Drawable>(scene, n), *T_B_C);
  } catch (...) {
    // A frame that cannot be drawn is skipped; finish() reports what is wrong with the outputs.
  }
}

int finish(void* camera, char* error, std::size_t error_len) {
  try {
    static_cast<Camera*>(camera)->camera.finish();
    return 0;
  } catch (const std::exception& e) {
    put_error(error, error_len, e.what());
  } catch (...) {
    put_error(error, error_len, "unknown error");
  }
  return -1;
}

int frames(const void* camera) { return static_cast<const Camera*>(camera)->camera.frames(); }
double render_seconds(const void* camera) { return static_cast<const Camera*>(camera)->camera.render_seconds(); }
double encode_seconds(const void* camera) { return static_cast<const Camera*>(camera)->camera.encode_seconds(); }
const uint8_t* rgb(const void* camera) { return static_cast<const Camera*>(camera)->camera.rgb().data(); }

constexpr CameraModuleApi kApi{sizeof(CameraModuleApi), kCameraModuleVersion, create, destroy, render, finish, frames,
                               render_seconds,          encode_seconds,       rgb};

}  // namespace
}  // namespace haptel::bullet

extern "C" __attribute__((visibility("default"))) const haptel::bullet::CameraModuleApi* haptel_bullet_camera_module() {
  return &haptel::bullet::kApi;
}
