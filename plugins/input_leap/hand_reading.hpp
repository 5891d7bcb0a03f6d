// The rules that turn one Leap frame into what the operator is doing: which hand drives, whether it is
// tracked well enough to move the robot, and whether the clutch is engaged. Shared by the live plug-in
// and by recorded Leap frames, so a recording plays exactly as it would have live.
#pragma once

#include "leap_frame.hpp"
#include "leap_to_runtime.hpp"

namespace haptel::leap {

enum class ClutchSource {
  Key,    // the runtime's terminal (space key, the paper's clutch); the Leap reports clutch = 0
  Pinch,  // engaged while pinchStrength > pinch_threshold
};
// "key" | "pinch"; throws std::invalid_argument otherwise.
ClutchSource parse_clutch_source(std::string_view text);

struct ReadingRules {
  HandChoice hand = HandChoice::Right;
  double min_confidence = 0.2;  // hands below this are not trusted: tracking_valid = 0
  ClutchSource clutch = ClutchSource::Key;
  double pinch_threshold = 0.8;
};

struct HandReading {
  bool tracking = false;     // a hand of the chosen kind, confident, with a well-defined frame H
  HandInL pose;              // valid when tracking
  bool clutch = false;       // only ever true when tracking
  const char* why_not = "";  // static text saying why tracking is false
};

HandReading read_hand(const LeapFrame& frame, const ReadingRules& rules);

}  // namespace haptel::leap
