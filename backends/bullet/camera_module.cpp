// Plug-in side of the camera module: finds libbullet_camera.so beside the plug-in, dlopens it the first
// time a camera is wanted and keeps it loaded (OpenCV cannot be unloaded anyway).
#include "camera_module.hpp"

#include <dlfcn.h>

#include <cstring>
#include <filesystem>
#include <mutex>

namespace haptel::bullet {

namespace {

const CameraModuleApi* load_module() {
  static std::mutex mutex;
  static const CameraModuleApi* api = nullptr;
  std::lock_guard<std::mutex> lock(mutex);
  if (api) return api;
  const std::string path = LoadedCamera::module_path();
  dlerror();
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* e = dlerror();
    throw CameraError("cannot load the camera module " + path + ": " + (e ? e : "unknown error"));
  }
  void* sym = dlsym(handle, kCameraModuleSymbol);
  if (!sym) {
    dlclose(handle);
    throw CameraError(path + ": no symbol " + kCameraModuleSymbol + " (not the camera module?)");
  }
  using Entry = const CameraModuleApi* (*)();
  Entry entry = nullptr;
  static_assert(sizeof entry == sizeof sym);
  std::memcpy(&entry, &sym, sizeof entry);
  const CameraModuleApi* a = entry();
  if (!a || a->struct_size < sizeof(CameraModuleApi) || a->version != kCameraModuleVersion) {
    dlclose(handle);
    throw CameraError(path + ": camera module of another version (rebuild the bullet backend)");
  }
  api = a;  // the handle is never closed
  return api;
}

}  // namespace

std::string LoadedCamera::module_path() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&LoadedCamera::module_path), &info) == 0 || !info.dli_fname)
    return kCameraModuleFile;
  return (std::filesystem::path(info.dli_fname).parent_path() / kCameraModuleFile).string();
}

LoadedCamera::LoadedCamera(const CameraSettings& settings) : api_(load_module()) {
  char error[512] = "";
  camera_ = api_->create(&settings, error, sizeof error);
  if (!camera_) throw CameraError(error);
}

LoadedCamera::~LoadedCamera() {
  if (camera_) api_->destroy(camera_);
}

void LoadedCamera::render(const std::vector<Drawable>& scene, const Eigen::Isometry3d& T_B_C) {
  api_->render(camera_, scene.data(), scene.size(), &T_B_C);
}

void LoadedCamera::finish() {
  char error[512] = "";
  if (api_->finish(camera_, error, sizeof error) != 0) throw CameraError(error);
}

int LoadedCamera::frames() const { return api_->frames(camera_); }
double LoadedCamera::render_seconds() const { return api_->render_seconds(camera_); }
double LoadedCamera::encode_seconds() const { return api_->encode_seconds(camera_); }
const uint8_t* LoadedCamera::rgb() const { return api_->rgb(camera_); }

}  // namespace haptel::bullet
