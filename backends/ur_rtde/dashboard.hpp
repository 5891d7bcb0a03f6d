// The UR dashboard server (TCP 29999): line-based text commands, answered one line each after a welcome
// line. The backend asks one thing of it: whether an e-Series robot is in Remote Control mode, without
// which the controller ignores a program sent to the script port.
#pragma once

#include <cstdint>
#include <string>

namespace haptel::ur_rtde {

// Sends one command (without its newline) and returns the reply line, trimmed. Throws net::NetError on a
// socket error or no reply within timeout_s.
std::string dashboard_query(const std::string& host, uint16_t port, const std::string& command, double timeout_s);

enum class RemoteControl { kOn, kOff, kUnknown };
// "true" / "false" as the e-Series answers `is in remote control`; anything else is unknown.
RemoteControl parse_remote_control(const std::string& reply);

}  // namespace haptel::ur_rtde
