// A backend whose idea of haptel_robot_state differs from the runtime's (as if built against another
// header): refused with both sizes in the reason.
#include "haptel/backend_abi.h"

namespace {
const haptel_backend_vtable kVtable = {sizeof(haptel_backend_vtable),
                                       nullptr,
                                       nullptr,
                                       nullptr,
                                       nullptr,
                                       nullptr,
                                       nullptr,
                                       nullptr,
                                       nullptr,
                                       nullptr,
                                       nullptr,
                                       nullptr};
const haptel_descriptor kDescriptor = {sizeof(haptel_descriptor),
                                       HAPTEL_ABI_MAJOR,
                                       HAPTEL_ABI_MINOR,
                                       HAPTEL_KIND_BACKEND,
                                       "bad_size",
                                       "1.0.0",
                                       "1.0.0",
                                       "hand-written",
                                       99,
                                       sizeof(haptel_robot_command),
                                       0,
                                       0,
                                       nullptr,
                                       0,
                                       &kVtable};
}  // namespace

extern "C" HAPTEL_EXPORT const haptel_descriptor* haptel_plugin_entry(void) { return &kDescriptor; }
