// A backend table with read_state left NULL: refused at load time, never called.
#include "haptel/backend_abi.h"

namespace {
haptel_status create(const haptel_host*, const haptel_param_value*, uint32_t, void**, char*, uint32_t) {
  return HAPTEL_E_INTERNAL;
}
void destroy(void*) {}
haptel_status configure(void*, haptel_backend_info*) { return HAPTEL_OK; }
haptel_status simple(void*) { return HAPTEL_OK; }
haptel_status write_command(void*, const haptel_robot_command*) { return HAPTEL_OK; }
void stop(void*) {}
const char* last_error(void*) { return ""; }

const haptel_backend_vtable kVtable = {
    sizeof(haptel_backend_vtable), create,        destroy, configure,  simple,  simple,
    nullptr /* read_state */,      write_command, stop,    last_error, nullptr, nullptr};
const haptel_descriptor kDescriptor = {sizeof(haptel_descriptor),
                                       HAPTEL_ABI_MAJOR,
                                       HAPTEL_ABI_MINOR,
                                       HAPTEL_KIND_BACKEND,
                                       "missing_fn",
                                       "1.0.0",
                                       "1.0.0",
                                       "hand-written",
                                       sizeof(haptel_robot_state),
                                       sizeof(haptel_robot_command),
                                       0,
                                       0,
                                       nullptr,
                                       0,
                                       &kVtable};
}  // namespace

extern "C" HAPTEL_EXPORT const haptel_descriptor* haptel_plugin_entry(void) { return &kDescriptor; }
