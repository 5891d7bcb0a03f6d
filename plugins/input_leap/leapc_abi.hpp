// The part of Ultraleap's LeapC C API haptel uses, declared here so the plug-in can dlopen libLeapC.so
// without its SDK installed at build time. Layouts follow LeapC.h (protocols.md §3.2): the whole header
// is under #pragma pack(1), enums are 4 bytes, sizes are for 64-bit pointers. The static_asserts pin
// every size and offset to the values read from the header, so a mistake here fails to compile.
#pragma once

#include <cstddef>
#include <cstdint>

namespace haptel::leapc {

using eLeapRS = int32_t;  // LeapC's result enum (4 bytes)
constexpr eLeapRS kSuccess = 0;
constexpr eLeapRS kTimeout = static_cast<eLeapRS>(0xE2010004u);
constexpr eLeapRS kNotAvailable = static_cast<eLeapRS>(0xE7010002u);
inline bool succeeded(eLeapRS rs) { return (static_cast<uint32_t>(rs) & 0x80000000u) == 0; }

enum EventType : int32_t {
  kEventNone = 0,
  kEventConnection = 1,
  kEventConnectionLost = 2,
  kEventDevice = 3,
  kEventDeviceFailure = 4,
  kEventPolicy = 5,
  kEventTracking = 0x100,
};

constexpr uint64_t kPolicyBackgroundFrames = 0x1;

#pragma pack(push, 1)
struct LEAP_VECTOR {
  float x, y, z;
};
struct LEAP_QUATERNION {
  float x, y, z, w;
};
struct LEAP_BONE {
  LEAP_VECTOR prev_joint;
  LEAP_VECTOR next_joint;
  float width;
  LEAP_QUATERNION rotation;
};
struct LEAP_DIGIT {
  int32_t finger_id;
  LEAP_BONE bones[4];  // metacarpal, proximal, intermediate, distal
  uint32_t is_extended;
};
struct LEAP_PALM {
  LEAP_VECTOR position;
  LEAP_VECTOR stabilized_position;
  LEAP_VECTOR velocity;
  LEAP_VECTOR normal;
  float width;
  LEAP_VECTOR direction;
  LEAP_QUATERNION orientation;
};
struct LEAP_HAND {
  uint32_t id;
  uint32_t flags;
  int32_t type;  // 0 left, 1 right
  float confidence;
  uint64_t visible_time;  // µs
  float pinch_distance;   // mm
  float grab_angle;       // rad
  float pinch_strength;
  float grab_strength;
  LEAP_PALM palm;
  LEAP_DIGIT digits[5];  // thumb, index, middle, ring, pinky
  LEAP_BONE arm;
};
struct LEAP_FRAME_HEADER {
  void* reserved;
  int64_t frame_id;
  int64_t timestamp;  // µs, LeapGetNow's clock
};
struct LEAP_TRACKING_EVENT {
  LEAP_FRAME_HEADER info;
  int64_t tracking_frame_id;
  uint32_t nHands;
  LEAP_HAND* pHands;
  float framerate;
};
struct LEAP_CONNECTION_MESSAGE {
  uint32_t size;
  int32_t type;         // EventType
  const void* pointer;  // the event; valid until the next poll
  uint32_t device_id;
};
#pragma pack(pop)

static_assert(sizeof(LEAP_VECTOR) == 12 && sizeof(LEAP_QUATERNION) == 16);
static_assert(sizeof(LEAP_BONE) == 44 && sizeof(LEAP_DIGIT) == 184 && sizeof(LEAP_PALM) == 80);
static_assert(sizeof(LEAP_HAND) == 1084 && offsetof(LEAP_HAND, palm) == 40 && offsetof(LEAP_HAND, digits) == 120 &&
              offsetof(LEAP_HAND, arm) == 1040);
static_assert(sizeof(LEAP_FRAME_HEADER) == 24);
static_assert(sizeof(LEAP_TRACKING_EVENT) == 48 && offsetof(LEAP_TRACKING_EVENT, pHands) == 36 &&
              offsetof(LEAP_TRACKING_EVENT, framerate) == 44);
static_assert(sizeof(LEAP_CONNECTION_MESSAGE) == 20 && offsetof(LEAP_CONNECTION_MESSAGE, pointer) == 8 &&
              offsetof(LEAP_CONNECTION_MESSAGE, device_id) == 16);

using LEAP_CONNECTION = void*;
extern "C" {
using LeapCreateConnection_fn = eLeapRS (*)(const void* config, LEAP_CONNECTION* out);
using LeapOpenConnection_fn = eLeapRS (*)(LEAP_CONNECTION);
using LeapPollConnection_fn = eLeapRS (*)(LEAP_CONNECTION, uint32_t timeout_ms, LEAP_CONNECTION_MESSAGE* out);
using LeapCloseConnection_fn = void (*)(LEAP_CONNECTION);
using LeapDestroyConnection_fn = void (*)(LEAP_CONNECTION);
using LeapGetNow_fn = int64_t (*)();
using LeapSetPolicyFlags_fn = eLeapRS (*)(LEAP_CONNECTION, uint64_t set, uint64_t clear);
}

}  // namespace haptel::leapc
