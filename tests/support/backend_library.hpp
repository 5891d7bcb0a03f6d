// The two halves of driving a real backend .so the way the runtime does, shared by the Bullet and UR
// harnesses: the library opened once with dlopen and its descriptor taken from the entry point, and the
// parameter list every declared key gets (the test's value, else the declared default; a key without a
// default is left out unless the test sets it, as a user's config would).
#pragma once

#include <dlfcn.h>

#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "haptel/abi.h"

namespace haptel_test {

// Loaded once per path and kept loaded until exit, as the runtime does.
inline const haptel_descriptor& backend_descriptor(const std::string& library) {
  static std::mutex mutex;
  static std::map<std::string, const haptel_descriptor*> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = loaded.find(library); it != loaded.end()) return *it->second;
  void* lib = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (lib == nullptr) throw std::runtime_error(std::string("dlopen: ") + dlerror());
  auto entry = reinterpret_cast<haptel_entry_fn>(dlsym(lib, HAPTEL_ENTRY_SYMBOL));
  if (entry == nullptr) throw std::runtime_error(library + ": no entry point");
  const haptel_descriptor* d = entry();
  if (d == nullptr || d->kind != HAPTEL_KIND_BACKEND) throw std::runtime_error(library + ": not a backend plug-in");
  loaded.emplace(library, d);
  return *d;
}

// Owns the key/value texts the haptel_param_value array points into.
class ParamList {
 public:
  ParamList(const haptel_descriptor& d, const std::map<std::string, std::string>& overrides) {
    for (const auto& [key, value] : overrides) {
      bool known = false;
      for (uint32_t i = 0; i < d.n_params; ++i) known = known || key == d.params[i].key;
      if (!known) throw std::runtime_error("test passes unknown parameter " + key);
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

}  // namespace haptel_test
