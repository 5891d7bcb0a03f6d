#include "log/summary.hpp"

#include "haptel/sdk/input_bounds.hpp"
#include "haptel/sdk/output_file.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace haptel::log {

namespace {
nlohmann::json optional_number(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
}  // namespace

void write_summary(const std::string& path, const TrialSummary& s) {
  nlohmann::json j;
  j["config_file"] = s.config_file;
  nlohmann::json values = nlohmann::json::object();
  for (const auto& [k, v] : s.config_values) values[k] = v;
  j["config"] = {{"yaml", s.config_yaml}, {"values", values}};
  nlohmann::json plugins = nlohmann::json::array();
  for (const auto& p : s.plugins) {
    nlohmann::json params = nlohmann::json::object();
    for (const auto& [k, v] : p.params) params[k] = v;
    plugins.push_back({{"role", p.role},
                       {"name", p.name},
                       {"version", p.version},
                       {"sdk_version", p.sdk_version},
                       {"build_info", p.build_info},
                       {"path", p.path},
                       {"params", params}});
  }
  j["plugins"] = plugins;
  j["mode"] = s.mode;
  j["seed"] = s.seed;
  j["period_s"] = s.period_s;
  j["duration_s"] = s.duration_s;
  j["wall_s"] = s.wall_s;
  j["cycles"] = s.cycles;
  j["deadline_misses"] = s.deadline_misses;
  j["log_rows"] = s.log_rows;
  j["log_stalls"] = s.log_stalls;
  j["cycle_time_us"] = {{"median", s.cycle_median_us}, {"p99", s.cycle_p99_us}, {"max", s.cycle_max_us}};
  j["outcome"] = s.outcome;
  j["outcome_detail"] = s.outcome_detail;
  j["completion_time_s"] = optional_number(s.completion_time_s);
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : s.safety_events) events.push_back({{"t", e.t_s}, {"code", e.code}, {"detail", e.detail}});
  j["safety_events"] = events;
  j["max_tau_k_norm"] = s.max_tau_k_norm;
  j["max_f_w_norm"] = s.max_f_w_norm;
  j["true_max_tau_k_norm"] = optional_number(s.true_max_tau_k_norm);
  j["true_max_f_w_norm"] = optional_number(s.true_max_f_w_norm);
  j["wrist_bias"] = {{"samples", s.wrist_bias_samples}, {"w_S", s.wrist_bias_S}};
  nlohmann::json frames = nlohmann::json::object();
  for (const auto& [site, n] : s.haptic_frames) frames[site] = n;
  j["haptic_frames"] = frames;
  j["exit_code"] = s.exit_code;
  if (s.view) {
    nlohmann::json sinks = nlohmann::json::array();
    for (const ViewSinkSummary& sink : s.view->sinks) {
      nlohmann::json channels = nlohmann::json::object();
      for (const auto& [topic, n] : sink.channels) channels[topic] = n;
      sinks.push_back({{"name", sink.name},
                       {"path", sink.path},
                       {"every_cycles", sink.every_cycles},
                       {"dropped", sink.dropped},
                       {"channels", channels}});
    }
    j["view"] = {{"frames", s.view->frames},
                 {"dropped_frames", s.view->dropped_frames},
                 {"dropped_images", s.view->dropped_images},
                 {"error", s.view->error},
                 {"sinks", sinks}};
  }

  sdk::write_file_atomically(path, j.dump(2) + "\n");
}

std::string read_summary_text(const std::string& path) {
  std::string text = sdk::read_text_file(path);
  sdk::check_json_nesting(text, path);
  return text;
}

}  // namespace haptel::log
