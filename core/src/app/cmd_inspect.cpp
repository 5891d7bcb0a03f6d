// `haptel inspect URDF [--q q1,...,q6] [--tip LINK] [--json]`: the robot model at one configuration.
// Thin on purpose: the work is haptel::model::run_inspect (unit tested).
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "model/inspect.hpp"

namespace {

void add_inspect(CLI::App& app) {
  struct Args {
    haptel::model::InspectOptions options;
    std::string q_text;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd =
      app.add_subcommand("inspect", "Print a URDF chain, joint limits, tip pose, Jacobian and gravity torques at q");
  cmd->add_option("urdf", args->options.urdf, "URDF file")->required();
  cmd->add_option("--q", args->q_text, "joint positions q1,...,q6 in rad (default: all zero)");
  cmd->add_option("--tip", args->options.tip, "tip link of the chain (hand = arm + sensor + hand, tool0 = arm alone)")
      ->capture_default_str();
  cmd->add_flag("--json", args->options.json, "print one JSON object instead of text");
  cmd->callback([args] {
    if (!args->q_text.empty()) {
      std::string error;
      if (!haptel::model::parse_joint_list(args->q_text, args->options.q, error)) {
        throw haptel::app::Exit(2, "inspect: --q: " + error);
      }
    }
    haptel::app::command_exit_code() = haptel::model::run_inspect(args->options, std::cout, std::cerr);
  });
}

}  // namespace

HAPTEL_CLI_COMMAND("inspect", add_inspect);
