// The LeapC path: tracking events converted to frames (unit), and the leap plug-in reading through a
// stand-in libLeapC.so (fake_leapc.cpp) that it finds by searching folders and dlopen-ing, as it would
// the real one. Assertions on behaviour; waits are hang guards only.
#include <dlfcn.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <haptel/sdk/types.hpp>
#include <numbers>

#include "leap_emulator.hpp"
#include "leapc_abi.hpp"
#include "leapc_frame.hpp"
#include "plugin_harness.hpp"
#include "temp_file.hpp"

namespace {

using namespace haptel::leapc;
using haptel::testing::wait_until;
using haptel_test::InputInstance;
using haptel_test::InputLibrary;
using haptel_test::TestHost;
using std::numbers::pi;

LEAP_HAND right_hand_at(float x_mm, bool index_bent = false) {
  LEAP_HAND h{};
  h.id = 5;
  h.type = 1;
  h.confidence = 1.0f;
  h.pinch_strength = 0.25f;
  h.palm.position = {x_mm, 200.0f, 0.0f};
  h.palm.normal = {0.0f, -1.0f, 0.0f};
  h.palm.direction = {0.0f, 0.0f, -1.0f};
  h.digits[1].bones[3].prev_joint = {x_mm, 200.0f, -70.0f};
  h.digits[1].bones[3].next_joint = index_bent ? LEAP_VECTOR{x_mm, 180.0f, -70.0f} : LEAP_VECTOR{x_mm, 200.0f, -90.0f};
  // Other digits somewhere else, so reading the wrong one would show.
  h.digits[2].bones[3].prev_joint = {x_mm + 20, 230.0f, -60.0f};
  h.digits[2].bones[3].next_joint = {x_mm + 20, 260.0f, -60.0f};
  return h;
}

TEST(InputLeapC, TrackingEventBecomesAFrameInTheDeviceFrame) {
  LEAP_HAND hands[2] = {right_hand_at(30.0f), right_hand_at(-40.0f)};
  hands[1].type = 0;
  hands[1].id = 9;
  LEAP_TRACKING_EVENT ev{};
  ev.info.timestamp = 123456789;
  ev.tracking_frame_id = 77;
  ev.nHands = 2;
  ev.pHands = hands;
  const haptel::leap::LeapFrame f = haptel::leap::frame_from_leapc(ev);
  EXPECT_EQ(f.id, 77);
  EXPECT_EQ(f.timestamp_us, 123456789);
  ASSERT_EQ(f.n_hands, 2);
  EXPECT_TRUE(f.hands[0].is_right);
  EXPECT_FALSE(f.hands[1].is_right);
  EXPECT_EQ(f.hands[1].id, 9);
  EXPECT_DOUBLE_EQ(f.hands[0].pinch_strength, 0.25);
  EXPECT_TRUE(f.hands[0].palm_position_D_mm == Eigen::Vector3d(30, 200, 0));
  EXPECT_TRUE(f.hands[0].index_dip_D_mm == Eigen::Vector3d(30, 200, -70));  // digits[1] = index, bones[3] = distal
  EXPECT_TRUE(f.hands[0].index_btip_D_mm == Eigen::Vector3d(30, 200, -90));

  // Recorded as v6 JSON, it parses back to the same frame.
  const auto back = haptel::leap::parse_message(haptel::leap::to_v6_json(f));
  ASSERT_EQ(back.kind, haptel::leap::MessageKind::Frame);
  EXPECT_EQ(back.frame.timestamp_us, 123456789);
  ASSERT_EQ(back.frame.n_hands, 2);
  EXPECT_TRUE(back.frame.hands[0].index_btip_D_mm == f.hands[0].index_btip_D_mm);
  EXPECT_TRUE(back.frame.hands[1].palm_position_D_mm == f.hands[1].palm_position_D_mm);
  EXPECT_FALSE(back.frame.hands[1].is_right);
}

// The stand-in library, opened by the same path the plug-in finds: the same loaded object, so the test
// reaches its control functions.
struct FakeLeapC {
  void* lib = dlopen(HAPTEL_FAKE_LEAPC, RTLD_NOW | RTLD_LOCAL);
  template <typename F>
  F fn(const char* name) const {
    return reinterpret_cast<F>(dlsym(lib, name));
  }
  void reset() const { fn<void (*)()>("fake_leapc_reset")(); }
  void event(int32_t type) const { fn<void (*)(int32_t)>("fake_leapc_push_event")(type); }
  void tracking(const LEAP_HAND& h, int64_t id) const {
    fn<void (*)(const LEAP_HAND*, uint32_t, int64_t, int64_t)>("fake_leapc_push_tracking")(&h, 1, id, 1000 * id);
  }
  void fail_polls(eLeapRS rs) const { fn<void (*)(eLeapRS)>("fake_leapc_fail_polls_with")(rs); }
  uint64_t policy() const { return fn<uint64_t (*)()>("fake_leapc_policy")(); }
  int polls() const { return fn<int (*)()>("fake_leapc_polls")(); }
};

const FakeLeapC& fake() {
  static const FakeLeapC f;
  return f;
}

const InputLibrary& library() {
  static const InputLibrary lib(HAPTEL_LEAP_PLUGIN);
  return lib;
}

haptel_hand_sample sample(InputInstance& in) {
  haptel_hand_sample s;
  EXPECT_EQ(in.sample(1'000'000'000, s), HAPTEL_OK);
  return s;
}

bool at_x(InputInstance& in, double x_m) {
  const haptel_hand_sample s = sample(in);
  return s.tracking_valid == 1 && std::abs(haptel::sdk::T_L_H(s).translation().x() - x_m) < 1e-6;
}

std::map<std::string, std::string> leapc_params() {
  return {{"transport", "leapc"},
          {"leapc_search_path", "/nonexistent/haptel:" HAPTEL_FAKE_LEAPC_DIR},
          {"stale_timeout_s", "30"},
          {"reconnect_min_s", "0.02"}};
}

TEST(InputLeapC, PluginReadsThroughLeapCSetsBackgroundPolicyAndSurvivesConnectionLoss) {
  ASSERT_NE(fake().lib, nullptr) << dlerror();
  fake().reset();
  TestHost host;
  const haptel::testing::TempFile rec("leapc.jsonl", "");
  auto params = leapc_params();
  params["record_to"] = rec.path();
  InputInstance in(library(), host, params);
  ASSERT_TRUE(in.ok()) << in.create_error();
  ASSERT_EQ(in.start(), HAPTEL_OK);
  EXPECT_TRUE(host.contains("connecting to LeapC (" HAPTEL_FAKE_LEAPC_DIR "/libLeapC.so)")) << host.dump();
  fake().event(kEventConnection);
  ASSERT_TRUE(wait_until([] { return fake().policy() == kPolicyBackgroundFrames; }));
  fake().tracking(right_hand_at(10.0f), 1);
  ASSERT_TRUE(wait_until([&] { return at_x(in, 0.010); }));
  // Same conversion as the WebSocket path: palm down, fingers forward -> x right, y down, z forward.
  Eigen::Matrix3d expected;
  expected << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  EXPECT_NEAR((haptel::sdk::T_L_H(sample(in)).linear() - expected).norm(), 0.0, 1e-6);
  EXPECT_NEAR(sample(in).g_h, 0.0, 1e-3);

  fake().event(kEventConnectionLost);
  ASSERT_TRUE(wait_until([&] { return sample(in).tracking_valid == 0; }));
  fake().event(kEventConnection);
  fake().tracking(right_hand_at(20.0f, /*index_bent=*/true), 2);
  ASSERT_TRUE(wait_until([&] { return at_x(in, 0.020); }));
  EXPECT_NEAR(sample(in).g_h, pi / 2, 1e-6);
  in.stop();
  EXPECT_TRUE(host.contains("stopped: connections=2 frames=2 rejected=0 tracked=2")) << host.dump();

  // Frames from LeapC are recorded as v6 JSON lines the recorded_poses plug-in plays.
  std::ifstream file(rec.path());
  std::vector<std::string> lines;
  for (std::string l; std::getline(file, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 2u);
  const auto f = haptel::leap::parse_message(lines[1]);
  EXPECT_TRUE(f.frame.hands[0].palm_position_D_mm == Eigen::Vector3d(20, 200, 0));
}

TEST(InputLeapC, ServiceNotRunningIsReportedAndRetried) {
  fake().reset();
  fake().fail_polls(kNotAvailable);
  TestHost host;
  InputInstance in(library(), host, leapc_params());
  ASSERT_TRUE(in.ok()) << in.create_error();
  in.start();
  ASSERT_TRUE(wait_until([&] { return host.contains("the Ultraleap tracking service is not running"); }))
      << host.dump();
  EXPECT_EQ(sample(in).tracking_valid, 0);
  fake().fail_polls(kSuccess);
  fake().event(kEventConnection);
  fake().tracking(right_hand_at(30.0f), 3);
  ASSERT_TRUE(wait_until([&] { return at_x(in, 0.030); }));
}

TEST(InputLeapC, AbsentLibraryIsReportedAndAutoFallsBackToTheWebSocket) {
  TestHost host;
  InputInstance in(library(), host, {{"transport", "auto"}, {"leapc_search_path", "/nonexistent/haptel"}});
  ASSERT_TRUE(in.ok()) << in.create_error();
  EXPECT_TRUE(host.contains("libLeapC.so not found in /nonexistent/haptel; using the WebSocket protocol instead"))
      << host.dump();
  // And it really speaks WebSocket: against the emulator it tracks.
  haptel::testing::LeapEmulatorScript script;
  script.frames = {
      R"({"id":1,"timestamp":1,"hands":[{"id":1,"type":"right","palmPosition":[40,200,0],"palmNormal":[0,-1,0],"direction":[0,0,-1]}],"pointables":[{"id":11,"handId":1,"type":1,"dipPosition":[40,200,-70],"btipPosition":[40,200,-90]}]})"};
  haptel::testing::LeapEmulator emu(script);
  InputInstance ws(library(), {{"transport", "auto"},
                               {"leapc_search_path", "/nonexistent/haptel"},
                               {"port", std::to_string(emu.port())},
                               {"stale_timeout_s", "30"}});
  ASSERT_TRUE(ws.ok());
  ws.start();
  ASSERT_TRUE(wait_until([&] { return at_x(ws, 0.040); }));
}

TEST(InputLeapC, RequiredButAbsentFailsCreateSayingWhereItLooked) {
  InputInstance in(library(), {{"transport", "leapc"}, {"leapc_search_path", "/nonexistent/a:/nonexistent/b"}});
  EXPECT_EQ(in.create_status(), HAPTEL_E_CONFIG);
  EXPECT_EQ(in.create_error(), "transport leapc: libLeapC.so not found in /nonexistent/a:/nonexistent/b");
}

}  // namespace
