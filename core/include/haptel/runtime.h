/*
 * The haptel runtime as a library (libhaptel_runtime.so), for programs that run trials themselves: a
 * study runner, a Python script through ctypes, a test rig. A small C API, so any language can call it.
 * Link with the CMake target haptel::runtime (find_package(haptel)).
 */
#ifndef HAPTEL_RUNTIME_H
#define HAPTEL_RUNTIME_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* "haptel <version> (plug-in ABI <major>.<minor>)" */
const char* haptel_runtime_version(void);

typedef struct haptel_run_request {
  uint32_t struct_size;         /* sizeof(haptel_run_request) */
  const char* config_path;      /* trial config (YAML); NULL or "" = the shipped default */
  const char* out_dir;          /* where log.csv and summary.json go; NULL or "" = no files */
  double duration_s;            /* <= 0: the config's run.duration_s */
  int32_t realtime;             /* -1: the config's run.mode, 0: fast, 1: realtime */
  const char* const* overrides; /* "key.path=value" strings, like --set; may be NULL */
  uint32_t n_overrides;
} haptel_run_request;

/* Runs one trial to its end. Returns the exit code haptel run would (0 ok, 2 bad configuration,
 * 3 runtime fault) and writes the reason of a non-zero code into err (NUL-terminated, at most err_len). */
int haptel_run(const haptel_run_request* request, char* err, size_t err_len);

/* Asks a running haptel_run (in another thread) to stop the robot and end cleanly, as SIGINT would. */
void haptel_request_stop(void);

#ifdef __cplusplus
}
#endif

#endif /* HAPTEL_RUNTIME_H */
