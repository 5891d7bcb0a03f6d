/*
 * haptel plug-in ABI, part 3: input devices (the operator's hand: a Leap Motion, a recording).
 *
 * Frames: L the tracker's base frame (documented in the README), H the operator's hand frame.
 * Lifecycle: created -> start() (device streaming / recording armed) -> stop() -> destroy().
 * sample() is called from the control loop once per cycle and must never block: a live device returns
 * its latest sample (its own timestamp); a recording interpolates at the runtime time t_ns, so --fast
 * runs are deterministic.
 *
 * ABI 1.1 adds what an operator model needs to close the loop the way a person does (a synthetic
 * operator): feel() hands it each armband frame the runtime sends, see() what the operator's screen
 * shows. Both are optional and called from the control loop, after the cycle's command, so whatever
 * the device makes of them reaches the robot from the next sample() on. They must not block.
 */
#ifndef HAPTEL_INPUT_ABI_H
#define HAPTEL_INPUT_ABI_H

#include "haptel/abi.h"
#include "haptel/haptic_abi.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct haptel_hand_sample {
  uint32_t struct_size;
  int64_t t_ns;           /* when the sample was taken (device clock mapped to the runtime clock) */
  double T_L_H[16];       /* hand pose in the tracker frame, 4x4 homogeneous, column-major, metres */
  double g_h;             /* grasp angle of Eq. 1, rad: 0 index straight, pi fully bent */
  int32_t tracking_valid; /* 0: no hand, low confidence, stale or disconnected -> the robot holds */
  int32_t clutch;         /* 1 while the operator engages the clutch */
} haptel_hand_sample;

/* One frame the runtime sent to a haptic site (a worn armband), exactly as the display got it. */
typedef struct haptel_haptic_frame {
  uint32_t struct_size;
  int64_t t_ns;                    /* runtime clock when the frame was sent */
  char site[HAPTEL_SITE_NAME_LEN]; /* "forearm" (hand/wrist contacts), "upper_arm" (arm contacts) */
  uint32_t n_actuators;
  double intensity[HAPTEL_MAX_ACTUATORS]; /* [0,1] of full scale, as haptel_haptic_vtable.write */
} haptel_haptic_frame;

#define HAPTEL_MAX_SEEN_CONTACTS 16

/* What the operator's screen shows in one cycle (paper Sec. IV-A: the wrist camera's image and a
 * rendering of the robot's configuration with the target's approximate location; no obstacle is drawn).
 * It carries the facts the picture is made of; the device decides what a person makes of them (what is
 * in the camera's view, how late, how noisy). Nothing here comes from the ground-truth observers. */
typedef struct haptel_operator_view {
  uint32_t struct_size;
  int64_t t_ns;          /* runtime clock of the robot state shown */
  double T_B_E[16];      /* the robot hand's pose, from the measured joints through the model (column-major) */
  double g_r_measured;   /* the hand's closure as the hand reports it, [0,1] (NaN unknown) */
  int32_t robot_stopped; /* 1 while the robot is stopped by its safety system (the screen shows it) */
  int32_t target_known;  /* 1 when the world reports the target object (a simulation with a task) */
  double target_p_B[3];  /* the target object's centre, m: visible only where the camera sees it */
  uint32_t n_hand_contacts;
  /* Where the world touches the robot hand or wrist (links from the wrist sensor on), m. A person sees
   * a contact only when it is in the camera's view; contacts on the arm are never listed. */
  double hand_contact_p_B[HAPTEL_MAX_SEEN_CONTACTS][3];
} haptel_operator_view;

typedef struct haptel_input_vtable {
  uint32_t struct_size;
  haptel_create_fn create;
  void (*destroy)(void* inst);
  haptel_status (*start)(void* inst);
  void (*stop)(void* inst);
  haptel_status (*sample)(void* inst, int64_t t_ns, haptel_hand_sample* out);
  const char* (*last_error)(void* inst);
  /* ABI 1.1, optional (NULL: the device feels nothing). Called once per frame the runtime sends to a
   * worn armband, if the trial delivers the frames to the operator (run.feedback_to_operator). */
  void (*feel)(void* inst, const haptel_haptic_frame* frame);
  /* ABI 1.1, optional (NULL: the device sees nothing). Called once per cycle. */
  void (*see)(void* inst, const haptel_operator_view* view);
} haptel_input_vtable;

#ifdef __cplusplus
}
#endif

#endif /* HAPTEL_INPUT_ABI_H */
