// The control loop end to end with real plug-ins (LoopFixture style): fixed cycle counts, the log's
// columns, fault paths that stop the robot first, clutch/hold behaviour, haptic frame scheduling,
// determinism, and SIGINT handling of the real executable.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "log/log_row.hpp"
#include "loop/runtime.hpp"
#include "model/robot_model.hpp"
#include "truth/ground_truth.hpp"

namespace fs = std::filesystem;
using namespace haptel;

namespace {

class Loop : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("HAPTEL_PLUGIN_PATH", (std::string(HAPTEL_LOOP_FIXTURE_DIR) + ":" + HAPTEL_BUILD_PLUGIN_DIR).c_str(), 1);
    dir_ = fs::temp_directory_path() / ("haptel_loop_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    loop::stop_requested().store(false);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string config(const std::string& backend_extra = "", const std::string& input_extra = "",
                     const std::string& rest = "") {
    const fs::path p = dir_ / "trial.yaml";
    std::ofstream(p) << "backend:\n  plugin: fake\n"
                     << backend_extra << "input:\n  plugin: scripted_input\n"
                     << input_extra
                     << "haptics:\n  - plugin: capture_haptic\n    file: " << (dir_ / "frames.csv").string() << "\n"
                     << "robot:\n  urdf: " << HAPTEL_URDF << "\n"
                     << rest;
    return p.string();
  }

  int run(const std::string& cfg, uint64_t cycles, log::TrialSummary& summary, std::string& error,
          std::function<void(const loop::CycleView&)> on_cycle = {}, const std::string& out = "out") {
    loop::RunOptions o;
    o.config_path = cfg;
    o.out_dir = (dir_ / out).string();
    o.max_cycles = cycles;
    o.on_cycle = std::move(on_cycle);
    return loop::run_trial(o, summary, error);
  }

  std::vector<std::string> lines(const fs::path& p) {
    std::ifstream in(p);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }

  fs::path dir_;
};

}  // namespace

TEST_F(Loop, RunsAFixedNumberOfCyclesAndLogsEachOne) {
  log::TrialSummary s;
  std::string error;
  uint64_t seen = 0;
  ASSERT_EQ(run(config(), 250, s, error, [&](const loop::CycleView& v) { EXPECT_EQ(v.cycle, seen++); }), 0) << error;
  EXPECT_EQ(seen, 250u);
  EXPECT_EQ(s.cycles, 250u);
  EXPECT_EQ(s.outcome, "completed");
  EXPECT_DOUBLE_EQ(s.period_s, 0.008);
  EXPECT_NEAR(s.duration_s, 2.0, 1e-9);
  const auto log_lines = lines(dir_ / "out" / "log.csv");
  ASSERT_EQ(log_lines.size(), 251u);
  std::string expected_header;
  for (const auto& name : log::column_names()) expected_header += (expected_header.empty() ? "" : ",") + name;
  EXPECT_EQ(log_lines[0], expected_header);
  EXPECT_EQ(log_lines[0].rfind("t,q1,q2,q3,q4,q5,q6,qd1,", 0), 0u);
  EXPECT_NE(log_lines[0].find(",w_fx,w_fy,w_fz,w_tx,w_ty,w_tz,ww_fx,"), std::string::npos);
  EXPECT_NE(log_lines[0].find(",D_x,D_y,D_z,D_qx,D_qy,D_qz,D_qw,E_x,"), std::string::npos);
  EXPECT_EQ(log_lines[1].rfind("0,", 0), 0u);  // t = 0 at the first cycle
  EXPECT_EQ(log_lines[2].rfind("0.008,", 0), 0u);
  ASSERT_TRUE(fs::exists(dir_ / "out" / "summary.json"));
  std::ifstream js(dir_ / "out" / "summary.json");
  std::stringstream ss;
  ss << js.rdbuf();
  EXPECT_NE(ss.str().find("\"cycles\": 250"), std::string::npos);
  EXPECT_NE(ss.str().find("\"name\": \"fake\""), std::string::npos);
}

// The ground truth runs on a worker thread one step behind the loop; every observed row must still hold
// the ground truth of its own cycle's joint angles (the arm moves, so the distance to the table changes
// every cycle and a row paired with a neighbour's truth would differ).
TEST_F(Loop, EachRowHoldsTheGroundTruthOfItsOwnCycle) {
  model::ModelSpec spec;
  spec.urdf_path = HAPTEL_URDF;
  const model::RobotModel model(spec);
  config::Values truth_values = truth::default_truth_values();
  // Distances unsaturated, and only the links that move with the hand's descent.
  truth_values.set("truth.distance_cutoff", "2.0");
  truth_values.set("truth.ignore_links", "base_link,shoulder_link,upper_arm_link");
  truth::GroundTruth direct(model, HAPTEL_URDF, "", truth_values);
  direct.set_forces_known(true);  // the fake backend reports true contacts (none)
  log::TrialSummary s;
  std::string error;
  int compared = 0;
  double dist_first = 0, dist_last = 0;
  const auto check = [&](const loop::CycleView& v) {
    log::LogRow want;
    want.clear();
    direct.update(Eigen::Map<const Eigen::Matrix<double, 6, 1>>(v.state.q), {}, want);
    for (int c = log::col::gt_arm; c <= log::col::gt_dist; ++c)
      if (!std::isnan(want[c]) || !std::isnan(v.row[c])) {
        EXPECT_EQ(v.row[c], want[c]) << "cycle " << v.cycle << " column " << c;
      }
    if (compared++ == 0) dist_first = want[log::col::gt_dist];
    dist_last = want[log::col::gt_dist];
  };
  ASSERT_EQ(run(config("", "  velocity_H: [0, 0, 0.1]\n",
                       "truth:\n  distance_cutoff: 2.0\n  ignore_links: base_link,shoulder_link,upper_arm_link\n"),
                200, s, error, check),
            0)
      << error;
  EXPECT_EQ(compared, 200);
  EXPECT_GT(std::abs(dist_last - dist_first), 0.05) << "the arm must move relative to the table";
}

TEST_F(Loop, BackendFaultStopsTheRobotAndStillWritesTheSummary) {
  log::TrialSummary s;
  std::string error;
  EXPECT_EQ(run(config("  fault_at_cycle: 40\n"), 500, s, error), loop::kExitFault);
  EXPECT_EQ(s.outcome, "fault");
  EXPECT_EQ(s.cycles, 40u);
  EXPECT_NE(s.outcome_detail.find("injected fault at cycle 40"), std::string::npos) << s.outcome_detail;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "summary.json"));
  EXPECT_EQ(lines(dir_ / "out" / "log.csv").size(), 41u);
  // the haptic displays were zeroed and stopped on the way out
  const auto frames = lines(dir_ / "frames.csv");
  ASSERT_GE(frames.size(), 3u);
  EXPECT_EQ(frames.back(), "stop");
}

TEST_F(Loop, NonFiniteStateIsAFault) {
  log::TrialSummary s;
  std::string error;
  EXPECT_EQ(run(config("  nan_at_cycle: 10\n"), 500, s, error), loop::kExitFault);
  EXPECT_EQ(s.outcome, "fault");
  ASSERT_EQ(s.safety_events.size(), 1u);
  EXPECT_EQ(s.safety_events[0].detail, "non-finite value in the robot state");
}

TEST_F(Loop, RobotProtectiveStopEndsTheTrialWithThatOutcome) {
  log::TrialSummary s;
  std::string error;
  EXPECT_EQ(run(config("  protective_stop_at_cycle: 30\n"), 500, s, error), loop::kExitOk);
  EXPECT_EQ(s.outcome, "protective_stop");
  EXPECT_NE(s.outcome_detail.find("injected protective stop"), std::string::npos);
}

TEST_F(Loop, UnknownPluginIsAUsageError) {
  const fs::path p = dir_ / "bad.yaml";
  std::ofstream(p) << "backend: {plugin: warp_drive}\ninput: {plugin: scripted_input}\nrobot: {urdf: " << HAPTEL_URDF
                   << "}\n";
  log::TrialSummary s;
  std::string error;
  EXPECT_EQ(run(p.string(), 10, s, error), loop::kExitUsage);
  EXPECT_NE(error.find(p.string() + ":1: backend.plugin: no backend plug-in named 'warp_drive'"), std::string::npos)
      << error;
}

TEST_F(Loop, HoldsUntilClutchedThenFollowsAndHoldsOnTrackingLoss) {
  log::TrialSummary s;
  std::string error;
  const std::string cfg = config("", "  clutch_on_s: 0.2\n  tracking_lost_from_s: 1.0\n  tracking_lost_to_s: 1.2\n");
  double moved_norm = 0;
  ASSERT_EQ(run(cfg, 200, s, error,
                [&](const loop::CycleView& v) {
                  double n = 0;
                  for (int i = 0; i < 6; ++i) n += v.row[log::col::cmd_qd + i] * v.row[log::col::cmd_qd + i];
                  if (v.t_s < 0.19 || (v.t_s >= 1.0 && v.t_s < 1.19)) {
                    EXPECT_EQ(n, 0.0) << "robot moved at t=" << v.t_s << " (not clutched or tracking lost)";
                  }
                  if (v.t_s > 0.4 && v.t_s < 0.9) moved_norm = std::max(moved_norm, n);
                }),
            0)
      << error;
  EXPECT_GT(moved_norm, 1e-6) << "the robot never followed the clutched hand";
}

TEST_F(Loop, SameConfigAndSeedGiveByteIdenticalLogs) {
  log::TrialSummary s1, s2;
  std::string e1, e2;
  const std::string cfg = config("", "  clutch_on_s: 0.1\n");
  ASSERT_EQ(run(cfg, 300, s1, e1, {}, "a"), 0) << e1;
  ASSERT_EQ(run(cfg, 300, s2, e2, {}, "b"), 0) << e2;
  std::ifstream a(dir_ / "a" / "log.csv"), b(dir_ / "b" / "log.csv");
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  EXPECT_GT(sa.str().size(), 1000u);
  EXPECT_EQ(sa.str(), sb.str());
}

TEST_F(Loop, HapticFramesAtThePeriodAndAtOnceOnOnset) {
  // A 20 N push on the hand along x of the sensor from t = 1.1 s: the forearm channel goes active
  // between two 200 ms frames, and must get a frame at that very cycle. The fake reports the state at
  // the end of its step, so runtime cycle k (t = k * 8 ms) sees the push from k + 1 = 138 on: t = 1.096 s.
  log::TrialSummary s;
  std::string error;
  const std::string cfg = config("  wrench_S: 20,0,0,0,0,0\n  wrench_start_s: 1.1\n", "  clutch_on_s: 100\n");
  ASSERT_EQ(run(cfg, 200, s, error), 0) << error;
  const auto frames = lines(dir_ / "frames.csv");
  std::vector<long long> forearm_t;
  bool onset_seen = false;
  for (const auto& f : frames) {
    if (f == "stop") continue;
    long long t = 0;
    unsigned site = 0;
    double m[4] = {};
    ASSERT_EQ(std::sscanf(f.c_str(), "%lld,%u,%lf,%lf,%lf,%lf", &t, &site, &m[0], &m[1], &m[2], &m[3]), 6) << f;
    if (site != 0) continue;
    forearm_t.push_back(t);
    if (t < 1096000000LL) {
      EXPECT_EQ(std::max({m[0], m[1], m[2], m[3]}), 0.0) << "vibration before the push at " << t;
    }
    if (t == 1096000000LL) {
      onset_seen = true;
      EXPECT_GT(std::max({m[0], m[1], m[2], m[3]}), 0.5) << "onset frame should carry the push";
    }
  }
  EXPECT_TRUE(onset_seen) << "no frame at the onset cycle";
  ASSERT_GE(forearm_t.size(), 8u);
  EXPECT_EQ(forearm_t[0], 0);
  EXPECT_EQ(forearm_t[1], 200000000);
  EXPECT_EQ(forearm_t[2], 400000000);
}

namespace {
// Starts a realtime run, waits until it logs, sends `signal_number` and checks what it leaves.
void interrupt_a_run(int signal_number, int expected_exit) {
  const fs::path out =
      fs::temp_directory_path() / ("haptel_signal_" + std::to_string(::getpid()) + "_" + std::to_string(signal_number));
  fs::remove_all(out);
  const fs::path cfg = out.string() + ".yaml";
  std::ofstream(cfg) << "backend: {plugin: fake}\ninput: {plugin: scripted_input}\nrobot: {urdf: " << HAPTEL_URDF
                     << "}\n";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    setenv("HAPTEL_PLUGIN_PATH", HAPTEL_LOOP_FIXTURE_DIR, 1);
    execl(HAPTEL_EXE, HAPTEL_EXE, "run", cfg.c_str(), "--realtime", "--duration", "60", "--out", out.c_str(), "-q",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // wait until the run is logging, then interrupt it
  for (int i = 0; i < 200 && !fs::exists(out / "log.csv"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_EQ(kill(child, signal_number), 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), expected_exit);  // 128 + the signal, as a shell reports it
  std::ifstream js(out / "summary.json");
  std::stringstream ss;
  ss << js.rdbuf();
  EXPECT_NE(ss.str().find("\"outcome\": \"interrupted\""), std::string::npos) << ss.str();
  EXPECT_NE(ss.str().find("\"exit_code\": " + std::to_string(expected_exit)), std::string::npos) << ss.str();
  // every cycle the summary counts is in the log
  std::ifstream log(out / "log.csv");
  long rows = -1;
  for (std::string l; std::getline(log, l);) ++rows;
  EXPECT_NE(ss.str().find("\"cycles\": " + std::to_string(rows)), std::string::npos) << "log rows " << rows;
  EXPECT_GT(rows, 10);
  fs::remove_all(out);
  fs::remove(cfg);
}
}  // namespace

TEST(Signals, SigintLeavesACompleteSummaryAndExits130) { interrupt_a_run(SIGINT, 130); }

TEST(Signals, SigtermLeavesACompleteSummaryAndExits143) { interrupt_a_run(SIGTERM, 143); }
