// The haptic devices of a trial config, without the robot: what `haptel haptics test` and
// `haptel haptics discrimination` drive. Devices are loaded exactly as `haptel run` loads them (the
// plug-in registry, the config's haptics[...] blocks, the same parameter validation), started, and
// stopped again (all-zero frames) when the rig goes.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <ostream>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace haptel::haptics_tools {

// One armband (a haptic site) of one device.
struct SiteRef {
  std::string name;          // "forearm", "upper_arm"
  uint32_t n_actuators = 0;  // motors, at most 4 are used by the tools
  int64_t period_ns = 0;     // how often the site wants a frame
};

using Motors = std::array<double, 4>;  // intensities in [0, 1]

// What the tools need from the devices; PluginRig is the real one, tests may add others.
class HapticOutput {
 public:
  virtual ~HapticOutput() = default;
  virtual const std::vector<SiteRef>& sites() const = 0;
  // Sends one frame to a site now. Throws std::runtime_error with the plug-in's message on failure.
  virtual void write(std::size_t site, const Motors& intensity) = 0;
  virtual int64_t now_ns() const = 0;  // monotonic
  virtual void sleep_until_ns(int64_t t_ns) = 0;
};

struct RigOptions {
  std::string config_path;
  std::vector<std::string> overrides;  // --set key.path=value, as for `haptel run`
  std::string out_dir;                 // handed to the plug-ins (the virtual armband writes haptics.csv); "" none
};

class PluginRig final : public HapticOutput {
 public:
  // Throws config::ConfigError (bad config), std::runtime_error (plug-in missing or failing).
  // Plug-in log lines go to `log`.
  static std::unique_ptr<PluginRig> open(const RigOptions& options, std::ostream& log);
  ~PluginRig() override;  // every site to zero, then every device stopped

  const std::vector<SiteRef>& sites() const override;
  void write(std::size_t site, const Motors& intensity) override;
  int64_t now_ns() const override;
  void sleep_until_ns(int64_t t_ns) override;

  struct Impl;

 private:
  explicit PluginRig(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Set by SIGINT/SIGTERM once install_cancel_handlers() ran: hold() then throws Cancelled, so the rig's
// destructor still switches every motor off (a killed process would leave them to the firmware timeout).
std::atomic<bool>& cancel_requested();
void install_cancel_handlers();
struct Cancelled : std::runtime_error {
  Cancelled() : std::runtime_error("interrupted") {}
};

// Holds `values[site]` on every site for `duration_s`: a frame at once, then one per site period (the
// armband firmware switches off after 500 ms without frames, so a long pulse must be refreshed).
void hold(HapticOutput& out, const std::vector<Motors>& values, double duration_s);

}  // namespace haptel::haptics_tools
