// `haptel bench sim`: how much faster than real time a scene simulates at 1 kHz physics, as a library.
//
// Two modes:
//   backend  -- the simulation backend alone, driven through the real plug-in loader and its C vtable,
//               with a fixed scripted motion: the paper's task done blind (over the target, down through
//               the obstacles, grasp, lift; repeated), or a sweep through the clutter when the scene has
//               no target. A protective stop ends a trial and the next starts in a fresh world (as an
//               experiment runs them); only the stepping is timed, not the building of worlds;
//   runtime  -- a whole trial (run_trial: estimators, ground truth, haptics, logging) in --fast mode
//               on the given scene: one trial covering the simulated time, driven (without --config) by
//               the default config with the looped recording recordings/sweep_loop.csv, which keeps the
//               hand moving among the obstacles with contacts. Its wall time includes the trial's setup
//               (config, plug-ins, model, worlds) and shutdown, also reported on their own.
// Both report real_time_factor = simulated seconds / wall seconds and where the time goes (the
// backend's own profile: physics steps, camera rendering, video encoding, the rest).
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

namespace haptel::bench {

struct SimBenchOptions {
  std::string scene;      // scene YAML (absolute, relative to the working folder, or to the assets)
  double seconds = 20.0;  // simulated time
  bool camera = false;    // render the wrist camera (and encode its video)
  bool runtime = true;    // whole-runtime mode (the figure); false = the backend alone
  std::string config;     // runtime mode: trial config ("" = the default config)
  std::string urdf;       // "" = the shipped assets/urdf/ur5.urdf
  std::string backend = "bullet";
  uint64_t seed = 1;
};

struct SimBenchResult {
  std::string mode;    // "backend" | "runtime"
  std::string scene;   // resolved path
  double seconds = 0;  // simulated time covered
  bool camera = false;
  double wall_s = 0;  // the timed loop (backend mode) or the whole trial (runtime mode)
  double real_time_factor = 0;
  // From the backend's profile (its host log line "profile: ..."); negative when it logged none.
  long long physics_steps = -1;
  double physics_s = -1, camera_render_s = -1, camera_video_s = -1, backend_other_s = -1;
  int camera_frames = -1;
  double outside_backend_s = 0;  // wall time not spent inside the backend (driver loop / rest of the runtime)
  std::string backend_profile;   // the raw profile line
  std::string outcome;           // runtime mode: the trial's outcome; backend mode: the protective stops
  long long cycles = 0;          // control periods run
  long long contact_cycles =
      0;               // periods with a contact (backend: a true contact; runtime: the ground truth's gt_arm/gt_hand)
  std::string motion;  // what drove the arm
  int trials = 0;      // worlds (backend mode) or trials (runtime mode) run
  // Runtime mode: where the wall time goes. wall_s = setup_s + loop_s + shutdown_s.
  double setup_s = 0, loop_s = 0, shutdown_s = 0;
  double steady_real_time_factor = 0;  // seconds / loop_s: the rate once running
  double backend_s = 0;                // the backend's read_state time (physics, camera, bookkeeping)
  double runtime_us_per_cycle = 0;     // (loop_s - backend_s) per control cycle: the runtime's own work
};

// Throws std::runtime_error (with a message naming what was wrong) on a bad scene, a missing plug-in, ...
SimBenchResult run_sim_bench(const SimBenchOptions& options);

void print_sim_bench(const SimBenchResult& result, bool json, std::ostream& out);

// Parses a backend "profile: ..." log line into `r` (the fields above); false if it is not one.
bool parse_backend_profile(const std::string& line, SimBenchResult& r);

}  // namespace haptel::bench
