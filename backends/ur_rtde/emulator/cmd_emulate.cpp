// haptel emulate ur5 [--scene SCENE] [--version 3.15|5.11] [--host 127.0.0.1] [--*-port N] [--hand]: the
// Bullet simulation of the UR5 behind the servers of its controller (RTDE, primary/secondary interfaces,
// dashboard), of its wrist sensor's Net F/T box (RDT/UDP, /netftapi2.xml) and, with --hand, of the
// SoftHand's board on a pseudo-terminal, for rehearsing a real-robot config without the robot. Compiled into the
// `haptel` executable from this folder (the composition is at the executable's level: core itself knows no backend);
// the Bullet backend is loaded as a plug-in.
#include <pthread.h>
#include <signal.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "loop/runtime.hpp"
#include "netft_emulator.hpp"
#include "rtde_emulator.hpp"
#include "simulated_ur5.hpp"

namespace fs = std::filesystem;

namespace {

struct EmulateArgs {
  std::string robot, scene = "scenes/soft_target_a.yaml", version = "3.15", host = "127.0.0.1";
  uint16_t rtde_port = 30004, primary_port = 30001, secondary_port = 30002, dashboard_port = 29999;
  uint16_t ft_port = 49152, ft_http_port = 80;
  bool hand = false;
};

// As a config's paths resolve: as given (relative to the working directory), else in the shipped assets.
std::string find_asset(const std::string& path, const std::string& asset_dir) {
  if (fs::exists(path)) return fs::absolute(path).string();
  for (const fs::path& candidate : {fs::path(asset_dir) / path, fs::path(asset_dir) / "scenes" / path})
    if (fs::exists(candidate)) return candidate.string();
  throw haptel::app::Exit(2, "--scene " + path + ": no such file (looked in . and " + asset_dir + ")");
}

void set_controller(const std::string& version, haptel::ur_rtde::emulator::RtdeEmulatorOptions& o) {
  if (version == "3.15") {
    o.major = 3, o.minor = 15, o.bugfix = 7, o.build = 106331;  // CB3: 125 Hz
  } else if (version == "5.11") {
    o.major = 5, o.minor = 11, o.bugfix = 1, o.build = 108318;  // e-Series: 500 Hz
  } else {
    throw haptel::app::Exit(2, "--version: expected 3.15 (CB3) or 5.11 (e-Series), got '" + version + "'");
  }
}

void print_ports(const EmulateArgs& a, const haptel::ur_rtde::emulator::RtdeEmulator& robot,
                 const haptel::ur_rtde::emulator::NetftEmulator& box, const std::string& scene,
                 const std::string& plugin, const haptel::softhand::SoftHandEmulator* hand) {
  const std::string h = a.host;
  std::printf("haptel emulate ur5: PolyScope %s (%s, %.0f Hz), scene %s, Bullet %s\n", a.version.c_str(),
              a.version == "3.15" ? "CB3" : "e-Series", 1.0 / robot.step_s(), scene.c_str(), plugin.c_str());
  std::printf("  rtde %s:%u\n  primary %s:%u\n  secondary %s:%u\n  dashboard %s:%u\n", h.c_str(), robot.rtde_port(),
              h.c_str(), robot.primary_port(), h.c_str(), robot.script_port(), h.c_str(), robot.dashboard_port());
  std::printf("  netft_rdt %s:%u/udp\n  netft_http %s:%u\n", h.c_str(), box.udp_port(), h.c_str(), box.http_port());
  if (hand != nullptr) std::printf("  softhand %s\n", hand->port().c_str());
  std::printf("ready; Ctrl-C stops\n");
  std::fflush(stdout);
}

void emulate(const EmulateArgs& a) {
  namespace em = haptel::ur_rtde::emulator;
  // Signals are taken by sigwait below: blocked before any thread starts, so every thread inherits it.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  em::RtdeEmulatorOptions ro;
  set_controller(a.version, ro);
  const std::string assets = haptel::loop::asset_dir();
  em::SimulatedUr5Options so;
  so.asset_dir = assets;
  so.urdf_path = (fs::path(assets) / "urdf" / "ur5.urdf").string();
  so.scene_path = find_asset(a.scene, assets);
  so.period_s = em::RtdeEmulator::step_s_for(ro.major);  // the arm steps with the controller
  std::unique_ptr<em::SimulatedUr5> arm;
  std::unique_ptr<em::NetftEmulator> box;
  std::unique_ptr<em::RtdeEmulator> robot;
  std::unique_ptr<haptel::softhand::SoftHandEmulator> hand;
  try {
    arm = std::make_unique<em::SimulatedUr5>(so);
    em::NetftEmulatorOptions no;
    no.bind_host = a.host;
    no.udp_port = a.ft_port;
    no.http_port = a.ft_http_port;
    box = std::make_unique<em::NetftEmulator>(no);
    arm->feed_sensor(box.get());
    if (a.hand) {
      const haptel::softhand::SoftHandEmulatorOptions ho;
      hand = std::make_unique<haptel::softhand::SoftHandEmulator>(ho);
      arm->follow_hand(hand.get(), ho.position_limit);
    }
    ro.bind_host = a.host;
    ro.rtde_port = a.rtde_port;
    ro.primary_port = a.primary_port;
    ro.secondary_port = a.secondary_port;
    ro.dashboard_port = a.dashboard_port;
    ro.q0 = arm->q0();
    ro.plant = [raw = arm.get()](const std::array<double, 6>& qd, em::PlantSample& out) { raw->step(qd, out); };
    robot = std::make_unique<em::RtdeEmulator>(ro);
  } catch (const haptel::app::Exit&) {
    throw;
  } catch (const std::exception& e) {
    throw haptel::app::Exit(3, std::string("emulate: ") + e.what());
  }
  print_ports(a, *robot, *box, so.scene_path, arm->plugin_path(), hand.get());
  int signal = 0;
  sigwait(&stop_signals, &signal);
  std::fprintf(stderr, "haptel emulate: %s, stopping\n", signal == SIGINT ? "SIGINT" : "SIGTERM");
  robot.reset();  // the controller stops ticking before the arm and the box go
  box.reset();
  arm.reset();
  hand.reset();
}

void add_emulate(CLI::App& app) {
  auto a = std::make_shared<EmulateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "emulate", "Run a simulated robot behind its real network interfaces (rehearse a real-robot config without it)");
  cmd->add_option("robot", a->robot, "what to emulate: ur5 (UR5 controller + ATI Net F/T, Bullet simulation)")
      ->required()
      ->check(CLI::IsMember({"ur5"}));
  cmd->add_option("--scene", a->scene, "scene file the simulation builds (default: the default trial's)");
  cmd->add_option("--version", a->version, "controller software: 3.15 (CB3, 125 Hz) or 5.11 (e-Series, 500 Hz)");
  cmd->add_option("--host", a->host, "IPv4 address the servers bind (default 127.0.0.1: this machine only)");
  cmd->add_option("--rtde-port", a->rtde_port, "RTDE (0: any free port, printed)");
  cmd->add_option("--primary-port", a->primary_port, "primary interface");
  cmd->add_option("--secondary-port", a->secondary_port, "secondary interface");
  cmd->add_option("--dashboard-port", a->dashboard_port, "dashboard server");
  cmd->add_option("--ft-port", a->ft_port, "Net F/T RDT (UDP)");
  cmd->add_option("--ft-http-port", a->ft_http_port, "Net F/T web server (/netftapi2.xml)");
  cmd->add_flag("--hand", a->hand,
                "also a SoftHand board on a pseudo-terminal (printed): the simulated fingers follow its set point");
  cmd->callback([a] { emulate(*a); });
}

}  // namespace

HAPTEL_CLI_COMMAND("emulate", add_emulate);
