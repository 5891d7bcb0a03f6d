/*
 * haptel plug-in ABI, part 1: what every plug-in kind shares.
 *
 * This is the C boundary between the runtime and a plug-in loaded with dlopen. Only plain C types cross
 * it: fixed-width integers, doubles, char arrays and function pointers. Never Eigen or other C++ types
 * (their layout changes with compiler SIMD flags), never an exception.
 *
 * Versioning: HAPTEL_ABI_MAJOR changes on any incompatible change; the runtime refuses a plug-in of
 * another major. HAPTEL_ABI_MINOR grows append-only: new fields go at the end of a struct (every struct
 * starts with its own struct_size, so each side reads only what both know), new functions at the end of
 * a vtable, and a NULL optional function means "not provided".
 *
 * ABI 1.2 adds haptel_host.publish_image (a plug-in's camera frames to the view channels). A plug-in
 * built against 1.2 checks host->struct_size covers it (and that it is not NULL) before calling it.
 *
 * A plug-in exports exactly one symbol, HAPTEL_ENTRY_SYMBOL, returning a pointer to static, constant
 * data. The entry point must not allocate, start threads or touch hardware: the runtime calls it just to
 * list what is installed (`haptel plugins`).
 *
 * Compiles as C11 and as C++20.
 */
#ifndef HAPTEL_ABI_H
#define HAPTEL_ABI_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define HAPTEL_ABI_MAJOR 1
#define HAPTEL_ABI_MINOR 2

/* Name of the single exported function: const haptel_descriptor* haptel_plugin_entry(void). */
#define HAPTEL_ENTRY_SYMBOL "haptel_plugin_entry"

#if defined(_WIN32)
#define HAPTEL_EXPORT __declspec(dllexport)
#else
#define HAPTEL_EXPORT __attribute__((visibility("default")))
#endif

/* Result of every ABI call. Errors are values: the cycle never unwinds. */
typedef enum haptel_status {
  HAPTEL_OK = 0,
  HAPTEL_E_CONFIG = 1,  /* bad parameter or configuration */
  HAPTEL_E_IO = 2,      /* device, socket, file or serial port error */
  HAPTEL_E_TIMEOUT = 3, /* no data within the allowed time */
  HAPTEL_E_STATE = 4,   /* call not allowed in the current lifecycle state */
  HAPTEL_E_FAULT = 5,   /* the robot reports a fault or protective stop */
  HAPTEL_E_INTERNAL = 6 /* a bug in the plug-in, e.g. an exception caught at the boundary */
} haptel_status;

typedef enum haptel_kind {
  HAPTEL_KIND_BACKEND = 1, /* a robot: real hardware or a simulation (backend_abi.h) */
  HAPTEL_KIND_INPUT = 2,   /* the operator's hand: a tracker or a recording (input_abi.h) */
  HAPTEL_KIND_HAPTIC = 3   /* a haptic display: armbands, a virtual display (haptic_abi.h) */
} haptel_kind;

typedef enum haptel_log_level {
  HAPTEL_LOG_DEBUG = 0,
  HAPTEL_LOG_INFO = 1,
  HAPTEL_LOG_WARN = 2,
  HAPTEL_LOG_ERROR = 3
} haptel_log_level;

/* Services the runtime offers a plug-in. Valid from create() until destroy() returns. */
typedef struct haptel_host {
  uint32_t struct_size;
  void* ctx;
  /* Thread-safe and real-time safe (the message is copied into a ring); plug-ins never print directly. */
  void (*log)(void* ctx, int32_t level, const char* plugin_name, const char* message);
  /* The runtime's clock in ns: simulated time in --fast runs, monotonic wall time in --realtime runs. */
  int64_t (*now_ns)(void* ctx);
  /* Absolute paths resolved by the runtime from the trial config; "" when the config has none. */
  const char* urdf_path;  /* robot model */
  const char* scene_path; /* scene description (a YAML file in assets/scenes) */
  const char* out_dir;    /* the trial's output directory ("" when the run writes none) */
  uint64_t seed;          /* the trial's random seed: same seed, same run */
  int32_t realtime;       /* 1 when paced to the wall clock (a human in the loop), 0 in --fast */
  /* Where a plug-in resolves a relative path from its parameters, in this order (as the runtime does
   * for the config's own paths): the trial config's folder, then the asset folder. */
  const char* config_dir;
  const char* asset_dir;
  /* ABI 1.2: hands one camera frame to the view channels (the live view's and the recording's /camera).
   * rgb8: width x height pixels, 3 bytes each (R, G, B), row 0 at the top, rows `stride` bytes apart;
   * t_ns: the runtime time the frame shows (now_ns() clock). Thread-safe, may be called from any
   * plug-in thread, never blocks: the host copies the frame or drops it (it keeps only the latest).
   * Called with rgb8 NULL it announces the stream: a plug-in that will publish frames calls it so once
   * from configure(), before activate(), so the host advertises the channel; frames of a stream never
   * announced are dropped. A no-op when nothing shows or records the view. NULL on hosts before 1.2. */
  void (*publish_image)(void* ctx, const char* plugin_name, const char* frame_id, int64_t t_ns, uint32_t width,
                        uint32_t height, uint32_t stride, const uint8_t* rgb8);
} haptel_host;

/* Parameter schema: each plug-in declares its parameters so the runtime validates a config block
 * before create() and `haptel plugins --describe NAME` documents it. */
typedef enum haptel_param_type {
  HAPTEL_PARAM_BOOL = 0,   /* "true" / "false" */
  HAPTEL_PARAM_INT = 1,    /* decimal integer */
  HAPTEL_PARAM_NUMBER = 2, /* floating point, in the unit given */
  HAPTEL_PARAM_STRING = 3,
  HAPTEL_PARAM_NUMBER_LIST = 4 /* comma-separated numbers, e.g. "13.2,13.2,13.2,9.3,9.3,9.3" */
} haptel_param_type;

typedef struct haptel_param_spec {
  const char* key;
  int32_t type;              /* haptel_param_type */
  const char* unit;          /* SI unit ("m", "rad/s", "N", "") */
  const char* default_value; /* NULL: the parameter is required */
  const char* doc;           /* one line */
} haptel_param_spec;

/* A validated parameter, as text in the canonical form of its type. create() receives every declared
 * parameter, the defaults filled in. */
typedef struct haptel_param_value {
  const char* key;
  const char* value;
} haptel_param_value;

/* Signature shared by every kind's factory. On failure it writes a one-line reason into err (always
 * NUL-terminated, at most err_len bytes) and leaves *out_instance NULL. */
typedef haptel_status (*haptel_create_fn)(const haptel_host* host, const haptel_param_value* params, uint32_t n_params,
                                          void** out_instance, char* err, uint32_t err_len);

typedef struct haptel_descriptor {
  /* Fixed prefix: never reordered, so any runtime can read it before trusting the rest. */
  uint32_t struct_size;
  uint16_t abi_major;
  uint16_t abi_minor;
  /* ABI 1.0 */
  int32_t kind;            /* haptel_kind */
  const char* name;        /* the name configs use: "bullet", "fake", "recorded_poses", ... */
  const char* version;     /* the plug-in's own semantic version */
  const char* sdk_version; /* haptel SDK the plug-in was built with */
  const char* build_info;  /* compiler and flags, shown by `haptel plugins` */
  /* Layout check: sizeof each ABI struct as the plug-in was compiled (0 where the kind does not use it). */
  uint32_t sizeof_robot_state;
  uint32_t sizeof_robot_command;
  uint32_t sizeof_hand_sample;
  uint32_t sizeof_haptic_site;
  const haptel_param_spec* params;
  uint32_t n_params;
  const void* vtable; /* haptel_backend_vtable, haptel_input_vtable or haptel_haptic_vtable, by kind */
} haptel_descriptor;

typedef const haptel_descriptor* (*haptel_entry_fn)(void);

#ifdef __cplusplus
}
#endif

#endif /* HAPTEL_ABI_H */
