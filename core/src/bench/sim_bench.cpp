#include "bench/sim_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "log/log_row.hpp"
#include "log/machine.hpp"
#include "loop/runtime.hpp"
#include "model/robot_model.hpp"
#include "plugin/host_services.hpp"
#include "plugin/instances.hpp"
#include "plugin/loader.hpp"

namespace haptel::bench {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A scene by path, or by name as the scenes folder lists it ("soft_target_a" = scenes/soft_target_a.yaml).
std::string resolve(const std::string& path, const std::string& assets) {
  std::error_code ec;
  std::vector<fs::path> candidates{path};
  if (fs::path(path).extension().empty()) candidates.emplace_back(path + ".yaml");
  for (const fs::path& p : candidates) {
    if (fs::exists(p, ec)) return fs::absolute(p, ec).string();
    if (p.is_absolute()) continue;
    if (fs::exists(fs::path(assets) / p, ec)) return (fs::path(assets) / p).string();
    if (fs::exists(fs::path(assets) / "scenes" / p, ec)) return (fs::path(assets) / "scenes" / p).string();
  }
  throw std::runtime_error("scene '" + path + "' not found (looked in the working folder, " + assets + " and " +
                           assets + "/scenes)");
}

// A temporary folder for the camera's video (and the runtime's log), removed on exit.
struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("haptel-bench-sim-" + std::to_string(Clock::now().time_since_epoch().count()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// The scripted motion, the same for every run. With a target in the scene it is the paper's task done
// blind, over and over: from the start pose over the target, straight down to the grasp pose (through
// whatever is in the way: the hand pushes foam and bumps polystyrene), close, lift, open, back up.
// Without a target the hand travels a slow Lissajous path through the clutter. Palm down throughout;
// resolved-rate control through the core's robot model.
class Sweep {
 public:
  Sweep(const std::string& urdf, bool has_target, const Eigen::Vector3d& target_B)
      : model_([&] {
          model::ModelSpec spec;
          spec.urdf_path = urdf;
          return spec;
        }()),
        has_target_(has_target),
        target_B_(target_B) {}

  void command(double t, const haptel_robot_state& s, haptel_robot_command& c) {
    model::Vector6 q;
    for (int j = 0; j < 6; ++j) q[j] = s.q[j];
    const Eigen::Isometry3d T_B_E = model_.pose(model::Frame::Tip, q);
    if (!have_start_) {
      R_B_E0_ = T_B_E.linear();
      p0_ = T_B_E.translation();
      have_start_ = true;
    }
    double g_r = 0.0;
    const Eigen::Vector3d p_d = has_target_ ? task_path(t, g_r) : lissajous(t, g_r);
    model::Vector6 twist;
    const Eigen::Vector3d e = p_d - T_B_E.translation();
    twist.head<3>() =
        e.norm() > 0.05 ? Eigen::Vector3d(0.15 * e.normalized()) : Eigen::Vector3d(3.0 * e);  // ≤ 0.15 m/s
    const Eigen::AngleAxisd err(R_B_E0_ * T_B_E.linear().transpose());
    twist.tail<3>() = 2.0 * err.angle() * err.axis();
    const model::Vector6 qd = model_.jacobian(model::Frame::Tip, q).colPivHouseholderQr().solve(twist);
    c.mode = HAPTEL_CMD_JOINT_VELOCITY;
    for (int j = 0; j < 6; ++j) c.qd[j] = std::clamp(qd[j], -1.0, 1.0);
    c.g_r = g_r;
  }

 private:
  // One 12 s cycle: 0–3 s over the target, 3–6 s down, 6–7.5 s close, 7.5–9.5 s lift, 9.5–10.5 s open,
  // 10.5–12 s up again.
  Eigen::Vector3d task_path(double t, double& g_r) const {
    // Hand origin for the grasp, palm down with the ball under the palm (the soft hand's geometry).
    const Eigen::Vector3d grasp = target_B_ - R_B_E0_ * Eigen::Vector3d(0.0625, 0.0, 0.105);
    const Eigen::Vector3d above = grasp + Eigen::Vector3d(0, 0, 0.25), lifted = grasp + Eigen::Vector3d(0, 0, 0.15);
    const double u = std::fmod(t, 12.0);
    if (t < 3.0) return p0_ + (above - p0_) * (t / 3.0);
    if (u < 3.0) return above;
    if (u < 6.0) return above + (grasp - above) * ((u - 3.0) / 3.0);
    g_r = u < 10.5 ? 1.0 : 0.0;
    if (u < 7.5) return grasp;
    if (u < 10.5) return lifted;
    return lifted + (above - lifted) * std::min(1.0, (u - 10.5) / 1.5);
  }
  Eigen::Vector3d lissajous(double t, double& g_r) const {
    const Eigen::Vector3d centre(0.62, 0.0, 0.22);
    const double blend = std::min(1.0, t / 3.0);
    const Eigen::Vector3d path(centre.x() + 0.14 * std::sin(0.35 * t), centre.y() + 0.26 * std::sin(0.23 * t),
                               centre.z() + 0.07 * std::sin(0.5 * t));
    g_r = 0.5 + 0.5 * std::sin(0.6 * t);
    return (1.0 - blend) * p0_ + blend * path;
  }

  model::RobotModel model_;
  bool has_target_;
  Eigen::Vector3d target_B_;
  bool have_start_ = false;
  Eigen::Matrix3d R_B_E0_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p0_ = Eigen::Vector3d::Zero();
};

// A result whose backend figures start at zero: both modes add up the profiles of several worlds/trials.
SimBenchResult accumulating_result(const char* mode, const std::string& scene, const SimBenchOptions& o) {
  SimBenchResult r;
  r.mode = mode;
  r.scene = scene;
  r.camera = o.camera;
  r.physics_steps = 0;
  r.physics_s = r.camera_render_s = r.camera_video_s = r.backend_other_s = 0;
  r.camera_frames = 0;
  return r;
}

SimBenchResult backend_mode(const SimBenchOptions& o, const std::string& scene, const std::string& urdf) {
  SimBenchResult r = accumulating_result("backend", scene, o);
  const plugin::Registry registry;
  const plugin::PluginInfo& info = registry.require(o.backend, HAPTEL_KIND_BACKEND);
  std::vector<std::pair<std::string, std::string>> kv;
  bool has_camera = false;
  for (uint32_t i = 0; i < info.descriptor->n_params; ++i) {
    const haptel_param_spec& p = info.descriptor->params[i];
    std::string value = p.default_value ? p.default_value : "";
    if (std::string(p.key) == "camera") {
      value = o.camera ? "true" : "false";
      has_camera = true;
    }
    kv.emplace_back(p.key, value);
  }
  if (o.camera && !has_camera) throw std::runtime_error("backend '" + o.backend + "' has no 'camera' parameter");
  TempDir tmp;
  const std::string out_dir = o.camera ? tmp.path.string() : "";
  const plugin::ParamSet params(kv);
  double backend_s = 0;
  long long target_cycles = -1;
  std::vector<haptel_true_contact> contacts(64);
  for (auto& tc : contacts) tc.struct_size = sizeof tc;
  std::string stops;
  // Trials back to back, as an experiment runs them: a protective stop ends a trial and a fresh world
  // starts the next. Building a world is setup and not timed.
  while (target_cycles < 0 || r.cycles < target_cycles) {
    std::string profile;  // the backend's own timing, which it logs as "profile: ..." on deactivate
    plugin::HostSettings settings;
    settings.urdf_path = urdf;
    settings.scene_path = scene;
    settings.out_dir = out_dir;
    settings.seed = o.seed + static_cast<uint64_t>(r.trials);
    settings.on_message = [&profile](int32_t, const std::string&, const std::string& message) {
      if (message.rfind("profile:", 0) == 0) profile = message;
    };
    const plugin::HostServices host(std::move(settings));
    {
      plugin::BackendInstance backend(info, host.host(), params);
      haptel_backend_info binfo{};
      binfo.struct_size = sizeof binfo;
      backend.configure(binfo);
      backend.activate();
      const double dt = static_cast<double>(binfo.period_ns) * 1e-9;
      if (target_cycles < 0) target_cycles = std::max<long long>(1, std::llround(o.seconds / dt));
      haptel_robot_state s{};
      s.struct_size = sizeof s;
      haptel_robot_command c{};
      c.struct_size = sizeof c;
      haptel_task_state task{};
      task.struct_size = sizeof task;
      const bool has_task = backend.has_task() && backend.task_state(task) == HAPTEL_OK && task.has_task != 0;
      Sweep sweep(urdf, has_task, Eigen::Vector3d(task.object_p_B[0], task.object_p_B[1], task.object_p_B[2]));
      r.motion = has_task ? "reach-grasp-lift cycles on the target" : "Lissajous sweep through the clutter";
      ++r.trials;
      const auto t0 = Clock::now();
      for (long long k = 0; r.cycles < target_cycles; ++k) {
        const auto ta = Clock::now();
        if (backend.read_state(s) != HAPTEL_OK) throw std::runtime_error("read_state: " + backend.last_error());
        const bool touching = backend.has_true_contacts() &&
                              backend.true_contacts(contacts.data(), static_cast<uint32_t>(contacts.size())) > 0;
        backend_s += std::chrono::duration<double>(Clock::now() - ta).count();
        ++r.cycles;
        r.contact_cycles += touching ? 1 : 0;
        if (s.safety_mode != HAPTEL_SAFETY_NORMAL) {
          char line[160];
          std::snprintf(line, sizeof line, "%strial %d stopped at %.2f s (%s)", stops.empty() ? "" : "; ", r.trials,
                        static_cast<double>(k + 1) * dt, s.safety_detail);
          stops += line;
          break;
        }
        sweep.command(static_cast<double>(k) * dt, s, c);
        const auto tb = Clock::now();
        const haptel_status st = backend.write_command(c);
        backend_s += std::chrono::duration<double>(Clock::now() - tb).count();
        if (st != HAPTEL_OK) throw std::runtime_error("write_command: " + backend.last_error());
      }
      r.wall_s += std::chrono::duration<double>(Clock::now() - t0).count();
      r.seconds = static_cast<double>(r.cycles) * dt;
      backend.deactivate();  // the backend logs its profile here
    }
    SimBenchResult part;
    part.mode = r.mode;
    if (!profile.empty() && parse_backend_profile(profile, part)) {
      r.backend_profile = part.backend_profile;
      r.physics_steps += part.physics_steps;
      r.physics_s += part.physics_s;
      r.camera_render_s += part.camera_render_s;
      r.camera_video_s += part.camera_video_s;
      r.camera_frames += part.camera_frames;
      r.backend_other_s += part.backend_other_s;
    }
  }
  r.real_time_factor = r.wall_s > 0 ? r.seconds / r.wall_s : 0;
  r.outside_backend_s = r.wall_s - backend_s;
  r.outcome = stops.empty() ? "no protective stop" : stops;
  return r;
}

// The recording the runtime mode plays when no --config is given: a closed loop of the hand among the
// obstacles, released at both ends, looped, so one trial keeps moving with contacts for as long as it
// runs (assets/recordings/README.md). The default config's own recording ends after ~11 s with the ball
// lifted (the trial's success ends it): a rate measured over back-to-back short trials is mostly setup,
// not the steady state of a trial in the scene.
constexpr const char* kRuntimeRecording = "recordings/sweep_loop.csv";

SimBenchResult runtime_mode(const SimBenchOptions& o, const std::string& scene) {
  using Sec = std::chrono::duration<double>;
  SimBenchResult r = accumulating_result("runtime", scene, o);
  r.motion = o.config.empty() ? std::string(kRuntimeRecording) + " looped (the default config otherwise)"
                              : "the trial config's own input";
  double backend_wall = 0;
  // One trial covering the simulated time; should it still end early (success, a stop), the next one
  // starts, as an experiment would.
  while (r.seconds < o.seconds - 1e-9) {
    TempDir tmp;
    loop::RunOptions ro;
    ro.config_path = o.config.empty() ? loop::default_config_path() : o.config;
    ro.out_dir = tmp.path.string();
    ro.duration_s = o.seconds - r.seconds;
    ro.mode = "fast";
    ro.overrides = {"scene=" + scene, std::string("backend.camera=") + (o.camera ? "true" : "false"),
                    "run.seed=" + std::to_string(o.seed + static_cast<uint64_t>(r.trials))};
    if (o.config.empty()) {
      ro.overrides.push_back(std::string("input.file=") + kRuntimeRecording);
      ro.overrides.push_back("input.loop=true");
    }
    std::ostringstream progress;
    ro.progress = &progress;
    // The loop's own span: from the end of the first cycle to the end of the last (the observer runs
    // after each cycle's work). Setup (config, plug-ins, model, worlds) is what precedes the first cycle,
    // shutdown (closing the log, the video) what follows the last.
    Clock::time_point first{}, last{};
    long long contact_cycles = 0;
    ro.on_cycle = [&](const loop::CycleView& v) {
      last = Clock::now();
      if (v.cycle == 0) first = last;
      if (v.row[log::col::gt_arm] > 0 || v.row[log::col::gt_hand] > 0) ++contact_cycles;
    };
    log::TrialSummary summary;
    std::string error;
    const auto t_call = Clock::now();
    const int code = loop::run_trial(ro, summary, error);
    const auto t_done = Clock::now();
    if (code == loop::kExitUsage) throw std::runtime_error(error);
    if (!(summary.duration_s > 0)) throw std::runtime_error("the trial ran no time: " + summary.outcome + " " + error);
    ++r.trials;
    r.seconds += summary.duration_s;
    r.wall_s += Sec(t_done - t_call).count();  // everything: setup, the loop, shutdown
    r.cycles += static_cast<long long>(summary.cycles);
    r.contact_cycles += contact_cycles;
    // The first cycle's own work counts as setup (it is a few tens of us).
    r.setup_s += Sec(first - t_call).count();
    r.loop_s += Sec(last - first).count();
    r.shutdown_s += Sec(t_done - last).count();
    r.outcome += (r.outcome.empty() ? "" : "; ") + summary.outcome +
                 (summary.outcome_detail.empty() ? "" : " (" + summary.outcome_detail + ")");
    std::ifstream profile(tmp.path / "bullet_profile.txt");
    std::string line;
    SimBenchResult part;
    part.mode = "backend";  // just the backend's own numbers
    if (std::getline(profile, line) && parse_backend_profile(line, part)) {
      r.backend_profile = part.backend_profile;
      r.physics_steps += part.physics_steps;
      r.physics_s += part.physics_s;
      r.camera_render_s += part.camera_render_s;
      r.camera_video_s += part.camera_video_s;
      r.camera_frames += part.camera_frames;
      r.backend_other_s += part.backend_other_s;
      double simulated = 0, wall = 0;
      long long steps = 0;
      if (std::sscanf(line.c_str(), "profile: %lld physics steps, %lf s simulated in %lf s wall", &steps, &simulated,
                      &wall) == 3)
        backend_wall += wall;
    }
  }
  r.real_time_factor = r.wall_s > 0 ? r.seconds / r.wall_s : 0;
  r.steady_real_time_factor = r.loop_s > 0 ? r.seconds / r.loop_s : 0;
  r.outside_backend_s = r.wall_s - backend_wall;
  r.backend_s = backend_wall;
  // Per control cycle, the runtime's own work in the loop: estimators, ground truth, haptics, logging.
  r.runtime_us_per_cycle = r.cycles > 0 ? 1e6 * (r.loop_s - backend_wall) / static_cast<double>(r.cycles) : 0;
  return r;
}

}  // namespace

bool parse_backend_profile(const std::string& line, SimBenchResult& r) {
  long long steps = 0;
  double simulated = 0, wall = 0, physics = 0, per_step = 0, render = 0, video = 0, other = 0;
  int frames = 0;
  const int n = std::sscanf(
      line.c_str(),
      "profile: %lld physics steps, %lf s simulated in %lf s wall; physics %lf s (%lf us/step), camera render %lf s "
      "+ video %lf s (%d frames), bookkeeping %lf s",
      &steps, &simulated, &wall, &physics, &per_step, &render, &video, &frames, &other);
  if (n != 9) return false;
  r.backend_profile = line;
  r.physics_steps = steps;
  r.physics_s = physics;
  r.camera_render_s = render;
  r.camera_video_s = video;
  r.camera_frames = frames;
  r.backend_other_s = other;
  return true;
}

SimBenchResult run_sim_bench(const SimBenchOptions& o) {
  if (!(o.seconds > 0)) throw std::runtime_error("--seconds must be positive");
  const std::string assets = loop::asset_dir();
  const std::string scene = resolve(o.scene, assets);
  const std::string urdf = o.urdf.empty() ? assets + "/urdf/ur5.urdf" : o.urdf;
  return o.runtime ? runtime_mode(o, scene) : backend_mode(o, scene, urdf);
}

void print_sim_bench(const SimBenchResult& r, bool json, std::ostream& out) {
  char buf[2048];
  if (json) {
    auto esc = [](const std::string& s) {
      std::string e;
      for (char ch : s) {
        if (ch == '"' || ch == '\\') e += '\\';
        e += ch;
      }
      return e;
    };
    std::snprintf(
        buf, sizeof buf,
        "{\"mode\": \"%s\", \"scene\": \"%s\", \"camera\": %s, \"simulated_s\": %.3f, \"wall_s\": %.4f, "
        "\"real_time_factor\": %.2f, \"physics_steps\": %lld, \"physics_s\": %.4f, \"physics_us_per_step\": %.2f, "
        "\"camera_render_s\": %.4f, \"camera_video_s\": %.4f, \"camera_frames\": %d, \"backend_other_s\": %.4f, "
        "\"outside_backend_s\": %.4f, \"contact_cycles\": %lld, \"cycles\": %lld, \"trials\": %d, \"motion\": \"%s\", "
        "\"outcome\": \"%s\", "
        "\"setup_s\": %.4f, \"loop_s\": %.4f, \"shutdown_s\": %.4f, \"steady_real_time_factor\": %.2f, \"backend_s\": "
        "%.4f, "
        "\"runtime_us_per_cycle\": %.2f, \"machine\": ",
        r.mode.c_str(), esc(r.scene).c_str(), r.camera ? "true" : "false", r.seconds, r.wall_s, r.real_time_factor,
        r.physics_steps, r.physics_s,
        r.physics_steps > 0 ? 1e6 * r.physics_s / static_cast<double>(r.physics_steps) : 0.0, r.camera_render_s,
        r.camera_video_s, r.camera_frames, r.backend_other_s, r.outside_backend_s, r.contact_cycles, r.cycles, r.trials,
        r.motion.c_str(), esc(r.outcome).c_str(), r.setup_s, r.loop_s, r.shutdown_s, r.steady_real_time_factor,
        r.backend_s, r.runtime_us_per_cycle);
    out << buf << "\"" << esc(log::machine_text(log::this_machine())) << "\"}\n";
    return;
  }
  std::snprintf(buf, sizeof buf,
                "bench sim (%s): %s, camera %s\n  %.2f s simulated in %.3f s wall: real-time factor %.1fx\n",
                r.mode.c_str(), r.scene.c_str(), r.camera ? "on" : "off", r.seconds, r.wall_s, r.real_time_factor);
  out << buf;
  if (r.physics_steps > 0) {
    const double total = r.wall_s > 0 ? r.wall_s : 1;
    std::snprintf(
        buf, sizeof buf,
        "  where the time goes: physics %.3f s (%.0f %%, %.1f us per 1 ms step), camera render %.3f s (%.0f %%, %d "
        "frames), "
        "video %.3f s (%.0f %%), backend bookkeeping %.3f s (%.0f %%), outside the backend %.3f s (%.0f %%)\n",
        r.physics_s, 100 * r.physics_s / total, 1e6 * r.physics_s / static_cast<double>(r.physics_steps),
        r.camera_render_s, 100 * r.camera_render_s / total, r.camera_frames, r.camera_video_s,
        100 * r.camera_video_s / total, r.backend_other_s, 100 * r.backend_other_s / total, r.outside_backend_s,
        100 * r.outside_backend_s / total);
    out << buf;
  }
  if (r.mode == "backend")
    out << "  motion: " << r.motion << " in " << r.trials
        << " trial(s); cycles with a true contact: " << r.contact_cycles << " of " << r.cycles << "\n";
  else {
    std::snprintf(buf, sizeof buf,
                  "  runtime: setup %.3f s, loop %.3f s (steady state %.1fx: backend %.3f s, the runtime's own work "
                  "%.1f us per %lld control cycles), "
                  "shutdown %.3f s\n  %d trial(s), --fast, %s; cycles with a ground-truth contact: %lld of %lld\n",
                  r.setup_s, r.loop_s, r.steady_real_time_factor, r.backend_s, r.runtime_us_per_cycle, r.cycles,
                  r.shutdown_s, r.trials, r.motion.c_str(), r.contact_cycles, r.cycles);
    out << buf;
  }
  out << "  outcome: " << r.outcome << "\n  machine: " << log::machine_text(log::this_machine()) << "\n";
}

}  // namespace haptel::bench
