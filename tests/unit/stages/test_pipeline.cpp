// The whole cycle on the real UR5 model. The paper's Fig. 6 experiment, synthesised physically: known
// forces on link 4 and on the hand give the motor currents (τ = g(q) − J_4ᵀ f_4 − J_Sᵀ w_hand, the motors
// holding the arm still against them) and the sensor reading (the hand's weight plus the hand contact,
// in S); the arm channel must be active only while the arm is loaded, the hand channel only while the
// hand is. Then the command side: clutch, hold, re-clutch without a jump, grasp, safety, log columns.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "stage_test_util.hpp"
#include "stages/estimator_static.hpp"
#include "stages/pipeline.hpp"
#include "stages/stage_config.hpp"

using namespace stage_test;
using namespace haptel::stages;
using haptel::model::Frame;
using haptel::model::RobotModel;

namespace {

const Vector3d kGravity(0, 0, -9.81);
const Vector6 kKtau = v6(13.2, 13.2, 13.2, 9.3, 9.3, 9.3);

// Linear Jacobian (3x6, in B) of a point fixed to `link`, built from the joint axes and origins of the
// link frames (every joint turns about +z of its child link): column j = z_j × (p − o_j) for the joints
// up to that link, zero beyond. Independent of RobotModel::jacobian.
Eigen::Matrix<double, 3, 6> point_jacobian(const RobotModel& model, const Vector6& q, const std::string& link,
                                           const Vector3d& p_B) {
  std::vector<Isometry3d> poses;
  model.link_poses(q, poses);
  const auto& links = model.links();
  Eigen::Matrix<double, 3, 6> J = Eigen::Matrix<double, 3, 6>::Zero();
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].joint_index >= 0) {
      const Vector3d z = poses[i].linear().col(2);
      J.col(links[i].joint_index) = z.cross(p_B - poses[i].translation());
    }
    if (links[i].link == link) return J;
  }
  ADD_FAILURE() << "no link " << link;
  return J;
}

Isometry3d link_pose(const RobotModel& model, const Vector6& q, const std::string& link) {
  std::vector<Isometry3d> poses;
  model.link_poses(q, poses);
  const auto names = model.link_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == link) return poses[i];
  ADD_FAILURE() << "no link " << link;
  return Isometry3d::Identity();
}

haptel_hand_sample idle_hand() {
  haptel_hand_sample h{};
  h.struct_size = sizeof h;
  for (int i = 0; i < 4; ++i) h.T_L_H[i * 5] = 1.0;
  h.g_h = 0.0;
  return h;
}

// A robot at rest at q, with a force f4_B on link 4 at p4_B and a force fh_B on the hand at ph_B (both on
// the robot), the sensor carrying an offset.
struct Loads {
  Vector3d f4_B = Vector3d::Zero();
  Vector3d fh_B = Vector3d::Zero();
};

class Fig6 {
 public:
  explicit Fig6(const RobotModel& m, const Vector6& q_at = ur5_working_posture()) : model(m), q(q_at) {
    // On the surface of the wrist-1 housing (r 0.045 m about joint 4's axis), on its side, so a vertical
    // force has a lever about joint 4 as well as about joints 1-3.
    const Isometry3d T_B_L4 = link_pose(model, q, "wrist_1_link");
    const Vector3d z4 = T_B_L4.linear().col(2);
    p4_B = T_B_L4.translation() + 0.045 * z4.cross(Vector3d::UnitZ()).normalized();
    J4 = point_jacobian(model, q, "wrist_1_link", p4_B);
    T_B_S = model.pose(Frame::Sensor, q);
    ph_B = model.pose(Frame::Tip, q) * Vector3d(0.03, 0.0, 0.10);  // on the palm
    J_S = model.jacobian(Frame::Sensor, q);
  }

  // Contact wrench on the hand at S's origin, in B.
  Vector6 hand_wrench_B(const Loads& l) const {
    Vector6 w;
    w << l.fh_B, (ph_B - T_B_S.translation()).cross(l.fh_B);
    return w;
  }
  Vector6 expected_tau_k(const Loads& l) const { return J4.transpose() * l.f4_B; }
  Vector6 expected_tau_e(const Loads& l) const { return J_S.transpose() * hand_wrench_B(l); }

  haptel_robot_state state(const Loads& l) const {
    haptel_robot_state s{};
    s.struct_size = sizeof s;
    s.n_joints = 6;
    const Vector6 tau = model.gravity(q) - expected_tau_k(l) - expected_tau_e(l);
    // Sensor: the load the hand puts on it = its weight at the CoG + the contact, moments about S.
    const Vector3d cog_B = model.pose(Frame::Tip, q) * model.hand_cog_E();
    const Vector3d weight_B = model.hand_mass_kg() * kGravity;
    Vector6 load_B;
    load_B << weight_B, (cog_B - T_B_S.translation()).cross(weight_B);
    load_B += hand_wrench_B(l);
    const Matrix3d Rt = T_B_S.linear().transpose();
    Vector6 w_S;
    w_S << Rt * load_B.head<3>(), Rt * load_B.tail<3>();
    w_S += sensor_offset;
    for (int i = 0; i < 6; ++i) {
      s.q[i] = q[i];
      s.current_A[i] = tau[i] / kKtau[i];
      s.w_S[i] = w_S[i];
    }
    s.g_r_measured = NAN;
    return s;
  }

  const RobotModel& model;
  Vector6 q;
  Vector6 sensor_offset = v6(2.0, -1.0, 4.0, 0.1, 0.05, -0.02);
  Vector3d p4_B, ph_B;
  Eigen::Matrix<double, 3, 6> J4;
  Isometry3d T_B_S;
  Matrix6 J_S;
};

class PipelineUr5 : public ::testing::Test {
 protected:
  RobotModel model{ur5_spec()};
  haptel::config::Values values = default_stage_values();
};

void run_fig6(const RobotModel& model, const haptel::config::Values& values, bool observer) {
  Fig6 fig(model);
  const auto dut_owner = make_pipeline(values, model);
  Pipeline& dut = *dut_owner;
  const Loads none;
  Loads arm, both, hand;
  arm.f4_B = both.f4_B = {0, 0, -20};   // a 2 kg weight on link 4
  both.fh_B = hand.fh_B = {0, 0, -15};  // a 1.5 kg weight on the palm
  // The setup must load joint 4 (and joint 3, the one Fig. 6 plots) measurably.
  ASSERT_GT(std::abs(fig.expected_tau_k(arm)[3]), 0.5);
  ASSERT_GT(std::abs(fig.expected_tau_k(arm)[2]), 2.0);
  ASSERT_GT(std::abs(fig.expected_tau_e(hand)[2]), 2.0);

  dut.start(fig.state(none));  // bias taken with the hand unloaded: removes the sensor offset
  const haptel_hand_sample h = idle_hand();
  struct Phase {
    const char* name;
    Loads loads;
    bool arm_on, hand_on;
  };
  const Phase phases[] = {{"unloaded", none, false, false},
                          {"arm", arm, true, false},
                          {"arm and hand", both, true, true},
                          {"hand", hand, false, true},
                          {"unloaded again", none, false, false}};
  for (const auto& ph : phases) {
    CycleResult out;
    for (int k = 0; k < 60; ++k) out = dut.cycle(fig.state(ph.loads), h, 0.008);  // 0.48 s per phase
    SCOPED_TRACE(std::string(ph.name) + (observer ? " (observer)" : " (static)"));
    EXPECT_EQ(out.haptics.upper_arm_active, ph.arm_on);
    EXPECT_EQ(out.haptics.forearm_active, ph.hand_on);
    const Vector6 tau_k = out.estimate.tau_k;
    const Vector6 tau_e = out.estimate.tau_e;
    const double tol = observer ? 1e-4 : 1e-8;
    EXPECT_LT((tau_k - fig.expected_tau_k(ph.loads)).norm(), tol) << tau_k.transpose();
    EXPECT_LT((tau_e - fig.expected_tau_e(ph.loads)).norm(), tol) << tau_e.transpose();
    EXPECT_EQ(out.estimate.isolation, ph.arm_on ? 4 : 0);
    EXPECT_EQ(out.safety_code, kSafetyNormal) << out.safety_detail;
    // The hand channel's force is the hand contact, in E.
    const Vector3d f_w_E = out.estimate.w_w_E.head<3>();
    const Vector3d fh_E = model.pose(Frame::Tip, fig.q).linear().transpose() * ph.loads.fh_B;
    EXPECT_LT((f_w_E - fh_E).norm(), 1e-8);
    if (observer) {
      EXPECT_TRUE(out.residual.allFinite());
    } else {
      EXPECT_TRUE(out.residual.array().isNaN().all());
    }
  }
}

}  // namespace

TEST_F(PipelineUr5, Fig6ArmChannelOnlyWhileTheArmIsLoadedHandChannelOnlyWhileTheHandIs) {
  run_fig6(model, values, false);
}

TEST_F(PipelineUr5, Fig6WithTheMomentumObserver) {
  values.set("estimation.estimator", "momentum_observer");
  run_fig6(model, values, true);
}

// Eq. 8 with the hand's inertia (estimation.hand_inertia): the acceleration is the period's mean from a
// difference of velocities, while the sensor reads the load at the sample. A sudden stop between two
// samples makes them differ by up to m_H |Δa| for a cycle (the soft wrist swings): the hand channel must
// not call that a contact, and a real contact while the motion is steady must still read in full.
TEST_F(PipelineUr5, HandInertiaCompensationDoesNotCallTheStopTransientAContact) {
  values.set("estimation.hand_inertia", "true");
  Fig6 fig(model);
  const auto dut_owner = make_pipeline(values, model);
  Pipeline& dut = *dut_owner;
  const haptel_hand_sample h = idle_hand();
  const double dt = 0.008, m_H = model.hand_mass_kg();
  Vector6 qd = Vector6::Zero();
  qd[0] = 0.6;  // the base joint at 0.6 rad/s: the hand's CoG moves at ~0.3 m/s
  const Vector3d cog_B = model.pose(Frame::Tip, fig.q) * model.hand_cog_E();
  const Matrix6 J = model.jacobian(Frame::Tip, fig.q);
  const Vector3d r = cog_B - model.pose(Frame::Tip, fig.q).translation();
  const Vector3d v_cog = J.topRows<3>() * qd + (J.bottomRows<3>() * qd).cross(r);
  // The stop's mean deceleration over one period, and the load it puts on the sensor.
  const Vector3d a_stop = -v_cog / dt;
  ASSERT_GT(m_H * a_stop.norm(), 2 * 5.0);  // the transient below exceeds the 5 N threshold
  auto cycle = [&](const Loads& l, const Vector6& qd_now, CycleResult& out) {
    haptel_robot_state st = fig.state(l);
    for (int i = 0; i < 6; ++i) st.qd[i] = qd_now[i];
    out = dut.cycle(st, h, dt);
  };
  CycleResult out;
  dut.start(fig.state(Loads{}));
  for (int k = 0; k < 20; ++k) cycle(Loads{}, qd, out);  // steady motion, nothing touching
  EXPECT_FALSE(out.haptics.forearm_active);
  // Steady motion with a 9 N push on the palm: read in full (no acceleration change, no allowance).
  Loads push;
  push.fh_B = {0, 0, -9};
  for (int k = 0; k < 3; ++k) cycle(push, qd, out);
  EXPECT_TRUE(out.haptics.forearm_active);
  EXPECT_NEAR(out.estimate.w_w_E.head<3>().norm(), 9.0, 1e-6);
  for (int k = 0; k < 3; ++k) cycle(Loads{}, qd, out);
  EXPECT_FALSE(out.haptics.forearm_active);
  // The stop: the sensor carries the hand's inertial load of the mean deceleration (compensated) ...
  Loads braking;
  braking.fh_B = -m_H * a_stop;
  cycle(braking, Vector6::Zero(), out);
  EXPECT_FALSE(out.haptics.forearm_active);
  // ... then, at rest, a swing load of 70 % of m_H |Δa| for one sample: no contact.
  Loads swing;
  swing.fh_B = -0.7 * m_H * a_stop;
  cycle(swing, Vector6::Zero(), out);
  EXPECT_FALSE(out.haptics.forearm_active) << "hand force read " << out.estimate.w_w_E.head<3>().norm();
  // Back at rest the allowance is gone: the same 9 N push reads in full again.
  cycle(Loads{}, Vector6::Zero(), out);
  cycle(push, Vector6::Zero(), out);
  EXPECT_TRUE(out.haptics.forearm_active);
  EXPECT_NEAR(out.estimate.w_w_E.head<3>().norm(), 9.0, 1e-6);
}

// ur5.urdf has T_S_E = I; the code must not rely on it. The same experiment with the hand frame turned
// and offset from the sensor (the model's own sensor Jacobian and poses synthesise the data).
TEST(PipelineOffsetHand, Fig6HoldsWhenTheHandFrameIsNotTheSensorFrame) {
  std::ifstream in(HAPTEL_UR5_URDF);
  std::stringstream text;
  text << in.rdbuf();
  std::string urdf = text.str();
  const std::string joint = "<joint name=\"hand_fixed_joint\" type=\"fixed\">";
  const auto at = urdf.find("<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>", urdf.find(joint));
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, std::string("<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>").size(),
               "<origin xyz=\"0.01 -0.02 0.09\" rpy=\"0.3 0 0.5\"/>");
  const auto path =
      std::filesystem::temp_directory_path() / ("haptel_stages_offset_hand_" + std::to_string(::getpid()) + ".urdf");
  std::ofstream(path) << urdf;
  auto spec = ur5_spec();
  spec.urdf_path = path.string();
  const RobotModel model(spec);
  std::filesystem::remove(path);
  ASSERT_GT(model.T_S_E().translation().norm(), 0.05);
  auto values = default_stage_values();
  run_fig6(model, values, false);
  values.set("estimation.estimator", "momentum_observer");
  run_fig6(model, values, true);

  // Without a bias to hide it, the hand's weight (Eq. 7-8, r_H from the CoG in E through T_S_E) must
  // cancel in every orientation.
  values.set("estimation.bias_on_start", "false");
  const auto dut_owner = make_pipeline(values, model);
  Pipeline& dut = *dut_owner;
  const haptel_hand_sample h = idle_hand();
  for (const Vector6& q :
       {v6(0, -1, 1, 0, 0, 0), v6(0.5, -2.0, 0.7, 1.0, 1.2, -2.0), v6(-1, -0.4, 2.1, -2.5, 0.3, 1.0)}) {
    Fig6 fig(model, q);
    fig.sensor_offset.setZero();
    CycleResult out;
    out = dut.cycle(fig.state(Loads{}), h, 0.008);
    Vector6 ww;
    ww = out.estimate.w_w_E;
    EXPECT_LT(ww.norm(), 1e-9) << ww.transpose();
  }
}

namespace {
// A perfect velocity-controlled robot: integrates the command.
struct SimRobot {
  Vector6 q = ur5_working_posture();
  haptel_robot_state state(const RobotModel& model) const {
    haptel_robot_state s{};
    s.struct_size = sizeof s;
    s.n_joints = 6;
    const Vector6 g = model.gravity(q);
    const Isometry3d T_B_S = model.pose(Frame::Sensor, q);
    const Vector3d weight_S = T_B_S.linear().transpose() * (model.hand_mass_kg() * kGravity);
    const Vector3d r_H = model.hand_cog_S();
    for (int i = 0; i < 6; ++i) {
      s.q[i] = q[i];
      s.current_A[i] = g[i] / kKtau[i];
    }
    for (int i = 0; i < 3; ++i) {
      s.w_S[i] = weight_S[i];
      s.w_S[3 + i] = r_H.cross(weight_S)[i];
    }
    s.g_r_measured = NAN;
    return s;
  }
  void apply(const haptel_robot_command& c, double dt) {
    if (c.mode != HAPTEL_CMD_JOINT_VELOCITY) return;
    for (int i = 0; i < 6; ++i) q[i] += c.qd[i] * dt;
  }
};

haptel_hand_sample hand_at(const Isometry3d& T_L_H, bool clutch, bool tracked = true, double g_h = 0.0) {
  haptel_hand_sample h{};
  h.struct_size = sizeof h;
  Eigen::Map<Eigen::Matrix4d>(h.T_L_H) = T_L_H.matrix();
  h.clutch = clutch ? 1 : 0;
  h.tracking_valid = tracked ? 1 : 0;
  h.g_h = g_h;
  return h;
}

}  // namespace

TEST_F(PipelineUr5, FollowsTheHandHoldsOnReleaseAndReclutchesWithoutAJump) {
  const auto dut_owner = make_pipeline(values, model);
  Pipeline& dut = *dut_owner;
  SimRobot robot;
  const double dt = 0.008;
  dut.start(robot.state(model));
  CycleResult out;
  const Isometry3d E_start = model.pose(Frame::Tip, robot.q);

  // Engage and move the hand 5 cm along x of H over 1 s; hold still 1 s more: the robot follows along
  // x of E.
  Isometry3d hand = pose({0.0, 0.1, 0.2}, Rz(0.3));
  for (int k = 0; k <= 250; ++k) {
    const double t = std::min(1.0, k * dt);
    const Isometry3d h = hand * pose({0.05 * t, 0, 0});
    out = dut.cycle(robot.state(model), hand_at(h, true), dt);
    ASSERT_EQ(out.command.mode, HAPTEL_CMD_JOINT_VELOCITY);
    robot.apply(out.command, dt);
  }
  const Isometry3d E_moved = model.pose(Frame::Tip, robot.q);
  const Vector3d expected = E_start * Vector3d(0.05, 0, 0);
  EXPECT_LT((E_moved.translation() - expected).norm(), 1e-4);
  EXPECT_LT((E_moved.linear() - E_start.linear()).norm(), 1e-4);

  // Release and move the hand far away: the robot holds.
  for (int k = 0; k < 50; ++k) {
    out = dut.cycle(robot.state(model), hand_at(pose({0.4, -0.3, 0.1}, Rx(1.0)), false), dt);
    EXPECT_EQ(out.command.mode, HAPTEL_CMD_HOLD);
    for (int i = 0; i < 6; ++i) EXPECT_EQ(out.command.qd[i], 0.0);
    EXPECT_FALSE(out.clutch_engaged);
    robot.apply(out.command, dt);
  }
  EXPECT_LT((model.pose(Frame::Tip, robot.q).matrix() - E_moved.matrix()).norm(), 1e-12);

  // Re-engage there: zero command at once (T_B_D = T_B_E), and D continues from E without a jump.
  out = dut.cycle(robot.state(model), hand_at(pose({0.4, -0.3, 0.1}, Rx(1.0)), true), dt);
  EXPECT_TRUE(out.clutch_engaged);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(out.command.qd[i], 0.0, 1e-9);
  EXPECT_LT((out.T_B_D.matrix() - E_moved.matrix()).norm(), 1e-9);
  EXPECT_LT((out.T_B_E.matrix() - E_moved.matrix()).norm(), 1e-9);
}

TEST_F(PipelineUr5, TrackingLossHoldsTheRobotAndTheGrasp) {
  const auto dut_owner = make_pipeline(values, model);
  Pipeline& dut = *dut_owner;
  SimRobot robot;
  dut.start(robot.state(model));
  CycleResult out;
  out = dut.cycle(robot.state(model), hand_at(Isometry3d::Identity(), true, true, kPi / 2), 0.008);
  EXPECT_DOUBLE_EQ(out.command.g_r, 0.5);
  out = dut.cycle(robot.state(model), hand_at(Isometry3d::Identity(), true, false, kPi), 0.008);
  EXPECT_EQ(out.command.mode, HAPTEL_CMD_HOLD);
  EXPECT_DOUBLE_EQ(out.command.g_r, 0.5);  // the lost sample's g_h is not used
}

TEST_F(PipelineUr5, WorkspaceClipIsLoggedButDoesNotStop) {
  values.set("control.workspace_min", "-0.95,-0.95,-1.0");
  values.set("control.workspace_max", "0.95,0.95,0.0");  // everything above the base plane is out
  const auto dut_owner = make_pipeline(values, model);
  Pipeline& dut = *dut_owner;
  SimRobot robot;
  dut.start(robot.state(model));
  CycleResult out;
  out = dut.cycle(robot.state(model), hand_at(Isometry3d::Identity(), true), 0.008);
  EXPECT_EQ(out.safety_code, kSafetyWorkspace);
  EXPECT_FALSE(out.stop);
  EXPECT_NEAR(out.T_B_D.translation().z(), 0.0, 1e-12);
}

TEST_F(PipelineUr5, ALargeHandForceStopsTheRobot) {
  Fig6 fig(model);
  const auto dut_owner = make_pipeline(values, model);
  Pipeline& dut = *dut_owner;
  dut.start(fig.state(Loads{}));
  Loads push;
  push.fh_B = {0, 130, 0};  // above the 120 N soft limit
  CycleResult out;
  out = dut.cycle(fig.state(push), hand_at(Isometry3d::Identity(), true), 0.008);
  EXPECT_TRUE(out.stop);
  EXPECT_EQ(out.safety_code, kSafetyEeForce);
  EXPECT_EQ(out.command.mode, HAPTEL_CMD_STOP);
  EXPECT_NE(std::string(out.safety_detail).find("end-effector force"), std::string::npos);
}

TEST_F(PipelineUr5, NonFiniteStateStops) {
  const auto dut_owner = make_pipeline(values, model);
  Pipeline& dut = *dut_owner;
  SimRobot robot;
  dut.start(robot.state(model));
  auto s = robot.state(model);
  s.qd[2] = NAN;
  CycleResult out;
  out = dut.cycle(s, hand_at(Isometry3d::Identity(), true), 0.008);
  EXPECT_TRUE(out.stop);
  EXPECT_EQ(out.safety_code, kSafetyNonFinite);
  EXPECT_EQ(out.command.mode, HAPTEL_CMD_STOP);
  EXPECT_FALSE(out.state_finite);
  EXPECT_TRUE(out.estimate.tau_k.array().isNaN().all());  // nothing is estimated from it
  EXPECT_TRUE(out.estimate.w_w_E.array().isNaN().all());
}

TEST_F(PipelineUr5, AModelWithAnotherHandIsRefused) {
  values.set("robot.hand_mass", "0.8");
  EXPECT_THROW(make_pipeline(values, model), haptel::config::ConfigError);
  EXPECT_THROW(Pipeline(read_pipeline_config(values), model), std::invalid_argument);
  auto spec = model_spec_from_config(values, HAPTEL_UR5_URDF);
  const RobotModel heavier(spec);
  EXPECT_NO_THROW(make_pipeline(values, heavier));
}

TEST_F(PipelineUr5, TheBiasIsTheMeanOfItsReadingsThenStaysUntilRequestedAgain) {
  Fig6 fig(model);
  const double offsets[] = {0.3, -0.6, 0.9, 5.0};  // the sensor's reading of f_x drifting, then a push
  auto run = [&](int samples, bool request_after = false) {
    values.set("estimation.bias_samples", std::to_string(samples));
    const auto dut = make_pipeline(values, model);
    dut->start(fig.state(Loads{}));
    for (double off : offsets) {
      haptel_robot_state s = fig.state(Loads{});
      s.w_S[0] += off;
      (void)dut->cycle(s, idle_hand(), 0.008);
    }
    if (request_after) {
      dut->request_bias();
      haptel_robot_state s = fig.state(Loads{});
      (void)dut->cycle(s, idle_hand(), 0.008);
    }
    return dut->wrist_bias();
  };
  const WristBias one = run(1), three = run(3), again = run(1, true);
  EXPECT_EQ(one.samples, 1);
  EXPECT_EQ(three.samples, 3);
  // Same pose each time, so the bias differs only by the offsets: mean of the first three vs the first.
  EXPECT_NEAR(three.w_S[0] - one.w_S[0], (0.3 - 0.6 + 0.9) / 3 - 0.3, 1e-12);
  for (int i = 1; i < 6; ++i) EXPECT_NEAR(three.w_S[i], one.w_S[i], 1e-12);
  EXPECT_NEAR(again.w_S[0] - one.w_S[0], -0.3, 1e-12);  // a new bias from the reading without offset
}
