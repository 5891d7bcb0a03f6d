// The real `haptel bench sim`, run as a user would: the JSON keys (real_time_factor and the breakdown of
// where the time went, parsed from the backend's own profile), both modes, and a clear refusal of a
// missing scene.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "run_command.hpp"

namespace {

using CliRun = haptel_test::CommandRun;

CliRun haptel(const std::string& args, bool with_stderr = true) {
  return haptel_test::run_command(std::string("'") + HAPTEL_BINARY + "' " + args +
                                  (with_stderr ? " 2>&1" : " 2>/dev/null"));
}

TEST(BenchSimCli, BackendModeReportsTheRealTimeFactorAndWhereTheTimeWent) {
  const CliRun r = haptel("bench sim --scene scenes/hard_target_a.yaml --seconds 1 --backend-only --json", false);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mode"], "backend");
  EXPECT_GT(j["real_time_factor"].get<double>(), 0.0);
  EXPECT_NEAR(j["simulated_s"].get<double>(), 1.0, 1e-9);
  EXPECT_EQ(j["physics_steps"].get<long long>(), 1000) << "1 kHz physics";
  EXPECT_EQ(j["cycles"].get<long long>(), 125) << "8 ms control period";
  EXPECT_GT(j["physics_s"].get<double>(), 0.0);
  EXPECT_LE(j["physics_s"].get<double>(), j["wall_s"].get<double>());
  EXPECT_EQ(j["camera_frames"].get<int>(), 0);
  EXPECT_GE(j["trials"].get<int>(), 1);
}

TEST(BenchSimCli, CameraOnRendersTenFramesPerSimulatedSecond) {
  const CliRun r =
      haptel("bench sim --scene scenes/validation_fig6.yaml --seconds 1 --camera on --backend-only --json", false);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["camera"].get<bool>());
  EXPECT_GE(j["camera_frames"].get<int>(), 10);
  EXPECT_GT(j["camera_render_s"].get<double>(), 0.0);
}

// The command line, nothing added: the whole runtime is timed, and a scene may be named as the
// scenes folder lists it.
TEST(BenchSimCli, TheDefaultModeTimesAWholeTrialOfASceneGivenByName) {
  const CliRun r = haptel("bench sim --scene soft_target_b --seconds 0.5 --json", false);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mode"], "runtime");
  EXPECT_GT(j["real_time_factor"].get<double>(), 0.0);
  EXPECT_NEAR(j["simulated_s"].get<double>(), 0.5, 0.01);
  EXPECT_EQ(j["physics_steps"].get<long long>(), std::llround(j["simulated_s"].get<double>() * 1000))
      << "the backend stepped the whole trial at 1 kHz";
  EXPECT_GE(j["outside_backend_s"].get<double>(), 0.0);
  EXPECT_NE(j["scene"].get<std::string>().find("scenes/soft_target_b.yaml"), std::string::npos) << j["scene"];
  EXPECT_EQ(haptel("bench sim --scene soft_target_b --backend-only --runtime").code, 2) << "two modes at once";
  EXPECT_NE(j["machine"].get<std::string>().find("logical cores"), std::string::npos) << "the machine is noted";
}

// The runtime mode's steady state: one trial of the looped sweep recording, which reaches the hard
// wall of target B after ~3 s and rubs along it without a protective stop; the wall time splits into
// setup + loop + shutdown, and the runtime's own per-cycle work is what the loop spent outside the
// backend.
TEST(BenchSimCli, RuntimeModeIsOneTrialOfTheLoopedSweepWithContactsAndSplitsTheWallTime) {
  const CliRun r = haptel("bench sim --scene scenes/hard_target_b.yaml --seconds 6 --runtime --json", false);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["trials"].get<int>(), 1) << j["outcome"];
  EXPECT_EQ(j["outcome"], "timeout") << "no protective stop, no early end";
  EXPECT_EQ(j["cycles"].get<long long>(), 750);
  EXPECT_GT(j["contact_cycles"].get<long long>(), 50) << "the hand rubs the wall";
  EXPECT_NE(j["motion"].get<std::string>().find("sweep_loop.csv looped"), std::string::npos);
  const double wall = j["wall_s"].get<double>(), setup = j["setup_s"].get<double>(), loop = j["loop_s"].get<double>(),
               shutdown = j["shutdown_s"].get<double>(), backend = j["backend_s"].get<double>();
  EXPECT_GT(setup, 0.0);
  EXPECT_GT(loop, 0.0);
  EXPECT_GE(shutdown, 0.0);
  EXPECT_NEAR(setup + loop + shutdown, wall, 1e-3);
  EXPECT_LT(backend, loop);
  EXPECT_NEAR(j["runtime_us_per_cycle"].get<double>(), 1e6 * (loop - backend) / 750.0, 0.15)
      << "JSON seconds carry 4 decimals";
  EXPECT_NEAR(j["real_time_factor"].get<double>(), 6.0 / wall, 0.01 * 6.0 / wall + 0.01);
  EXPECT_GT(j["steady_real_time_factor"].get<double>(), j["real_time_factor"].get<double>());
}

TEST(BenchSimCli, MissingSceneIsUsageWithAReason) {
  const CliRun r = haptel("bench sim --scene no_such_scene.yaml --seconds 1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("scene 'no_such_scene.yaml' not found"), std::string::npos) << r.out;
  EXPECT_EQ(haptel("bench sim --seconds 1").code, 2) << "--scene is required";
  EXPECT_EQ(haptel("bench sim --scene scenes/soft_target_a.yaml --camera maybe").code, 2);
}

}  // namespace
