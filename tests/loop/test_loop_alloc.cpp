// No heap allocation inside the control cycle once running: a replaced global operator new counts the
// allocations made by the loop's thread (the log writer thread allocates freely, off the loop), and the
// count must not grow between cycle 20 and the last cycle. This covers everything the loop thread runs:
// the backend and input plug-ins (real .so files), the pipeline, the haptic lane and the log push.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>

#include "alloc_counter.hpp"
#include "loop/runtime.hpp"

namespace fs = std::filesystem;

TEST(LoopAllocations, NonePerCycleOnceRunning) {
  setenv("HAPTEL_PLUGIN_PATH", (std::string(HAPTEL_LOOP_FIXTURE_DIR) + ":" + HAPTEL_BUILD_PLUGIN_DIR).c_str(), 1);
  const fs::path dir = fs::temp_directory_path() / ("haptel_alloc_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path cfg = dir / "trial.yaml";
  // clutched motion with a wrench on the sensor, so every stage does real work
  std::ofstream(cfg) << "backend: {plugin: fake, wrench_S: [12, -3, 4, 0.1, 0, 0], wrench_start_s: 0.5}\n"
                     << "input: {plugin: scripted_input, clutch_on_s: 0.05}\n"
                     << "haptics:\n  - plugin: capture_haptic\n    file: " << (dir / "frames.csv").string() << "\n"
                     << "robot: {urdf: " << HAPTEL_URDF << "}\n";
  haptel::loop::RunOptions o;
  o.config_path = cfg.string();
  o.out_dir = (dir / "out").string();
  o.max_cycles = 400;
  long long at_20 = -1, at_end = -1;
  o.on_cycle = [&](const haptel::loop::CycleView& v) {
    if (v.cycle == 20) at_20 = haptel_test::allocations_this_thread();
    if (v.cycle == 399) at_end = haptel_test::allocations_this_thread();
  };
  haptel::log::TrialSummary s;
  std::string error;
  ASSERT_EQ(haptel::loop::run_trial(o, s, error), 0) << error;
  ASSERT_GT(at_20, 100) << "the counter must see the setup's allocations, else it counts nothing";
  EXPECT_EQ(at_end - at_20, 0) << "allocations on the loop thread in 379 cycles";
  fs::remove_all(dir);
}
