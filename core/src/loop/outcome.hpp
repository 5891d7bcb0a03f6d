// How a trial ended: summary.json's "outcome" (a public contract: scripts and `haptel study` read it).
#pragma once

#include <optional>
#include <string>

#include "log/summary.hpp"

namespace haptel::loop {

enum class Outcome {
  Completed,       // ran its whole duration; the backend has no task
  Timeout,         // ran its whole duration without completing the task
  Success,         // the task was completed (run.success_height_m held for run.success_hold_s)
  ProtectiveStop,  // the safety monitor or the robot stopped the arm
  Fault,           // a plug-in error, a non-finite value, the ground truth failing
  Interrupted,     // a signal or a stop request
};

inline const char* outcome_name(Outcome o) {
  switch (o) {
    case Outcome::Completed:
      return "completed";
    case Outcome::Timeout:
      return "timeout";
    case Outcome::Success:
      return "success";
    case Outcome::ProtectiveStop:
      return "protective_stop";
    case Outcome::Fault:
      return "fault";
    case Outcome::Interrupted:
      return "interrupted";
  }
  return "fault";
}

// A loop that ends early says why.
struct Ending {
  Outcome outcome = Outcome::Fault;
  std::string detail;
  int exit_code = 0;
  bool cycle_counts = false;  // the ending cycle ran to its end (success) and counts in summary.cycles
  std::optional<log::SafetyEvent> safety_event = std::nullopt;
};

}  // namespace haptel::loop
