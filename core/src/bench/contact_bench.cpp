// The contact benchmark's runner: episodes on worker threads, one simulation per episode driven through
// the real plug-in loader, every estimator configuration fed the same state stream, ground truth beside.
#include "bench/contact_bench.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <mutex>
#include <sstream>
#include <string_view>
#include <thread>

#include "calib/calibrate.hpp"
#include "calib/calibrate_trial.hpp"
#include "config/trial_config.hpp"
#include "log/machine.hpp"
#include "model/robot_model.hpp"
#include "plugin/host_services.hpp"
#include "plugin/instances.hpp"
#include "plugin/loader.hpp"
#include "stages/pipeline.hpp"
#include "stages/stage_config.hpp"
#include "truth/geometry_sources.hpp"
#include "truth/ground_truth.hpp"

namespace haptel::bench {

namespace fs = std::filesystem;

const std::vector<std::string>& estimator_names() {
  static const std::vector<std::string> names = {"static_paper_literal", "static", "momentum_observer",
                                                 "momentum_observer2"};
  return names;
}

std::pair<int, int> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash != std::string::npos) {
    auto whole_number = [](std::string_view v, int& out) {
      const auto r = std::from_chars(v.data(), v.data() + v.size(), out);
      return !v.empty() && r.ec == std::errc() && r.ptr == v.data() + v.size();
    };
    int k = 0, n = 0;
    const std::string_view all(text);
    if (whole_number(all.substr(0, slash), k) && whole_number(all.substr(slash + 1), n) && n >= 1 && k >= 1 && k <= n)
      return {k, n};
  }
  throw BenchError("--shard: expected K/N with 1 <= K <= N (e.g. 2/4), got '" + text + "'");
}

namespace {

using Clock = std::chrono::steady_clock;

// The pipeline configuration behind each estimator name.
config::Values estimator_values(const std::string& name) {
  config::Values v = stages::default_stage_values();
  if (name == "static_paper_literal") {
    v.set("estimation.estimator", "static");
    v.set("estimation.arm_wrench_map", "paper_literal");
  } else if (name == "static") {
    v.set("estimation.estimator", "static");
    v.set("estimation.arm_wrench_map", "consistent");
  } else if (name == "momentum_observer" || name == "momentum_observer2") {
    // Ours, beyond the paper: the observer, the force at the contact point located on the isolated
    // link's collision surface (not its end-effector equivalent, nor at the link's centre of mass as
    // contact_link puts it), and isolation thresholds at ~4x the calibrated joint model's residual RMS (about
    // 0.35 N·m on joints 1-3, 0.1 N·m on 4-6 once filtered) instead of the uncalibrated 2 / 0.5 N·m, and
    // Eq. 8 compensating the hand's inertia as well as its weight. Both observers share that arm chain,
    // so the two differ in the observer alone.
    v.set("estimation.estimator", name);
    if (name == "momentum_observer") {
      // The gain at 100 1/s (10 ms): with its pulse guard (estimation.observer_pulse_accel) sudden stops
      // no longer limit it; at 150 1/s the joint-state noise does (the velocity's noise reaches r through
      // p = M q̇ at K / (1 + K dt): one-sample spikes on joints 1-2, 0.24 false alarms/min in smooth motion).
      v.set("estimation.observer_gain", "100");
    } else {
      // The second-order observer (momentum_observer2.hpp) at 120 rad/s on every joint (its default): on
      // 1,000 episodes at 8 ms the widest bandwidth that stays within 0.1 false alarms / min (150 rad/s:
      // 0.24 / min, p95 24 ms instead of 32).
      v.set("estimation.observer2_bandwidth", "120,120,120,120,120,120");
    }
    v.set("estimation.arm_wrench_map", "contact_point");
    v.set("estimation.isolation_threshold", "1.5,1.5,1.5,0.4,0.4,0.4");
    v.set("estimation.hand_inertia", "true");
  } else {
    std::string list;
    for (const auto& n : estimator_names()) list += (list.empty() ? "" : ", ") + n;
    throw BenchError("--estimator: expected one of " + list + ", got '" + name + "'");
  }
  return v;
}

// The strongest motor(s) of a channel's motor values as a bit mask (ties: several bits); 0 all off.
unsigned strongest(const std::array<double, 4>& m) {
  double v = 0.0;
  for (double x : m) v = std::max(v, x);
  unsigned mask = 0;
  if (v > 0.0)
    for (int i = 0; i < 4; ++i)
      if (m[static_cast<std::size_t>(i)] == v) mask |= 1u << i;
  return mask;
}

// The motor a direction d_E calls for through the motor axes; -1 when the direction is within 60° of
// the tool axis (less than half of it in the armband's x-y plane): such a push calls for no motor in
// particular, and friction, not the normal, then decides which way the measured force leans.
int called_motor(const Eigen::Vector3d& d_E, const stages::MotorAxes& axes) {
  if (!(d_E.norm() > 0)) return -1;
  const Eigen::Vector3d d = d_E.normalized();
  if (std::hypot(d.x(), d.y()) < 0.5) return -1;
  int best = -1;
  double v = 0.0;
  for (int i = 0; i < 4; ++i) {
    const auto& a = axes[static_cast<std::size_t>(i)];
    const double x = a.sign * d[a.axis];
    if (x > v) {
      v = x;
      best = i;
    }
  }
  return best;
}

// |f| of a wrench, summed in the order the figures were always computed in.
double force_norm(const Vector6& w) { return std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]); }

// The host a benchmark's backend instance gets: plug-in messages are not printed (a thousand episodes
// would drown the terminal), no output folder, stepped as fast as it goes.
std::unique_ptr<plugin::HostServices> bench_host(const std::string& urdf, const std::string& scene, uint64_t seed) {
  plugin::HostSettings settings;
  settings.urdf_path = urdf;
  settings.scene_path = scene;
  settings.seed = seed;
  return std::make_unique<plugin::HostServices>(std::move(settings));
}

struct Shared {
  Shared(const ContactBenchOptions& o, const plugin::PluginInfo& b) : opt(o), backend(b) {}
  const ContactBenchOptions& opt;
  const plugin::PluginInfo& backend;
  std::vector<std::pair<std::string, std::string>> backend_kv;
  std::vector<std::string> estimators;
  std::vector<std::pair<std::string, std::string>> calibration;  // estimation.* overrides
  std::vector<int> indices;
  std::string urdf;
  std::string tmp_dir;
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  std::string error;
  std::vector<EpisodeResult> results;  // by position in `indices`
};

// The default stage values with the sweep's calibration: the model must carry the hand the pipelines
// are given (a dynamic calibration's identified payload).
config::Values calibrated_defaults(const Shared& s) {
  config::Values v = stages::default_stage_values();
  for (const auto& [key, value] : s.calibration) v.set(key, value);
  return v;
}

class Worker {
 public:
  explicit Worker(Shared& s)
      : s_(s),
        model_(stages::model_spec_from_config(calibrated_defaults(s), s.urdf)),
        table_(truth::scene_shapes_from_file("").front()),
        planner_(model_, truth::robot_shapes_from_urdf(s.urdf, model_.link_names()), table_, s.opt.planner) {
    for (const auto& name : s.estimators) {
      values_.push_back(estimator_values(name));
      for (const auto& [key, value] : s.calibration) values_.back().set(key, value);
      for (const auto& [key, value] : s.opt.estimator_overrides) values_.back().set(key, value);
    }
    haptic_ = stages::read_pipeline_config(values_.front()).haptic;
    // Hidden contacts exist only for an arm channel that isolation gates (the Eq. 13 maps render τ_k
    // whatever its size).
    for (const auto& v : values_) {
      const stages::StaticEstimatorConfig est = stages::read_pipeline_config(v).estimation;
      std::optional<IsolationThresholds> t;
      if (est.arm_wrench_map == stages::ArmWrenchMap::ContactPoint ||
          est.arm_wrench_map == stages::ArmWrenchMap::ContactLink) {
        t.emplace();
        for (int j = 0; j < 6; ++j) (*t)[static_cast<std::size_t>(j)] = static_cast<float>(est.isolation_threshold[j]);
      }
      thresholds_.push_back(t);
    }
    // The ground truth's defaults, but distances are only needed near contact here (the benchmark scores
    // contacts, not clearances): a small cutoff keeps the narrowphase out of contact-free cycles.
    truth_config_ = truth::read_truth_config(truth::default_truth_values());
    truth_config_.world.distance_cutoff = 0.02;
    robot_shapes_ = truth::robot_shapes_from_urdf(s.urdf, model_.link_names());
    // Per link: the joint that moves it (fixed links ride on their parent's joint), 1-based.
    const auto& links = model_.links();
    int joint = 0;
    for (const auto& l : links) {
      if (l.joint_index >= 0) joint = l.joint_index + 1;
      joint_of_link_.push_back(joint);
    }
  }

  void run() {
    for (;;) {
      const std::size_t i = s_.next.fetch_add(1);
      if (i >= s_.indices.size() || s_.failed.load()) return;
      try {
        s_.results[i] = episode(s_.indices[i]);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(s_.error_mutex);
        if (!s_.failed.exchange(true)) s_.error = "episode " + std::to_string(s_.indices[i]) + ": " + e.what();
        return;
      }
      s_.done.fetch_add(1);
    }
  }

 private:
  // The planner checks its poses against the URDF's collision shapes; the simulated soft hand's fingers
  // reach beyond them, so a plan can start with a finger on an obstacle. The sensor's bias is taken at
  // the start and must be taken unloaded (Sec. III-B.1), so such an episode is drawn again (another plan
  // for the same index: shards and single runs still agree).
  struct StartsInContact {};
  static constexpr int kMaxRedraws = 20;

  EpisodeResult episode(int index) {
    for (int attempt = 0; attempt <= kMaxRedraws; ++attempt) {
      try {
        EpisodeResult r = run_plan(planner_.plan(s_.opt.seed, index, attempt));
        r.redraws = attempt;
        return r;
      } catch (const StartsInContact&) {
      }
    }
    throw BenchError("every plan drawn for this episode starts in contact in the simulation (" +
                     std::to_string(kMaxRedraws + 1) + " tried)");
  }

  EpisodeResult run_plan(const EpisodePlan& plan) {
    const int index = plan.index;
    const std::string scene_path = (fs::path(s_.tmp_dir) / ("episode_" + std::to_string(index) + ".yaml")).string();
    {
      std::ofstream f(scene_path);
      f << scene_yaml(plan, table_);
      if (!f) throw BenchError(scene_path + ": cannot write the episode's scene file");
    }
    struct RemoveFile {
      std::string path;
      ~RemoveFile() {
        std::error_code ec;
        fs::remove(path, ec);
      }
    } remove_scene{scene_path};

    truth::GroundTruth truth(model_, robot_shapes_, truth::scene_shapes_from_file(scene_path), truth_config_);
    truth.set_forces_known(true);

    const auto host = bench_host(s_.urdf, scene_path, plan.backend_seed());
    plugin::ParamSet params(s_.backend_kv);
    plugin::BackendInstance backend(s_.backend, host->host(), params);
    haptel_backend_info info{};
    backend.configure(info);
    if (info.n_joints != 6)
      throw BenchError("backend '" + s_.opt.backend + "' reports " + std::to_string(info.n_joints) + " joints");
    if (!backend.has_true_contacts())
      throw BenchError("backend '" + s_.opt.backend + "' provides no true contacts (the benchmark needs a simulation)");
    backend.activate();
    const double dt = static_cast<double>(info.period_ns) * 1e-9;
    if (std::abs(dt - s_.opt.planner.period_s) > 1e-9)
      throw BenchError("backend control period " + std::to_string(dt) + " s differs from the planner's " +
                       std::to_string(s_.opt.planner.period_s) + " s");

    std::vector<std::unique_ptr<stages::Pipeline>> pipelines;
    for (const auto& v : values_) pipelines.push_back(stages::make_pipeline(v, model_));
    const auto n_cycles = static_cast<int>(std::llround(plan.duration_s / dt));
    std::vector<TruthCycle> truth_series;
    truth_series.reserve(static_cast<std::size_t>(n_cycles));
    std::vector<std::vector<EstimatorCycle>> est(pipelines.size());
    for (auto& e : est) e.reserve(static_cast<std::size_t>(n_cycles));

    haptel_hand_sample hand{};
    hand.struct_size = sizeof hand;
    hand.tracking_valid = 0;  // no operator: the pipelines hold, the plan drives the arm
    std::array<haptel_true_contact, 128> contacts{};
    stages::CycleResult result;
    bool stopped = false;
    std::string stop_detail;
    const bool tracing = index == s_.opt.trace_episode && !s_.opt.trace_path.empty();
    std::ostringstream trace;
    if (tracing) {
      trace << "t,scored,stop_window,touch_arm,touch_hand,f_arm,f_hand,arm_joint,motor_arm,motor_hand,geometry_agrees,"
               "n_contacts,tau_arm_max";
      for (int j = 1; j <= 6; ++j) trace << ",q" << j;
      for (int j = 1; j <= 6; ++j) trace << ",cmd_qd" << j;
      for (const auto& name : s_.estimators)
        for (const char* f : {"arm_on", "hand_on", "f_arm", "f_hand", "iso", "motors_arm", "motors_hand"})
          trace << "," << name << "_" << f;
      trace << "\n";
    }
    for (int k = 0; k < n_cycles; ++k) {
      haptel_robot_state state{};
      state.struct_size = sizeof state;
      const haptel_status rs = backend.read_state(state);
      if (rs != HAPTEL_OK)
        throw BenchError(std::string("backend read_state [") + plugin::status_name(rs) + "]: " + backend.last_error());
      const double t = static_cast<double>(state.t_ns) * 1e-9;  // end of the period just simulated
      if (state.safety_mode != HAPTEL_SAFETY_NORMAL) {
        stopped = true;
        stop_detail = state.safety_detail;
        break;
      }
      const uint32_t nc = backend.true_contacts(contacts.data(), static_cast<uint32_t>(contacts.size()));
      if (k == 0 && nc > 0) throw StartsInContact{};
      const Vector6 q = Eigen::Map<const Vector6>(state.q);
      truth.update(q, std::span<const haptel_true_contact>(contacts.data(), nc));
      truth_series.push_back(truth_cycle(plan, truth, contacts.data(), nc, q, t));

      for (std::size_t e = 0; e < pipelines.size(); ++e) {
        result = pipelines[e]->cycle(state, hand, dt);
        EstimatorCycle ec;
        ec.arm_on = result.haptics.upper_arm_active;
        ec.hand_on = result.haptics.forearm_active;
        ec.f_arm = static_cast<float>(force_norm(result.estimate.w_k_E));
        ec.f_hand = static_cast<float>(force_norm(result.estimate.w_w_E));
        ec.iso = result.estimate.isolation;
        ec.motors_arm = strongest(result.haptics.upper_arm);
        ec.motors_hand = strongest(result.haptics.forearm);
        est[e].push_back(ec);
      }

      haptel_robot_command cmd{};
      cmd.struct_size = sizeof cmd;
      cmd.mode = HAPTEL_CMD_JOINT_VELOCITY;
      cmd.t_ns = state.t_ns;
      const Vector6 qd = plan.velocity(t + 0.5 * dt);  // the period's mean, near enough
      for (int j = 0; j < 6; ++j) cmd.qd[j] = qd[j];
      cmd.g_r = 0.0;
      if (tracing) {
        const TruthCycle& tc = truth_series.back();
        trace << t << "," << tc.scored << "," << tc.stop_window << "," << tc.touch_arm << "," << tc.touch_hand << ","
              << tc.f_arm << "," << tc.f_hand << "," << tc.arm_joint << "," << tc.motor_arm << "," << tc.motor_hand
              << "," << tc.geometry_agrees << "," << nc << "," << tc.tau_arm_max();
        for (int j = 0; j < 6; ++j) trace << "," << q[j];
        for (int j = 0; j < 6; ++j) trace << "," << qd[j];
        for (const auto& e : est) {
          const EstimatorCycle& c = e.back();
          trace << "," << c.arm_on << "," << c.hand_on << "," << c.f_arm << "," << c.f_hand << "," << c.iso << ","
                << c.motors_arm << "," << c.motors_hand;
        }
        trace << "\n";
      }
      const haptel_status ws = backend.write_command(cmd);
      if (ws != HAPTEL_OK)
        throw BenchError(std::string("backend write_command [") + plugin::status_name(ws) +
                         "]: " + backend.last_error());
    }
    backend.stop();
    backend.deactivate();
    if (tracing) {
      std::ofstream f(s_.opt.trace_path);
      f << trace.str();
      if (!f) throw BenchError(s_.opt.trace_path + ": cannot write the trace");
    }

    EpisodeResult r = score_episode(index, kind_name(plan.kind), dt, truth_series, est, s_.opt.scoring, thresholds_);
    r.protective_stop = stopped;
    r.stop_detail = stop_detail;
    return r;
  }

  TruthCycle truth_cycle(const EpisodePlan& plan, const truth::GroundTruth& truth, const haptel_true_contact* contacts,
                         uint32_t n, const Vector6& q, double t) {
    const truth::TruthSample& s = truth.sample();
    TruthCycle c;
    c.scored = t > plan.warmup_s + 1e-9;
    for (double ts : plan.stop_times)
      if (t >= ts && t < ts + 0.5) c.stop_window = true;
    c.touch_arm = s.arm;
    c.touch_hand = s.hand;
    c.f_arm = static_cast<float>(s.f_arm_B.norm());
    c.f_hand = static_cast<float>(s.f_hand_B.norm());
    for (uint32_t i = 0; i < n; ++i) {
      if (std::strncmp(contacts[i].other, "scripted", HAPTEL_NAME_LEN) != 0) continue;
      const int link = truth.link_index(std::string_view(contacts[i].link, strnlen(contacts[i].link, HAPTEL_NAME_LEN)));
      if (link < 0) continue;
      const auto ch = truth.channel_of(link);
      if (ch == truth::Channel::Arm) c.scripted_arm = true;
      if (ch == truth::Channel::Hand) c.scripted_hand = true;
    }
    c.arm_joint = s.arm_link > 0 ? joint_of_link_[static_cast<std::size_t>(s.arm_link)] : 0;
    const Vector6 tau_arm = truth::true_arm_torque(truth, std::span<const haptel_true_contact>(contacts, n)).cwiseAbs();
    for (int j = 0; j < 6; ++j) c.tau_arm[static_cast<std::size_t>(j)] = static_cast<float>(tau_arm[j]);
    const double thr = s_.opt.scoring.threshold_N;
    if (c.f_arm >= thr || c.f_hand >= thr) {
      const Eigen::Matrix3d R_E_B = model_.pose(model::Frame::Tip, q).linear().transpose();
      // The true force through the map with no threshold: only which motor leads matters here.
      if (c.f_arm >= thr) {
        c.motor_arm = called_motor(R_E_B * s.n_arm_B, haptic_.upper_arm_axes);
        c.motor_force_arm = called_motor(R_E_B * s.f_arm_B, haptic_.upper_arm_axes);
        c.motors_force_arm =
            strongest(stages::map_channel(R_E_B * s.f_arm_B, 0.0, haptic_.scale, haptic_.upper_arm_axes).motors);
      }
      if (c.f_hand >= thr) {
        c.motor_hand = called_motor(R_E_B * s.n_hand_B, haptic_.forearm_axes);
        c.motor_force_hand = called_motor(R_E_B * s.f_hand_B, haptic_.forearm_axes);
        c.motors_force_hand =
            strongest(stages::map_channel(R_E_B * s.f_hand_B, 0.0, haptic_.scale, haptic_.forearm_axes).motors);
      }
    }
    c.geometry_agrees = !((c.f_arm >= thr && !s.geometric_arm && !c.scripted_arm) ||
                          (c.f_hand >= thr && !s.geometric_hand && !c.scripted_hand));
    return c;
  }

  Shared& s_;
  model::RobotModel model_;
  truth::SceneShape table_;
  EpisodePlanner planner_;
  std::vector<config::Values> values_;
  std::vector<std::optional<IsolationThresholds>> thresholds_;  // per estimator, for hidden contacts
  truth::TruthConfig truth_config_;
  std::vector<truth::RobotShape> robot_shapes_;
  stages::HapticMapConfig haptic_;
  std::vector<int> joint_of_link_;
};

// The shortest text that reads back as exactly x: settings compare exactly across shards, and stay
// readable (0.008, not 0.0080000000000000002).
std::string shortest(double x) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

std::string settings_text(const ContactBenchOptions& o, const std::vector<std::pair<std::string, std::string>>& kv) {
  std::ostringstream s;
  const PlannerSettings& p = o.planner;
  auto range = [](double lo, double hi) { return shortest(lo) + ".." + shortest(hi); };
  s << "planner: period " << shortest(p.period_s) << " episode " << shortest(p.episode_s) << " warmup "
    << shortest(p.warmup_s) << " v " << range(p.ee_speed_min, p.ee_speed_max) << " approach "
    << shortest(p.approach_speed_max) << " accel " << shortest(p.joint_accel_max) << "/" << shortest(p.servo_accel)
    << " stops " << shortest(p.sudden_stop_share) << " force " << range(p.force_min_N, p.force_max_N) << " duration "
    << range(p.force_duration_min_s, p.force_duration_max_s) << " shares " << shortest(p.share_scripted) << "/"
    << shortest(p.share_obstacle) << " depth " << range(p.depth_min_m, p.depth_max_m) << " hold "
    << range(p.hold_min_s, p.hold_max_s) << " torque " << shortest(p.torque_share) << " clearance "
    << shortest(p.clearance_m) << "; ";
  const ScoringSettings& c = o.scoring;
  s << "scoring: threshold " << shortest(c.threshold_N) << " strong " << shortest(c.strong_N) << " gap "
    << c.event_gap_cycles << " settle " << shortest(c.free_settle_s) << "; backend " << o.backend << ":";
  for (const auto& [k, v] : kv) s << " " << k << "=" << v;
  if (!o.estimator_overrides.empty()) s << "; estimators:";
  for (const auto& [k, v] : o.estimator_overrides) s << " " << k << "=" << v;
  return s.str();
}

void print_progress(std::ostream& out, std::size_t done, std::size_t total, double elapsed_s, bool final) {
  const int width = 30;
  const double frac = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  const int filled = static_cast<int>(frac * width);
  const double rate = elapsed_s > 0 ? static_cast<double>(done) / elapsed_s : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
  char line[160];
  std::snprintf(line, sizeof line, "\r[%-*s] %zu/%zu episodes  %.1f ep/s  %s %.0f s   ", width,
                std::string(static_cast<std::size_t>(filled), '#').c_str(), done, total, rate, final ? "took" : "ETA",
                final ? elapsed_s : eta);
  out << line << (final ? "\n" : "") << std::flush;
}

// The estimators' joint model for the sweep (ContactBenchOptions::calibration). "auto" runs the
// calibration routine on a backend instance with the sweep's parameters on the bare table (the episodes'
// obstacles are not needed to identify a joint model), seeded from the sweep's seed so every shard gets
// the same result.
std::vector<std::pair<std::string, std::string>> sweep_calibration(
    const ContactBenchOptions& o, const plugin::PluginInfo& info,
    const std::vector<std::pair<std::string, std::string>>& kv, std::string& source) {
  if (o.calibration == "nominal") {
    source = "nominal";
    return {};
  }
  const bool dynamic = o.calibration == "dynamic";
  if (o.calibration != "auto" && !dynamic) {
    source = "file " + o.calibration;
    std::vector<std::pair<std::string, std::string>> out;
    try {
      for (const auto& line : calib::calibration_overrides_from_file(o.calibration)) {
        const auto eq = line.find('=');
        out.emplace_back(line.substr(0, eq), line.substr(eq + 1));
      }
    } catch (const calib::CalibrationError& e) {
      throw BenchError(std::string("--calibration: ") + e.what());
    }
    return out;
  }
  const config::Values defaults = stages::default_stage_values();
  const model::RobotModel model(stages::model_spec_from_config(defaults, o.urdf_path));
  truth::GroundTruth truth(model, truth::robot_shapes_from_urdf(o.urdf_path, model.link_names()),
                           truth::scene_shapes_from_file(""), truth::read_truth_config(truth::default_truth_values()));
  const std::string bare_table;  // the default scene: the table alone
  const auto host = bench_host(o.urdf_path, bare_table, o.seed ^ 0x63616c6962ULL);  // "calib": no episode's seed
  plugin::ParamSet params(kv);
  plugin::BackendInstance backend(info, host->host(), params);
  haptel_backend_info binfo{};
  backend.configure(binfo);
  backend.activate();
  calib::CalibrationOptions copt;
  copt.fit.k_tau_nominal = stages::read_pipeline_config(defaults).estimation.k_tau;
  if (dynamic) copt = calib::dynamic_identification(copt);
  calib::CalibrationResult result;
  try {
    result = calib::calibrate(backend, static_cast<double>(binfo.period_ns) * 1e-9, model, truth, copt);
  } catch (const calib::CalibrationError& e) {
    throw BenchError("--calibration " + o.calibration + ": " + e.what());
  }
  backend.deactivate();
  std::ostringstream text;
  text << o.calibration << " (" << result.fit.samples << " samples, fit residual RMS";
  for (int j = 0; j < 6; ++j) text << (j ? "," : " ") << std::setprecision(3) << result.fit.residual_rms_Nm[j];
  text << " N·m, K_tau relative standard error";
  for (int j = 0; j < 6; ++j) text << (j ? "," : " ") << std::setprecision(2) << result.fit.k_tau_se[j];
  std::string kept;
  for (int j = 0; j < 6; ++j)
    if (!result.fit.k_tau_fitted[static_cast<std::size_t>(j)])
      kept += (kept.empty() ? "" : ",") + std::to_string(j + 1);
  text << (kept.empty() ? std::string() : "; K_tau of joint(s) " + kept + " kept nominal");
  // The dynamic identification also gives the estimators the hand the sensor weighed.
  if (dynamic)
    text << "; hand " << std::setprecision(4) << result.hand.mass_kg << " ± " << std::setprecision(2)
         << result.hand.mass_se_kg << " kg, CoG in E " << std::setprecision(3) << result.hand_cog_E.x() << ","
         << result.hand_cog_E.y() << "," << result.hand_cog_E.z() << " m";
  text << ")";
  source = text.str();
  auto values = calib::calibration_values(result.fit);
  if (dynamic)
    for (auto& hand : calib::payload_values(result)) values.push_back(std::move(hand));
  return values;
}

}  // namespace

ContactBenchRun run_contact_bench(const ContactBenchOptions& o) {
  const auto t_start = Clock::now();
  if (o.n < 1) throw BenchError("--n: expected at least 1 episode, got " + std::to_string(o.n));
  if (o.shard_n < 1 || o.shard_k < 1 || o.shard_k > o.shard_n)
    throw BenchError("--shard: expected K/N with 1 <= K <= N, got " + std::to_string(o.shard_k) + "/" +
                     std::to_string(o.shard_n));
  if (o.urdf_path.empty() || !fs::exists(o.urdf_path)) throw BenchError("robot model '" + o.urdf_path + "' not found");
  std::vector<std::string> estimators = o.estimators.empty() ? estimator_names() : o.estimators;
  for (const auto& e : estimators) {  // unknown names and bad overrides fail here, before any episode
    config::Values v = estimator_values(e);
    for (const auto& [key, value] : o.estimator_overrides) {
      if (!v.has(key)) throw BenchError("--set " + key + ": not a pipeline config key");
      v.set(key, value);
    }
    try {
      (void)stages::read_pipeline_config(v);
    } catch (const std::exception& ex) {
      throw BenchError(std::string("--set: ") + ex.what());
    }
  }
  for (std::size_t i = 0; i < estimators.size(); ++i)
    for (std::size_t j = i + 1; j < estimators.size(); ++j)
      if (estimators[i] == estimators[j]) throw BenchError("--estimator: '" + estimators[i] + "' given twice");

  plugin::Registry registry = o.plugin_path.empty() ? plugin::Registry() : plugin::Registry(o.plugin_path);
  const plugin::PluginInfo* info = nullptr;
  try {
    info = &registry.require(o.backend, HAPTEL_KIND_BACKEND);
  } catch (const std::runtime_error& e) {
    throw BenchError(std::string("backend plug-in: ") + e.what());
  }
  config::PluginBlock block;
  block.section = "backend";
  block.plugin = o.backend;
  for (const auto& [k, v] : o.backend_params) block.params.push_back({k, v, false, false, 0});
  std::vector<std::pair<std::string, std::string>> kv;
  try {
    kv = config::validate_plugin_params(
        "bench contacts", block,
        std::span<const haptel_param_spec>(info->descriptor->params, info->descriptor->n_params));
  } catch (const config::ConfigError& e) {
    throw BenchError(e.what());
  }

  std::string pattern = (fs::temp_directory_path() / "haptel-bench-contacts-XXXXXX").string();
  std::vector<char> tmpl(pattern.begin(), pattern.end());
  tmpl.push_back('\0');
  if (mkdtemp(tmpl.data()) == nullptr)
    throw BenchError("cannot create a temporary folder for the episodes' scene files");
  const std::string tmp_dir(tmpl.data());

  std::string calibration_source;
  const auto calibration = sweep_calibration(o, *info, kv, calibration_source);

  Shared shared(o, *info);
  shared.backend_kv = kv;
  shared.calibration = calibration;
  shared.estimators = estimators;
  shared.urdf = o.urdf_path;
  shared.tmp_dir = tmp_dir;
  for (int i = 0; i < o.n; ++i)
    if (i % o.shard_n == o.shard_k - 1) shared.indices.push_back(i);
  shared.results.resize(shared.indices.size());
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int threads = std::max(1, std::min<int>(o.threads > 0 ? o.threads : static_cast<int>(std::min(2u, hw)),
                                                static_cast<int>(shared.indices.size())));
  std::vector<std::thread> pool;
  std::vector<std::unique_ptr<Worker>> workers(static_cast<std::size_t>(threads));
  std::mutex init_mutex;
  std::string init_error;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      try {
        workers[static_cast<std::size_t>(t)] = std::make_unique<Worker>(shared);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(init_mutex);
        if (!shared.failed.exchange(true)) shared.error = e.what();
        return;
      }
      workers[static_cast<std::size_t>(t)]->run();
    });
  if (o.progress) {
    while (shared.done.load() < shared.indices.size() && !shared.failed.load()) {
      print_progress(*o.progress, shared.done.load(), shared.indices.size(),
                     std::chrono::duration<double>(Clock::now() - t_start).count(), false);
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  }
  for (auto& th : pool) th.join();
  std::error_code ec;
  fs::remove_all(tmp_dir, ec);
  if (shared.failed.load()) throw BenchError(shared.error);

  ContactBenchRun run;
  run.seed = o.seed;
  run.n = o.n;
  run.shards = std::to_string(o.shard_k) + "/" + std::to_string(o.shard_n);
  run.estimators = estimators;
  run.settings = settings_text(o, kv);
  run.calibration_source = calibration_source;
  run.calibration = calibration;
  run.episodes = std::move(shared.results);
  run.scoring = o.scoring;
  run.wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  run.machine = log::machine_text(log::this_machine());
  if (o.progress) print_progress(*o.progress, run.episodes.size(), run.episodes.size(), run.wall_s, true);
  return run;
}

}  // namespace haptel::bench
