/* Runs a trial through libhaptel_runtime.so: argv[1] = a good config, argv[2] = a bad one, argv[3] = out dir. */
#include <stdio.h>
#include <string.h>

#include "haptel/runtime.h"

int main(int argc, char** argv) {
  if (argc != 4) return 64;
  char err[1024];
  printf("%s\n", haptel_runtime_version());
  haptel_run_request req;
  memset(&req, 0, sizeof(req));
  req.struct_size = sizeof(req);
  req.config_path = argv[2];
  req.duration_s = 0.5;
  req.realtime = 0;
  int code = haptel_run(&req, err, sizeof(err));
  printf("bad config: %d %s\n", code, err);
  if (code != 2 || strstr(err, "unknown key") == NULL) return 1;
  req.config_path = argv[1];
  req.out_dir = argv[3];
  code = haptel_run(&req, err, sizeof(err));
  printf("good config: %d %s\n", code, err);
  return code == 0 ? 0 : 2;
}
