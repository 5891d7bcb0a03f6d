// Drives a real plug-in .so the way the runtime does, for every test that loads one: the library opened
// with dlopen and its descriptor checked as the runtime's loader checks it (core/src/plugin/loader.cpp;
// tests/loader checks the loader itself), the kind's C vtable, the parameter list create() gets, a host
// that records what the plug-in logs, and one instance per object, destroyed with it.
//
//   const haptel_test::HapticLibrary& lib = ...;       // PluginLibrary<haptel_haptic_vtable>
//   haptel_test::TestHost host;                         // optional: an instance makes its own otherwise
//   haptel_test::HapticInstance dut(lib, host, {{"period_s", "0.05"}});
//   ASSERT_TRUE(dut.ok()) << dut.create_error();
#pragma once

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "haptel/abi.h"
#include "haptel/backend_abi.h"
#include "haptel/haptic_abi.h"
#include "haptel/input_abi.h"

namespace haptel_test {

using PluginParams = std::map<std::string, std::string>;

// The kind each vtable belongs to, and what a library of that kind must provide.
template <class Vtable>
struct PluginKind;

template <>
struct PluginKind<haptel_backend_vtable> {
  static constexpr int32_t kind = HAPTEL_KIND_BACKEND;
  static constexpr const char* name = "backend";
  // The optional functions (true_contacts, task_state) may be missing from an older table.
  static constexpr std::size_t min_vtable_size = offsetof(haptel_backend_vtable, true_contacts);
};

template <>
struct PluginKind<haptel_input_vtable> {
  static constexpr int32_t kind = HAPTEL_KIND_INPUT;
  static constexpr const char* name = "input";
  // An ABI 1.0 input table ends before feel/see.
  static constexpr std::size_t min_vtable_size = offsetof(haptel_input_vtable, feel);
};

template <>
struct PluginKind<haptel_haptic_vtable> {
  static constexpr int32_t kind = HAPTEL_KIND_HAPTIC;
  static constexpr const char* name = "haptic";
  static constexpr std::size_t min_vtable_size = sizeof(haptel_haptic_vtable);
};

inline std::string size_mismatch(const char* what, uint32_t got, std::size_t want) {
  return std::string("sizeof(") + what + ") " + std::to_string(got) + " != " + std::to_string(want);
}

// Why the runtime would refuse this descriptor as a plug-in of `kind`; "" when it would load it. The same
// checks as the loader's, so a plug-in that passes here is one the runtime accepts.
inline std::string handshake_refusal(const haptel_descriptor* d, int32_t kind) {
  if (d == nullptr) return std::string(HAPTEL_ENTRY_SYMBOL) + " returned NULL";
  if (d->struct_size < offsetof(haptel_descriptor, kind)) return "descriptor too small";
  if (d->abi_major != HAPTEL_ABI_MAJOR)
    return "built for ABI " + std::to_string(d->abi_major) + "." + std::to_string(d->abi_minor) + ", not ABI " +
           std::to_string(HAPTEL_ABI_MAJOR);
  if (d->struct_size < sizeof(haptel_descriptor)) return "descriptor is " + std::to_string(d->struct_size) + " bytes";
  if (d->kind != kind) return "kind " + std::to_string(d->kind) + ", expected " + std::to_string(kind);
  if (d->name == nullptr || d->name[0] == '\0') return "descriptor has no name";
  if (d->version == nullptr) return "descriptor has no version";
  if (d->vtable == nullptr) return "descriptor has no function table";
  if (d->n_params > 0 && d->params == nullptr) return "descriptor declares parameters but gives no table";
  for (uint32_t i = 0; i < d->n_params; ++i)
    if (d->params[i].key == nullptr || d->params[i].type < HAPTEL_PARAM_BOOL ||
        d->params[i].type > HAPTEL_PARAM_NUMBER_LIST)
      return "parameter " + std::to_string(i) + " of the schema has no key or an unknown type";
  switch (kind) {
    case HAPTEL_KIND_BACKEND: {
      if (d->sizeof_robot_state != sizeof(haptel_robot_state))
        return size_mismatch("haptel_robot_state", d->sizeof_robot_state, sizeof(haptel_robot_state));
      if (d->sizeof_robot_command != sizeof(haptel_robot_command))
        return size_mismatch("haptel_robot_command", d->sizeof_robot_command, sizeof(haptel_robot_command));
      const auto* vt = static_cast<const haptel_backend_vtable*>(d->vtable);
      if (vt->struct_size < PluginKind<haptel_backend_vtable>::min_vtable_size) return "backend vtable too small";
      if (!vt->create || !vt->destroy || !vt->configure || !vt->activate || !vt->deactivate || !vt->read_state ||
          !vt->write_command || !vt->stop || !vt->last_error)
        return "a required function is NULL in the backend vtable";
      return "";
    }
    case HAPTEL_KIND_INPUT: {
      if (d->sizeof_hand_sample != sizeof(haptel_hand_sample))
        return size_mismatch("haptel_hand_sample", d->sizeof_hand_sample, sizeof(haptel_hand_sample));
      const auto* vt = static_cast<const haptel_input_vtable*>(d->vtable);
      if (vt->struct_size < PluginKind<haptel_input_vtable>::min_vtable_size) return "input vtable too small";
      if (!vt->create || !vt->destroy || !vt->start || !vt->stop || !vt->sample || !vt->last_error)
        return "a required function is NULL in the input vtable";
      return "";
    }
    case HAPTEL_KIND_HAPTIC: {
      if (d->sizeof_haptic_site != sizeof(haptel_haptic_site))
        return size_mismatch("haptel_haptic_site", d->sizeof_haptic_site, sizeof(haptel_haptic_site));
      const auto* vt = static_cast<const haptel_haptic_vtable*>(d->vtable);
      if (vt->struct_size < PluginKind<haptel_haptic_vtable>::min_vtable_size) return "haptic vtable too small";
      if (!vt->create || !vt->destroy || !vt->n_sites || !vt->site || !vt->start || !vt->stop || !vt->write ||
          !vt->last_error)
        return "a required function is NULL in the haptic vtable";
      return "";
    }
    default:
      return "unknown plug-in kind " + std::to_string(kind);
  }
}

// One opened plug-in library of the kind `Vtable` belongs to. Throws std::runtime_error (with the path and
// the reason) when the file does not open or the runtime would refuse it. Closed when the object goes.
template <class Vtable>
class PluginLibrary {
 public:
  explicit PluginLibrary(std::string path) : path_(std::move(path)) {
    // RTLD_NODELETE: closing releases the handle but leaves the code mapped, as the runtime keeps its
    // plug-ins until exit, so nothing the plug-in's dependencies registered (thread-local destructors,
    // atexit handlers, the globals LeakSanitizer scans) outlives its code.
    dlerror();
    handle_ = ::dlopen(path_.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
    if (handle_ == nullptr) {
      const char* e = dlerror();
      throw std::runtime_error("dlopen " + path_ + ": " + (e != nullptr ? e : "unknown error"));
    }
    void* sym = ::dlsym(handle_, HAPTEL_ENTRY_SYMBOL);
    if (sym == nullptr) refuse("no " HAPTEL_ENTRY_SYMBOL);
    haptel_entry_fn entry = nullptr;
    static_assert(sizeof entry == sizeof sym);
    std::memcpy(&entry, &sym, sizeof entry);
    desc_ = entry();
    if (std::string why = handshake_refusal(desc_, PluginKind<Vtable>::kind); !why.empty())
      refuse("refused as a plug-in of kind " + std::string(PluginKind<Vtable>::name) + ": " + why);
  }
  ~PluginLibrary() { ::dlclose(handle_); }
  // Instances keep a reference to their library: it never moves.
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

  const std::string& path() const { return path_; }
  const haptel_descriptor& descriptor() const { return *desc_; }
  const Vtable& vtable() const { return *static_cast<const Vtable*>(desc_->vtable); }

  // Declared default of `key`, or nullptr (a required key, or no such key).
  const char* default_of(const std::string& key) const {
    for (uint32_t i = 0; i < desc_->n_params; ++i)
      if (key == desc_->params[i].key) return desc_->params[i].default_value;
    return nullptr;
  }

 private:
  [[noreturn]] void refuse(const std::string& why) {
    ::dlclose(handle_);
    throw std::runtime_error(path_ + ": " + why);
  }

  std::string path_;
  void* handle_ = nullptr;
  const haptel_descriptor* desc_ = nullptr;
};

using BackendLibrary = PluginLibrary<haptel_backend_vtable>;
using InputLibrary = PluginLibrary<haptel_input_vtable>;
using HapticLibrary = PluginLibrary<haptel_haptic_vtable>;

struct LogLine {
  int32_t level;
  std::string plugin;
  std::string message;
};

// The runtime's services for one test, recorded. Defaults: no robot model, scene or output folder, seed 1,
// --fast (realtime 0), a clock the test sets (0 until it does), and the path resolution of a config in a
// folder without files, so a relative parameter path is found only in the assets. The log is thread-safe
// (plug-ins log from their own threads).
class TestHost {
 public:
  TestHost() {
    host_.struct_size = sizeof host_;
    host_.ctx = this;
    host_.log = [](void* ctx, int32_t level, const char* plugin, const char* message) {
      auto* self = static_cast<TestHost*>(ctx);
      ++self->messages_;
      if (!self->keep_log_.load()) return;
      std::lock_guard<std::mutex> lock(self->mutex_);
      self->lines_.push_back({level, plugin != nullptr ? plugin : "", message != nullptr ? message : ""});
    };
    host_.now_ns = [](void* ctx) { return static_cast<TestHost*>(ctx)->now_ns_.load(); };
    host_.seed = 1;
    host_.realtime = 0;
    set_config_dir("/nonexistent-config-dir");
#ifdef HAPTEL_SOURCE_DIR
    set_asset_dir(HAPTEL_SOURCE_DIR "/assets");
#endif
    point_at_texts();
  }
  // The plug-in keeps the host's address.
  TestHost(const TestHost&) = delete;
  TestHost& operator=(const TestHost&) = delete;

  const haptel_host* get() const { return &host_; }

  // Take effect for the instances created after the call (a plug-in reads the paths in create()).
  void set_urdf_path(std::string p) { set(urdf_, std::move(p)); }
  void set_scene_path(std::string p) { set(scene_, std::move(p)); }
  void set_out_dir(std::string p) { set(out_dir_, std::move(p)); }
  void set_config_dir(std::string p) { set(config_dir_, std::move(p)); }
  void set_asset_dir(std::string p) { set(asset_dir_, std::move(p)); }
  void set_seed(uint64_t seed) { host_.seed = seed; }
  void set_realtime(bool on) { host_.realtime = on ? 1 : 0; }
  void set_now_ns(int64_t t) { now_ns_.store(t); }
  // false: lines are only counted, so a test that counts heap allocations does not count the host's.
  void set_keep_log(bool keep) { keep_log_.store(keep); }

  long long messages() const { return messages_.load(); }
  std::vector<LogLine> lines() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return lines_;
  }
  // Lines at `level` whose message contains `needle`.
  int count(int32_t level, const std::string& needle) const {
    int n = 0;
    for (const auto& l : lines())
      if (l.level == level && l.message.find(needle) != std::string::npos) ++n;
    return n;
  }
  // Whether any line, at any level, contains `needle`.
  bool contains(const std::string& needle) const {
    for (const auto& l : lines())
      if (l.message.find(needle) != std::string::npos) return true;
    return false;
  }
  // The messages logged at warning level or above.
  std::vector<std::string> warnings() const {
    std::vector<std::string> out;
    for (const auto& l : lines())
      if (l.level >= HAPTEL_LOG_WARN) out.push_back(l.message);
    return out;
  }
  // Every line, for a failure message.
  std::string dump() const {
    std::string out;
    for (const auto& l : lines()) out += "[" + std::to_string(l.level) + "] " + l.plugin + ": " + l.message + "\n";
    return out;
  }

 private:
  void set(std::string& field, std::string value) {
    field = std::move(value);
    point_at_texts();
  }
  void point_at_texts() {
    host_.urdf_path = urdf_.c_str();
    host_.scene_path = scene_.c_str();
    host_.out_dir = out_dir_.c_str();
    host_.config_dir = config_dir_.c_str();
    host_.asset_dir = asset_dir_.c_str();
  }

  haptel_host host_{};
  std::string urdf_, scene_, out_dir_, config_dir_, asset_dir_;
  std::atomic<int64_t> now_ns_{0};
  std::atomic<bool> keep_log_{true};
  std::atomic<long long> messages_{0};
  mutable std::mutex mutex_;
  std::vector<LogLine> lines_;
};

// The parameters create() gets, as the runtime builds them from a config block: every declared key with
// the test's value, else its declared default; a key without a default is left out unless the test sets
// it (the plug-in must refuse that itself). A key the plug-in does not declare is a mistake in the test.
class ParamList {
 public:
  ParamList(const haptel_descriptor& d, const PluginParams& overrides) {
    for (const auto& [key, value] : overrides) {
      bool known = false;
      for (uint32_t i = 0; i < d.n_params; ++i) known = known || key == d.params[i].key;
      if (!known) throw std::runtime_error("test passes parameter " + key + ", which " + d.name + " does not declare");
    }
    for (uint32_t i = 0; i < d.n_params; ++i) {
      const haptel_param_spec& spec = d.params[i];
      const auto it = overrides.find(spec.key);
      if (it == overrides.end() && spec.default_value == nullptr) continue;
      texts_.emplace_back(spec.key, it != overrides.end() ? it->second : std::string(spec.default_value));
    }
    for (const auto& [key, value] : texts_) values_.push_back({key.c_str(), value.c_str()});
  }
  ParamList(const ParamList&) = delete;
  ParamList& operator=(const ParamList&) = delete;
  const haptel_param_value* data() const { return values_.data(); }
  uint32_t size() const { return static_cast<uint32_t>(values_.size()); }

 private:
  std::vector<std::pair<std::string, std::string>> texts_;
  std::vector<haptel_param_value> values_;
};

// One instance made by the library's create(), destroyed (destroy() only: the ABI says it must leave the
// device safe by itself) with the object. The host is the test's, or the instance's own.
template <class Vtable>
class PluginInstance {
 public:
  PluginInstance(const PluginLibrary<Vtable>& lib, TestHost& host, const PluginParams& params)
      : PluginInstance(lib, &host, CreateLater{}) {
    create(params);
  }
  PluginInstance(const PluginLibrary<Vtable>& lib, const PluginParams& params)
      : PluginInstance(lib, nullptr, CreateLater{}) {
    create(params);
  }
  ~PluginInstance() { destroy(); }
  PluginInstance(const PluginInstance&) = delete;
  PluginInstance& operator=(const PluginInstance&) = delete;

  haptel_status create_status() const { return create_status_; }
  const std::string& create_error() const { return create_error_; }
  bool ok() const { return inst_ != nullptr; }
  std::string last_error() const { return vt_.last_error(inst_); }
  // The instance's last error, or why create() failed.
  std::string error() const { return inst_ != nullptr ? vt_.last_error(inst_) : create_error_; }
  void destroy() {
    if (inst_ != nullptr) vt_.destroy(inst_);
    inst_ = nullptr;
  }

  const Vtable& vtable() const { return vt_; }
  void* instance() const { return inst_; }
  TestHost& host() const { return *host_; }

 protected:
  // For a wrapper that sets up the host (its own when `host` is null) before it calls create().
  struct CreateLater {};
  PluginInstance(const PluginLibrary<Vtable>& lib, TestHost* host, CreateLater)
      : lib_(lib), vt_(lib.vtable()), host_(host != nullptr ? host : &own_host_) {}

  void create(const PluginParams& params) {
    params_.emplace(lib_.descriptor(), params);  // kept: a plug-in may read its parameters after create()
    char err[1024] = {0};
    create_status_ = vt_.create(host_->get(), params_->data(), params_->size(), &inst_, err, sizeof err);
    create_error_ = err;
  }

 private:
  const PluginLibrary<Vtable>& lib_;
  const Vtable& vt_;
  TestHost own_host_;
  TestHost* host_;
  std::optional<ParamList> params_;
  void* inst_ = nullptr;
  haptel_status create_status_ = HAPTEL_E_INTERNAL;
  std::string create_error_;
};

// A backend instance with the calls the runtime's cycle makes, each struct sized as the ABI wants.
class BackendInstance : public PluginInstance<haptel_backend_vtable> {
 public:
  using PluginInstance::PluginInstance;

  haptel_status configure() {
    info_ = {};
    info_.struct_size = sizeof info_;
    return vtable().configure(instance(), &info_);
  }
  const haptel_backend_info& info() const { return info_; }
  haptel_status activate() { return vtable().activate(instance()); }
  haptel_status deactivate() { return vtable().deactivate(instance()); }
  void stop() { vtable().stop(instance()); }

  haptel_status read(haptel_robot_state& s) {
    s = {};
    s.struct_size = sizeof s;
    return vtable().read_state(instance(), &s);
  }
  // read_state, failing the test unless it succeeds.
  haptel_robot_state read_ok() {
    haptel_robot_state s{};
    const haptel_status st = read(s);
    EXPECT_EQ(st, HAPTEL_OK) << error();
    return s;
  }
  haptel_status command(int32_t mode, const std::vector<double>& qd = {}, double g_r = 0.0) {
    haptel_robot_command c{};
    c.struct_size = sizeof c;
    c.mode = mode;
    for (std::size_t i = 0; i < qd.size() && i < HAPTEL_MAX_JOINTS; ++i) c.qd[i] = qd[i];
    c.g_r = g_r;
    return vtable().write_command(instance(), &c);
  }
  std::vector<haptel_true_contact> contacts() {
    std::vector<haptel_true_contact> out(64);
    for (auto& c : out) c.struct_size = sizeof c;
    out.resize(vtable().true_contacts(instance(), out.data(), static_cast<uint32_t>(out.size())));
    return out;
  }
  haptel_task_state task() {
    haptel_task_state t{};
    t.struct_size = sizeof t;
    EXPECT_EQ(vtable().task_state(instance(), &t), HAPTEL_OK);
    return t;
  }

 private:
  haptel_backend_info info_{};
};

// An input instance; stopped, then destroyed, with the object (the runtime's order).
class InputInstance : public PluginInstance<haptel_input_vtable> {
 public:
  using PluginInstance::PluginInstance;
  ~InputInstance() {
    if (ok()) stop();
  }
  InputInstance(const InputInstance&) = delete;
  InputInstance& operator=(const InputInstance&) = delete;

  haptel_status start() { return vtable().start(instance()); }
  void stop() { vtable().stop(instance()); }
  haptel_status sample(int64_t t_ns, haptel_hand_sample& out) {
    out = haptel_hand_sample{};
    out.struct_size = sizeof(haptel_hand_sample);
    return vtable().sample(instance(), t_ns, &out);
  }
};

// A haptic display instance: its sites and frames.
class HapticInstance : public PluginInstance<haptel_haptic_vtable> {
 public:
  using PluginInstance::PluginInstance;

  std::vector<haptel_haptic_site> sites() const {
    std::vector<haptel_haptic_site> out;
    const uint32_t n = vtable().n_sites(instance());
    for (uint32_t i = 0; i < n; ++i) {
      haptel_haptic_site s{};
      s.struct_size = sizeof s;
      if (vtable().site(instance(), i, &s) != HAPTEL_OK) throw std::runtime_error("site() failed");
      out.push_back(s);
    }
    return out;
  }
  haptel_status start() { return vtable().start(instance()); }
  void stop() { vtable().stop(instance()); }
  haptel_status write(uint32_t site, int64_t t_ns, const std::vector<double>& x) {
    return vtable().write(instance(), site, t_ns, x.data(), static_cast<uint32_t>(x.size()));
  }
};

}  // namespace haptel_test
