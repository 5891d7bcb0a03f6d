// HAPTIC plug-in "armband_serial": the paper's two vibrotactile armbands (Sec. II-A), each on its own
// serial port (RN-42 Bluetooth SPP -> /dev/rfcommN, or a USB-serial adapter). Division of labour:
// the runtime's haptic lane decides WHEN a site gets a frame (every period_ns, and at once on a
// silent -> active transition) and calls write(); this plug-in turns the intensities into the bytes of
// wire_format.h and hands them to one writer thread per port, so write() never blocks.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "haptel/sdk/plugin.hpp"
#include "motor_packet.hpp"
#include "port_writer.hpp"
#include "serial_port.hpp"

namespace haptel::armband {
namespace {

constexpr double kMinPeriodS = 0.01;
// Below the firmware's 500 ms no-packet timeout, with margin for Bluetooth latency.
constexpr double kMaxPeriodS = 0.4;

constexpr haptel_param_spec kParams[] = {
    {"forearm_port", HAPTEL_PARAM_STRING, "", "",
     "serial device of the forearm armband (hand/wrist contacts), e.g. /dev/rfcomm0; empty: none"},
    {"upper_arm_port", HAPTEL_PARAM_STRING, "", "",
     "serial device of the upper-arm armband (arm contacts), e.g. /dev/rfcomm1; empty: none"},
    {"baud", HAPTEL_PARAM_INT, "1/s", "115200", "UART speed, 8N1 (RN-42 factory setting: 115200)"},
    {"format", HAPTEL_PARAM_STRING, "", "framed",
     "paper (4 motor bytes, as in the paper) or framed (0xA5, seq, 4 motor bytes, CRC-8/SMBUS)"},
    {"period_s", HAPTEL_PARAM_NUMBER, "s", "0.2", "send period of each armband, 0.01 to 0.4 (paper: 0.2)"},
    {"reconnect_max_s", HAPTEL_PARAM_NUMBER, "s", "2",
     "longest wait between attempts to reopen a lost port (backoff starts at 0.05 s)"},
};

struct SiteSpec {
  const char* name;
  const char* port_key;
};
constexpr SiteSpec kSites[] = {{"forearm", "forearm_port"}, {"upper_arm", "upper_arm_port"}};

class ArmbandSerial final : public sdk::HapticDevice {
 public:
  ArmbandSerial(const sdk::Host& host, const sdk::Params& p) {
    const double period_s = p.number("period_s");
    if (!std::isfinite(period_s) || period_s < kMinPeriodS || period_s > kMaxPeriodS)
      throw sdk::ConfigError("period_s: expected a number of seconds in [0.01, 0.4], got " + p.string("period_s"));
    const int64_t baud = p.integer("baud");
    if (baud <= 0 || baud > 4000000 || !termios_speed(static_cast<uint32_t>(baud)))
      throw sdk::ConfigError(
          "baud: expected a standard rate (9600, 19200, 38400, 57600, 115200, 230400, "
          "460800, 921600, ...), got " +
          p.string("baud"));
    const auto format = parse_wire_format(p.string("format"));
    if (!format) throw sdk::ConfigError("format: expected 'paper' or 'framed', got '" + p.string("format") + "'");
    const double reconnect_max_s = p.number("reconnect_max_s");
    if (!std::isfinite(reconnect_max_s) || reconnect_max_s < 0.01 || reconnect_max_s > 60)
      throw sdk::ConfigError("reconnect_max_s: expected seconds in [0.01, 60], got " + p.string("reconnect_max_s"));

    const auto period = std::chrono::nanoseconds(std::llround(period_s * 1e9));
    for (const auto& s : kSites) {
      const std::string path = p.string(s.port_key);
      if (path.empty()) continue;
      PortConfig c;
      c.site = s.name;
      c.path = path;
      c.baud = static_cast<uint32_t>(baud);
      c.format = *format;
      c.reconnect_max = std::chrono::nanoseconds(std::llround(reconnect_max_s * 1e9));
      c.reconnect_min = std::min(c.reconnect_min, c.reconnect_max);
      ports_.push_back(std::make_unique<PortWriter>(std::move(c), host));
      haptel_haptic_site site{};
      site.struct_size = sizeof site;
      std::snprintf(site.name, sizeof site.name, "%s", s.name);
      site.n_actuators = HAPTEL_ARMBAND_N_MOTORS;
      site.period_ns = period.count();
      sites_.push_back(site);
    }
    if (ports_.empty())
      throw sdk::ConfigError("forearm_port, upper_arm_port: expected at least one serial device path, both are empty");
  }

  ~ArmbandSerial() override { stop(); }

  static std::span<const haptel_param_spec> params() { return kParams; }

  std::vector<haptel_haptic_site> sites() const override { return sites_; }

  haptel_status start() override {
    for (auto& port : ports_) port->start();
    running_.store(true, std::memory_order_release);
    return HAPTEL_OK;
  }

  // All-zero packet to every armband first, then the threads end (bounded by the flush timeout).
  void stop() noexcept override {
    running_.store(false, std::memory_order_release);
    for (auto& port : ports_) port->request_close();
    for (auto& port : ports_) port->join();
  }

  haptel_status write(uint32_t site_index, int64_t /*t_ns*/, std::span<const double> intensity) override {
    if (site_index >= ports_.size()) return fail(HAPTEL_E_CONFIG, "write: site index out of range");
    if (intensity.size() != HAPTEL_ARMBAND_N_MOTORS) return fail(HAPTEL_E_CONFIG, "write: expected 4 intensities");
    if (!running_.load(std::memory_order_acquire)) return fail(HAPTEL_E_STATE, "write: not started, or stopped");
    MotorBytes motors{};
    for (std::size_t i = 0; i < motors.size(); ++i) motors[i] = intensity_to_byte(intensity[i]);
    if (!ports_[site_index]->post(motors)) return fail(HAPTEL_E_STATE, "write: stopped");
    return HAPTEL_OK;
  }

 private:
  std::vector<std::unique_ptr<PortWriter>> ports_;  // index == site index
  std::vector<haptel_haptic_site> sites_;
  std::atomic<bool> running_{false};
};

}  // namespace
}  // namespace haptel::armband

HAPTEL_EXPORT_HAPTIC(haptel::armband::ArmbandSerial, "armband_serial", "1.0.0")
