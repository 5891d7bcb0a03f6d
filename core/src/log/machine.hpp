// What a measurement ran on, for the benchmarks' reports: a speed figure means little without the
// machine (CPU model, logical cores, kernel).
#pragma once

#include <string>

namespace haptel::log {

struct Machine {
  std::string cpu;             // /proc/cpuinfo "model name" ("unknown" when unreadable); printable, no quotes
  unsigned logical_cores = 0;  // std::thread::hardware_concurrency()
  std::string os;              // uname: system and release
};

// Read once per process.
const Machine& this_machine();
// "AMD EPYC 7B13, 2 logical cores, Linux 6.1.0-18-amd64": the benchmarks' `machine` key and line.
std::string machine_text(const Machine& m);

}  // namespace haptel::log
