// haptel plug-in SDK: header-only C++ compiled INTO each plug-in.
//
// Authors derive from haptel::sdk::Backend, InputDevice or HapticDevice, declare their parameters, and
// export the class with one macro:
//
//   class MyBackend : public haptel::sdk::Backend {
//    public:
//     MyBackend(const haptel::sdk::Host& host, const haptel::sdk::Params& p);   // may throw: create fails
//     static std::span<const haptel_param_spec> params();                         // the schema
//     haptel_status configure(haptel_backend_info& info) override;
//     ...
//   };
//   HAPTEL_EXPORT_BACKEND(MyBackend, "my_backend", "0.3.1")
//
// The macro writes the extern "C" entry point and trampolines that catch every exception at the boundary
// (it becomes HAPTEL_E_INTERNAL with the message in last_error), so no exception ever reaches the runtime.
#ifndef HAPTEL_SDK_PLUGIN_HPP
#define HAPTEL_SDK_PLUGIN_HPP

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "haptel/abi.h"
#include "haptel/backend_abi.h"
#include "haptel/haptic_abi.h"
#include "haptel/input_abi.h"

// 1.2.0: sdk/random.hpp and the scene library (haptel/scene/scene.hpp, target haptel::scene).
// 1.3.0: ABI 1.2, haptel_robot_state.hand_current_A (a backend with a hand reports its motor current);
//        haptel_host.publish_image and Host::publish_image (camera frames to the view's /camera).
#define HAPTEL_SDK_VERSION "1.3.0"

namespace haptel::sdk {

// Thrown by a plug-in's constructor (or by Params) for a configuration problem; becomes HAPTEL_E_CONFIG.
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The runtime's services, as the plug-in sees them.
class Host {
 public:
  explicit Host(const haptel_host* host, const char* plugin_name) : host_(host), name_(plugin_name) {}
  void log(haptel_log_level level, const std::string& message) const {
    if (host_ != nullptr && host_->log != nullptr) host_->log(host_->ctx, level, name_, message.c_str());
  }
  void info(const std::string& m) const { log(HAPTEL_LOG_INFO, m); }
  void warn(const std::string& m) const { log(HAPTEL_LOG_WARN, m); }
  void error(const std::string& m) const { log(HAPTEL_LOG_ERROR, m); }
  int64_t now_ns() const { return host_ != nullptr && host_->now_ns != nullptr ? host_->now_ns(host_->ctx) : 0; }
  std::string urdf_path() const { return host_ != nullptr && host_->urdf_path ? host_->urdf_path : ""; }
  std::string scene_path() const { return host_ != nullptr && host_->scene_path ? host_->scene_path : ""; }
  std::string out_dir() const { return host_ != nullptr && host_->out_dir ? host_->out_dir : ""; }
  uint64_t seed() const { return host_ != nullptr ? host_->seed : 0; }
  bool realtime() const { return host_ != nullptr && host_->realtime != 0; }
  std::string config_dir() const {
    return has(offsetof(haptel_host, config_dir)) && host_->config_dir ? host_->config_dir : "";
  }
  std::string asset_dir() const {
    return has(offsetof(haptel_host, asset_dir)) && host_->asset_dir ? host_->asset_dir : "";
  }
  // A camera frame to the view channels (abi.h, haptel_host.publish_image); rgb8 nullptr announces the
  // stream. Does nothing on a host before ABI 1.2.
  void publish_image(const char* frame_id, int64_t t_ns, uint32_t width, uint32_t height, uint32_t stride,
                     const uint8_t* rgb8) const {
    if (has(offsetof(haptel_host, publish_image)) && host_->publish_image != nullptr)
      host_->publish_image(host_->ctx, name_, frame_id, t_ns, width, height, stride, rgb8);
  }

  // Resolves a path given in a parameter the way the runtime resolves the config's paths: absolute as
  // is; relative against the config's folder, then the asset folder. Throws ConfigError listing where
  // it looked when the file is in none of them.
  std::string find_file(const std::string& key, const std::string& file) const {
    namespace fs = std::filesystem;
    std::vector<fs::path> tried;
    const fs::path p(file);
    if (p.is_absolute()) {
      tried.push_back(p);
    } else {
      for (const std::string& dir : {config_dir(), asset_dir()})
        if (!dir.empty()) tried.push_back(fs::path(dir) / p);
      tried.push_back(p);  // the working directory, last
    }
    std::error_code ec;
    for (const auto& candidate : tried)
      if (fs::is_regular_file(candidate, ec)) return candidate.lexically_normal().string();
    std::string where;
    for (const auto& candidate : tried) where += (where.empty() ? "" : ", ") + candidate.lexically_normal().string();
    throw ConfigError(key + ": file '" + file + "' not found (looked at " + where + ")");
  }

 private:
  bool has(std::size_t offset) const { return host_ != nullptr && host_->struct_size >= offset + sizeof(void*); }
  const haptel_host* host_;
  const char* name_;
};

// The validated parameters a plug-in receives: every declared key, defaults filled in, in canonical text.
class Params {
 public:
  Params(const haptel_param_value* values, uint32_t n) : values_(values, n) {}

  bool has(std::string_view key) const { return find(key) != nullptr; }
  std::string string(std::string_view key) const { return require(key); }
  double number(std::string_view key) const { return parse_double(key, require(key)); }
  int64_t integer(std::string_view key) const {
    const std::string text = require(key);
    char* end = nullptr;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (end == text.c_str() || *end != '\0')
      throw ConfigError(std::string(key) + ": expected an integer, got '" + text + "'");
    return v;
  }
  bool boolean(std::string_view key) const {
    const std::string text = require(key);
    if (text == "true") return true;
    if (text == "false") return false;
    throw ConfigError(std::string(key) + ": expected true or false, got '" + text + "'");
  }
  std::vector<double> numbers(std::string_view key) const {
    std::vector<double> out;
    std::stringstream ss(require(key));
    std::string item;
    while (std::getline(ss, item, ',')) out.push_back(parse_double(key, item));
    return out;
  }

 private:
  const char* find(std::string_view key) const {
    for (const auto& v : values_)
      if (v.key != nullptr && key == v.key) return v.value;
    return nullptr;
  }
  std::string require(std::string_view key) const {
    const char* v = find(key);
    if (v == nullptr) throw ConfigError("missing parameter '" + std::string(key) + "'");
    return v;
  }
  static double parse_double(std::string_view key, const std::string& text) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || *end != '\0')
      throw ConfigError(std::string(key) + ": expected a number, got '" + text + "'");
    return v;
  }
  std::span<const haptel_param_value> values_;
};

// What every plug-in instance has: the host and the text of its last error.
class PluginBase {
 public:
  virtual ~PluginBase() = default;
  const char* last_error() const noexcept { return last_error_.c_str(); }
  void set_error(std::string message) noexcept {
    try {
      last_error_ = std::move(message);
    } catch (...) {
    }
  }
  // Returns status after recording the reason, so `return fail(HAPTEL_E_IO, "...")` reads naturally.
  haptel_status fail(haptel_status status, std::string message) noexcept {
    set_error(std::move(message));
    return status;
  }

 private:
  std::string last_error_;
};

// A robot arm with its hand and wrist sensor. See backend_abi.h for the lifecycle.
class Backend : public PluginBase {
 public:
  static constexpr haptel_kind kind = HAPTEL_KIND_BACKEND;
  virtual haptel_status configure(haptel_backend_info& info) = 0;
  virtual haptel_status activate() = 0;
  virtual haptel_status deactivate() { return HAPTEL_OK; }
  virtual haptel_status read_state(haptel_robot_state& state) = 0;
  virtual haptel_status write_command(const haptel_robot_command& command) = 0;
  virtual void stop() noexcept = 0;
  virtual uint32_t true_contacts(haptel_true_contact* /*out*/, uint32_t /*max*/) { return 0; }
  // Simulations with a task override this; the default says "no task".
  virtual haptel_status task_state(haptel_task_state& out) {
    out.has_task = 0;
    return HAPTEL_OK;
  }
};

// The operator's hand. See input_abi.h.
class InputDevice : public PluginBase {
 public:
  static constexpr haptel_kind kind = HAPTEL_KIND_INPUT;
  virtual haptel_status start() = 0;
  virtual void stop() noexcept = 0;
  virtual haptel_status sample(int64_t t_ns, haptel_hand_sample& out) = 0;
  // An operator model overrides these (input_abi.h, ABI 1.1); a tracker or a recording ignores them.
  virtual void feel(const haptel_haptic_frame& /*frame*/) {}
  virtual void see(const haptel_operator_view& /*view*/) {}
};

// A haptic display with one or more sites. See haptic_abi.h.
class HapticDevice : public PluginBase {
 public:
  static constexpr haptel_kind kind = HAPTEL_KIND_HAPTIC;
  virtual std::vector<haptel_haptic_site> sites() const = 0;
  virtual haptel_status start() = 0;
  virtual void stop() noexcept = 0;
  virtual haptel_status write(uint32_t site_index, int64_t t_ns, std::span<const double> intensity) = 0;
};

namespace detail {

inline void copy_error(char* err, uint32_t err_len, const char* message) noexcept {
  if (err == nullptr || err_len == 0) return;
  std::snprintf(err, err_len, "%s", message);
}

// Runs f, turning any exception into a status and a message: the firewall at the boundary.
template <typename F>
haptel_status guarded(PluginBase* self, F&& f) noexcept {
  try {
    return f();
  } catch (const ConfigError& e) {
    if (self) self->set_error(e.what());
    return HAPTEL_E_CONFIG;
  } catch (const std::exception& e) {
    if (self) self->set_error(std::string("exception: ") + e.what());
    return HAPTEL_E_INTERNAL;
  } catch (...) {
    if (self) self->set_error("unknown exception");
    return HAPTEL_E_INTERNAL;
  }
}

template <typename T, const char* Name>
haptel_status create(const haptel_host* host, const haptel_param_value* params, uint32_t n, void** out, char* err,
                     uint32_t err_len) noexcept {
  if (out == nullptr) return HAPTEL_E_INTERNAL;
  *out = nullptr;
  try {
    *out = static_cast<PluginBase*>(new T(Host(host, Name), Params(params, n)));
    return HAPTEL_OK;
  } catch (const ConfigError& e) {
    copy_error(err, err_len, e.what());
    return HAPTEL_E_CONFIG;
  } catch (const std::exception& e) {
    copy_error(err, err_len, e.what());
    return HAPTEL_E_INTERNAL;
  } catch (...) {
    copy_error(err, err_len, "unknown exception in constructor");
    return HAPTEL_E_INTERNAL;
  }
}

template <typename T>
void destroy(void* inst) noexcept {
  try {
    delete static_cast<PluginBase*>(inst);
  } catch (...) {
  }
}

template <typename T>
const char* last_error(void* inst) noexcept {
  return inst ? static_cast<PluginBase*>(inst)->last_error() : "";
}

template <typename T>
T* as(void* inst) noexcept {
  return static_cast<T*>(static_cast<PluginBase*>(inst));
}

template <typename T, const char* Name>
const haptel_backend_vtable* backend_vtable() noexcept {
  static const haptel_backend_vtable table = {
      sizeof(haptel_backend_vtable),
      &create<T, Name>,
      &destroy<T>,
      [](void* i, haptel_backend_info* info) noexcept {
        return guarded(as<T>(i), [&] { return as<T>(i)->configure(*info); });
      },
      [](void* i) noexcept { return guarded(as<T>(i), [&] { return as<T>(i)->activate(); }); },
      [](void* i) noexcept { return guarded(as<T>(i), [&] { return as<T>(i)->deactivate(); }); },
      [](void* i, haptel_robot_state* s) noexcept {
        return guarded(as<T>(i), [&] { return as<T>(i)->read_state(*s); });
      },
      [](void* i, const haptel_robot_command* c) noexcept {
        return guarded(as<T>(i), [&] { return as<T>(i)->write_command(*c); });
      },
      [](void* i) noexcept { as<T>(i)->stop(); },
      &last_error<T>,
      [](void* i, haptel_true_contact* out, uint32_t max) noexcept -> uint32_t {
        try {
          return as<T>(i)->true_contacts(out, max);
        } catch (...) {
          return 0;
        }
      },
      [](void* i, haptel_task_state* out) noexcept {
        return guarded(as<T>(i), [&] { return as<T>(i)->task_state(*out); });
      },
  };
  return &table;
}

template <typename T, const char* Name>
const haptel_input_vtable* input_vtable() noexcept {
  static const haptel_input_vtable table = {
      sizeof(haptel_input_vtable),
      &create<T, Name>,
      &destroy<T>,
      [](void* i) noexcept { return guarded(as<T>(i), [&] { return as<T>(i)->start(); }); },
      [](void* i) noexcept { as<T>(i)->stop(); },
      [](void* i, int64_t t, haptel_hand_sample* out) noexcept {
        return guarded(as<T>(i), [&] { return as<T>(i)->sample(t, *out); });
      },
      &last_error<T>,
      [](void* i, const haptel_haptic_frame* f) noexcept {
        guarded(as<T>(i), [&] {
          as<T>(i)->feel(*f);
          return HAPTEL_OK;
        });
      },
      [](void* i, const haptel_operator_view* v) noexcept {
        guarded(as<T>(i), [&] {
          as<T>(i)->see(*v);
          return HAPTEL_OK;
        });
      },
  };
  return &table;
}

template <typename T, const char* Name>
const haptel_haptic_vtable* haptic_vtable() noexcept {
  static const haptel_haptic_vtable table = {
      sizeof(haptel_haptic_vtable),
      &create<T, Name>,
      &destroy<T>,
      [](void* i) noexcept -> uint32_t {
        try {
          return static_cast<uint32_t>(as<T>(i)->sites().size());
        } catch (...) {
          return 0;
        }
      },
      [](void* i, uint32_t index, haptel_haptic_site* out) noexcept {
        return guarded(as<T>(i), [&] {
          const auto all = as<T>(i)->sites();
          if (index >= all.size()) return as<T>(i)->fail(HAPTEL_E_CONFIG, "site index out of range");
          *out = all[index];
          return HAPTEL_OK;
        });
      },
      [](void* i) noexcept { return guarded(as<T>(i), [&] { return as<T>(i)->start(); }); },
      [](void* i) noexcept { as<T>(i)->stop(); },
      [](void* i, uint32_t site, int64_t t, const double* v, uint32_t n) noexcept {
        return guarded(as<T>(i), [&] { return as<T>(i)->write(site, t, std::span<const double>(v, n)); });
      },
      &last_error<T>,
  };
  return &table;
}

template <typename T, const char* Name>
const void* vtable_for() noexcept {
  if constexpr (T::kind == HAPTEL_KIND_BACKEND)
    return backend_vtable<T, Name>();
  else if constexpr (T::kind == HAPTEL_KIND_INPUT)
    return input_vtable<T, Name>();
  else
    return haptic_vtable<T, Name>();
}

#define HAPTEL_SDK_STR2(x) #x
#define HAPTEL_SDK_STR(x) HAPTEL_SDK_STR2(x)

template <typename T, const char* Name>
const haptel_descriptor* descriptor(const char* version) noexcept {
  static const std::span<const haptel_param_spec> schema = T::params();
  static const haptel_descriptor d = {
      sizeof(haptel_descriptor),
      HAPTEL_ABI_MAJOR,
      HAPTEL_ABI_MINOR,
      T::kind,
      Name,
      version,
      HAPTEL_SDK_VERSION,
      "gcc " __VERSION__ " C++" HAPTEL_SDK_STR(__cplusplus),
      T::kind == HAPTEL_KIND_BACKEND ? static_cast<uint32_t>(sizeof(haptel_robot_state)) : 0u,
      T::kind == HAPTEL_KIND_BACKEND ? static_cast<uint32_t>(sizeof(haptel_robot_command)) : 0u,
      T::kind == HAPTEL_KIND_INPUT ? static_cast<uint32_t>(sizeof(haptel_hand_sample)) : 0u,
      T::kind == HAPTEL_KIND_HAPTIC ? static_cast<uint32_t>(sizeof(haptel_haptic_site)) : 0u,
      schema.data(),
      static_cast<uint32_t>(schema.size()),
      vtable_for<T, Name>(),
  };
  return &d;
}

}  // namespace detail

// Fills the struct_size fields the way the runtime expects. Plug-ins write into structs the runtime
// owns, so they only ever set fields, never struct_size; these helpers are for the runtime and tests.
template <typename S>
S make_abi_struct() {
  S s{};
  s.struct_size = sizeof(S);
  return s;
}

}  // namespace haptel::sdk

// Exports CLASS as the plug-in named NAME. One per shared library.
#define HAPTEL_EXPORT_PLUGIN_(CLASS, NAME, VERSION)                                \
  namespace {                                                                      \
  constexpr char haptel_plugin_name_[] = NAME;                                     \
  }                                                                                \
  extern "C" HAPTEL_EXPORT const haptel_descriptor* haptel_plugin_entry(void) {    \
    return ::haptel::sdk::detail::descriptor<CLASS, haptel_plugin_name_>(VERSION); \
  }

#define HAPTEL_EXPORT_BACKEND(CLASS, NAME, VERSION) HAPTEL_EXPORT_PLUGIN_(CLASS, NAME, VERSION)
#define HAPTEL_EXPORT_INPUT(CLASS, NAME, VERSION) HAPTEL_EXPORT_PLUGIN_(CLASS, NAME, VERSION)
#define HAPTEL_EXPORT_HAPTIC(CLASS, NAME, VERSION) HAPTEL_EXPORT_PLUGIN_(CLASS, NAME, VERSION)

#endif  // HAPTEL_SDK_PLUGIN_HPP
