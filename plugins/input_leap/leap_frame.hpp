// One Leap Motion tracking frame as the service's WebSocket JSON protocol v6 sends it, reduced to what
// haptel uses, still in the Leap DEVICE frame D (millimetres, right-handed, origin at the top centre of
// the device, +x along the long edge to the operator's right, +y up, +z towards the operator).
// The conversion to the runtime's frames L and H lives in leap_to_runtime.hpp, nowhere else.
//
// Wire facts (../shared/design/protocols.md §3.1): the service sends no bones array, so the index
// finger's distal bone is rebuilt from the pointable's dipPosition -> btipPosition joints, as leapjs
// does; left-hand `bases` are left-handed, which is why haptel never reads them.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace haptel::leap {

// A frame field that is missing or has the wrong type. `path` is a JSON path into the frame
// ("hands[0].palmNormal"), `what` says what was expected.
struct FrameError : std::runtime_error {
  std::string path;    // "" for the message as a whole
  std::string detail;  // what was expected
  FrameError(std::string p, std::string d)
      : std::runtime_error(p.empty() ? d : p + ": " + d), path(std::move(p)), detail(std::move(d)) {}
};

struct LeapHand {
  int64_t id = 0;
  bool is_right = false;
  double confidence = 1.0;      // 0..1; absent on the wire -> 1
  double pinch_strength = 0.0;  // 0..1; absent on the wire -> 0
  Eigen::Vector3d palm_position_D_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d palm_normal_D = Eigen::Vector3d::Zero();    // out of the palm; unit on the wire
  Eigen::Vector3d direction_D = Eigen::Vector3d::Zero();      // palm centre towards the fingers; unit
  bool has_index = false;                                     // a pointable of type 1 with this handId
  Eigen::Vector3d index_dip_D_mm = Eigen::Vector3d::Zero();   // distal bone: dip joint ...
  Eigen::Vector3d index_btip_D_mm = Eigen::Vector3d::Zero();  // ... to bone tip
};

struct LeapFrame {
  static constexpr int kMaxHands = 4;  // the service tracks at most two; extra hands are ignored
  int64_t id = 0;
  int64_t timestamp_us = 0;  // service clock, microseconds
  int n_hands = 0;
  std::array<LeapHand, kMaxHands> hands{};
};

// What one text message from the service is.
enum class MessageKind { Frame, Version, Event, Other };

struct ParsedMessage {
  MessageKind kind = MessageKind::Other;
  LeapFrame frame;              // kind == Frame
  int version = 0;              // kind == Version: the protocol version the service speaks
  std::string service_version;  // kind == Version: "2.3.1+33747" (may be empty)
};

// Parses one message. Throws FrameError for a frame with a missing or mistyped field we need, and
// std::invalid_argument("JSON syntax error at byte N: ...") for text that is not JSON. `byte` offsets
// are 1-based so that, for one message per line, they are the column.
ParsedMessage parse_message(std::string_view text);

// The frame as one line of v6 JSON with the keys parse_message reads (hands, and the index pointable
// with handId*10+1 ids as the bridge numbers them): how frames from LeapC are recorded, so the
// recorded_poses plug-in plays them like WebSocket frames.
std::string to_v6_json(const LeapFrame& frame);

enum class HandChoice { Right, Left, First };
// "right" | "left" | "first"; throws std::invalid_argument otherwise.
HandChoice parse_hand_choice(std::string_view text);

// The hand the operator drives with: the first hand of the chosen type (or the first hand at all), or
// nullptr when the frame has none.
const LeapHand* select_hand(const LeapFrame& frame, HandChoice choice);

}  // namespace haptel::leap
