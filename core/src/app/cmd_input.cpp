// haptel input show CONFIG [--n N] [--rate HZ] [--json] [--fast|--realtime] [--set key=value]
//   runs only the config's input plug-in and prints its samples: t, palm position in L (m), quaternion
//   of H in L (x y z w), g_h (rad), tracking, clutch. How to check a Leap setup or a recording.
// The logic lives in core/src/input_tools (tested in tests/input); this file maps the command line.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "input_tools/input_session.hpp"
#include "loop/runtime.hpp"

namespace {

namespace it = haptel::input_tools;

struct ShowArgs {
  std::string config;
  std::vector<std::string> sets;
  it::ShowOptions options;
  bool fast = false;
  bool realtime = false;
};

void add_input(CLI::App& app) {
  CLI::App* input = app.add_subcommand("input", "Check the operator input (a Leap Motion, a recording) on its own");
  input->require_subcommand(1);
  auto a = std::make_shared<ShowArgs>();
  CLI::App* show = input->add_subcommand("show", "Run only the config's input plug-in and print its samples");
  show->add_option("config", a->config, "Trial config (YAML) whose input: section names the plug-in")->required();
  show->add_option("--n", a->options.n, "Samples to print (0: until Ctrl-C)")->capture_default_str();
  show->add_option("--rate", a->options.rate_hz, "Samples per second of runtime time")->capture_default_str();
  show->add_flag("--json", a->options.json, "One JSON object per line");
  auto* fast = show->add_flag("--fast", a->fast, "Simulated clock, no waiting (default when run.mode is fast)");
  show->add_flag("--realtime", a->realtime, "Paced by the wall clock (default when run.mode is realtime)")
      ->excludes(fast);
  show->add_option("--set", a->sets, "Override a config value: key.path=value (repeatable)");
  show->callback([a] {
    if (a->fast) a->options.pacing = it::Pacing::Fast;
    if (a->realtime) a->options.pacing = it::Pacing::Realtime;
    haptel::loop::install_signal_handlers();
    std::unique_ptr<it::InputSession> session;
    try {
      session = it::InputSession::from_config(a->config, a->sets, std::cerr);
    } catch (const std::exception& e) {
      throw haptel::app::Exit(2, e.what());
    }
    try {
      it::show(*session, a->options, std::cout, haptel::loop::stop_requested());
    } catch (const std::invalid_argument& e) {
      throw haptel::app::Exit(2, e.what());
    } catch (const std::exception& e) {
      throw haptel::app::Exit(3, e.what());
    }
    haptel::app::command_exit_code() = 0;
  });
}

}  // namespace

HAPTEL_CLI_COMMAND("input", add_input);
