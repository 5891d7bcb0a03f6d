// The bullet backend through its C ABI: statics against an independent model, servo tracking, the
// wrist sensor's frame and sign, scripted forces, the protective stop, determinism.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "bullet_plugin.hpp"
#include "reference_arm.hpp"

namespace haptel::bullet::testing {
namespace {

const Eigen::Vector3d kGravity(0, 0, -9.81);
constexpr double kHandMass = 0.62;
const Eigen::Vector3d kHandCog(0.004, -0.003, 0.07);

// A quiet robot: no noise, no bias, known torque constants, known hand, rigid wrist.
Options quiet(std::map<std::string, std::string> extra = {}) {
  Options o;
  o.params = {{"q_noise", "0"},
              {"qd_noise", "0"},
              {"current_noise", "0"},
              {"sensor_noise_force", "0"},
              {"sensor_noise_torque", "0"},
              {"sensor_bias", "0,0,0,0,0,0"},
              {"k_tau_true", "10,10,10,5,5,5"},
              {"hand_mass_true", std::to_string(kHandMass)},
              {"hand_cog_true", "0.004,-0.003,0.07"},
              {"wrist_stiffness", "0"}};
  for (auto& [k, v] : extra) o.params[k] = v;
  return o;
}

std::string list(const Vec6& q) {
  std::string s;
  for (int i = 0; i < 6; ++i) s += (i ? "," : "") + std::to_string(q[i]);
  return s;
}

Vec6 torques(const haptel_robot_state& s, const Vec6& k_tau) {
  Vec6 t;
  for (int j = 0; j < 6; ++j) t[j] = s.current_A[j] * k_tau[j];
  return t;
}

const Vec6 kKtau = (Vec6() << 10, 10, 10, 5, 5, 5).finished();

TEST(BulletPlugin, MotorTorquesAtRestMatchGravityOfAnIndependentModel) {
  const ReferenceArm ref(asset("urdf/ur5.urdf"));
  const Vec6 poses[] = {(Vec6() << 0, -1.75, 1.85, -1.67, -1.57, 0).finished(),
                        (Vec6() << 0.5, -0.6, 0.4, -1.2, 0.8, 1.0).finished(),
                        (Vec6() << -1.0, -2.2, 1.2, 0.3, -0.7, -2.0).finished()};
  for (const Vec6& q0 : poses) {
    auto o = quiet({{"q0", list(q0)}});
    BulletPlugin p(o);
    p.start();
    p.run(1.0);  // settle
    Vec6 mean = Vec6::Zero(), q = Vec6::Zero();
    const int n = 25;
    for (int i = 0; i < n; ++i) {
      const auto s = p.read();
      mean += torques(s, kKtau) / n;
      for (int j = 0; j < 6; ++j) q[j] = s.q[j];
    }
    const Vec6 g = ref.gravity(q, kHandMass, kHandCog, kGravity);
    for (int j = 0; j < 6; ++j)
      EXPECT_NEAR(mean[j], g[j], 0.01 * std::abs(g[j]) + 0.03) << "joint " << j + 1 << " at q0 = " << list(q0);
    EXPECT_LT((q - q0).cwiseAbs().maxCoeff(), 0.01) << "the servo holds the start pose";
  }
}

}  // namespace
}  // namespace haptel::bullet::testing

namespace haptel::bullet::testing {
namespace {

// A scene file written for one test, removed afterwards.
class TempScene {
 public:
  explicit TempScene(const std::string& yaml) {
    // ctest runs tests in parallel processes: the pid keeps their scene files apart
    path_ = std::string(::testing::TempDir()) + "bullet_scene_" + std::to_string(::getpid()) + "_" +
            std::to_string(counter()++) + ".yaml";
    std::ofstream(path_) << yaml;
  }
  ~TempScene() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  static int& counter() {
    static int n = 0;
    return n;
  }
  std::string path_;
};

const Vec6 kReady = (Vec6() << 0, -1.5708, 1.5708, 0, 1.5708, -1.5708).finished();

TEST(BulletPlugin, ReportsSixUrJointsAtTheConfiguredPeriodOnASteppedClock) {
  Options o = quiet();
  o.params["period_s"] = "0.002";
  BulletPlugin p(o);
  p.start();
  EXPECT_EQ(p.info().n_joints, 6u);
  EXPECT_EQ(p.info().period_ns, 2000000);
  EXPECT_EQ(p.info().clock, HAPTEL_CLOCK_STEPPED);
  EXPECT_EQ(p.info().capabilities, HAPTEL_CAP_CURRENTS | HAPTEL_CAP_WRENCH | HAPTEL_CAP_GROUND_TRUTH);
  EXPECT_STREQ(p.info().joint_names[0], "shoulder_pan_joint");
  EXPECT_STREQ(p.info().joint_names[5], "wrist_3_joint");
  const auto a = p.read();
  const auto b = p.read();
  EXPECT_EQ(a.t_ns, 2000000);
  EXPECT_EQ(b.t_ns - a.t_ns, 2000000);
  EXPECT_EQ(b.robot_mode, HAPTEL_ROBOT_RUNNING);
  EXPECT_EQ(b.safety_mode, HAPTEL_SAFETY_NORMAL);
}

TEST(BulletPlugin, RefusesCommandsBeforeActivateAndBadParameters) {
  BulletPlugin p(quiet());
  ASSERT_EQ(p.create_status(), HAPTEL_OK);
  EXPECT_EQ(p.command(HAPTEL_CMD_HOLD), HAPTEL_E_STATE);
  ASSERT_EQ(p.configure(), HAPTEL_OK) << p.error();
  EXPECT_EQ(p.command(HAPTEL_CMD_HOLD), HAPTEL_E_STATE) << "configured is readable, not commandable";
  (void)p.read();

  Options bad = quiet({{"period_s", "0.0075"}, {"physics_hz", "1000"}});
  BulletPlugin q(bad);
  EXPECT_EQ(q.create_status(), HAPTEL_E_CONFIG);
  EXPECT_NE(q.create_error().find("period_s"), std::string::npos) << q.create_error();

  Options missing = quiet();
  missing.scene = "/nonexistent/scene.yaml";
  BulletPlugin r(missing);
  ASSERT_EQ(r.create_status(), HAPTEL_OK);
  EXPECT_EQ(r.configure(), HAPTEL_E_CONFIG);
  EXPECT_NE(r.error().find("/nonexistent/scene.yaml"), std::string::npos) << r.error();
}

TEST(BulletPlugin, TracksACommandedJointVelocity) {
  BulletPlugin p(quiet({{"q0", list(kReady)}}));
  p.start();
  p.run(0.2);
  const std::vector<double> qd = {0.2, -0.15, 0.25, 0.3, -0.3, 0.5};
  const auto before = p.read();
  ASSERT_EQ(p.command(HAPTEL_CMD_JOINT_VELOCITY, qd), HAPTEL_OK);
  const auto after = p.run(1.0);
  const double t = static_cast<double>(after.t_ns - before.t_ns) * 1e-9;
  for (int j = 0; j < 6; ++j) {
    EXPECT_NEAR(after.qd[j], qd[static_cast<std::size_t>(j)], 2e-3) << "joint " << j + 1;
    // The set-point ramps at 15 rad/s², so the arm lags the command by half the ramp time.
    const double ramp = std::abs(qd[static_cast<std::size_t>(j)]) / 15.0;
    EXPECT_NEAR(after.q[j] - before.q[j], qd[static_cast<std::size_t>(j)] * (t - ramp / 2), 2e-3) << "joint " << j + 1;
  }
  ASSERT_EQ(p.command(HAPTEL_CMD_HOLD), HAPTEL_OK);
  const auto held = p.run(0.5);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(held.qd[j], 0.0, 1e-3) << "HOLD stops joint " << j + 1;
}

TEST(BulletPlugin, SensorReadsTheHandWeightInTheSensorFrameInThreeOrientations) {
  const ReferenceArm ref(asset("urdf/ur5.urdf"));
  const Vec6 poses[] = {kReady,                                                          // palm down
                        (Vec6() << 0, -1.5708, 1.5708, -1.5708, -1.5708, 0).finished(),  // tool axis down
                        (Vec6() << 0.3, -1.2, 1.0, -0.7, 0.9, 2.4).finished()};          // tilted
  for (const Vec6& q0 : poses) {
    BulletPlugin p(quiet({{"q0", list(q0)}, {"sensor_bias", "0.5,-0.4,0.3,0.02,-0.03,0.01"}}));
    p.start();
    p.run(0.5);
    Vec6 mean = Vec6::Zero(), q;
    const int n = 25;
    for (int i = 0; i < n; ++i) {
      const auto s = p.read();
      for (int k = 0; k < 6; ++k) mean[k] += s.w_S[k] / n;
      for (int k = 0; k < 6; ++k) q[k] = s.q[k];
    }
    const Eigen::Isometry3d T_B_S = ref.frame("ft_sensor", q);
    const Eigen::Isometry3d T_S_E = T_B_S.inverse() * ref.frame("hand", q);
    const Eigen::Vector3d f_S = T_B_S.linear().transpose() * (kHandMass * kGravity);
    const Eigen::Vector3d r_S = T_S_E * kHandCog;
    const Eigen::Vector3d m_S = r_S.cross(f_S);
    const Vec6 bias = (Vec6() << 0.5, -0.4, 0.3, 0.02, -0.03, 0.01).finished();
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(mean[k] - bias[k], f_S[k], 0.01 * kHandMass * 9.81) << "force " << k << " at q0 = " << list(q0);
      EXPECT_NEAR(mean[3 + k] - bias[3 + k], m_S[k], 0.004) << "torque " << k << " at q0 = " << list(q0);
    }
  }
}

TEST(BulletPlugin, ScriptedPushOnTheForearmIsGroundTruthAndLoadsTheMotors) {
  const ReferenceArm ref(asset("urdf/ur5.urdf"));
  TempScene scene(R"(
name: push
forces:
  - {link: forearm_link, point: [-0.2, 0.0, 0.02], force: [0, 0, -30], start: 1.0, end: 3.0}
)");
  Options o = quiet({{"q0", list(kReady)}});
  o.scene = scene.path();
  BulletPlugin p(o);
  p.start();
  p.run(0.9);
  EXPECT_TRUE(p.contacts().empty()) << "no contact before the push";
  Vec6 before = Vec6::Zero();
  for (int i = 0; i < 10; ++i) before += torques(p.read(), kKtau) / 10;
  p.run(1.0);  // t = 1.98 s
  Vec6 during = Vec6::Zero(), q;
  for (int i = 0; i < 10; ++i) {
    const auto s = p.read();
    during += torques(s, kKtau) / 10;
    for (int k = 0; k < 6; ++k) q[k] = s.q[k];
  }
  const auto contacts = p.contacts();
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_STREQ(contacts[0].link, "forearm_link");
  EXPECT_STREQ(contacts[0].other, "scripted");
  EXPECT_NEAR(contacts[0].f_B[0], 0.0, 1e-9);
  EXPECT_NEAR(contacts[0].f_B[2], -30.0, 1e-9);
  const Eigen::Vector3d p_B = ref.frame("forearm_link", q) * Eigen::Vector3d(-0.2, 0, 0.02);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(contacts[0].p_B[k], p_B[k], 1e-3);
  // The servo holds the arm against the push: its torques change by −Jᵀf.
  const Vec6 expected =
      -ref.generalised_force(q, "forearm_link", Eigen::Vector3d(-0.2, 0, 0.02), Eigen::Vector3d(0, 0, -30));
  EXPECT_GT(expected.cwiseAbs().maxCoeff(), 5.0) << "the push must matter for the check to mean anything";
  for (int j = 0; j < 6; ++j)
    EXPECT_NEAR(during[j] - before[j], expected[j], 0.02 * std::abs(expected[j]) + 0.05) << "joint " << j + 1;
  const auto after = p.run(1.5);
  EXPECT_TRUE(p.contacts().empty()) << "the push ends at 3 s";
  EXPECT_EQ(after.safety_mode, HAPTEL_SAFETY_NORMAL) << "30 N on the forearm is below every limit";
}

TEST(BulletPlugin, PushAboveTheLimitsTriggersAProtectiveStop) {
  TempScene scene(R"(
forces:
  - {link: forearm_link, point: [-0.3, 0.0, 0.02], force: [0, 0, -250], start: 0.5, end: 5.0}
)");
  Options o = quiet({{"q0", list(kReady)}});
  o.scene = scene.path();
  BulletPlugin p(o);
  p.start();
  const auto normal = p.run(0.45);
  EXPECT_EQ(normal.safety_mode, HAPTEL_SAFETY_NORMAL);
  ASSERT_EQ(p.command(HAPTEL_CMD_JOINT_VELOCITY, {0.0, -0.1, 0.0, 0.0, 0.0, 0.0}), HAPTEL_OK);
  const auto s = p.run(0.2);
  ASSERT_EQ(s.safety_mode, HAPTEL_SAFETY_PROTECTIVE_STOP);
  EXPECT_NE(std::string(s.safety_detail).find("joint"), std::string::npos) << s.safety_detail;
  EXPECT_NE(std::string(s.safety_detail).find("> 42"), std::string::npos) << s.safety_detail;
  EXPECT_EQ(p.command(HAPTEL_CMD_JOINT_VELOCITY, {0.0, -0.1, 0.0, 0.0, 0.0, 0.0}), HAPTEL_E_FAULT);
  EXPECT_NE(p.error().find("protective stop"), std::string::npos);
  EXPECT_EQ(p.command(HAPTEL_CMD_HOLD), HAPTEL_OK) << "standing still is always allowed";
  const auto later = p.run(0.5);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(later.qd[j], 0.0, 2e-3) << "the robot brakes to a stop";
  EXPECT_FALSE(p.warnings().empty()) << "the stop is logged";
}

TEST(BulletPlugin, EndEffectorForceLimitTripsWithItsOwnReason) {
  TempScene scene(R"(
forces:
  - {link: hand, point: [0, 0, 0.1], force: [0, 0, -30], start: 0.2, end: 5.0}
)");
  Options o = quiet({{"q0", list(kReady)}, {"ee_force_limit", "25"}, {"torque_limits", "500,500,500,500,500,500"}});
  o.scene = scene.path();
  BulletPlugin p(o);
  p.start();
  const auto s = p.run(0.5);
  ASSERT_EQ(s.safety_mode, HAPTEL_SAFETY_PROTECTIVE_STOP);
  EXPECT_NE(std::string(s.safety_detail).find("end-effector force"), std::string::npos) << s.safety_detail;
}

std::vector<haptel_robot_state> record(uint64_t seed, const std::string& scene) {
  Options o;  // default noise on
  o.seed = seed;
  o.scene = scene;
  o.params["q0"] = list(kReady);
  BulletPlugin p(o);
  p.start();
  std::vector<haptel_robot_state> out;
  for (int i = 0; i < 150; ++i) {
    const double t = i * 0.008;
    EXPECT_EQ(p.command(HAPTEL_CMD_JOINT_VELOCITY, {0.1 * std::sin(3 * t), -0.1, 0.1, 0.2 * std::cos(2 * t), 0, 0.3},
                        i > 50 ? 1.0 : 0.0),
              HAPTEL_OK);
    out.push_back(p.read());
  }
  return out;
}

TEST(BulletPlugin, SameSeedGivesByteIdenticalStatesAndAnotherSeedDoesNot) {
  const std::string scene = asset("scenes/soft_target_a.yaml");
  const auto a = record(7, scene), b = record(7, scene), c = record(8, scene);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(haptel_robot_state)), 0);
  EXPECT_NE(std::memcmp(a.data(), c.data(), a.size() * sizeof(haptel_robot_state)), 0);
}

}  // namespace
}  // namespace haptel::bullet::testing

namespace haptel::bullet::testing {
namespace {

// Moves the hand origin to `target` (B) at `speed`, holding the hand's orientation R_B_E0, with
// resolved-rate control through the independent model's Jacobian, for `seconds`.
haptel_robot_state move_hand(BulletPlugin& p, const ReferenceArm& ref, haptel_robot_state s,
                             const Eigen::Vector3d& target, const Eigen::Matrix3d& R_B_E0, double speed, double g_r,
                             double seconds) {
  for (double t = 0; t < seconds; t += 0.008) {
    Vec6 q;
    for (int j = 0; j < 6; ++j) q[j] = s.q[j];
    const Eigen::Isometry3d T_B_E = ref.frame("hand", q);
    const Eigen::Vector3d e = target - T_B_E.translation();
    Vec6 twist;
    twist.head<3>() =
        e.norm() > 1e-4 ? Eigen::Vector3d(e.normalized() * std::min(speed, 3.0 * e.norm())) : Eigen::Vector3d::Zero();
    const Eigen::AngleAxisd err(R_B_E0 * T_B_E.linear().transpose());
    twist.tail<3>() = 2.0 * err.angle() * err.axis();
    const Vec6 qd = ref.jacobian(q, "hand", Eigen::Vector3d::Zero()).lu().solve(twist);
    EXPECT_EQ(p.command(HAPTEL_CMD_JOINT_VELOCITY, std::vector<double>(qd.data(), qd.data() + 6), g_r), HAPTEL_OK)
        << p.error();
    s = p.read();
  }
  return s;
}

TEST(BulletPlugin, SoftHandGraspsAndLiftsTheBallAndTheGroundTruthCarriesItsWeight) {
  const ReferenceArm ref(asset("urdf/ur5.urdf"));
  TempScene scene(R"(
objects:
  - {name: ball, shape: sphere, size: [0.04], pose: {xyz: [0.613, 0.109, 0.0401]}, material: ball, mass: 0.05}
)");
  Options o = quiet({{"q0", list(kReady)}, {"wrist_stiffness", "20"}});  // the soft hand's compliant wrist
  o.scene = scene.path();
  BulletPlugin p(o);
  p.start();
  auto s = p.read();
  const Eigen::Matrix3d R_B_E0 = ref.frame("hand", kReady).linear();  // palm down, fingers along +x
  auto task = p.task();
  ASSERT_EQ(task.has_task, 1);
  EXPECT_EQ(task.object_held, 0);
  EXPECT_NEAR(task.object_height_m, 0.0, 1e-3) << "the ball starts on the table";

  s = move_hand(p, ref, s, {0.508, 0.109, 0.1025}, R_B_E0, 0.15, 0.0, 3.0);  // palm just above the ball
  EXPECT_EQ(p.task().object_held, 0) << "open hand above the ball: the table still carries it";
  s = move_hand(p, ref, s, {0.508, 0.109, 0.1025}, R_B_E0, 0.15, 1.0, 1.5);  // close
  EXPECT_NEAR(s.g_r_measured, 1.0, 1e-9) << "the synergy motor reports the closure";
  s = move_hand(p, ref, s, {0.508, 0.109, 0.30}, R_B_E0, 0.10, 1.0, 2.5);  // lift
  s = move_hand(p, ref, s, {0.508, 0.109, 0.30}, R_B_E0, 0.10, 1.0, 1.2);  // hold still > 1 s
  task = p.task();
  EXPECT_EQ(task.object_held, 1) << "touching the hand and nothing else";
  EXPECT_GT(task.object_height_m, 0.15) << "lifted well above the paper's 5 cm";
  EXPECT_EQ(s.safety_mode, HAPTEL_SAFETY_NORMAL);

  // Held still, the hand's contacts carry exactly the ball's weight (normal and friction forces summed).
  Eigen::Vector3d f_on_hand = Eigen::Vector3d::Zero();
  for (const auto& c : p.contacts()) {
    EXPECT_STREQ(c.link, "hand") << "fingers and palm report as the URDF's hand link";
    EXPECT_STREQ(c.other, "ball");
    f_on_hand += Eigen::Vector3d(c.f_B[0], c.f_B[1], c.f_B[2]);
  }
  EXPECT_NEAR(f_on_hand.z(), -0.05 * 9.81, 0.05);
  EXPECT_NEAR(f_on_hand.x(), 0.0, 0.05);
  EXPECT_NEAR(f_on_hand.y(), 0.0, 0.05);

  // Opening the hand drops it.
  s = move_hand(p, ref, s, {0.508, 0.109, 0.30}, R_B_E0, 0.10, 0.0, 1.5);
  task = p.task();
  EXPECT_EQ(task.object_held, 0);
  EXPECT_LT(task.object_height_m, 0.01) << "back on the table";
}

}  // namespace
}  // namespace haptel::bullet::testing

namespace haptel::bullet::testing {
namespace {

// The shipped Fig. 6 scene: the forearm weight only in the true contacts from 2 s to 8 s, the hand weight
// from 5 s to 11 s; the wrist sensor sees the hand's weight only, rotated into S.
TEST(BulletPlugin, ValidationSceneLoadsTheForearmThenTheHandAndOnlyTheHandReachesTheSensor) {
  const ReferenceArm ref(asset("urdf/ur5.urdf"));
  Options o = quiet();
  o.scene = asset("scenes/validation_fig6.yaml");
  BulletPlugin p(o);
  p.start();
  auto mean_wrench = [&](double seconds) {
    Vec6 w = Vec6::Zero();
    const int n = static_cast<int>(seconds / 0.008);
    for (int i = 0; i < n; ++i) {
      const auto s = p.read();
      for (int k = 0; k < 6; ++k) w[k] += s.w_S[k] / n;
    }
    return w;
  };
  auto names = [&] {
    std::string out;
    for (const auto& c : p.contacts()) out += std::string(out.empty() ? "" : ",") + c.link;
    return out;
  };
  p.run(1.5);
  const Vec6 w_before = mean_wrench(0.4);  // t 1.5–1.9 s
  EXPECT_EQ(names(), "");
  p.run(1.0);  // t 2.9
  EXPECT_EQ(names(), "forearm_link");
  const Vec6 w_forearm = mean_wrench(0.4);
  EXPECT_LT((w_forearm - w_before).norm(), 0.05) << "a weight on the forearm does not reach the wrist sensor";
  p.run(2.5);  // t 5.8
  EXPECT_EQ(names(), "forearm_link,hand");
  const Vec6 w_both = mean_wrench(0.4);
  p.run(2.8);  // t 9.0
  EXPECT_EQ(names(), "hand");
  p.run(2.5);  // t 11.5
  EXPECT_EQ(names(), "");
  // The hand's 1 kg at (0, 0, 0.08) in E, in the sensor frame.
  Vec6 q;
  const auto s = p.read();
  for (int k = 0; k < 6; ++k) q[k] = s.q[k];
  const Eigen::Isometry3d T_B_S = ref.frame("ft_sensor", q);
  const Eigen::Vector3d f_S = T_B_S.linear().transpose() * Eigen::Vector3d(0, 0, -9.81);
  const Eigen::Vector3d r_S = T_B_S.inverse() * (ref.frame("hand", q) * Eigen::Vector3d(0, 0, 0.08));
  const Vec6 dw = w_both - w_forearm;
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(dw[k], f_S[k], 0.1) << "force " << k;
    EXPECT_NEAR(dw[3 + k], r_S.cross(f_S)[k], 0.01) << "torque " << k;
  }
}

}  // namespace
}  // namespace haptel::bullet::testing
