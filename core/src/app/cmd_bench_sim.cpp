// `haptel bench sim --scene SCENE [--seconds T] [--camera on|off] [--config FILE | --backend-only] [--json]`:
// the real-time factor of a scene at 1 kHz physics with the whole runtime on, or of the backend alone.
// Thin on purpose: the work is haptel::bench::run_sim_bench.
// `bench` is a parent shared with other benchmarks (cycle, contacts, merge): whoever registers first
// creates it.
#include <iostream>
#include <memory>
#include <string>

#include "bench/sim_bench.hpp"
#include "commands.hpp"

namespace {

void add_bench_sim(CLI::App& app) {
  struct Args {
    haptel::bench::SimBenchOptions options;
    std::string camera = "off";
    bool json = false;
    bool backend_only = false;
    bool runtime_flag = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = haptel::app::bench_parent(app)->add_subcommand(
      "sim",
      "Real-time factor of a simulated scene at 1 kHz physics: one whole --fast trial (estimators, ground "
      "truth, haptics, logging), or with --backend-only the backend alone (a scripted sweep of the arm)");
  cmd->add_option("--scene", args->options.scene, "scene YAML or name (e.g. scenes/soft_target_a.yaml, soft_target_a)")
      ->required();
  cmd->add_option("--seconds", args->options.seconds, "simulated seconds")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--camera", args->camera, "render the wrist camera and encode its video")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  auto* backend_only =
      cmd->add_flag("--backend-only", args->backend_only, "time the Bullet plug-in alone, without the runtime");
  // The default since the whole runtime became the default mode; kept so that scripts naming it still run.
  cmd->add_flag("--runtime", args->runtime_flag, "time the whole runtime (the default)")->excludes(backend_only);
  cmd->add_option("--config", args->options.config, "trial config (default: the default config)")
      ->excludes(backend_only);
  cmd->add_option("--seed", args->options.seed, "random seed")->capture_default_str();
  cmd->add_flag("--json", args->json, "print one JSON object (key real_time_factor)");
  cmd->callback([args] {
    args->options.camera = args->camera == "on";
    args->options.runtime = !args->backend_only;
    try {
      const auto result = haptel::bench::run_sim_bench(args->options);
      haptel::bench::print_sim_bench(result, args->json, std::cout);
    } catch (const std::exception& e) {
      throw haptel::app::Exit(2, std::string("bench sim: ") + e.what());
    }
  });
}

}  // namespace

HAPTEL_CLI_COMMAND("bench_sim", add_bench_sim);
