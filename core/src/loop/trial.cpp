#include "loop/trial.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "stages/stage_config.hpp"
#include "view/mcap_writer.hpp"

namespace haptel::loop {

namespace {

namespace fs = std::filesystem;

constexpr double kMaxDurationS = 1e6;  // ~11.6 days: longer is a typo, and runs forever in practice

// A fresh folder for the trial's files. One that holds a trial already is refused (its files would be
// mixed with the new run's) unless `force`, which removes that trial's files first: the regular files and
// links at its top level, never a subfolder or what a link points to.
void prepare_out_dir(const std::string& dir, bool force) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw config::ConfigError("--out " + dir + ": cannot create the folder: " + ec.message());
  if (!fs::is_directory(fs::symlink_status(dir, ec)))
    throw config::ConfigError("--out " + dir + ": is not a folder (a symbolic link is not followed)");
  const bool holds_trial = fs::exists(fs::symlink_status(fs::path(dir) / "summary.json", ec)) ||
                           fs::exists(fs::symlink_status(fs::path(dir) / "log.csv", ec));
  if (!holds_trial) return;
  if (!force)
    throw config::ConfigError("--out " + dir +
                              ": already holds a trial (summary.json, log.csv); choose another folder, or --force "
                              "to replace it");
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.is_symlink(ec) || entry.is_regular_file(ec)) fs::remove(entry.path(), ec);
}

// The config, with what its schema cannot check: the run's length, the clutch key, the output folder.
void load_config(const RunOptions& options, Trial& trial) {
  const std::string path = options.config_path.empty() ? default_config_path() : options.config_path;
  // The pipeline's keys, then the ground truth's (truth.*).
  std::vector<config::SchemaEntry> schema(stages::stage_schema().begin(), stages::stage_schema().end());
  schema.insert(schema.end(), truth::truth_schema().begin(), truth::truth_schema().end());
  trial.cfg = config::load_trial_config(path, options.overrides, asset_dir(), schema);
  const config::Values& values = trial.cfg.values;
  const std::string mode = options.mode.value_or(values.string("run.mode"));
  if (mode != "fast" && mode != "realtime")
    throw config::ConfigError("mode: expected fast or realtime, got '" + mode + "'");
  trial.realtime = mode == "realtime";
  trial.duration_s = options.duration_s.value_or(values.number("run.duration_s"));
  if (!(trial.duration_s > 0 && trial.duration_s <= kMaxDurationS))  // NaN and inf fail too
    throw config::ConfigError((options.duration_s ? std::string("--duration") : trial.cfg.file + ": run.duration_s") +
                              ": expected a duration in (0, " + std::to_string(static_cast<long long>(kMaxDurationS)) +
                              "] s, got " + std::to_string(trial.duration_s));
  if (values.string("clutch.key").size() != 1)
    throw config::ConfigError(trial.cfg.file + ": clutch.key: expected one character, got '" +
                              values.string("clutch.key") + "'");
  if (!options.out_dir.empty()) prepare_out_dir(options.out_dir, options.force);
}

std::unique_ptr<plugin::HostServices> make_host(const RunOptions& options, const Trial& trial) {
  plugin::HostSettings s;
  s.urdf_path = trial.cfg.urdf_path;
  s.scene_path = trial.cfg.scene_path;
  s.out_dir = options.out_dir.empty() ? "" : fs::absolute(options.out_dir).string();
  s.config_dir = fs::absolute(trial.cfg.file).parent_path().string();
  s.asset_dir = asset_dir();
  s.seed = static_cast<uint64_t>(trial.cfg.values.integer("run.seed"));
  s.realtime = trial.realtime;
  s.print_to = &std::cerr;
  // Plug-ins log rarely (connection changes, errors), never per cycle; a quiet run keeps the warnings.
  s.print_level = options.progress == nullptr ? HAPTEL_LOG_WARN : HAPTEL_LOG_DEBUG;
  return std::make_unique<plugin::HostServices>(std::move(s));
}

log::PluginUse plugin_use(const char* role, const plugin::ResolvedPlugin& p) {
  const auto* d = p.info->descriptor;
  return {role,
          d->name,
          d->version,
          d->sdk_version ? d->sdk_version : "",
          d->build_info ? d->build_info : "",
          p.info->path,
          p.params.pairs()};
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

// The model, pipeline and ground truth. The truth's worker thread starts before the backend is
// configured, for the reason the log's writer does (create_plugins).
void build_model(Trial& trial) {
  const config::Values& values = trial.cfg.values;
  trial.model = std::make_unique<model::RobotModel>(stages::model_spec_from_config(values, trial.cfg.urdf_path));
  trial.pipeline = stages::make_pipeline(values, *trial.model);
  if (!values.boolean("truth.enabled")) return;
  try {
    trial.ground_truth =
        std::make_unique<truth::GroundTruth>(*trial.model, trial.cfg.urdf_path, trial.cfg.scene_path, values);
  } catch (const truth::TruthError& e) {
    throw config::ConfigError(trial.cfg.file + ": ground truth: " + e.what());
  }
  trial.truth_worker = std::make_unique<TruthWorker>(*trial.ground_truth, kMaxTrueContacts);
}

// --mcap as given (relative: to the working directory), else run.mcap (relative: in the --out folder).
std::string mcap_path(const RunOptions& options, const Trial& trial) {
  if (options.mcap_path) return *options.mcap_path;
  const std::string configured = trial.cfg.values.string("run.mcap");
  if (configured.empty() || options.out_dir.empty() || fs::path(configured).is_absolute()) return configured;
  return (fs::path(options.out_dir) / configured).string();
}

// The view channels' sinks and their thread, created here for the reason the log's writer is: a sink may
// start threads (the live view's server). Their rates are set once the backend has given its period.
void create_view(const RunOptions& options, Trial& trial) {
  std::vector<view::SinkSlot> sinks;
  for (const ViewSinkFactory& factory : options.view_sinks) {
    try {
      sinks.push_back({factory.name, "", factory.make(), 1});
    } catch (const std::exception& e) {
      throw config::ConfigError("view " + factory.name + ": " + e.what());
    }
  }
  if (const std::string mcap = mcap_path(options, trial); !mcap.empty()) {
    try {
      sinks.push_back({"mcap", mcap, std::make_unique<view::McapWriter>(mcap), 1});
    } catch (const std::exception& e) {
      throw config::ConfigError(e.what());
    }
  }
  if (sinks.empty()) return;
  scene::Scene world;
  try {
    world = trial.cfg.scene_path.empty() ? scene::empty_scene() : scene::load_scene(trial.cfg.scene_path);
  } catch (const scene::SceneError& e) {
    throw config::ConfigError(e.what());
  }
  // A realtime loop never waits for the view; a fast run has no deadline and records every frame, unless
  // no sink needs every frame (the live view alone).
  const bool all_may_drop =
      sinks.size() == options.view_sinks.size() && std::all_of(options.view_sinks.begin(), options.view_sinks.end(),
                                                               [](const ViewSinkFactory& f) { return f.may_drop; });
  const auto policy = trial.realtime || all_may_drop ? view::Publisher::Policy::Drop : view::Publisher::Policy::Wait;
  // A camera's frames: the host copies each into the queue (its publish_image), the view thread takes
  // them; a recording of a fast run keeps them all. The queue is shared so a camera thread that outlives
  // the view still writes somewhere valid.
  auto images = std::make_shared<view::ImageQueue>(
      policy == view::Publisher::Policy::Wait ? view::ImageQueue::Policy::Wait : view::ImageQueue::Policy::Drop);
  trial.host->set_image_handler([images](const plugin::HostImage& image) {
    if (image.rgb8 == nullptr)
      images->announce(image.frame_id);
    else
      images->put(image.t_ns, image.width, image.height, image.stride, image.rgb8);
  });
  trial.view = std::make_unique<view::Publisher>(std::make_unique<view::Encoder>(*trial.model, std::move(world)),
                                                 std::move(sinks), policy, 64, std::move(images));
}

// Cycles between two messages of a channel at `rate_hz` (0: every cycle).
uint64_t cycles_per_message(double rate_hz, double period_s) {
  if (!(rate_hz > 0)) return 1;
  return static_cast<uint64_t>(std::max(1.0, std::round(1.0 / (rate_hz * period_s))));
}

void set_view_rates(const RunOptions& options, Trial& trial) {
  if (!trial.view) return;
  const double period_s = static_cast<double>(trial.info.period_ns) * 1e-9;
  for (std::size_t i = 0; i < options.view_sinks.size(); ++i)
    trial.view->set_every_cycles(i, cycles_per_message(options.view_sinks[i].rate_hz, period_s));
  if (trial.view->sinks() == options.view_sinks.size()) return;
  // The recording's messages fall on logged cycles: a multiple of run.log_every, so each has its row.
  const auto log_every = static_cast<uint64_t>(std::max<long long>(1, trial.cfg.values.integer("run.log_every")));
  const uint64_t n = cycles_per_message(trial.cfg.values.number("run.mcap_rate_hz"), period_s);
  trial.view->set_every_cycles(options.view_sinks.size(), log_every * ((n + log_every - 1) / log_every));
}

void create_plugins(const RunOptions& options, Trial& trial, log::TrialSummary& summary) {
  const config::TrialConfig& cfg = trial.cfg;
  for (const auto& warning : trial.registry.warnings()) std::cerr << "warning: " << warning << std::endl;
  const auto backend = plugin::resolve_plugin(trial.registry, cfg.file, cfg.backend, HAPTEL_KIND_BACKEND);
  const auto input = plugin::resolve_plugin(trial.registry, cfg.file, cfg.input, HAPTEL_KIND_INPUT);
  std::vector<plugin::ResolvedPlugin> haptics;
  for (const auto& block : cfg.haptics)
    haptics.push_back(plugin::resolve_plugin(trial.registry, cfg.file, block, HAPTEL_KIND_HAPTIC));
  build_model(trial);
  const haptel_host* host = trial.host->host();
  trial.backend = std::make_unique<plugin::BackendInstance>(*backend.info, host, backend.params);
  summary.plugins.push_back(plugin_use("backend", backend));
  trial.input = std::make_unique<plugin::InputInstance>(*input.info, host, input.params);
  summary.plugins.push_back(plugin_use("input", input));
  for (const auto& h : haptics) {
    trial.haptics.push_back(std::make_unique<plugin::HapticInstance>(*h.info, host, h.params));
    summary.plugins.push_back(plugin_use("haptic", h));
  }
  // The log (and its writer thread) before the backend is configured: a backend may start loading a
  // heavy module on a thread of its own (the Bullet camera's OpenCV), and while that load holds the
  // dynamic loader's lock no thread can be created here.
  if (!options.out_dir.empty()) {
    try {
      trial.csv = std::make_unique<log::CsvLog>((fs::path(options.out_dir) / "log.csv").string(),
                                                cfg.values.number("run.flush_period_s"));
    } catch (const std::exception& e) {
      throw config::ConfigError(e.what());
    }
  }
  create_view(options, trial);
}

void configure_backend(Trial& trial) {
  trial.backend->configure(trial.info);
  // The simulation knows the true contact forces.
  if (trial.ground_truth) trial.ground_truth->set_forces_known(trial.backend->has_true_contacts());
  if (trial.info.n_joints != static_cast<uint32_t>(model::kJoints))
    throw plugin::PluginError(HAPTEL_E_CONFIG, "backend '" + trial.backend->info().name() + "' has " +
                                                   std::to_string(trial.info.n_joints) + " joints, the model " +
                                                   std::to_string(model::kJoints));
}

extern "C" void feel_frame(void* input, const haptel_haptic_frame& frame) {
  static_cast<plugin::InputInstance*>(input)->feel(frame);
}

// Starts the displays and the operator's device, and routes each haptic site to its channel.
void connect_operator(const RunOptions& options, Trial& trial) {
  trial.input->start();
  std::vector<HapticLane::Site> sites;
  for (auto& device : trial.haptics) {
    device->start();
    const auto device_sites = device->sites();
    for (uint32_t i = 0; i < device_sites.size(); ++i) {
      HapticLane::Site site;
      site.device = device.get();
      site.index = i;
      site.name = device_sites[i].name;
      site.n_actuators = device_sites[i].n_actuators;
      site.period_ns = device_sites[i].period_ns > 0 ? device_sites[i].period_ns : trial.info.period_ns;
      site.channel = channel_of_site(site.name);
      if (site.channel == Channel::None && options.progress)
        *options.progress << "warning: haptic site '" << site.name << "' of '" << device->info().name()
                          << "' is neither forearm nor upper_arm; it gets no frames" << std::endl;
      sites.push_back(std::move(site));
    }
  }
  const config::Values& values = trial.cfg.values;
  trial.lane = std::make_unique<HapticLane>(std::move(sites), values.string("haptic_map.hold") != "latest");
  // The operator wears the armbands: in a trial without feedback the frames still reach the displays
  // (and their logs) but not the operator.
  if (values.boolean("run.feedback_to_operator") && trial.input->feels())
    trial.lane->set_listener(feel_frame, trial.input.get());
  if (trial.input->sees()) trial.operator_view = std::make_unique<OperatorViewBuilder>(hand_links(*trial.model));
}

// The space-bar clutch of an interactive run. Its reader thread must not be created while a backend
// module loads (see create_plugins), so this comes after configure.
void make_key_clutch(const RunOptions& options, Trial& trial) {
  const config::Values& values = trial.cfg.values;
  const std::string source = values.string("clutch.source");
  if (!(source == "key" || (source == "auto" && trial.realtime && isatty(STDIN_FILENO)))) return;
  const std::string key = values.string("clutch.key");
  const bool toggle = values.string("clutch.key_mode") == "toggle";
  trial.key_clutch = std::make_unique<TerminalClutch>(
      key[0], toggle ? TerminalClutch::Mode::Toggle : TerminalClutch::Mode::Hold, values.number("clutch.release_s"));
  if (!options.progress) return;
  if (trial.key_clutch->active())
    *options.progress << "clutch: " << (toggle ? "press" : "hold") << " '" << (key == " " ? std::string("space") : key)
                      << "' to move the robot" << std::endl;
  else
    *options.progress << "clutch: stdin is not a terminal, using the input device's clutch" << std::endl;
}

void describe_config(const Trial& trial, log::TrialSummary& summary) {
  summary.config_file = trial.cfg.file;
  summary.config_yaml = trial.cfg.effective_yaml;
  for (const auto& [k, v] : trial.cfg.values.all()) summary.config_values.emplace_back(k, v);
  summary.mode = trial.realtime ? "realtime" : "fast";
  summary.seed = trial.host->host()->seed;
}

}  // namespace

int set_up_trial(const RunOptions& options, Trial& trial, log::TrialSummary& summary, std::string& error) {
  in_setup().store(true);
  try {
    load_config(options, trial);
    trial.host = make_host(options, trial);
    describe_config(trial, summary);
    create_plugins(options, trial, summary);
    configure_backend(trial);
    set_view_rates(options, trial);
    connect_operator(options, trial);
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
  const double period_s = static_cast<double>(trial.info.period_ns) * 1e-9;
  if (std::llround(trial.duration_s / period_s) == 0) {
    trial.backend->stop();
    error = "the trial (" + std::to_string(trial.duration_s) + " s) is shorter than one control period (" +
            std::to_string(period_s) + " s): nothing would run";
    return kExitUsage;
  }
  // From here a signal is the loop's to handle: the key clutch changes the terminal, activation moves the arm.
  in_setup().store(false);
  make_key_clutch(options, trial);
  return kExitOk;
}

}  // namespace haptel::loop
