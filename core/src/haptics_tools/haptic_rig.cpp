#include "haptics_tools/haptic_rig.hpp"

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "config/trial_config.hpp"
#include "loop/runtime.hpp"
#include "plugin/host_services.hpp"
#include "plugin/instances.hpp"
#include "plugin/loader.hpp"
#include "stages/stage_config.hpp"

namespace haptel::haptics_tools {

struct PluginRig::Impl {
  std::unique_ptr<plugin::HostServices> host;  // before the devices, which use it until destroyed
  config::TrialConfig cfg;
  std::string out_dir;
  plugin::Registry registry;
  std::vector<std::unique_ptr<plugin::HapticInstance>> devices;
  struct Route {
    plugin::HapticInstance* device;
    uint32_t index;
  };
  std::vector<Route> routes;
  std::vector<SiteRef> sites;
};

std::unique_ptr<PluginRig> PluginRig::open(const RigOptions& options, std::ostream& log) {
  auto impl = std::make_unique<Impl>();
  impl->cfg =
      config::load_trial_config(options.config_path, options.overrides, loop::asset_dir(), stages::stage_schema());
  if (impl->cfg.haptics.empty())
    throw config::ConfigError(impl->cfg.file +
                              ": haptics: no haptic device configured (expected e.g. "
                              "haptics: [{plugin: armband_serial, forearm_port: /dev/rfcomm0, ...}])");
  if (!options.out_dir.empty()) {
    std::filesystem::create_directories(options.out_dir);
    impl->out_dir = std::filesystem::absolute(options.out_dir).string();
  }
  plugin::HostSettings settings;
  settings.urdf_path = impl->cfg.urdf_path;
  settings.scene_path = impl->cfg.scene_path;
  settings.out_dir = impl->out_dir;
  settings.seed = static_cast<uint64_t>(impl->cfg.values.integer("run.seed"));
  settings.realtime = true;  // a person feels these frames: wall-clock pacing
  settings.wall_clock = true;
  settings.print_to = &log;
  impl->host = std::make_unique<plugin::HostServices>(std::move(settings));

  for (const auto& block : impl->cfg.haptics) {
    auto resolved = plugin::resolve_plugin(impl->registry, impl->cfg.file, block, HAPTEL_KIND_HAPTIC);
    impl->devices.push_back(
        std::make_unique<plugin::HapticInstance>(*resolved.info, impl->host->host(), resolved.params));
  }
  for (auto& d : impl->devices) {
    d->start();
    const auto sites = d->sites();
    for (uint32_t i = 0; i < sites.size(); ++i) {
      impl->routes.push_back({d.get(), i});
      impl->sites.push_back({sites[i].name, sites[i].n_actuators, sites[i].period_ns});
    }
  }
  if (impl->sites.empty()) throw std::runtime_error(impl->cfg.file + ": the haptic devices offer no site");
  return std::unique_ptr<PluginRig>(new PluginRig(std::move(impl)));
}

PluginRig::PluginRig(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

PluginRig::~PluginRig() {
  for (std::size_t s = 0; s < impl_->sites.size(); ++s) {
    try {
      write(s, Motors{});
    } catch (...) {
      // stop() below zeroes the device anyway
    }
  }
  for (auto& d : impl_->devices) d->stop();
}

const std::vector<SiteRef>& PluginRig::sites() const { return impl_->sites; }

void PluginRig::write(std::size_t site, const Motors& intensity) {
  const auto& route = impl_->routes.at(site);
  std::array<double, 16> frame{};
  const uint32_t n = std::min<uint32_t>(impl_->sites[site].n_actuators, static_cast<uint32_t>(frame.size()));
  for (uint32_t i = 0; i < n && i < intensity.size(); ++i) frame[i] = intensity[i];
  const haptel_status st = route.device->write(route.index, now_ns(), frame.data(), n);
  if (st != HAPTEL_OK)
    throw std::runtime_error("haptic plug-in '" + route.device->info().name() + "' refused a frame for site '" +
                             impl_->sites[site].name + "': " + plugin::status_name(st) + ": " +
                             route.device->last_error());
}

int64_t PluginRig::now_ns() const { return impl_->host->now(); }

void PluginRig::sleep_until_ns(int64_t t_ns) {
  std::this_thread::sleep_until(impl_->host->start_time() + std::chrono::nanoseconds(t_ns));
}

std::atomic<bool>& cancel_requested() {
  static std::atomic<bool> flag{false};
  return flag;
}

namespace {
extern "C" void on_cancel_signal(int) { cancel_requested().store(true); }
}  // namespace

void install_cancel_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_cancel_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a prompt waiting for an answer returns and the session ends
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

void hold(HapticOutput& out, const std::vector<Motors>& values, double duration_s) {
  const auto& sites = out.sites();
  const int64_t t0 = out.now_ns();
  const int64_t end = t0 + static_cast<int64_t>(duration_s * 1e9);
  std::vector<int64_t> next(sites.size(), t0);
  for (bool first = true;; first = false) {
    if (cancel_requested().load()) throw Cancelled();
    const int64_t now = out.now_ns();
    if (!first && now >= end) return;
    for (std::size_t s = 0; s < sites.size(); ++s) {
      if (now < next[s]) continue;
      out.write(s, s < values.size() ? values[s] : Motors{});
      // Never faster than 10 ms, whatever a device reports.
      next[s] = now + std::max<int64_t>(sites[s].period_ns, 10'000'000);
    }
    int64_t wake = end;
    for (int64_t t : next) wake = std::min(wake, t);
    out.sleep_until_ns(wake);
  }
}

}  // namespace haptel::haptics_tools
