// Runs a command line through the shell, as a user (or a cluster job) would, and returns its exit code
// and what it printed on stdout (add " 2>&1" to the line to capture stderr too). For the tests that run
// the real `haptel` executable.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace haptel_test {

struct CommandRun {
  int code = -1;  // the exit status; -1 when the command could not be started or did not exit normally
  std::string out;
};

inline CommandRun run_command(const std::string& command_line) {
  CommandRun r;
  FILE* pipe = ::popen(command_line.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  while (const std::size_t n = std::fread(buf.data(), 1, buf.size(), pipe)) r.out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace haptel_test
