// `haptel input show` and `haptel record leap` logic (core/src/input_tools): the real plug-ins found by
// the real registry, a real config file, a real WebSocket emulator.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <haptel/sdk/types.hpp>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "config/values.hpp"
#include "input_tools/input_session.hpp"
#include "input_tools/sample_format.hpp"
#include "leap_emulator.hpp"
#include "leap_test_frames.hpp"
#include "temp_file.hpp"

namespace {

using haptel::testing::TempFile;
namespace it = haptel::input_tools;

haptel_hand_sample make_sample() {
  haptel_hand_sample s{};
  s.struct_size = sizeof s;
  s.t_ns = 1'500'000'000;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // 90° about z
  T.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  haptel::sdk::from_isometry(T, s.T_L_H);
  s.g_h = 0.25;
  s.tracking_valid = 1;
  s.clutch = 0;
  return s;
}

TEST(InputTools, SampleAsJsonCarriesExactValues) {
  const auto j = nlohmann::json::parse(it::format_sample_json(make_sample()));
  EXPECT_EQ(j["t_ns"], 1500000000);
  EXPECT_EQ(j["t_s"], 1.5);
  EXPECT_EQ(j["p_L_m"], nlohmann::json::array({0.1, -0.2, 0.3}));
  const double h = std::sqrt(0.5);  // (0, 0, sin 45°, cos 45°)
  EXPECT_NEAR(j["q_L_H_xyzw"][0].get<double>(), 0.0, 1e-15);
  EXPECT_NEAR(j["q_L_H_xyzw"][1].get<double>(), 0.0, 1e-15);
  EXPECT_NEAR(j["q_L_H_xyzw"][2].get<double>(), h, 1e-15);
  EXPECT_NEAR(j["q_L_H_xyzw"][3].get<double>(), h, 1e-15);
  EXPECT_EQ(j["g_h_rad"], 0.25);
  EXPECT_EQ(j["tracking"], 1);
  EXPECT_EQ(j["clutch"], 0);
}

TEST(InputTools, SampleAsText) {
  EXPECT_EQ(it::format_sample_text(make_sample()),
            "t=1.500000 s  p_L=[+0.1000 -0.2000 +0.3000] m  q_L_H=[+0.0000 +0.0000 +0.7071 +0.7071]  g_h=0.250 rad  "
            "tracking=1  clutch=0");
}

std::string config_for(const std::string& input_block) { return "backend: {plugin: fake}\ninput:\n" + input_block; }

TEST(InputTools, ShowPlaysTheConfiguredRecording) {
  const TempFile csv("r.csv",
                     "t_s,x_m,y_m,z_m,qx,qy,qz,qw,g_h_rad,tracking,clutch\n"
                     "0.0,0.00,0,0.2,0,0,0,1,0.1,1,0\n"
                     "0.2,0.02,0,0.2,0,0,0,1,0.3,1,1\n");
  const TempFile cfg("c.yaml", config_for("  plugin: recorded_poses\n  file: " + csv.path() + "\n"));
  std::ostringstream log, out;
  auto session = it::InputSession::from_config(cfg.path(), {}, log);
  EXPECT_EQ(session->plugin_name(), "recorded_poses");
  it::ShowOptions o;
  o.n = 4;
  o.rate_hz = 10;
  o.json = true;
  o.pacing = it::Pacing::Fast;
  std::atomic<bool> stop{false};
  EXPECT_EQ(it::show(*session, o, out, stop), 4);
  std::istringstream lines(out.str());
  std::string line;
  std::vector<nlohmann::json> rows;
  while (std::getline(lines, line)) rows.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(rows.size(), 4u);
  // t = 0, 0.1 (half way), 0.2, 0.3 (held at the end).
  const double x[] = {0.0, 0.01, 0.02, 0.02}, g[] = {0.1, 0.2, 0.3, 0.3};
  const int clutch[] = {0, 0, 1, 1};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(rows[k]["t_ns"], k * 100000000LL);
    EXPECT_NEAR(rows[k]["p_L_m"][0].get<double>(), x[k], 1e-12) << k;
    EXPECT_NEAR(rows[k]["g_h_rad"].get<double>(), g[k], 1e-12) << k;
    EXPECT_EQ(rows[k]["clutch"], clutch[k]) << k;
  }
}

TEST(InputTools, AShippedConfigsRecordingIsFoundAsHaptelRunFindsIt) {
  // default.yaml names recordings/grasp_lift.csv relative to the asset folder, not the working directory.
  std::ostringstream log, out;
  auto session =
      it::InputSession::from_config(std::string(HAPTEL_SOURCE_DIR) + "/assets/configs/default.yaml", {}, log);
  it::ShowOptions o;
  o.n = 2;
  o.pacing = it::Pacing::Fast;
  std::atomic<bool> stop{false};
  EXPECT_EQ(it::show(*session, o, out, stop), 2) << log.str();
}

TEST(InputTools, BadInputBlockNamesFileLineAndKey) {
  const TempFile cfg("c.yaml", config_for("  plugin: recorded_poses\n  file: x.csv\n  speeed: 2\n"));
  std::ostringstream log;
  try {
    it::InputSession::from_config(cfg.path(), {}, log);
    FAIL() << "no error";
  } catch (const haptel::config::ConfigError& e) {
    EXPECT_THAT(e.what(),
                ::testing::StartsWith(cfg.path() + ":5: input.speeed: unknown key for plug-in 'recorded_poses'"));
  }
}

TEST(InputTools, RecordLeapWritesEveryFrameAndTheRecordingPlaysBack) {
  haptel::testing::LeapEmulatorScript script;
  for (int i = 0; i < 12; ++i) {
    haptel::testing::TestHand h;
    h.palm_mm = {10.0 * i, 200, 0};
    h.dip_mm = {10.0 * i, 200, -70};
    h.btip_mm = {10.0 * i, 200, -90};
    script.frames.push_back(haptel::testing::frame_json(100 + i, 1'000'000 + 10'000 * i, {h}));
  }
  haptel::testing::LeapEmulator emu(script);
  const TempFile rec("rec.jsonl", "");
  it::RecordOptions o;
  o.out = rec.path();
  o.port = emu.port();
  o.seconds = 30;  // hang guard; the watcher below ends it
  std::atomic<bool> stop{false};
  std::thread watcher([&] {
    haptel::testing::wait_until([&] {
      std::ifstream in(rec.path());
      return std::count(std::istreambuf_iterator<char>(in), {}, '\n') >= 12;
    });
    stop = true;
  });
  std::ostringstream status, log;
  const long frames = it::record_leap(o, status, log, stop);
  watcher.join();
  EXPECT_EQ(frames, 12);
  EXPECT_THAT(status.str(), ::testing::HasSubstr("wrote 12 frames to " + rec.path()));
  std::ifstream in(rec.path());
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  EXPECT_EQ(lines, script.frames);

  // Played back: 10 ms apart, x = 10 mm per frame, so at t = 55 ms the palm is at 55 mm.
  std::ostringstream play_log;
  auto player = it::InputSession::from_params("recorded_poses", {{"file", rec.path()}}, play_log);
  player->start();
  EXPECT_NEAR(haptel::sdk::T_L_H(player->sample(0)).translation().x(), 0.0, 1e-12);
  EXPECT_NEAR(haptel::sdk::T_L_H(player->sample(55'000'000)).translation().x(), 0.055, 1e-12);
  EXPECT_EQ(player->sample(55'000'000).clutch, 1);  // leap_jsonl default: clutch always
}

}  // namespace
