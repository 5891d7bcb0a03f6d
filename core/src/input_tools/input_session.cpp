#include "input_tools/input_session.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "config/trial_config.hpp"
#include "input_tools/sample_format.hpp"
#include "loop/runtime.hpp"
#include "plugin/host_services.hpp"
#include "plugin/instances.hpp"
#include "plugin/loader.hpp"
#include "stages/stage_config.hpp"

namespace haptel::input_tools {

namespace {

int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

struct InputSession::Impl {
  std::unique_ptr<plugin::HostServices> host;  // before the input, which uses it until destroyed
  std::string run_mode = "realtime";
  plugin::Registry registry;
  std::unique_ptr<plugin::InputInstance> input;
  bool started = false;

  // A plug-in resolves its relative paths as in `haptel run`: the config's folder, then the assets.
  void init_host(plugin::HostSettings settings, std::ostream& log) {
    settings.asset_dir = loop::asset_dir();
    settings.print_to = &log;
    host = std::make_unique<plugin::HostServices>(std::move(settings));
  }
};

InputSession::InputSession(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

InputSession::~InputSession() { stop(); }

std::unique_ptr<InputSession> InputSession::from_config(const std::string& config_path,
                                                        const std::vector<std::string>& overrides, std::ostream& log) {
  auto impl = std::make_unique<Impl>();
  const config::TrialConfig cfg =
      config::load_trial_config(config_path, overrides, loop::asset_dir(), stages::stage_schema());
  impl->run_mode = cfg.values.string("run.mode");
  plugin::HostSettings settings;
  settings.urdf_path = cfg.urdf_path;
  settings.scene_path = cfg.scene_path;
  settings.config_dir = std::filesystem::absolute(cfg.file).parent_path().string();
  settings.seed = static_cast<uint64_t>(cfg.values.integer("run.seed"));
  settings.realtime = impl->run_mode == "realtime";
  impl->init_host(std::move(settings), log);
  auto resolved = plugin::resolve_plugin(impl->registry, cfg.file, cfg.input, HAPTEL_KIND_INPUT);
  impl->input = std::make_unique<plugin::InputInstance>(*resolved.info, impl->host->host(), resolved.params);
  return std::unique_ptr<InputSession>(new InputSession(std::move(impl)));
}

std::unique_ptr<InputSession> InputSession::from_params(const std::string& plugin_name,
                                                        const std::vector<std::pair<std::string, std::string>>& params,
                                                        std::ostream& log) {
  auto impl = std::make_unique<Impl>();
  plugin::HostSettings settings;
  settings.realtime = true;
  impl->init_host(std::move(settings), log);
  config::PluginBlock block;
  block.section = "input";
  block.plugin = plugin_name;
  block.line = 0;
  for (const auto& [k, v] : params) block.params.push_back({k, v, false, false, 0});
  auto resolved = plugin::resolve_plugin(impl->registry, "(command line)", block, HAPTEL_KIND_INPUT);
  impl->input = std::make_unique<plugin::InputInstance>(*resolved.info, impl->host->host(), resolved.params);
  return std::unique_ptr<InputSession>(new InputSession(std::move(impl)));
}

std::string InputSession::plugin_name() const { return impl_->input->info().name(); }
std::string InputSession::run_mode() const { return impl_->run_mode; }

void InputSession::start() {
  impl_->input->start();
  impl_->started = true;
}

void InputSession::stop() {
  if (impl_ && impl_->input && impl_->started) {
    impl_->input->stop();
    impl_->started = false;
  }
}

void InputSession::set_now_ns(int64_t t_ns) { impl_->host->set_now(t_ns); }

haptel_hand_sample InputSession::sample(int64_t t_ns) {
  haptel_hand_sample s{};
  s.struct_size = sizeof s;
  const haptel_status st = impl_->input->sample(t_ns, s);
  if (st != HAPTEL_OK)
    throw std::runtime_error("input '" + plugin_name() + "' sample: " + plugin::status_name(st) + ": " +
                             impl_->input->last_error());
  return s;
}

int show(InputSession& session, const ShowOptions& options, std::ostream& out, const std::atomic<bool>& stop) {
  if (!(options.rate_hz > 0)) throw std::invalid_argument("--rate: expected a rate > 0 Hz");
  if (options.n < 0) throw std::invalid_argument("--n: expected a count >= 0");
  const Pacing pacing = options.pacing.value_or(session.run_mode() == "realtime" ? Pacing::Realtime : Pacing::Fast);
  session.set_now_ns(0);
  session.start();
  const int64_t t0 = steady_ns();
  int printed = 0;
  for (int64_t k = 0; options.n == 0 || k < options.n; ++k) {
    if (stop.load()) break;
    // Runtime time of the k-th sample; in realtime, wait for the wall clock to reach it.
    const int64_t t_ns = static_cast<int64_t>(static_cast<double>(k) * 1e9 / options.rate_hz + 0.5);
    if (pacing == Pacing::Realtime) {
      while (!stop.load() && steady_ns() - t0 < t_ns)
        std::this_thread::sleep_for(std::chrono::nanoseconds(std::min<int64_t>(t_ns - (steady_ns() - t0), 20'000'000)));
      if (stop.load()) break;
    }
    session.set_now_ns(t_ns);
    const haptel_hand_sample s = session.sample(t_ns);
    out << (options.json ? format_sample_json(s) : format_sample_text(s)) << '\n';
    out.flush();
    ++printed;
  }
  session.stop();
  return printed;
}

namespace {
long count_lines(const std::string& path) {
  std::ifstream in(path);
  long n = 0;
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) ++n;
  return n;
}
}  // namespace

long record_leap(const RecordOptions& options, std::ostream& status, std::ostream& log, const std::atomic<bool>& stop) {
  if (options.out.empty()) throw std::invalid_argument("--out: expected a file to write");
  if (options.seconds < 0) throw std::invalid_argument("--seconds: expected a duration >= 0");
  if (options.port < 1 || options.port > 65535) throw std::invalid_argument("--port: expected 1..65535");
  auto session = InputSession::from_params("leap",
                                           {{"host", options.host},
                                            {"port", std::to_string(options.port)},
                                            {"record_to", options.out},
                                            {"hand", options.hand}},
                                           log);
  session->start();
  const int64_t t0 = steady_ns();
  int64_t next_status_ns = 0;
  int last_tracking = -1;
  while (!stop.load()) {
    const int64_t t_ns = steady_ns() - t0;
    if (options.seconds > 0 && static_cast<double>(t_ns) * 1e-9 >= options.seconds) break;
    session->set_now_ns(t_ns);
    const haptel_hand_sample s = session->sample(t_ns);
    if (t_ns >= next_status_ns || s.tracking_valid != last_tracking) {
      status << "t=" << static_cast<double>(t_ns / 100'000'000) / 10.0 << " s  "
             << (s.tracking_valid ? "hand tracked" : "no hand tracked") << std::endl;
      next_status_ns = t_ns + 1'000'000'000;
      last_tracking = s.tracking_valid;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  session->stop();  // flushes the file
  const long frames = count_lines(options.out);
  status << "wrote " << frames << " frames to " << options.out << std::endl;
  return frames;
}

}  // namespace haptel::input_tools
