// summary.json of a trial: what ran (config echo, plug-ins with versions), how long, how well the loop
// kept time, and the outcome. README.md "Trial output" documents every key.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace haptel::log {

struct PluginUse {
  std::string role;  // "backend", "input", "haptic"
  std::string name, version, sdk_version, build_info, path;
  std::vector<std::pair<std::string, std::string>> params;
};

struct SafetyEvent {
  double t_s = 0;
  int code = 0;
  std::string detail;
};

// The view channels a trial published (the MCAP recording, the live view): frames the loop handed over
// and dropped, and per sink the messages of each channel it received.
struct ViewSinkSummary {
  std::string name;  // "mcap", "live", ...
  std::string path;  // a file sink's, "" otherwise
  unsigned long long every_cycles = 1;
  unsigned long long dropped = 0;                                    // messages the sink itself could not deliver
  std::vector<std::pair<std::string, unsigned long long>> channels;  // topic -> messages
};

struct ViewSummary {
  unsigned long long frames = 0;          // cycles published
  unsigned long long dropped_frames = 0;  // cycles the full ring dropped (realtime runs only)
  unsigned long long dropped_images = 0;  // camera frames the full queue dropped (realtime runs only)
  std::string error;                      // what stopped the view ("" none); the trial itself went on
  std::vector<ViewSinkSummary> sinks;
};

struct TrialSummary {
  std::string config_file;
  std::string config_yaml;                                         // effective config after --set
  std::vector<std::pair<std::string, std::string>> config_values;  // every core/pipeline key, resolved
  std::vector<PluginUse> plugins;
  std::string mode;  // fast | realtime
  unsigned long long seed = 0;
  double period_s = 0;
  double duration_s = 0;  // runtime (simulated or robot) time covered
  double wall_s = 0;
  unsigned long long cycles = 0;
  unsigned long long deadline_misses = 0;
  unsigned long long log_rows = 0;
  unsigned long long log_stalls = 0;
  double cycle_median_us = 0, cycle_p99_us = 0, cycle_max_us = 0;  // pipeline compute per cycle
  std::string outcome;         // success | protective_stop | timeout | completed | interrupted | fault
  std::string outcome_detail;  // e.g. the limit that tripped
  std::optional<double> completion_time_s;
  std::vector<SafetyEvent> safety_events;
  // Paper Fig. 9 metrics, from the estimates and (simulation) from the true contact forces.
  double max_tau_k_norm = 0, max_f_w_norm = 0;
  std::optional<double> true_max_tau_k_norm, true_max_f_w_norm;
  // The wrist sensor's bias the estimates subtract (S, N and N·m) and how many readings it averages.
  std::array<double, 6> wrist_bias_S{};
  int wrist_bias_samples = 0;
  std::vector<std::pair<std::string, unsigned long long>> haptic_frames;  // frames sent per site
  int exit_code = 0;
  std::optional<ViewSummary> view;  // when the trial published its view channels
};

// Writes `s` to `path` atomically (temp file + rename). Throws std::runtime_error on failure.
void write_summary(const std::string& path, const TrialSummary& s);
// A summary.json's text, within the size and nesting a JSON parser can take; throws std::runtime_error
// naming the file.
std::string read_summary_text(const std::string& path);

}  // namespace haptel::log
