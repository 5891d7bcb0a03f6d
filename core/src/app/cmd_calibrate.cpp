// haptel calibrate [CONFIG] [--out FILE] [--seconds S] [--set key.path=value ...]: identifies the
// estimator's joint model (K_tau, Eq. 12's L, viscous b) on the config's backend by a contact-free
// swinging motion and writes it as a config fragment for `haptel run --calibration FILE`. Thin: the work
// is in core/src/calib.
#include <fstream>
#include <iostream>

#include "calib/calibrate_trial.hpp"
#include "commands.hpp"
#include "config/values.hpp"
#include "loop/runtime.hpp"
#include "plugin/instances.hpp"

namespace {

struct CalibrateArgs {
  std::string config;
  std::string out = "calibration.yaml";
  std::vector<std::string> sets;
  std::vector<double> home, amplitude;
  std::string excitation = "sines";
  double max_accel = 0.0, max_velocity = 0.0, base_hz = 0.0, max_se = 0.0, filter_hz = 0.0;  // 0: the defaults
  haptel::calib::CalibrationOptions options;
};

bool to_joints(const std::vector<double>& v, haptel::calib::Vector6& out) {
  if (v.empty()) return true;
  if (v.size() != 6) return false;
  for (int i = 0; i < 6; ++i) out[i] = v[static_cast<std::size_t>(i)];
  return true;
}

void add_calibrate(CLI::App& app) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Identify the estimator's K_tau, friction L and viscous b on the config's robot (a contact-free swinging "
      "motion; checked against the scene first) and write them for `haptel run --calibration FILE`");
  cmd->add_option("config", args->config,
                  "Trial config (YAML) naming the backend and scene; default: the default config");
  cmd->add_option("--out", args->out, "calibration file to write")->capture_default_str();
  cmd->add_option("--seconds", args->options.excitation.duration_s, "length of the swinging motion, s")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--home", args->home,
                  "pose the joints swing about, 6 values in rad (default: upper arm up, palm down)")
      ->delimiter(',');
  cmd->add_option("--amplitude", args->amplitude, "swing amplitude per joint, 6 values in rad")->delimiter(',');
  cmd->add_option("--clearance", args->options.clearance_m, "minimum planned distance of every link to the scene, m")
      ->capture_default_str();
  cmd->add_option("--excitation", args->excitation,
                  "sines: a sine per joint (K_tau of joints 2-4 from gravity's torque); fourier: a Fourier series per "
                  "joint chosen for the regressors' condition, every signal zero-phase filtered, the hand taken as the "
                  "payload the wrist sensor weighed, K_tau of every joint the inertial torques reveal (at least 240 s)")
      ->capture_default_str()
      ->check(CLI::IsMember({"sines", "fourier"}));
  cmd->add_option("--max-accel", args->max_accel, "fourier: per-joint acceleration bound, rad/s^2 (default 12)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-velocity", args->max_velocity, "fourier: per-joint velocity bound, rad/s (default 1.5)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--base-frequency", args->base_hz, "fourier: the series' base frequency, Hz (default 0.1)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-k-tau-se", args->max_se,
                  "keep the config's K_tau of a joint whose fitted K_tau has a larger relative standard error "
                  "(default 0.005 sines, 0.02 fourier)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--filter-hz", args->filter_hz,
                  "fourier: corner of the zero-phase low-pass applied to every signal before the fit, Hz (default 2)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--set", args->sets, "Override a config value: key.path=value (repeatable)");
  cmd->callback([args] {
    auto& o = args->options;
    if (!to_joints(args->home, o.excitation.home) || !to_joints(args->amplitude, o.excitation.amplitude))
      throw haptel::app::Exit(2, "calibrate: --home and --amplitude take 6 comma-separated values");
    if (args->excitation == "fourier") o = haptel::calib::dynamic_identification(o);
    if (args->max_accel > 0.0) o.fourier.max_accel = args->max_accel;
    if (args->max_velocity > 0.0) o.fourier.max_velocity = args->max_velocity;
    if (args->base_hz > 0.0) o.fourier.base_frequency_hz = args->base_hz;
    if (args->max_se > 0.0) o.fit.max_k_tau_se = args->max_se;
    if (args->filter_hz > 0.0) o.fit.signal_filter_hz = args->filter_hz;
    std::string backend;
    haptel::calib::CalibrationResult result;
    try {
      const std::string config = args->config.empty() ? haptel::loop::default_config_path() : args->config;
      result = haptel::calib::calibrate_trial_backend(config, args->sets, haptel::loop::asset_dir(), o, backend);
    } catch (const haptel::config::ConfigError& e) {
      throw haptel::app::Exit(2, std::string("calibrate: ") + e.what());
    } catch (const std::exception& e) {
      throw haptel::app::Exit(3, std::string("calibrate: ") + e.what());
    }
    const std::string text = haptel::calib::calibration_yaml(result, "backend '" + backend + "'");
    std::ofstream f(args->out);
    f << text;
    if (!f) throw haptel::app::Exit(3, "calibrate: cannot write " + args->out);
    std::cout << text;
    haptel::app::command_exit_code() = 0;
  });
}

}  // namespace

HAPTEL_CLI_COMMAND("calibrate", add_calibrate);
