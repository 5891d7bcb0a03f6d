// The runtime's small parts on their own: the log row a cycle's result maps to, the task's success rule,
// the host services every plug-in is handed.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "loop/cycle_log.hpp"
#include "loop/task_monitor.hpp"
#include "plugin/host_services.hpp"

namespace col = haptel::log::col;
using haptel::stages::CycleResult;

namespace {

haptel_robot_state state_with(double base) {
  haptel_robot_state s{};
  s.struct_size = sizeof s;
  s.n_joints = 6;
  for (int i = 0; i < 6; ++i) {
    s.q[i] = base + i;
    s.qd[i] = base + 10 + i;
    s.current_A[i] = base + 20 + i;
    s.w_S[i] = base + 30 + i;
  }
  return s;
}

haptel_task_state held_at(double height_m) {
  haptel_task_state t{};
  t.struct_size = sizeof t;
  t.has_task = 1;
  t.object_held = 1;
  t.object_height_m = height_m;
  t.object_p_B[0] = 0.6;
  return t;
}

}  // namespace

TEST(CycleLog, EveryEstimateAndTheCommandLandInTheirColumns) {
  CycleResult r;
  r.estimate.tau << 1, 2, 3, 4, 5, 6;
  r.estimate.w_w_E << 7, 8, 9, 10, 11, 12;
  r.estimate.tau_k << -1, -2, -3, -4, -5, -6;
  r.estimate.isolation = 4;
  r.residual.setConstant(0.5);
  r.T_B_E.translation() << 0.4, -0.1, 0.3;
  r.T_B_E.linear() = Eigen::AngleAxisd(4.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  r.qd_command << 0.1, 0, 0, 0, 0, -0.1;
  r.clutch_engaged = true;
  r.command.g_r = 0.25;
  r.safety_code = 5;
  r.haptics.upper_arm_active = true;
  haptel_hand_sample hand{};
  hand.tracking_valid = 1;
  hand.g_h = 0.7;
  haptel::log::LogRow row;
  row.clear();
  haptel::loop::log_cycle(state_with(100), hand, r, row);
  EXPECT_EQ(row[col::q + 2], 102);
  EXPECT_EQ(row[col::w + 5], 135);
  EXPECT_EQ(row[col::tau + 3], 4);
  EXPECT_EQ(row[col::ww + 5], 12);
  EXPECT_EQ(row[col::tau_k + 1], -2);
  EXPECT_EQ(row[col::r + 4], 0.5);
  EXPECT_EQ(row[col::iso], 4);
  EXPECT_EQ(row[col::clutch], 1);
  EXPECT_EQ(row[col::tracking], 1);
  EXPECT_EQ(row[col::g_h], 0.7);
  EXPECT_EQ(row[col::g_r], 0.25);
  EXPECT_EQ(row[col::safety], 5);
  EXPECT_EQ(row[col::cmd_qd + 5], -0.1);
  EXPECT_EQ(row[col::ua_on], 1);
  EXPECT_EQ(row[col::fa_on], 0);
  EXPECT_DOUBLE_EQ(row[col::E + 1], -0.1);
  // 4 rad about z is (x y z w) = (0, 0, sin 2, cos 2) with cos 2 < 0; the log's sign has w >= 0.
  EXPECT_NEAR(row[col::E + 5], -std::sin(2.0), 1e-12);
  EXPECT_NEAR(row[col::E + 6], -std::cos(2.0), 1e-12);
}

TEST(CycleLog, AnUnreadableStateLogsWhatWasReadAndNoPoses) {
  CycleResult r;
  r.state_finite = false;
  r.estimate.tau_k.setConstant(std::nan(""));
  haptel::log::LogRow row;
  row.clear();
  haptel_hand_sample hand{};
  haptel::loop::log_cycle(state_with(0), hand, r, row);
  EXPECT_EQ(row[col::q + 5], 5);
  EXPECT_TRUE(std::isnan(row[col::tau_k]));
  EXPECT_TRUE(std::isnan(row[col::D]));
  EXPECT_TRUE(std::isnan(row[col::E + 6]));
}

TEST(TaskMonitor, SuccessNeedsTheObjectHeldHighEnoughForTheWholeHold) {
  haptel::loop::TaskMonitor m(0.05, 1.0);
  EXPECT_FALSE(m.known());
  EXPECT_TRUE(std::isnan(m.target_p_B().x()));
  EXPECT_FALSE(m.update(0.0, held_at(0.06)));
  EXPECT_TRUE(m.known());
  EXPECT_DOUBLE_EQ(m.target_p_B().x(), 0.6);
  EXPECT_FALSE(m.update(0.9, held_at(0.06)));
  EXPECT_FALSE(m.update(0.95, held_at(0.04)));  // dipped below: the hold starts over
  EXPECT_FALSE(m.update(1.0, held_at(0.06)));
  EXPECT_FALSE(m.update(1.99, held_at(0.06)));
  EXPECT_TRUE(m.update(2.0, held_at(0.06)));
  EXPECT_TRUE(m.done());
  EXPECT_DOUBLE_EQ(m.completion_time_s(), 2.0);
  EXPECT_FALSE(m.update(2.5, held_at(0.06)));  // completed once
  EXPECT_DOUBLE_EQ(m.completion_time_s(), 2.0);
}

TEST(TaskMonitor, ABackendWithoutATaskIsNeverKnown) {
  haptel::loop::TaskMonitor m(0.05, 1.0);
  haptel_task_state none{};
  EXPECT_FALSE(m.update(0.0, none));
  EXPECT_FALSE(m.known());
}

TEST(HostServices, PathsSeedClockAndMessagesReachThePlugin) {
  std::ostringstream printed;
  std::vector<std::string> kept;
  haptel::plugin::HostSettings s;
  s.urdf_path = "/robot.urdf";
  s.config_dir = "/configs";
  s.seed = 42;
  s.realtime = true;
  s.print_to = &printed;
  s.print_level = HAPTEL_LOG_WARN;
  s.on_message = [&kept](int32_t level, const std::string& who, const std::string& text) {
    kept.push_back(std::to_string(level) + who + text);
  };
  haptel::plugin::HostServices services(std::move(s));
  const haptel_host* host = services.host();
  EXPECT_EQ(host->struct_size, sizeof(haptel_host));
  EXPECT_STREQ(host->urdf_path, "/robot.urdf");
  EXPECT_STREQ(host->scene_path, "");
  EXPECT_STREQ(host->config_dir, "/configs");
  EXPECT_EQ(host->seed, 42u);
  EXPECT_EQ(host->realtime, 1);
  services.set_now(123);
  EXPECT_EQ(host->now_ns(host->ctx), 123);
  host->log(host->ctx, HAPTEL_LOG_INFO, "p", "quiet");
  host->log(host->ctx, HAPTEL_LOG_ERROR, "p", "loud");
  EXPECT_EQ(printed.str(), "[error] p: loud\n");
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0], std::to_string(HAPTEL_LOG_INFO) + "pquiet");
  EXPECT_EQ(services.warnings(), 1);
}
