// `haptel bench cycle [--cycles N] [--urdf FILE] [--json]`: times one whole control cycle against the
// paper's per-cycle KDL LMA solve. Thin on purpose: the work is haptel::bench::run_bench_cycle.
// `bench` is a parent shared with other benchmarks (sim, contacts, merge): whoever registers first
// creates it.
#include <iostream>
#include <memory>
#include <string>

#include "alloc_counter.hpp"
#include "bench/cycle_bench.hpp"
#include "commands.hpp"
#include "loop/runtime.hpp"

namespace {

void add_bench_cycle(CLI::App& app) {
  struct Args {
    haptel::bench::BenchCycleOptions options;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = haptel::app::bench_parent(app)->add_subcommand(
      "cycle",
      "Time one control cycle (both estimators, haptic map, clutch, DLS IK step, limits, safety) "
      "against the paper's full KDL LMA solve per cycle");
  cmd->add_option("--cycles", args->options.cycles, "timed cycles per run")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000000));
  cmd->add_option("--urdf", args->options.urdf_path, "robot model (default: the shipped assets/urdf/ur5.urdf)");
  cmd->add_flag("--json", args->json, "print one JSON object");
  cmd->callback([args] {
    args->options.heap_allocations = &haptel::app::heap_allocation_count;
    if (args->options.urdf_path.empty()) args->options.urdf_path = haptel::loop::asset_dir() + "/urdf/ur5.urdf";
    try {
      const auto result = haptel::bench::run_bench_cycle(args->options);
      haptel::bench::print_bench_cycle(result, args->json, std::cout);
    } catch (const std::exception& e) {
      throw haptel::app::Exit(2, std::string("bench cycle: ") + e.what());
    }
  });
}

}  // namespace

HAPTEL_CLI_COMMAND("bench_cycle", add_bench_cycle);
