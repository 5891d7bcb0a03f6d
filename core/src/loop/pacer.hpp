// Paces a --realtime loop to the control period. A loop that falls more than a period behind counts a
// deadline miss and starts over from now: catching up a backlog would burst commands at the robot.
// A backend on its own clock (the real robot blocks in read_state) is not slept for, only measured.
#pragma once

#include <chrono>
#include <cstdint>

namespace haptel::loop {

class Pacer {
 public:
  // sleep: wait out each period (a stepped simulation); else the backend paces and this only counts.
  Pacer(int64_t period_ns, bool sleep) : period_(period_ns), sleep_(sleep) {}
  void wait();
  uint64_t deadline_misses() const { return misses_; }

 private:
  std::chrono::nanoseconds period_;
  bool sleep_;
  std::chrono::steady_clock::time_point next_wake_ = std::chrono::steady_clock::now();
  uint64_t misses_ = 0;
};

}  // namespace haptel::loop
