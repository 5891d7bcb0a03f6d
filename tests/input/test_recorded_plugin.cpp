// The recorded_poses plug-in as the runtime sees it: the real .so, opened with dlopen, driven through
// its C vtable. Expected values are worked out by hand from the file contents.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <haptel/sdk/types.hpp>
#include <numbers>
#include <sstream>

#include "plugin_harness.hpp"
#include "temp_file.hpp"

namespace {

using haptel::testing::TempFile;
using haptel_test::InputInstance;
using haptel_test::InputLibrary;
using std::numbers::pi;

const InputLibrary& library() {
  static const InputLibrary lib(HAPTEL_RECORDED_PLUGIN);
  return lib;
}

constexpr int64_t kOrigin = 5'000'000'000;  // the runtime clock need not start at 0
const double kS = std::sqrt(0.5);

// Four samples: identity, 90° about z, back to identity via -q (same rotation, other sign), tracking
// lost in the third. Columns in the documented order.
const std::string kCsv =
    "t_s,x_m,y_m,z_m,qx,qy,qz,qw,g_h_rad,tracking,clutch\n"
    "0.000,0.10,0.00,0.20,0,0,0,1,0.10,1,0\n"
    "0.013,0.10,0.02,0.20,0,0,0.7071067811865476,0.7071067811865476,0.30,1,1\n"
    "0.500,0.30,0.06,0.25,0,0,0,-1,2.00,0,1\n"
    "1.250,0.30,0.06,0.25,0,0,0,1,2.00,1,0\n";

haptel_hand_sample sample_at(InputInstance& in, double elapsed_s) {
  haptel_hand_sample out;
  EXPECT_EQ(in.sample(kOrigin + std::llround(elapsed_s * 1e9), out), HAPTEL_OK) << in.last_error();
  return out;
}

Eigen::Matrix4d pose(const haptel_hand_sample& s) { return haptel::sdk::T_L_H(s).matrix(); }

Eigen::Matrix4d expected_pose(double x, double y, double z, double qx, double qy, double qz, double qw) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
  T.topRightCorner<3, 1>() = Eigen::Vector3d(x, y, z);
  return T;
}

TEST(InputRecordedPlugin, DescribesItself) {
  const haptel_descriptor* d = &library().descriptor();
  EXPECT_STREQ(d->name, "recorded_poses");
  EXPECT_EQ(d->kind, HAPTEL_KIND_INPUT);
  EXPECT_STREQ(d->params[0].key, "file");
  EXPECT_EQ(d->params[0].default_value, nullptr);  // required
}

TEST(InputRecordedPlugin, ReproducesSamplesExactlyAtRecordedTimes) {
  const TempFile f("r.csv", kCsv);
  InputInstance in(library(), {{"file", f.path()}});
  ASSERT_TRUE(in.ok()) << in.create_error();
  ASSERT_EQ(in.start(), HAPTEL_OK);
  struct Row {
    double t, x, y, z, qx, qy, qz, qw, g;
    int tracking, clutch;
  };
  const Row rows[] = {{0.000, 0.10, 0.00, 0.20, 0, 0, 0, 1, 0.10, 1, 0},
                      {0.013, 0.10, 0.02, 0.20, 0, 0, 0.7071067811865476, 0.7071067811865476, 0.30, 1, 1},
                      {0.500, 0.30, 0.06, 0.25, 0, 0, 0, -1, 2.00, 0, 1},
                      {1.250, 0.30, 0.06, 0.25, 0, 0, 0, 1, 2.00, 1, 0}};
  for (const Row& r : rows) {
    const haptel_hand_sample s = sample_at(in, r.t);
    EXPECT_EQ(s.t_ns, kOrigin + std::llround(r.t * 1e9));
    EXPECT_TRUE(pose(s) == expected_pose(r.x, r.y, r.z, r.qx, r.qy, r.qz, r.qw)) << "t=" << r.t << "\n" << pose(s);
    EXPECT_EQ(s.g_h, r.g);
    EXPECT_EQ(s.tracking_valid, r.tracking);
    EXPECT_EQ(s.clutch, r.tracking && r.clutch) << "t=" << r.t;  // never clutched while untracked
  }
  // Hand-worked: 90° about z is [[0,-1,0],[1,0,0],[0,0,1]].
  const Eigen::Matrix4d T = pose(sample_at(in, 0.013));
  Eigen::Matrix3d Rz;
  Rz << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  EXPECT_NEAR((T.topLeftCorner<3, 3>() - Rz).norm(), 0.0, 1e-15);
}

TEST(InputRecordedPlugin, InterpolatesBetweenSamples) {
  const TempFile f("r.csv", kCsv);
  InputInstance in(library(), {{"file", f.path()}});
  ASSERT_TRUE(in.ok()) << in.create_error();
  ASSERT_EQ(in.start(), HAPTEL_OK);
  sample_at(in, 0.0);  // sets the origin
  // Half way between 0.013 (90° about z) and 0.5 (identity, written as -q): 45° about z by the short arc.
  const double mid = (0.013 + 0.5) / 2;
  const haptel_hand_sample s = sample_at(in, mid);
  const Eigen::Matrix4d T = pose(s);
  EXPECT_NEAR(T(0, 3), 0.20, 1e-12);
  EXPECT_NEAR(T(1, 3), 0.04, 1e-12);
  EXPECT_NEAR(T(2, 3), 0.225, 1e-12);
  const double c = std::cos(pi / 4), sn = std::sin(pi / 4);
  Eigen::Matrix3d R45;
  R45 << c, -sn, 0, sn, c, 0, 0, 0, 1;
  EXPECT_NEAR((T.topLeftCorner<3, 3>() - R45).norm(), 0.0, 1e-9);
  EXPECT_NEAR(s.g_h, 1.15, 1e-9);
  EXPECT_EQ(s.tracking_valid, 1);  // the earlier sample's flags
  EXPECT_EQ(s.clutch, 1);
  // A quarter of the way from 0.000 to 0.013: y = 0.005, 22.5° about z.
  const haptel_hand_sample q = sample_at(in, 0.00325);
  EXPECT_NEAR(pose(q)(1, 3), 0.005, 1e-9);
  EXPECT_NEAR(std::atan2(pose(q)(1, 0), pose(q)(0, 0)), pi / 8, 1e-6);  // 1 ns rounding of t
  EXPECT_EQ(q.clutch, 0);
}

TEST(InputRecordedPlugin, SpeedOffsetAndDeterminism) {
  const TempFile f("r.csv", kCsv);
  InputInstance a(library(), {{"file", f.path()}, {"speed", "2"}, {"start_offset_s", "0.5"}});
  InputInstance b(library(), {{"file", f.path()}, {"speed", "2"}, {"start_offset_s", "0.5"}});
  ASSERT_TRUE(a.ok() && b.ok()) << a.create_error();
  a.start();
  b.start();
  // elapsed 0.375 s at speed 2 from 0.5 s: recording time 1.25, the last sample.
  EXPECT_TRUE(pose(sample_at(a, 0.0)) == expected_pose(0.30, 0.06, 0.25, 0, 0, 0, -1));
  EXPECT_TRUE(pose(sample_at(a, 0.375)) == expected_pose(0.30, 0.06, 0.25, 0, 0, 0, 1));
  EXPECT_EQ(sample_at(a, 0.375).tracking_valid, 1);
  sample_at(b, 0.0);
  for (double t = 0.0; t < 0.5; t += 0.0371) {
    const haptel_hand_sample sa = sample_at(a, t), sb = sample_at(b, t);
    // Same file, same clock: the same bits.
    EXPECT_EQ(std::memcmp(sa.T_L_H, sb.T_L_H, sizeof sa.T_L_H), 0) << "t=" << t;
    EXPECT_EQ(sa.g_h, sb.g_h);
    EXPECT_EQ(sa.t_ns, sb.t_ns);
    EXPECT_EQ(sa.clutch, sb.clutch);
  }
}

TEST(InputRecordedPlugin, SoftStartHoldsReleasedThenEasesIn) {
  // Clutched from the first sample, moving at 0.1 m/s along x.
  const TempFile f("moving.csv",
                   "t_s,x_m,y_m,z_m,qx,qy,qz,qw,g_h_rad,tracking,clutch\n"
                   "0,0.0,0,0.2,0,0,0,1,0,1,1\n"
                   "2,0.2,0,0.2,0,0,0,1,0,1,1\n");
  InputInstance in(library(), {{"file", f.path()}, {"soft_start_s", "0.5"}});
  ASSERT_TRUE(in.ok()) << in.create_error();
  in.start();
  haptel_hand_sample s = sample_at(in, 0.0);
  EXPECT_EQ(s.clutch, 0);  // the hold: released, at the first pose
  EXPECT_EQ(s.tracking_valid, 1);
  EXPECT_EQ(pose(s)(0, 3), 0.0);
  s = sample_at(in, 0.45);
  EXPECT_EQ(s.clutch, 0);
  EXPECT_EQ(pose(s)(0, 3), 0.0);
  s = sample_at(in, 0.75);  // easing: u = 0.25 s, t_rec = u²/(2T) = 0.0625 s -> x = 6.25 mm
  EXPECT_EQ(s.clutch, 1);
  EXPECT_NEAR(pose(s)(0, 3), 0.00625, 1e-12);
  s = sample_at(in, 1.5);  // past the ease: t_rec = u - T/2 = 0.75 s -> x = 75 mm
  EXPECT_NEAR(pose(s)(0, 3), 0.075, 1e-12);
}

TEST(InputRecordedPlugin, LoopNeedsAReleasedWrap) {
  const std::string clutched =
      "t_s,x_m,y_m,z_m,qx,qy,qz,qw,g_h_rad,tracking,clutch\n"
      "0,0.0,0,0.2,0,0,0,1,0,1,1\n"
      "1,0.1,0,0.2,0,0,0,1,0,1,1\n";
  const TempFile f("loop.csv", clutched);
  InputInstance bad(library(), {{"file", f.path()}, {"loop", "true"}});
  EXPECT_EQ(bad.create_status(), HAPTEL_E_CONFIG);
  EXPECT_THAT(bad.create_error(),
              ::testing::HasSubstr("is clutched at both its start and its end, so each wrap would jump the robot"));
  InputInstance ok(library(), {{"file", f.path()}, {"loop", "true"}, {"soft_start_s", "0.2"}});
  ASSERT_TRUE(ok.ok()) << ok.create_error();
  ok.start();
  sample_at(ok, 0.0);
  // pass = 0.2 + 1 + 0.1 = 1.3 s; 0.1 s into the second pass is the hold: released.
  EXPECT_EQ(sample_at(ok, 1.4).clutch, 0);
  EXPECT_EQ(pose(sample_at(ok, 1.4))(0, 3), 0.0);
  EXPECT_EQ(sample_at(ok, 1.29).clutch, 1);
}

TEST(InputRecordedPlugin, BadFileFailsCreateNamingFileLineColumn) {
  const TempFile f("bad.csv",
                   "t_s,x_m,y_m,z_m,qx,qy,qz,qw,g_h_rad,tracking,clutch\n"
                   "0.0,0,0,0.2,0,0,0,1,0.1,1,0\n"
                   "0.0,0,0,0.2,0,0,0,1,0.1,1,0\n");
  InputInstance in(library(), {{"file", f.path()}});
  EXPECT_FALSE(in.ok());
  EXPECT_EQ(in.create_status(), HAPTEL_E_CONFIG);
  EXPECT_EQ(in.create_error(), f.path() +
                                   ":3:1: column 't_s': time 0 s is not after the previous sample's 0 s (line 2); "
                                   "times must increase strictly");
}

TEST(InputRecordedPlugin, MissingFileSaysWhereItLooked) {
  InputInstance in(library(), {{"file", "recordings/does_not_exist.csv"}});
  EXPECT_EQ(in.create_status(), HAPTEL_E_CONFIG);
  EXPECT_THAT(in.create_error(),
              ::testing::StartsWith("file: file 'recordings/does_not_exist.csv' not found (looked at "));
  EXPECT_THAT(in.create_error(), ::testing::HasSubstr("/nonexistent-config-dir/recordings/does_not_exist.csv"));
  EXPECT_THAT(in.create_error(), ::testing::HasSubstr("assets/recordings/does_not_exist.csv"));
}

TEST(InputRecordedPlugin, BadOptionsFailCreate) {
  const TempFile f("r.csv", kCsv);
  InputInstance speed(library(), {{"file", f.path()}, {"speed", "-1"}});
  EXPECT_EQ(speed.create_error(), "speed: expected a number > 0, got -1");
  InputInstance pinch(library(), {{"file", f.path()}, {"clutch_source", "pinch"}});
  EXPECT_THAT(pinch.create_error(), ::testing::HasSubstr("clutch_source 'pinch' needs Leap frames"));
}

TEST(InputRecordedPlugin, SampleBeforeStartIsAStateError) {
  const TempFile f("r.csv", kCsv);
  InputInstance in(library(), {{"file", f.path()}});
  haptel_hand_sample s;
  EXPECT_EQ(in.sample(0, s), HAPTEL_E_STATE);
  EXPECT_EQ(in.last_error(), "sample() called before start()");
}

// ---- the shipped recordings --------------------------------------------------------------------------

// Reads "# key: a,b,c" from a recording's comment header.
std::vector<double> header_numbers(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("# " + key + ":", 0) != 0) continue;
    std::vector<double> out;
    std::stringstream ss(line.substr(key.size() + 3));
    std::string item;
    while (std::getline(ss, item, ',')) out.push_back(std::stod(item));
    return out;
  }
  return {};
}

// What Eq. 5 makes of a recording: the end effector's displacement in its start frame E0, composing
// the hand's motion in H over every clutch engagement (T_E0_E <- T_E0_E * (T_L_H0^-1 T_L_H)).
struct Replay {
  Eigen::Isometry3d T_E0_E = Eigen::Isometry3d::Identity();
  int engagements = 0;
  double max_g_h = 0.0;
  double duration_s = 0.0;
};

Replay replay(InputInstance& in, double until_s) {
  Replay r;
  Eigen::Isometry3d T_E_at_engage = Eigen::Isometry3d::Identity(), T_L_H0 = Eigen::Isometry3d::Identity();
  bool engaged = false;
  for (double t = 0.0; t <= until_s; t += 0.004) {
    const haptel_hand_sample s = sample_at(in, t);
    const Eigen::Isometry3d T_L_H = haptel::sdk::T_L_H(s);
    const bool clutch = s.clutch && s.tracking_valid;
    if (clutch && !engaged) {
      ++r.engagements;
      T_L_H0 = T_L_H;
      T_E_at_engage = r.T_E0_E;
    }
    if (clutch) r.T_E0_E = T_E_at_engage * (T_L_H0.inverse() * T_L_H);
    engaged = clutch;
    r.max_g_h = std::max(r.max_g_h, s.g_h);
  }
  return r;
}

std::string asset(const std::string& name) { return std::string(HAPTEL_SOURCE_DIR) + "/assets/recordings/" + name; }

TEST(InputShippedRecordings, ReachWithClutchPressesMovesTheRobotByTheDeclaredDisplacement) {
  const std::string path = asset("reach_clutch.csv");
  const std::vector<double> d = header_numbers(path, "displacement_H_m");
  ASSERT_EQ(d.size(), 3u) << path << " has no '# displacement_H_m:' line";
  InputInstance in(library(), {{"file", path}});
  ASSERT_TRUE(in.ok()) << in.create_error();
  in.start();
  const Replay r = replay(in, header_numbers(path, "duration_s").at(0));
  EXPECT_GE(r.engagements, 2);  // clutch, move, release, move back, clutch again
  EXPECT_NEAR((r.T_E0_E.translation() - Eigen::Vector3d(d[0], d[1], d[2])).norm(), 0.0, 1e-3);
  EXPECT_NEAR(Eigen::AngleAxisd(r.T_E0_E.linear()).angle(), 0.0, 1e-6);
}

TEST(InputShippedRecordings, GraspAndLiftClosesTheHandThenLifts) {
  const std::string path = asset("grasp_lift.csv");
  const std::vector<double> d = header_numbers(path, "displacement_H_m");
  const std::vector<double> lift = header_numbers(path, "lift_H_m");
  ASSERT_EQ(d.size(), 3u);
  ASSERT_EQ(lift.size(), 3u);
  InputInstance in(library(), {{"file", path}});
  ASSERT_TRUE(in.ok()) << in.create_error();
  in.start();
  const Replay r = replay(in, header_numbers(path, "duration_s").at(0));
  EXPECT_NEAR(r.max_g_h, 0.8 * pi, 0.01);
  EXPECT_NEAR((r.T_E0_E.translation() - Eigen::Vector3d(d[0] + lift[0], d[1] + lift[1], d[2] + lift[2])).norm(), 0.0,
              1e-3);
}

TEST(InputShippedRecordings, LeapFramesVersionPlaysLikeTheCsv) {
  // The generator writes the same motion as Leap v6 frames (device frame, mm, clutch as pinch): an
  // independent inverse of the plug-ins' conversion. Both must give the same samples.
  InputInstance csv(library(), {{"file", asset("reach_clutch.csv")}});
  InputInstance leap(library(), {{"file", asset("reach_clutch_leap.jsonl")}, {"clutch_source", "pinch"}});
  ASSERT_TRUE(csv.ok()) << csv.create_error();
  ASSERT_TRUE(leap.ok()) << leap.create_error();
  csv.start();
  leap.start();
  int compared = 0;
  for (double t = 0.0; t < header_numbers(asset("reach_clutch.csv"), "duration_s").at(0); t += 0.1) {
    const haptel_hand_sample a = sample_at(csv, t), b = sample_at(leap, t);
    EXPECT_NEAR((pose(a) - pose(b)).norm(), 0.0, 1e-5) << "t=" << t;
    EXPECT_NEAR(a.g_h, b.g_h, 1e-5) << "t=" << t;
    EXPECT_EQ(a.clutch, b.clutch) << "t=" << t;
    EXPECT_EQ(a.tracking_valid, b.tracking_valid) << "t=" << t;
    ++compared;
  }
  EXPECT_GT(compared, 100);
}

}  // namespace
