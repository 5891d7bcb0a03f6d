// An input plug-in built for ABI 1.0: its function table ends before 1.1's feel/see. It must still
// load, and the runtime must never call past the end of its table.
#include <cstddef>

#include "haptel/input_abi.h"

namespace {
int instance;
haptel_status create(const haptel_host*, const haptel_param_value*, uint32_t, void** out, char*, uint32_t) {
  *out = &instance;
  return HAPTEL_OK;
}
void destroy(void*) {}
haptel_status start(void*) { return HAPTEL_OK; }
void stop(void*) {}
haptel_status sample(void*, int64_t, haptel_hand_sample*) { return HAPTEL_OK; }
const char* last_error(void*) { return ""; }

// The 1.1 slots exist in this header, so fill them with a trap the runtime must not reach.
void trap_feel(void*, const haptel_haptic_frame*) { __builtin_trap(); }
void trap_see(void*, const haptel_operator_view*) { __builtin_trap(); }

const haptel_input_vtable kVtable = {static_cast<uint32_t>(offsetof(haptel_input_vtable, feel)),
                                     create,
                                     destroy,
                                     start,
                                     stop,
                                     sample,
                                     last_error,
                                     trap_feel,
                                     trap_see};
const haptel_descriptor kDescriptor = {sizeof(haptel_descriptor),
                                       HAPTEL_ABI_MAJOR,
                                       0,
                                       HAPTEL_KIND_INPUT,
                                       "abi_1_0_input",
                                       "1.0.0",
                                       "1.0.0",
                                       "hand-written",
                                       0,
                                       0,
                                       sizeof(haptel_hand_sample),
                                       0,
                                       nullptr,
                                       0,
                                       &kVtable};
}  // namespace

extern "C" HAPTEL_EXPORT const haptel_descriptor* haptel_plugin_entry(void) { return &kDescriptor; }
