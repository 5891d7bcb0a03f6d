#include "ur_modes.hpp"

#include "haptel/backend_abi.h"

namespace haptel::ur_rtde {

const char* robot_mode_name(int32_t m) {
  switch (m) {
    case -1:
      return "no controller";
    case 0:
      return "disconnected";
    case 1:
      return "confirm safety";
    case 2:
      return "booting";
    case 3:
      return "power off";
    case 4:
      return "power on";
    case 5:
      return "idle";
    case 6:
      return "backdrive";
    case 7:
      return "running";
    case 8:
      return "updating firmware";
    default:
      return "unknown";
  }
}

const char* safety_mode_name(int32_t m) {
  switch (m) {
    case 1:
      return "normal";
    case 2:
      return "reduced";
    case 3:
      return "protective stop";
    case 4:
      return "recovery";
    case 5:
      return "safeguard stop";
    case 6:
      return "system emergency stop";
    case 7:
      return "robot emergency stop";
    case 8:
      return "violation";
    case 9:
      return "fault";
    case 10:
      return "validate joint id";
    case 11:
      return "undefined safety mode";
    case 12:
      return "automatic mode safeguard stop";
    case 13:
      return "system three-position enabling stop";
    case 14:
      return "teach pendant three-position enabling stop";
    case 15:
      return "IMMI emergency stop";
    case 16:
      return "IMMI safeguard stop";
    case 17:
      return "PROFIsafe waiting for parameters";
    case 18:
      return "PROFIsafe automatic mode safeguard stop";
    case 19:
      return "PROFIsafe safeguard stop";
    case 20:
      return "PROFIsafe emergency stop";
    case 22:
      return "safety API safeguard stop";
    default:
      return "unknown";
  }
}

const char* runtime_state_name(uint32_t s) {
  switch (s) {
    case 0:
      return "stopping";
    case 1:
      return "stopped";
    case 2:
      return "playing";
    case 3:
      return "pausing";
    case 4:
      return "paused";
    case 5:
      return "resuming";
    default:
      return "unknown";
  }
}

int32_t haptel_safety_mode(int32_t m) {
  switch (m) {
    case 1:
    case 2:
      return HAPTEL_SAFETY_NORMAL;
    case 3:
    case 5:
    case 12:
    case 13:
    case 14:
    case 16:
    case 18:
    case 19:
    case 22:
      return HAPTEL_SAFETY_PROTECTIVE_STOP;
    case 6:
    case 7:
    case 15:
    case 20:
      return HAPTEL_SAFETY_EMERGENCY_STOP;
    default:
      return HAPTEL_SAFETY_FAULT;
  }
}

}  // namespace haptel::ur_rtde
