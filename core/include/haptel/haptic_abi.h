/*
 * haptel plug-in ABI, part 4: haptic displays (vibrotactile armbands, a virtual display).
 *
 * A device offers one or more sites ("forearm", "upper_arm"), each with n actuators. The runtime decides
 * when a site gets a new frame (its period, plus at once on a silent -> active transition) and calls
 * write(); write() must never block the control loop: a device that talks to hardware queues the frame
 * for its own I/O thread.
 * Lifecycle: created -> start() -> stop() (all actuators off; callable any time, idempotent) -> destroy().
 */
#ifndef HAPTEL_HAPTIC_ABI_H
#define HAPTEL_HAPTIC_ABI_H

#include "haptel/abi.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HAPTEL_MAX_ACTUATORS 16
#define HAPTEL_SITE_NAME_LEN 32

typedef struct haptel_haptic_site {
  uint32_t struct_size;
  char name[HAPTEL_SITE_NAME_LEN]; /* "forearm" (hand/wrist contacts), "upper_arm" (arm contacts) */
  uint32_t n_actuators;            /* <= HAPTEL_MAX_ACTUATORS; the paper's armbands have 4 */
  int64_t period_ns;               /* how often the site wants a frame (paper: 200 ms) */
} haptel_haptic_site;

typedef struct haptel_haptic_vtable {
  uint32_t struct_size;
  haptel_create_fn create;
  void (*destroy)(void* inst);
  uint32_t (*n_sites)(void* inst);
  haptel_status (*site)(void* inst, uint32_t index, haptel_haptic_site* out);
  haptel_status (*start)(void* inst);
  void (*stop)(void* inst);
  /* intensity[i] in [0,1] of full scale (an armband sends round(255 * intensity) as its motor byte). */
  haptel_status (*write)(void* inst, uint32_t site_index, int64_t t_ns, const double* intensity, uint32_t n);
  const char* (*last_error)(void* inst);
} haptel_haptic_vtable;

#ifdef __cplusplus
}
#endif

#endif /* HAPTEL_HAPTIC_ABI_H */
