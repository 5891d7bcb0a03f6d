// A plug-in that claims ABI 2: the loader must refuse it before reading past the fixed prefix. Also
// copied into the build tree's plug-in folder as `example_wrong_abi`, so `haptel plugins` shows what a
// refusal looks like.
#include "haptel/abi.h"

namespace {
const haptel_descriptor kDescriptor = {sizeof(haptel_descriptor),
                                       2,
                                       0,
                                       HAPTEL_KIND_BACKEND,
                                       "wrong_abi",
                                       "9.9.9",
                                       "9.0.0",
                                       "hand-written",
                                       0,
                                       0,
                                       0,
                                       0,
                                       nullptr,
                                       0,
                                       nullptr};
}

extern "C" HAPTEL_EXPORT const haptel_descriptor* haptel_plugin_entry(void) { return &kDescriptor; }
