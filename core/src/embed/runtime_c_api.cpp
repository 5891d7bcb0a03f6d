// libhaptel_runtime.so: the C API of haptel/runtime.h over the runtime's run_trial(). Everything else in
// the library is hidden, so it cannot clash with a host program's own copies of Eigen, yaml-cpp or KDL.
#include "haptel/runtime.h"

#include <cstdio>
#include <exception>
#include <string>

#include "loop/runtime.hpp"

extern "C" {

#define HAPTEL_STRINGIFY(x) #x
#define HAPTEL_VERSION_TEXT(major, minor) \
  "haptel 0.1.0 (plug-in ABI " HAPTEL_STRINGIFY(major) "." HAPTEL_STRINGIFY(minor) ")"
// From the ABI header, so the text cannot fall behind the ABI again.
HAPTEL_RUNTIME_EXPORT const char* haptel_runtime_version(void) {
  return HAPTEL_VERSION_TEXT(HAPTEL_ABI_MAJOR, HAPTEL_ABI_MINOR);
}

HAPTEL_RUNTIME_EXPORT int haptel_run(const haptel_run_request* request, char* err, size_t err_len) {
  auto fail = [&](int code, const std::string& message) {
    if (err != nullptr && err_len > 0) std::snprintf(err, err_len, "%s", message.c_str());
    return code;
  };
  if (request == nullptr || request->struct_size < sizeof(haptel_run_request))
    return fail(haptel::loop::kExitUsage, "haptel_run: request is NULL or its struct_size is too small");
  try {
    haptel::loop::RunOptions options;
    if (request->config_path != nullptr) options.config_path = request->config_path;
    if (request->out_dir != nullptr) options.out_dir = request->out_dir;
    if (request->duration_s > 0) options.duration_s = request->duration_s;
    if (request->realtime == 0) options.mode = "fast";
    if (request->realtime == 1) options.mode = "realtime";
    for (uint32_t i = 0; i < request->n_overrides && request->overrides != nullptr; ++i)
      options.overrides.emplace_back(request->overrides[i]);
    haptel::loop::stop_requested().store(false);
    haptel::log::TrialSummary summary;
    std::string error;
    const int code = haptel::loop::run_trial(options, summary, error);
    if (code != 0) return fail(code, error);
    return fail(0, "");
  } catch (const std::exception& e) {
    return fail(haptel::loop::kExitFault, std::string("internal error: ") + e.what());
  } catch (...) {
    return fail(haptel::loop::kExitFault, "internal error");
  }
}

HAPTEL_RUNTIME_EXPORT void haptel_request_stop(void) { haptel::loop::stop_requested().store(true); }

}  // extern "C"
