// The leap plug-in, loaded as the real .so and driven through its C vtable, against the Leap service
// emulator (a real WebSocket server on loopback). Assertions are on behaviour (what sample() returns,
// what the emulator received); waits are hang guards only, never the thing under test.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <haptel/sdk/types.hpp>
#include <numbers>
#include <regex>

#include "leap_emulator.hpp"
#include "leap_test_frames.hpp"
#include "plugin_harness.hpp"
#include "temp_file.hpp"

namespace {

using haptel::testing::LeapEmulator;
using haptel::testing::LeapEmulatorScript;
using haptel::testing::TestHand;
using haptel::testing::wait_until;
using haptel_test::InputInstance;
using haptel_test::InputLibrary;
using haptel_test::TestHost;
using std::numbers::pi;

const InputLibrary& library() {
  static const InputLibrary lib(HAPTEL_LEAP_PLUGIN);
  return lib;
}

haptel_hand_sample sample(InputInstance& in) {
  haptel_hand_sample s;
  EXPECT_EQ(in.sample(1'000'000'000, s), HAPTEL_OK);
  return s;
}

Eigen::Vector3d position(const haptel_hand_sample& s) { return haptel::sdk::T_L_H(s).translation(); }

// A right hand, palm down, fingers forward, index straight, at x_mm to the right: L position x_mm/1000.
TestHand right_at(double x_mm, double pinch = 0.0) {
  TestHand h;
  h.id = 5;
  h.palm_mm = {x_mm, 200, 0};
  h.dip_mm = {x_mm, 200, -70};
  h.btip_mm = {x_mm, 200, -90};
  h.pinch = pinch;
  return h;
}

std::map<std::string, std::string> params_for(const LeapEmulator& emu) {
  return {{"port", std::to_string(emu.port())}, {"reconnect_min_s", "0.02"}, {"reconnect_max_s", "0.2"}};
}

bool at_x(InputInstance& in, double x_m) {
  const haptel_hand_sample s = sample(in);
  return s.tracking_valid == 1 && std::abs(position(s).x() - x_m) < 1e-9;
}

bool untracked(InputInstance& in) { return sample(in).tracking_valid == 0; }

// Waits until the frame produced by `done` shows up, after allowing the emulator one more frame.
void step(LeapEmulator& emu, InputInstance& in, const std::function<bool(InputInstance&)>& shows) {
  emu.send_next();
  ASSERT_TRUE(wait_until([&] { return shows(in); })) << "frame " << emu.frames_sent() << " never showed";
}

TEST(InputLeapPlugin, ParsesEveryServedFrameAndAppliesTheTrackingRules) {
  TestHand left = right_at(-150);
  left.type = "left";
  left.id = 6;
  TestHand unsure = right_at(40);
  unsure.confidence = 0.05;
  TestHand bent = right_at(70);
  bent.dip_mm = {70, 200, -70};
  bent.btip_mm = {70, 180, -70};  // distal bone pointing down, towards the palm side: 90°
  LeapEmulatorScript script;
  script.step_mode = true;
  script.frames = {haptel::testing::frame_json(1, 1000, {right_at(10)}),
                   haptel::testing::frame_json(2, 2000, {}),  // no hand
                   haptel::testing::frame_json(3, 3000, {right_at(20)}),
                   haptel::testing::frame_json(4, 4000, {left}),  // only the other hand
                   haptel::testing::frame_json(5, 5000, {right_at(30)}),
                   haptel::testing::frame_json(6, 6000, {unsure}),       // low confidence
                   haptel::testing::frame_json(7, 7000, {left, bent})};  // both hands: the right one
  LeapEmulator emu(script);
  TestHost host;
  auto params = params_for(emu);
  params["stale_timeout_s"] = "30";  // frames come only when the test allows them
  InputInstance in(library(), host, params);
  ASSERT_TRUE(in.ok()) << in.create_error();
  haptel_hand_sample before;
  EXPECT_EQ(in.sample(0, before), HAPTEL_E_STATE);
  ASSERT_EQ(in.start(), HAPTEL_OK);
  ASSERT_TRUE(wait_until([&] { return emu.client_messages().size() >= 2; }));
  EXPECT_THAT(emu.client_messages(), ::testing::ElementsAre(R"({"background":true})", R"({"focused":true})"));

  step(emu, in, [](InputInstance& i) { return at_x(i, 0.010); });
  step(emu, in, untracked);
  EXPECT_NEAR(position(sample(in)).x(), 0.010, 1e-12);  // the last tracked pose is held
  step(emu, in, [](InputInstance& i) { return at_x(i, 0.020); });
  step(emu, in, untracked);
  step(emu, in, [](InputInstance& i) { return at_x(i, 0.030); });
  step(emu, in, untracked);
  step(emu, in, [](InputInstance& i) { return at_x(i, 0.070); });
  const haptel_hand_sample s = sample(in);
  EXPECT_NEAR(s.g_h, pi / 2, 1e-12);
  EXPECT_EQ(s.clutch, 0);  // clutch_source key: the terminal's job
  // Palm down, fingers forward: H = x right, y down, z forward.
  Eigen::Matrix3d expected;
  expected << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  EXPECT_NEAR((haptel::sdk::T_L_H(s).linear() - expected).norm(), 0.0, 1e-12);
  EXPECT_NEAR(position(s).y(), 0.0, 1e-12);
  EXPECT_NEAR(position(s).z(), 0.200, 1e-12);

  in.stop();
  EXPECT_TRUE(host.contains("service 2.3.1+33747 speaks protocol v6")) << host.dump();
  EXPECT_TRUE(host.contains("stopped: connections=1 frames=7 rejected=0 tracked=4")) << host.dump();
}

TEST(InputLeapPlugin, PinchClutchAndRecording) {
  LeapEmulatorScript script;
  script.step_mode = true;
  script.frames = {haptel::testing::frame_json(1, 1000, {right_at(10, 0.95)}),
                   haptel::testing::frame_json(2, 2000, {right_at(20, 0.5)})};
  LeapEmulator emu(script);
  const haptel::testing::TempFile rec("rec.jsonl", "");
  auto params = params_for(emu);
  params["clutch_source"] = "pinch";
  params["stale_timeout_s"] = "30";
  params["record_to"] = rec.path();
  InputInstance in(library(), params);
  ASSERT_TRUE(in.ok()) << in.create_error();
  in.start();
  step(emu, in, [](InputInstance& i) { return at_x(i, 0.010); });
  EXPECT_EQ(sample(in).clutch, 1);  // pinch 0.95 > 0.8
  step(emu, in, [](InputInstance& i) { return at_x(i, 0.020); });
  EXPECT_EQ(sample(in).clutch, 0);
  in.stop();
  // The recording holds exactly the served frames, one per line (the version message is not a frame).
  std::ifstream file(rec.path());
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(file, line)) lines.push_back(line);
  EXPECT_EQ(lines, script.frames);
}

TEST(InputLeapPlugin, DropMidStreamLosesTrackingThenReconnectsAndParsesEveryFrame) {
  LeapEmulatorScript script;
  for (int i = 0; i < 40; ++i) script.frames.push_back(haptel::testing::frame_json(i, 1000 * i, {right_at(i)}));
  script.drop_after = 15;
  script.freeze_after_drop = true;  // the service stays away until the test says so
  LeapEmulator emu(script);
  TestHost host;
  auto params = params_for(emu);
  params["stale_timeout_s"] = "30";  // so only the disconnection can explain tracking loss
  InputInstance in(library(), host, params);
  ASSERT_TRUE(in.ok()) << in.create_error();
  in.start();
  ASSERT_TRUE(wait_until([&] { return emu.dropped(); }));
  ASSERT_TRUE(wait_until([&] { return untracked(in); })) << "the drop never showed as tracking loss";
  EXPECT_NEAR(position(sample(in)).x(), 0.014, 1e-12);  // last pose before the drop, held
  EXPECT_EQ(emu.frames_sent(), 15u);
  emu.thaw();
  ASSERT_TRUE(wait_until([&] { return at_x(in, 0.039); })) << "never saw the last frame after reconnecting";
  EXPECT_EQ(emu.connections(), 2u);
  EXPECT_EQ(emu.frames_sent(), 40u);
  in.stop();
  EXPECT_TRUE(host.contains("stopped: connections=2 frames=40 rejected=0 tracked=40")) << host.dump();
  EXPECT_TRUE(host.contains("tracking lost; retrying in")) << host.dump();
}

TEST(InputLeapPlugin, StaleFramesLoseTracking) {
  LeapEmulatorScript script;
  script.step_mode = true;
  script.frames = {haptel::testing::frame_json(1, 1000, {right_at(10)})};
  LeapEmulator emu(script);
  auto params = params_for(emu);
  params["stale_timeout_s"] = "0.05";
  InputInstance in(library(), params);
  ASSERT_TRUE(in.ok());
  in.start();
  emu.send_next();
  // Connected, and the one frame arrives; then nothing: once older than the timeout, it is not trusted.
  ASSERT_TRUE(wait_until([&] { return emu.frames_sent() == 1; }));
  ASSERT_TRUE(wait_until([&] { return untracked(in) && std::abs(position(sample(in)).x() - 0.010) < 1e-9; }));
  const haptel_hand_sample s = sample(in);
  EXPECT_LT(s.t_ns, 1'000'000'000 - 50'000'000);  // stamped with the frame's age on the runtime clock
}

TEST(InputLeapPlugin, AFrozenServiceNeverBlocksSample) {
  LeapEmulatorScript script;
  script.step_mode = true;
  script.frames = {haptel::testing::frame_json(1, 1000, {right_at(10)}),
                   haptel::testing::frame_json(2, 2000, {right_at(20)})};
  LeapEmulator emu(script);
  emu.freeze();  // the service's thread is stuck before the plug-in even connects
  auto params = params_for(emu);
  params["stale_timeout_s"] = "30";
  InputInstance in(library(), params);
  ASSERT_TRUE(in.ok());
  in.start();
  // If sample() waited for the network this loop would hang here (the service cannot answer).
  for (int i = 0; i < 2000; ++i) ASSERT_EQ(sample(in).tracking_valid, 0);
  emu.thaw();
  step(emu, in, [](InputInstance& i) { return at_x(i, 0.010); });
  emu.freeze();                                                 // stuck mid-stream, connection open
  for (int i = 0; i < 2000; ++i) ASSERT_TRUE(at_x(in, 0.010));  // the latest sample, every time
  emu.thaw();
  step(emu, in, [](InputInstance& i) { return at_x(i, 0.020); });
}

TEST(InputLeapPlugin, NoServiceIsReportedNotFatal) {
  // A port nobody listens on: bind to get a free one, then close it.
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  const int port = ntohs(addr.sin_port);
  ::close(fd);
  TestHost host;
  InputInstance in(library(), host, {{"port", std::to_string(port)}, {"reconnect_min_s", "0.02"}});
  ASSERT_TRUE(in.ok());
  ASSERT_EQ(in.start(), HAPTEL_OK);
  ASSERT_TRUE(wait_until([&] { return host.contains("Is the Leap service running?"); })) << host.dump();
  EXPECT_EQ(sample(in).tracking_valid, 0);
  EXPECT_THAT(host.dump(), ::testing::HasSubstr("ws://127.0.0.1:" + std::to_string(port) + "/v6.json: "));
}

TEST(InputLeapPlugin, BadParametersFailCreate) {
  InputInstance hand(library(), {{"hand", "middle"}});
  EXPECT_EQ(hand.create_status(), HAPTEL_E_CONFIG);
  EXPECT_EQ(hand.create_error(), "hand: expected right, left or first, got 'middle'");
  InputInstance clutch(library(), {{"clutch_source", "foot"}});
  EXPECT_EQ(clutch.create_error(), "clutch_source: expected key or pinch, got 'foot'");
  InputInstance conf(library(), {{"min_confidence", "1.5"}});
  EXPECT_EQ(conf.create_error(), "min_confidence: expected a number in [0, 1], got 1.5");
  InputInstance port(library(), {{"port", "70000"}});
  EXPECT_EQ(port.create_error(), "port: expected 1..65535, got 70000");
}

}  // namespace
