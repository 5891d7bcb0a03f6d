#include "loop/runtime.hpp"

#include <array>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>
#include <unistd.h>

#include "config/trial_config.hpp"
#include "log/csv_log.hpp"
#include "loop/cycle_stats.hpp"
#include "loop/haptic_lane.hpp"
#include "loop/operator_view.hpp"
#include "loop/terminal_clutch.hpp"
#include "loop/truth_worker.hpp"
#include "model/robot_model.hpp"
#include "plugin/instances.hpp"
#include "plugin/loader.hpp"
#include "truth/ground_truth.hpp"  // logged beside the estimates, never fed to them
#include "stages/stage_config.hpp"

namespace haptel::loop {

namespace fs = std::filesystem;

std::atomic<bool>& stop_requested() {
  static std::atomic<bool> flag{false};
  return flag;
}

std::atomic<int>& stop_signal() {
  static std::atomic<int> signal_number{0};
  return signal_number;
}

namespace {
extern "C" void on_stop_signal(int signal_number) {
  stop_signal().store(signal_number);
  stop_requested().store(true);
}
}  // namespace

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::string asset_dir() {
  if (const char* env = std::getenv("HAPTEL_ASSET_DIR"); env && *env) return env;
  std::error_code ec;
  for (const auto& prefix : plugin::runtime_prefixes()) {
    if (fs::is_directory(prefix / "assets", ec)) return fs::canonical(prefix / "assets", ec).string();
    if (fs::is_directory(prefix / "share" / "haptel" / "assets", ec)) return (prefix / "share" / "haptel" / "assets").string();
  }
  return "assets";
}

std::string default_config_path() { return (fs::path(asset_dir()) / "configs" / "default.yaml").string(); }

namespace {

constexpr std::size_t kMaxTrueContacts = 128;  // backend contact points per cycle the ground truth takes
constexpr double kMaxDurationS = 1e6;           // ~11.6 days: longer is a typo, and runs forever in practice

// The host services handed to every plug-in. Messages go to stderr under a lock: plug-ins log rarely
// (connection changes, errors), never per cycle.
struct HostContext {
  std::atomic<int64_t> now_ns{0};
  std::mutex log_mutex;
  bool quiet = false;
};

extern "C" void host_log(void* ctx, int32_t level, const char* plugin, const char* message) {
  auto* host = static_cast<HostContext*>(ctx);
  if (host->quiet && level < HAPTEL_LOG_WARN) return;
  static const char* names[] = {"debug", "info", "warn", "error"};
  std::lock_guard<std::mutex> lock(host->log_mutex);
  std::fprintf(stderr, "[%s] %s: %s\n", names[level < 0 || level > 3 ? 3 : level], plugin ? plugin : "?",
               message ? message : "");
}

extern "C" int64_t host_now(void* ctx) { return static_cast<HostContext*>(ctx)->now_ns.load(std::memory_order_relaxed); }

bool all_finite(const haptel_robot_state& s) {
  for (uint32_t i = 0; i < s.n_joints; ++i)
    if (!std::isfinite(s.q[i]) || !std::isfinite(s.qd[i]) || !std::isfinite(s.current_A[i])) return false;
  for (double v : s.w_S)
    if (!std::isfinite(v)) return false;
  return true;
}

bool all_finite(const haptel_robot_command& c, uint32_t n) {
  for (uint32_t i = 0; i < n; ++i)
    if (!std::isfinite(c.qd[i])) return false;
  return std::isfinite(c.g_r);
}

haptel_robot_state make_state() {
  haptel_robot_state s{};
  s.struct_size = sizeof(s);
  return s;
}

double norm_of(const log::LogRow& row, int offset, int n) {
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += row[offset + i] * row[offset + i];
  return std::sqrt(sum);
}

// The links a camera on the wrist shows: the wrist sensor and everything beyond it.
std::vector<std::string> hand_links(const model::RobotModel& model) {
  std::vector<std::string> out;
  bool beyond = false;
  for (const auto& link : model.links()) {
    beyond = beyond || link.link == model.spec().sensor_link;
    if (beyond) out.push_back(link.link);
  }
  return out;
}

extern "C" void feel_frame(void* input, const haptel_haptic_frame& frame) {
  static_cast<plugin::InputInstance*>(input)->feel(frame);
}

log::PluginUse plugin_use(const char* role, const plugin::PluginInfo& info, const plugin::ParamSet& params) {
  const auto* d = info.descriptor;
  return {role, d->name, d->version, d->sdk_version ? d->sdk_version : "", d->build_info ? d->build_info : "",
          info.path, params.pairs()};
}

}  // namespace

int run_trial(const RunOptions& options, log::TrialSummary& summary, std::string& error) {
  using clock = std::chrono::steady_clock;
  const auto wall_start = clock::now();
  auto say = [&](const std::string& m) {
    if (options.progress) *options.progress << m << std::endl;
  };

  // ---- setup: every failure here is a configuration problem (exit 2) or a plug-in refusing (exit 2/3)
  config::TrialConfig cfg;
  const std::string assets = asset_dir();
  try {
    const std::string path = options.config_path.empty() ? default_config_path() : options.config_path;
    // The pipeline's keys, then the ground truth's (truth.*).
    std::vector<config::SchemaEntry> schema(stages::stage_schema().begin(), stages::stage_schema().end());
    schema.insert(schema.end(), truth::truth_schema().begin(), truth::truth_schema().end());
    cfg = config::load_trial_config(path, options.overrides, assets, schema);
  } catch (const config::ConfigError& e) {
    error = e.what();
    return kExitUsage;
  }
  const auto& values = cfg.values;
  const std::string mode = options.mode.value_or(values.string("run.mode"));
  if (mode != "fast" && mode != "realtime") {
    error = cfg.file + ": run.mode: expected fast or realtime, got '" + mode + "'";
    return kExitUsage;
  }
  const double duration_s = options.duration_s.value_or(values.number("run.duration_s"));
  if (!(duration_s > 0 && duration_s <= kMaxDurationS)) {  // NaN and inf fail too
    error = (options.duration_s ? std::string("--duration") : cfg.file + ": run.duration_s") +
            ": expected a duration in (0, " + std::to_string(static_cast<long long>(kMaxDurationS)) + "] s, got " +
            std::to_string(duration_s);
    return kExitUsage;
  }
  const std::string clutch_source = values.string("clutch.source");
  const std::string clutch_key = values.string("clutch.key");
  const std::string clutch_mode = values.string("clutch.key_mode");
  if (clutch_source != "auto" && clutch_source != "key" && clutch_source != "device") {
    error = cfg.file + ": clutch.source: expected auto, key or device, got '" + clutch_source + "'";
    return kExitUsage;
  }
  if (clutch_key.size() != 1 || (clutch_mode != "hold" && clutch_mode != "toggle")) {
    error = cfg.file + ": clutch.key / clutch.key_mode: expected one character and hold or toggle";
    return kExitUsage;
  }
  const bool key_clutch_wanted =
      clutch_source == "key" || (clutch_source == "auto" && mode == "realtime" && isatty(STDIN_FILENO));
  if (!options.out_dir.empty()) {
    std::error_code ec;
    fs::create_directories(options.out_dir, ec);
    if (ec) {
      error = "--out " + options.out_dir + ": cannot create the folder: " + ec.message();
      return kExitUsage;
    }
  }

  HostContext host_ctx;
  host_ctx.quiet = options.progress == nullptr;
  const std::string out_dir_abs = options.out_dir.empty() ? "" : fs::absolute(options.out_dir).string();
  haptel_host host{};
  host.struct_size = sizeof(host);
  host.ctx = &host_ctx;
  host.log = host_log;
  host.now_ns = host_now;
  host.urdf_path = cfg.urdf_path.c_str();
  host.scene_path = cfg.scene_path.c_str();
  host.out_dir = out_dir_abs.c_str();
  host.seed = static_cast<uint64_t>(values.integer("run.seed"));
  host.realtime = mode == "realtime" ? 1 : 0;
  const std::string config_dir = fs::absolute(cfg.file).parent_path().string();
  host.config_dir = config_dir.c_str();
  host.asset_dir = assets.c_str();

  plugin::Registry registry;
  std::unique_ptr<model::RobotModel> model;
  std::unique_ptr<stages::Pipeline> pipeline;
  std::unique_ptr<truth::GroundTruth> ground_truth;  // null when truth.enabled is false
  // Two log rows: the loop fills one while the ground-truth worker finishes the previous cycle's. Declared
  // before the worker, which may hold a pointer to one of them until it is destroyed.
  std::array<log::LogRow, 2> rows;
  std::unique_ptr<TruthWorker> truth_worker;
  std::unique_ptr<plugin::BackendInstance> backend;
  std::unique_ptr<log::CsvLog> csv;
  std::unique_ptr<plugin::InputInstance> input;
  std::vector<std::unique_ptr<plugin::HapticInstance>> haptics;
  haptel_backend_info info{};
  std::vector<HapticLane::Site> lane_sites;

  summary.config_file = cfg.file;
  summary.config_yaml = cfg.effective_yaml;
  for (const auto& [k, v] : values.all()) summary.config_values.emplace_back(k, v);
  summary.mode = mode;
  summary.seed = host.seed;

  try {
    auto backend_plugin = plugin::resolve_plugin(registry, cfg.file, cfg.backend, HAPTEL_KIND_BACKEND);
    auto input_plugin = plugin::resolve_plugin(registry, cfg.file, cfg.input, HAPTEL_KIND_INPUT);
    std::vector<plugin::ResolvedPlugin> haptic_plugins;
    for (const auto& block : cfg.haptics)
      haptic_plugins.push_back(plugin::resolve_plugin(registry, cfg.file, block, HAPTEL_KIND_HAPTIC));

    model = std::make_unique<model::RobotModel>(stages::model_spec_from_config(values, cfg.urdf_path));
    pipeline = std::make_unique<stages::Pipeline>(values, *model);
    // ---- ground truth: FCL contacts of the measured q against the scene file ----
    if (values.boolean("truth.enabled")) {
      try {
        ground_truth = std::make_unique<truth::GroundTruth>(*model, cfg.urdf_path, cfg.scene_path, values);
      } catch (const truth::TruthError& e) {
        throw config::ConfigError(cfg.file + ": ground truth: " + e.what());
      }
      // Started before the backend is configured, for the reason the log's writer thread is (below).
      truth_worker = std::make_unique<TruthWorker>(*ground_truth, kMaxTrueContacts);
    }

    backend = std::make_unique<plugin::BackendInstance>(*backend_plugin.info, &host, backend_plugin.params);
    summary.plugins.push_back(plugin_use("backend", *backend_plugin.info, backend_plugin.params));
    input = std::make_unique<plugin::InputInstance>(*input_plugin.info, &host, input_plugin.params);
    summary.plugins.push_back(plugin_use("input", *input_plugin.info, input_plugin.params));
    for (auto& hp : haptic_plugins) {
      haptics.push_back(std::make_unique<plugin::HapticInstance>(*hp.info, &host, hp.params));
      summary.plugins.push_back(plugin_use("haptic", *hp.info, hp.params));
    }
    // The log (and its writer thread) before the backend is configured: a backend may start loading a
    // heavy module on a thread of its own (the Bullet camera's OpenCV), and while that load holds the
    // dynamic loader's lock no thread can be created here.
    if (!options.out_dir.empty()) {
      try {
        csv = std::make_unique<log::CsvLog>((fs::path(options.out_dir) / "log.csv").string(),
                                            values.number("run.flush_period_s"));
      } catch (const std::exception& e) {
        error = e.what();
        return kExitUsage;
      }
    }
    backend->configure(info);
    if (ground_truth) ground_truth->set_forces_known(backend->has_true_contacts());  // the simulation knows the true forces
    if (info.n_joints != static_cast<uint32_t>(model::kJoints))
      throw plugin::PluginError(HAPTEL_E_CONFIG, "backend '" + backend->info().name() + "' has " +
                                                     std::to_string(info.n_joints) + " joints, the model " +
                                                     std::to_string(model::kJoints));
    input->start();
    for (auto& h : haptics) {
      h->start();
      const auto sites = h->sites();
      for (uint32_t i = 0; i < sites.size(); ++i) {
        HapticLane::Site site;
        site.device = h.get();
        site.index = i;
        site.name = sites[i].name;
        site.n_actuators = sites[i].n_actuators;
        site.period_ns = sites[i].period_ns > 0 ? sites[i].period_ns : info.period_ns;
        site.channel = channel_of_site(site.name);
        if (site.channel == Channel::None)
          say("warning: haptic site '" + site.name + "' of '" + h->info().name() +
              "' is neither forearm nor upper_arm; it gets no frames");
        lane_sites.push_back(std::move(site));
      }
    }
  } catch (const config::ConfigError& e) {
    error = e.what();
    return kExitUsage;
  } catch (const model::ModelError& e) {
    error = std::string("robot model: ") + e.what();
    return kExitUsage;
  } catch (const plugin::PluginError& e) {
    error = e.what();
    return e.status == HAPTEL_E_CONFIG ? kExitUsage : kExitFault;
  } catch (const std::exception& e) {
    error = e.what();
    return kExitFault;
  }

  HapticLane lane(std::move(lane_sites), values.string("haptic_map.hold") != "latest");
  // The operator wears the armbands: in a trial without feedback the frames still reach the displays
  // (and their logs) but not the operator.
  if (values.boolean("run.feedback_to_operator") && input->feels()) lane.set_listener(feel_frame, input.get());
  std::unique_ptr<OperatorViewBuilder> operator_view;
  if (input->sees()) operator_view = std::make_unique<OperatorViewBuilder>(hand_links(*model));
  const double period_s = static_cast<double>(info.period_ns) * 1e-9;
  const uint64_t planned_cycles = static_cast<uint64_t>(std::llround(duration_s / period_s));
  if (planned_cycles == 0) {
    backend->stop();
    error = "the trial (" + std::to_string(duration_s) + " s) is shorter than one control period (" +
            std::to_string(period_s) + " s): nothing would run";
    return kExitUsage;
  }
  const uint64_t max_cycles = std::min<uint64_t>(planned_cycles, options.max_cycles.value_or(planned_cycles));
  const int64_t log_every = std::max<long long>(1, values.integer("run.log_every"));
  const bool realtime = mode == "realtime";
  const double success_height = values.number("run.success_height_m");
  const double success_hold = values.number("run.success_hold_s");
  const bool stop_on_success = values.boolean("run.stop_on_success");
  summary.period_s = period_s;

  // Before activation: its reader thread must not be created while a backend module loads (see above).
  std::unique_ptr<TerminalClutch> key_clutch;
  if (key_clutch_wanted) {
    key_clutch = std::make_unique<TerminalClutch>(
        clutch_key[0], clutch_mode == "toggle" ? TerminalClutch::Mode::Toggle : TerminalClutch::Mode::Hold,
        values.number("clutch.release_s"));
    if (key_clutch->active())
      say(std::string("clutch: ") + (clutch_mode == "toggle" ? "press" : "hold") + " '" +
          (clutch_key == " " ? std::string("space") : clutch_key) + "' to move the robot");
    else
      say("clutch: stdin is not a terminal, using the input device's clutch");
  }

  // ---- activation
  try {
    backend->activate();
  } catch (const plugin::PluginError& e) {
    backend->stop();
    error = e.what();
    return kExitFault;
  }
  say("running " + cfg.file + " (" + mode + ", " + std::to_string(duration_s) + " s, period " +
      std::to_string(period_s * 1e3) + " ms)");

  haptel_robot_state state = make_state();
  haptel_hand_sample hand{};
  stages::CycleResult result;
  std::vector<haptel_true_contact> true_contacts(kMaxTrueContacts);  // the backend's, preallocated
  // A cycle whose log row waits for its ground truth: it is finished (logged, observed) once the next
  // read_state() has returned, or after the loop.
  struct Unfinished {
    uint64_t cycle = 0;
    double t_s = 0;
    haptel_robot_state state{};
    haptel_hand_sample hand{};
    stages::CycleResult result;
    log::LogRow* row = nullptr;
  } unfinished;
  CycleStats stats;
  haptel_task_state task{};
  const bool has_task = backend->has_task();
  double held_since = -1.0;
  double max_tau_k = 0, max_f_w = 0;
  double true_max_tau_k = 0, true_max_f_w = 0;  // from the simulation's true contact forces
  bool task_known = false;  // the backend reported a task at least once
  std::string outcome;     // set when the loop ends early; else "timeout" (task not done) or "completed"
  std::string detail;
  int exit_code = kExitOk;
  uint64_t cycle = 0;
  int64_t t0_ns = 0;
  auto next_wake = clock::now();
  uint64_t deadline_misses = 0;
  std::string truth_error;  // what the ground truth threw; the loop then stops the robot
  Eigen::Vector3d target_p_B = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());

  const auto finish_cycle = [&]() -> bool {
    if (unfinished.row == nullptr) return true;
    log::LogRow& done_row = *unfinished.row;
    unfinished.row = nullptr;
    bool truth_ok = true;
    if (truth_worker) {
      try {
        const TruthWorker::Maxima m = truth_worker->collect();
        true_max_f_w = std::max(true_max_f_w, m.f_w_norm);
        true_max_tau_k = std::max(true_max_tau_k, m.tau_k_norm);
      } catch (const std::exception& e) {
        truth_error = std::string("ground truth: ") + e.what();
        truth_ok = false;  // the row is still logged: the estimates and the command are valid
      }
    }
    if (csv && static_cast<int64_t>(unfinished.cycle) % log_every == 0) csv->push(done_row);
    if (options.on_cycle)
      options.on_cycle(CycleView{unfinished.cycle, unfinished.t_s, unfinished.state, unfinished.hand,
                                 unfinished.result, done_row});
    return truth_ok;
  };

  for (; cycle < max_cycles; ++cycle) {
    if (stop_requested().load()) {
      outcome = "interrupted";
      const int signal_number = stop_signal().load();
      // As a shell reports a program a signal ended (130 for SIGINT, 143 for SIGTERM); a stop asked
      // for through the embedding API is no signal and ends normally.
      if (signal_number > 0) exit_code = 128 + signal_number;
      detail = signal_number > 0 ? std::string("stopped by signal ") + std::to_string(signal_number) : "stopped on request";
      break;
    }
    state = make_state();
    const haptel_status rs = backend->read_state(state);
    const auto compute_start = clock::now();
    if (!finish_cycle()) {
      backend->stop();
      outcome = "fault";
      detail = truth_error;
      exit_code = kExitFault;
      break;
    }
    if (rs != HAPTEL_OK) {
      backend->stop();
      outcome = "fault";
      detail = std::string("backend read_state [") + plugin::status_name(rs) + "]: " + backend->last_error();
      exit_code = kExitFault;
      break;
    }
    if (cycle == 0) t0_ns = state.t_ns;
    const int64_t t_ns = info.clock == HAPTEL_CLOCK_STEPPED ? static_cast<int64_t>(cycle) * info.period_ns
                                                            : state.t_ns - t0_ns;
    const double t_s = static_cast<double>(t_ns) * 1e-9;
    host_ctx.now_ns.store(t_ns, std::memory_order_relaxed);
    if (!all_finite(state)) {
      backend->stop();
      outcome = "fault";
      detail = "non-finite value in the robot state";
      exit_code = kExitFault;
      summary.safety_events.push_back({t_s, stages::kSafetyNonFinite, detail});
      break;
    }
    if (state.safety_mode != HAPTEL_SAFETY_NORMAL) {
      backend->stop();
      outcome = state.safety_mode == HAPTEL_SAFETY_PROTECTIVE_STOP ? "protective_stop" : "fault";
      detail = std::string("robot reports ") + (state.safety_detail[0] ? state.safety_detail : "a safety stop");
      summary.safety_events.push_back({t_s, stages::kSafetyBackendStop, detail});
      if (outcome == "fault") exit_code = kExitFault;
      break;
    }

    hand = {};
    hand.struct_size = sizeof(hand);
    if (input->sample(t_ns, hand) != HAPTEL_OK) hand.tracking_valid = 0;  // the robot holds
    if (key_clutch && key_clutch->active()) hand.clutch = key_clutch->engaged() ? 1 : 0;
    if (cycle == 0) pipeline->start(state);
    log::LogRow& row = rows[cycle & 1];
    row.clear();
    result = {};
    pipeline->cycle(state, hand, period_s, result, row);
    // ---- ground truth: the backend's true contacts of this state, taken before the command ----
    const uint32_t n_true = (truth_worker || operator_view) && backend->has_true_contacts()
                                ? backend->true_contacts(true_contacts.data(), static_cast<uint32_t>(true_contacts.size()))
                                : 0;
    result.command.struct_size = sizeof(result.command);
    result.command.t_ns = t_ns;
    if (!all_finite(result.command, info.n_joints)) {
      result.command.mode = HAPTEL_CMD_STOP;
      result.stop = true;
      result.safety_code = stages::kSafetyNonFinite;
      std::snprintf(result.safety_detail, sizeof(result.safety_detail), "non-finite joint velocity command");
    }
    if (result.stop) result.command.mode = HAPTEL_CMD_STOP;

    lane.update(t_ns, result.haptics);
    const haptel_status ws = backend->write_command(result.command);
    if (operator_view)
      input->see(operator_view->build(t_ns, state, row, task_known ? &task : nullptr,
                                      std::span<const haptel_true_contact>(true_contacts.data(), n_true)));

    row[log::col::t] = t_s;
    row.put(log::col::fa_m, lane.last_sent(Channel::Forearm), 4);
    row.put(log::col::ua_m, lane.last_sent(Channel::UpperArm), 4);

    const double tau_k_norm = norm_of(row, log::col::tau_k, 6);
    const double f_w_norm = norm_of(row, log::col::ww, 3);
    if (std::isfinite(tau_k_norm)) max_tau_k = std::max(max_tau_k, tau_k_norm);
    if (std::isfinite(f_w_norm)) max_f_w = std::max(max_f_w, f_w_norm);

    // The row is complete but for the gt_* columns, which the worker fills while the loop goes on.
    if (truth_worker)
      truth_worker->post(Eigen::Map<const Eigen::Matrix<double, 6, 1>>(state.q),
                         std::span<const haptel_true_contact>(true_contacts.data(), n_true), target_p_B, row);
    unfinished.cycle = cycle;
    unfinished.t_s = t_s;
    unfinished.state = state;
    unfinished.hand = hand;
    unfinished.result = result;
    unfinished.row = &row;
    stats.add(std::chrono::duration<double, std::micro>(clock::now() - compute_start).count());

    if (ws != HAPTEL_OK) {
      backend->stop();
      outcome = "fault";
      detail = std::string("backend write_command [") + plugin::status_name(ws) + "]: " + backend->last_error();
      exit_code = kExitFault;
      break;
    }
    if (result.stop) {
      backend->stop();
      outcome = "protective_stop";
      detail = result.safety_detail;
      summary.safety_events.push_back({t_s, result.safety_code, detail});
      break;
    }
    if (has_task && backend->task_state(task) == HAPTEL_OK && task.has_task) {
      task_known = true;
      target_p_B = Eigen::Map<const Eigen::Vector3d>(task.object_p_B);  // for the next cycle's truth
      if (task.object_held && task.object_height_m >= success_height) {
        if (held_since < 0) held_since = t_s;
        if (t_s - held_since >= success_hold && outcome != "success") {
          outcome = "success";
          summary.completion_time_s = t_s;
          if (stop_on_success) {
            ++cycle;
            break;
          }
        }
      } else {
        held_since = -1.0;
      }
    }
    if (realtime) {
      next_wake += std::chrono::nanoseconds(info.period_ns);
      const auto now = clock::now();
      if (now > next_wake + std::chrono::nanoseconds(info.period_ns)) {
        ++deadline_misses;
        next_wake = now;  // do not try to catch up a backlog: that would burst commands
      }
      if (info.clock == HAPTEL_CLOCK_STEPPED) std::this_thread::sleep_until(next_wake);
    }
  }

  if (!finish_cycle() && outcome != "fault") {
    backend->stop();
    outcome = "fault";
    detail = truth_error;
    exit_code = kExitFault;
  }
  if (outcome.empty()) outcome = task_known ? "timeout" : "completed";

  // ---- shutdown: the robot first, then the displays, then the files
  backend->stop();
  backend->deactivate();
  lane.zero_all(host_ctx.now_ns.load());
  for (auto& h : haptics) h->stop();
  input->stop();
  if (csv) csv->close();
  key_clutch.reset();  // the terminal back to normal before anything else is printed

  summary.cycles = cycle;
  summary.duration_s = static_cast<double>(cycle) * period_s;
  summary.wall_s = std::chrono::duration<double>(clock::now() - wall_start).count();
  summary.deadline_misses = deadline_misses;
  summary.log_rows = csv ? csv->rows_written() : 0;
  summary.log_stalls = csv ? csv->stalls() : 0;
  summary.cycle_median_us = stats.percentile(0.5);
  summary.cycle_p99_us = stats.percentile(0.99);
  summary.cycle_max_us = stats.max();
  summary.outcome = outcome;
  summary.outcome_detail = detail;
  summary.max_tau_k_norm = max_tau_k;
  summary.max_f_w_norm = max_f_w;
  if (ground_truth && ground_truth->forces_known()) {
    summary.true_max_tau_k_norm = true_max_tau_k;
    summary.true_max_f_w_norm = true_max_f_w;
  }
  for (const auto& site : lane.sites()) summary.haptic_frames.emplace_back(site.name, site.frames);
  summary.exit_code = exit_code;
  if (!options.out_dir.empty()) {
    try {
      log::write_summary((fs::path(options.out_dir) / "summary.json").string(), summary);
    } catch (const std::exception& e) {
      error = e.what();
      return kExitFault;
    }
  }
  if (exit_code != kExitOk) error = detail;
  return exit_code;
}

}  // namespace haptel::loop
