// `haptel bench cycle`'s library half: a short run must be a valid closed loop for both controllers (no
// safety stop, every LMA solve converged, both tracking the hand), and the output must carry the keys
// users' scripts read. Speed itself is the benchmark's business, never asserted here.
#include <gtest/gtest.h>

#include <sstream>
#include <thread>

#include "bench/cycle_bench.hpp"
#include "log/machine.hpp"

using haptel::bench::BenchCycleOptions;
using haptel::bench::print_bench_cycle;
using haptel::bench::run_bench_cycle;

namespace {
std::uint64_t fake_counter() { return 0; }
}  // namespace

TEST(BenchCycle, ShortRunIsAValidClosedLoopAndPrintsTheKeys) {
  BenchCycleOptions o;
  o.cycles = 300;
  o.warmup_cycles = 10;
  o.urdf_path = HAPTEL_UR5_URDF;
  o.heap_allocations = &fake_counter;
  const auto r = run_bench_cycle(o);
  EXPECT_EQ(r.haptel.cycles, 300);
  EXPECT_EQ(r.baseline.cycles, 300);
  EXPECT_EQ(r.safety_stops, 0);
  EXPECT_EQ(r.baseline_ik_failures, 0);
  EXPECT_LT(r.haptel_track_error_m, 0.05);  // both follow a ±8 cm hand path with a K_p lag
  EXPECT_LT(r.baseline_track_error_m, 0.05);
  EXPECT_EQ(r.haptel.heap_allocs_per_cycle, 0.0);
  EXPECT_LE(r.haptel.median_us, r.haptel.p99_us);
  EXPECT_LE(r.haptel.p99_us, r.haptel.max_us);

  std::ostringstream json;
  print_bench_cycle(r, true, json);
  for (const char* key : {"\"median_us\"", "\"p99_us\"", "\"max_us\"", "\"heap_allocs_per_cycle\"", "\"baseline\"",
                          "\"ratio_median\"", "\"ratio_p99\"", "\"cycles\": 300"})
    EXPECT_NE(json.str().find(key), std::string::npos) << key << " in " << json.str();
  std::ostringstream text;
  print_bench_cycle(r, false, text);
  EXPECT_NE(text.str().find("median_us"), std::string::npos);
  // The machine the figures were measured on, in both forms.
  const std::string machine = haptel::log::machine_text(haptel::log::this_machine());
  EXPECT_NE(machine.find(std::to_string(std::thread::hardware_concurrency()) + " logical cores"), std::string::npos)
      << machine;
  EXPECT_NE(json.str().find("\"machine\": \"" + machine + "\""), std::string::npos) << json.str();
  EXPECT_NE(text.str().find("machine: " + machine), std::string::npos) << text.str();
}
