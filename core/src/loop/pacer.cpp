#include "loop/pacer.hpp"

#include <thread>

namespace haptel::loop {

void Pacer::wait() {
  next_wake_ += period_;
  const auto now = std::chrono::steady_clock::now();
  if (now > next_wake_ + period_) {
    ++misses_;
    next_wake_ = now;
  }
  if (sleep_) std::this_thread::sleep_until(next_wake_);
}

}  // namespace haptel::loop
