#include "loop/runtime.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <span>
#include <vector>

#include "loop/cycle_log.hpp"
#include "loop/cycle_stats.hpp"
#include "loop/outcome.hpp"
#include "loop/pacer.hpp"
#include "loop/task_monitor.hpp"
#include "loop/trial.hpp"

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

std::atomic<bool>& in_setup() {
  static std::atomic<bool> flag{false};
  return flag;
}

namespace {
extern "C" void on_stop_signal(int signal_number) {
  if (in_setup().load()) {
    // Nothing moves yet and nothing is recorded: a set-up that takes long (a large scene, a sensor that
    // does not answer) ends at once, as a shell reports a signal.
    static const char kMessage[] = "haptel: stopped by a signal during set-up (the robot was never activated)\n";
    (void)!::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
    ::_exit(128 + signal_number);
  }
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
    if (fs::is_directory(prefix / "share" / "haptel" / "assets", ec))
      return (prefix / "share" / "haptel" / "assets").string();
  }
  return "assets";
}

std::string default_config_path() { return (fs::path(asset_dir()) / "configs" / "default.yaml").string(); }

namespace {

using Clock = std::chrono::steady_clock;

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

double norm_of(const log::LogRow& row, int offset, int n) {
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += row[offset + i] * row[offset + i];
  return std::sqrt(sum);
}

// The largest contact loads of the trial, estimated and (in a simulation) true.
struct Maxima {
  double tau_k = 0, f_w = 0;
  double true_tau_k = 0, true_f_w = 0;
};

// The control loop of one activated trial, cycle by cycle.
class Loop {
 public:
  Loop(const RunOptions& options, Trial& trial)
      : options_(options),
        t_(trial),
        period_s_(static_cast<double>(trial.info.period_ns) * 1e-9),
        log_every_(std::max<long long>(1, trial.cfg.values.integer("run.log_every"))),
        stop_on_success_(trial.cfg.values.boolean("run.stop_on_success")),
        monitor_(trial.cfg.values.number("run.success_height_m"), trial.cfg.values.number("run.success_hold_s")),
        pacer_(trial.info.period_ns, trial.info.clock == HAPTEL_CLOCK_STEPPED),
        true_contacts_(kMaxTrueContacts) {}

  // Runs up to max_cycles cycles; how the loop ended, or nullopt when it ran them all.
  std::optional<Ending> run(uint64_t max_cycles);
  uint64_t cycles() const { return cycle_; }
  const TaskMonitor& monitor() const { return monitor_; }
  const CycleStats& stats() const { return stats_; }
  const Maxima& maxima() const { return maxima_; }
  uint64_t deadline_misses() const { return pacer_.deadline_misses(); }
  double period_s() const { return period_s_; }
  // Logs the last cycle once the loop is over; false if its ground truth failed (truth_error()).
  bool finish_last() { return finish_cycle(); }
  const std::string& truth_error() const { return truth_error_; }

 private:
  std::optional<Ending> cycle();
  Ending stop_robot(Outcome outcome, std::string detail, int exit_code);
  std::optional<Ending> check_state(double t_s);
  void finalize_command(int64_t t_ns);
  void log_sent(log::LogRow& row, double t_s);
  uint32_t read_true_contacts();
  void keep_unfinished(int64_t t_ns, uint32_t n_true, log::LogRow& row);
  bool finish_cycle();
  void publish_view(const log::LogRow& done_row);
  bool task_completed(double t_s);
  Ending interrupted() const;

  const RunOptions& options_;
  Trial& t_;
  const double period_s_;
  const int64_t log_every_;
  const bool stop_on_success_;
  TaskMonitor monitor_;
  Pacer pacer_;
  uint64_t cycle_ = 0;
  int64_t t0_ns_ = 0;
  haptel_robot_state state_{};
  haptel_hand_sample hand_{};
  stages::CycleResult result_;
  haptel_task_state task_{};
  std::vector<haptel_true_contact> true_contacts_;  // the backend's, preallocated
  // A cycle whose log row waits for its ground truth: it is finished (logged, observed) once the next
  // read_state() has returned, or after the loop.
  struct Unfinished {
    uint64_t cycle = 0;
    int64_t t_ns = 0;
    double t_s = 0;
    uint32_t n_true = 0;  // its true contacts, still in true_contacts_ until the next cycle reads them
    haptel_robot_state state{};
    haptel_hand_sample hand{};
    stages::CycleResult result;
    log::LogRow* row = nullptr;
  } unfinished_;
  CycleStats stats_;
  Maxima maxima_;
  std::string truth_error_;  // what the ground truth threw; the loop then stops the robot
};

std::optional<Ending> Loop::run(uint64_t max_cycles) {
  for (; cycle_ < max_cycles; ++cycle_) {
    std::optional<Ending> ending = cycle();
    if (!ending) continue;
    if (ending->cycle_counts) ++cycle_;
    return ending;
  }
  return std::nullopt;
}

// One cycle, in order: state -> pipeline -> haptic lane -> command -> log.
std::optional<Ending> Loop::cycle() {
  if (stop_requested().load()) return interrupted();
  state_ = {};
  state_.struct_size = sizeof state_;
  const haptel_status read = t_.backend->read_state(state_);
  const auto compute_start = Clock::now();
  if (!finish_cycle()) return stop_robot(Outcome::Fault, truth_error_, kExitFault);
  if (t_.csv && t_.csv->failed()) return stop_robot(Outcome::Fault, t_.csv->error(), kExitFault);
  if (read != HAPTEL_OK)
    return stop_robot(
        Outcome::Fault,
        std::string("backend read_state [") + plugin::status_name(read) + "]: " + t_.backend->last_error(), kExitFault);
  if (cycle_ == 0) t0_ns_ = state_.t_ns;
  const int64_t t_ns =
      t_.info.clock == HAPTEL_CLOCK_STEPPED ? static_cast<int64_t>(cycle_) * t_.info.period_ns : state_.t_ns - t0_ns_;
  const double t_s = static_cast<double>(t_ns) * 1e-9;
  t_.host->set_now(t_ns);
  if (auto ending = check_state(t_s)) return ending;

  hand_ = {};
  hand_.struct_size = sizeof hand_;
  if (t_.input->sample(t_ns, hand_) != HAPTEL_OK) hand_.tracking_valid = 0;  // the robot holds
  if (t_.key_clutch && t_.key_clutch->active()) hand_.clutch = t_.key_clutch->engaged() ? 1 : 0;
  if (cycle_ == 0) t_.pipeline->start(state_);
  result_ = t_.pipeline->cycle(state_, hand_, period_s_);
  log::LogRow& row = t_.rows[cycle_ & 1];
  row.clear();
  log_cycle(state_, hand_, result_, row);
  const uint32_t n_true = read_true_contacts();  // of this state, before the command moves the robot
  finalize_command(t_ns);
  t_.lane->update(t_ns, result_.haptics);
  const haptel_status written = t_.backend->write_command(result_.command);
  if (t_.operator_view)
    t_.input->see(t_.operator_view->build(t_ns, state_, result_.T_B_E, monitor_.known() ? &task_ : nullptr,
                                          std::span<const haptel_true_contact>(true_contacts_.data(), n_true)));
  log_sent(row, t_s);
  keep_unfinished(t_ns, n_true, row);
  stats_.add(std::chrono::duration<double, std::micro>(Clock::now() - compute_start).count());

  if (written != HAPTEL_OK)
    return stop_robot(
        Outcome::Fault,
        std::string("backend write_command [") + plugin::status_name(written) + "]: " + t_.backend->last_error(),
        kExitFault);
  if (result_.stop) {
    Ending e = stop_robot(Outcome::ProtectiveStop, result_.safety_detail, kExitOk);
    e.safety_event = log::SafetyEvent{t_s, result_.safety_code, e.detail};
    return e;
  }
  if (task_completed(t_s) && stop_on_success_) return Ending{Outcome::Success, "", kExitOk, true, std::nullopt};
  if (t_.realtime) pacer_.wait();
  return std::nullopt;
}

// The one way a loop ends on a fault or a stop: the robot is commanded to stop first.
Ending Loop::stop_robot(Outcome outcome, std::string detail, int exit_code) {
  t_.backend->stop();
  return Ending{outcome, std::move(detail), exit_code, false, std::nullopt};
}

Ending Loop::interrupted() const {
  // As a shell reports a program a signal ended (130 for SIGINT, 143 for SIGTERM); a stop asked for
  // through the embedding API is no signal and ends normally.
  const int signal_number = stop_signal().load();
  if (signal_number > 0)
    return {Outcome::Interrupted, "stopped by signal " + std::to_string(signal_number), 128 + signal_number};
  return {Outcome::Interrupted, "stopped on request", kExitOk};
}

// What the robot reports about itself: a state that is not finite, or a stop of its own.
std::optional<Ending> Loop::check_state(double t_s) {
  if (!all_finite(state_)) {
    Ending e = stop_robot(Outcome::Fault, "non-finite value in the robot state", kExitFault);
    e.safety_event = log::SafetyEvent{t_s, stages::kSafetyNonFinite, e.detail};
    return e;
  }
  if (state_.safety_mode == HAPTEL_SAFETY_NORMAL) return std::nullopt;
  const bool protective = state_.safety_mode == HAPTEL_SAFETY_PROTECTIVE_STOP;
  Ending e =
      stop_robot(protective ? Outcome::ProtectiveStop : Outcome::Fault,
                 std::string("robot reports ") + (state_.safety_detail[0] ? state_.safety_detail : "a safety stop"),
                 protective ? kExitOk : kExitFault);
  e.safety_event = log::SafetyEvent{t_s, stages::kSafetyBackendStop, e.detail};
  return e;
}

// The command as sent: stamped, and a stop whenever it is not finite or the safety monitor tripped.
void Loop::finalize_command(int64_t t_ns) {
  result_.command.struct_size = sizeof(result_.command);
  result_.command.t_ns = t_ns;
  if (!all_finite(result_.command, t_.info.n_joints)) {
    result_.command.mode = HAPTEL_CMD_STOP;
    result_.stop = true;
    result_.safety_code = stages::kSafetyNonFinite;
    std::snprintf(result_.safety_detail, sizeof(result_.safety_detail), "non-finite joint velocity command");
  }
  if (result_.stop) result_.command.mode = HAPTEL_CMD_STOP;
}

// The row's time and the motor values the lane sent; the trial's largest estimated loads.
void Loop::log_sent(log::LogRow& row, double t_s) {
  row[log::col::t] = t_s;
  row.put(log::col::fa_m, t_.lane->last_sent(Channel::Forearm), 4);
  row.put(log::col::ua_m, t_.lane->last_sent(Channel::UpperArm), 4);
  const double tau_k_norm = norm_of(row, log::col::tau_k, 6);
  const double f_w_norm = norm_of(row, log::col::ww, 3);
  if (std::isfinite(tau_k_norm)) maxima_.tau_k = std::max(maxima_.tau_k, tau_k_norm);
  if (std::isfinite(f_w_norm)) maxima_.f_w = std::max(maxima_.f_w, f_w_norm);
}

uint32_t Loop::read_true_contacts() {
  if (!(t_.truth_worker || t_.operator_view || t_.view) || !t_.backend->has_true_contacts()) return 0;
  return t_.backend->true_contacts(true_contacts_.data(), static_cast<uint32_t>(true_contacts_.size()));
}

// The row is complete but for the gt_* columns, which the worker fills while the loop goes on.
void Loop::keep_unfinished(int64_t t_ns, uint32_t n_true, log::LogRow& row) {
  if (t_.truth_worker)
    t_.truth_worker->post(Eigen::Map<const Eigen::Matrix<double, 6, 1>>(state_.q),
                          std::span<const haptel_true_contact>(true_contacts_.data(), n_true), monitor_.target_p_B(),
                          row);
  unfinished_.cycle = cycle_;
  unfinished_.t_ns = t_ns;
  unfinished_.t_s = row[log::col::t];
  unfinished_.n_true = n_true;
  unfinished_.state = state_;
  unfinished_.hand = hand_;
  unfinished_.result = result_;
  unfinished_.row = &row;
}

bool Loop::finish_cycle() {
  if (unfinished_.row == nullptr) return true;
  log::LogRow& done_row = *unfinished_.row;
  unfinished_.row = nullptr;
  bool truth_ok = true;
  if (t_.truth_worker) {
    try {
      const TruthWorker::Maxima m = t_.truth_worker->collect();
      maxima_.true_f_w = std::max(maxima_.true_f_w, m.f_w_norm);
      maxima_.true_tau_k = std::max(maxima_.true_tau_k, m.tau_k_norm);
    } catch (const std::exception& e) {
      truth_error_ = std::string("ground truth: ") + e.what();
      truth_ok = false;  // the row is still logged: the estimates and the command are valid
    }
  }
  if (t_.csv && static_cast<int64_t>(unfinished_.cycle) % log_every_ == 0) t_.csv->push(done_row);
  if (t_.view) publish_view(done_row);
  if (options_.on_cycle)
    options_.on_cycle(CycleView{unfinished_.cycle, unfinished_.t_s, unfinished_.state, unfinished_.hand,
                                unfinished_.result, done_row});
  return truth_ok;
}

// A copy of the finished cycle for the view thread (no allocation); a full ring drops it in a realtime run.
void Loop::publish_view(const log::LogRow& done_row) {
  if (!t_.view->wants(unfinished_.cycle)) return;
  view::Frame* frame = t_.view->begin();
  if (frame == nullptr) return;
  frame->cycle = unfinished_.cycle;
  frame->t_ns = unfinished_.t_ns;
  frame->row = done_row;
  frame->task_known = monitor_.known();
  for (int i = 0; i < 3; ++i) frame->object_p_B[static_cast<std::size_t>(i)] = task_.object_p_B[i];
  frame->n_contacts = std::min<uint32_t>(unfinished_.n_true, view::kMaxFrameContacts);
  for (uint32_t k = 0; k < frame->n_contacts; ++k) {
    const haptel_true_contact& c = true_contacts_[k];
    view::FrameContact& out = frame->contacts[k];
    for (std::size_t i = 0; i < 3; ++i) {
      out.p_B[i] = c.p_B[i];
      out.n_B[i] = c.n_B[i];
      out.f_B[i] = c.f_B[i];
    }
  }
  t_.view->commit();
}

// The task's state after this cycle's command; true at the cycle it is completed.
bool Loop::task_completed(double t_s) {
  if (!t_.backend->has_task() || t_.backend->task_state(task_) != HAPTEL_OK) return false;
  return monitor_.update(t_s, task_);
}

// Robot first, then the displays, then the files.
void shut_down(Trial& t) {
  t.backend->stop();
  t.backend->deactivate();
  t.lane->zero_all(t.host->now());
  for (auto& h : t.haptics) h->stop();
  t.input->stop();
  if (t.csv) t.csv->close();
  if (t.view) t.view->close();  // what is queued is published and an MCAP file finished
  t.key_clutch.reset();         // the terminal back to normal before anything else is printed
}

log::ViewSummary view_summary(const view::Publisher& publisher) {
  log::ViewSummary out;
  out.frames = publisher.frames();
  out.dropped_frames = publisher.dropped_frames();
  out.dropped_images = publisher.dropped_images();
  out.error = publisher.error();
  for (const view::SinkCounts& c : publisher.counts())
    out.sinks.push_back({c.name, c.path, c.every_cycles, c.dropped, {c.per_channel.begin(), c.per_channel.end()}});
  return out;
}

void summarize(const Trial& t, const Loop& loop, const Ending& ending, Clock::time_point wall_start,
               log::TrialSummary& summary) {
  summary.period_s = loop.period_s();
  summary.cycles = loop.cycles();
  summary.duration_s = static_cast<double>(loop.cycles()) * loop.period_s();
  summary.wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  summary.deadline_misses = loop.deadline_misses();
  summary.log_rows = t.csv ? t.csv->rows_written() : 0;
  summary.log_stalls = t.csv ? t.csv->stalls() : 0;
  summary.cycle_median_us = loop.stats().percentile(0.5);
  summary.cycle_p99_us = loop.stats().percentile(0.99);
  summary.cycle_max_us = loop.stats().max();
  summary.outcome = outcome_name(ending.outcome);
  summary.outcome_detail = ending.detail;
  if (loop.monitor().done()) summary.completion_time_s = loop.monitor().completion_time_s();
  const stages::WristBias bias = t.pipeline->wrist_bias();
  for (int i = 0; i < 6; ++i) summary.wrist_bias_S[static_cast<std::size_t>(i)] = bias.w_S[i];
  summary.wrist_bias_samples = bias.samples;
  summary.max_tau_k_norm = loop.maxima().tau_k;
  summary.max_f_w_norm = loop.maxima().f_w;
  if (t.ground_truth && t.ground_truth->forces_known()) {
    summary.true_max_tau_k_norm = loop.maxima().true_tau_k;
    summary.true_max_f_w_norm = loop.maxima().true_f_w;
  }
  for (const auto& site : t.lane->sites()) summary.haptic_frames.emplace_back(site.name, site.frames);
  summary.exit_code = ending.exit_code;
  if (t.view) summary.view = view_summary(*t.view);
}

}  // namespace

int run_trial(const RunOptions& options, log::TrialSummary& summary, std::string& error) {
  const auto wall_start = Clock::now();
  Trial trial;
  if (const int code = set_up_trial(options, trial, summary, error); code != kExitOk) return code;
  try {
    trial.backend->activate();
  } catch (const plugin::PluginError& e) {
    trial.backend->stop();
    error = e.what();
    return kExitFault;
  }
  Loop loop(options, trial);
  const uint64_t planned = static_cast<uint64_t>(std::llround(trial.duration_s / loop.period_s()));
  if (options.progress)
    *options.progress << "running " << trial.cfg.file << " (" << (trial.realtime ? "realtime" : "fast") << ", "
                      << std::to_string(trial.duration_s) << " s, period " << std::to_string(loop.period_s() * 1e3)
                      << " ms)" << std::endl;

  std::optional<Ending> ending = loop.run(std::min<uint64_t>(planned, options.max_cycles.value_or(planned)));
  if (ending && ending->safety_event) summary.safety_events.push_back(*ending->safety_event);
  if (!loop.finish_last() && !(ending && ending->outcome == Outcome::Fault)) {
    trial.backend->stop();
    ending = Ending{Outcome::Fault, loop.truth_error(), kExitFault, false, std::nullopt};
  }
  if (!ending) {
    const Outcome ran_out = loop.monitor().done()    ? Outcome::Success
                            : loop.monitor().known() ? Outcome::Timeout
                                                     : Outcome::Completed;
    ending = Ending{ran_out, "", kExitOk, false, std::nullopt};
  }
  shut_down(trial);
  // The last rows are written at close: a write that fails there fails the trial too.
  if (trial.csv && trial.csv->failed() && ending->outcome != Outcome::Fault)
    ending = Ending{Outcome::Fault, trial.csv->error(), kExitFault, false, std::nullopt};
  summarize(trial, loop, *ending, wall_start, summary);
  if (summary.view && !summary.view->error.empty() && options.progress)
    *options.progress << "warning: " << summary.view->error << " (the trial went on without it)" << std::endl;
  if (!options.out_dir.empty()) {
    try {
      log::write_summary((fs::path(options.out_dir) / "summary.json").string(), summary);
    } catch (const std::exception& e) {
      error = e.what();
      return kExitFault;
    }
  }
  if (ending->exit_code != kExitOk) error = ending->detail;
  return ending->exit_code;
}

}  // namespace haptel::loop
