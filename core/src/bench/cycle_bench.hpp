// `haptel bench cycle`: times one whole control cycle — estimation (static and momentum observer), haptic
// map, clutch, pose map, one DLS IK step, limits, grasp map, safety, i.e. Pipeline::cycle — over N cycles
// of a synthetic teleoperation (the operator's hand drawing a smooth 3-D Lissajous path with the clutch
// held, the robot a perfect velocity servo, periodic contacts on the hand), and in the same run the
// paper's approach as the baseline: the same cycle plus a full KDL ChainIkSolverPos_LMA solve to T_B_D
// per cycle, the robot then following q̇ = K_p (q_LMA − q). The baseline therefore also contains our
// DLS step (a fraction of a microsecond), which makes the reported ratio conservative.
//
// Heap allocations are counted through a caller-supplied counter of global operator new calls (the
// haptel executable replaces the global allocator, core/src/app/alloc_counter.cpp); without one they are
// reported as not measured.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>

namespace haptel::bench {

struct BenchCycleOptions {
  int cycles = 20000;
  int warmup_cycles = 200;
  std::string urdf_path;
  double dt_s = 0.008;  // UR5 CB3 control period
  std::uint64_t (*heap_allocations)() = nullptr;
};

struct CycleTiming {
  double median_us = 0, p99_us = 0, max_us = 0;
  double heap_allocs_per_cycle = -1;  // < 0: not measured
  int cycles = 0;
};

struct BenchCycleResult {
  CycleTiming haptel;
  CycleTiming baseline;                                         // paper: full KDL LMA solve per cycle
  int baseline_ik_failures = 0;                                 // LMA solves that did not reach its tolerance
  double haptel_track_error_m = 0, baseline_track_error_m = 0;  // mean |p_D − p_E|, sanity of both loops
  int safety_stops = 0;                                         // cycles the safety monitor stopped (0 for a valid run)
  double ratio_median() const { return baseline.median_us / haptel.median_us; }
  double ratio_p99() const { return baseline.p99_us / haptel.p99_us; }
};

// Throws model::ModelError / config::ConfigError on a bad URDF.
BenchCycleResult run_bench_cycle(const BenchCycleOptions& options);

// Text for people, or one JSON object: median_us, p99_us, max_us, heap_allocs_per_cycle (haptel's), then
// "baseline": {...} with the same keys, ratio_median, ratio_p99, cycles.
void print_bench_cycle(const BenchCycleResult& result, bool json, std::ostream& out);

}  // namespace haptel::bench
