// The pieces behind the bullet backend, checked directly: URDF → RobotSpec → btMultiBody against the
// URDF as urdfdom reads it and against an independent forward kinematics; the soft hand's mass
// budget; the small laws (friction, mismatch, servo ramp, protective-stop filter). The scene file reader
// has its own tests (tests/unit/scene).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "arm_servo.hpp"
#include "backend_config.hpp"
#include "joint_friction.hpp"
#include "protective_stop.hpp"
#include "reference_arm.hpp"
#include "robot_spec.hpp"
#include "simulation.hpp"
#include "soft_hand.hpp"

namespace haptel::bullet::testing {
namespace {

std::string asset(const std::string& rel) { return std::string(HAPTEL_ASSET_DIR) + "/" + rel; }

Eigen::Isometry3d urdf_pose(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(w, x, y, z).toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

TEST(UrdfToSpec, EveryLinkKeepsTheUrdfMassInertiaAxisAndLimits) {
  const std::string path = asset("urdf/ur5.urdf");
  const RobotSpec spec = load_urdf(path);
  const ReferenceArm ref(path);
  const urdf::ModelInterface& model = ref.urdf();
  std::vector<urdf::LinkSharedPtr> links;
  model.getLinks(links);
  ASSERT_EQ(spec.bodies.size(), links.size());
  ASSERT_EQ(spec.arm_joints.size(), 6u);
  for (const auto& link : links) {
    const int b = spec.find(link->name);
    ASSERT_GE(b, 0) << link->name;
    const BodySpec& body = spec.bodies[static_cast<std::size_t>(b)];
    if (link->inertial) {
      EXPECT_DOUBLE_EQ(body.mass, link->inertial->mass) << link->name;
      const Eigen::Isometry3d T_L_I = urdf_pose(link->inertial->origin);
      EXPECT_LT((body.com_L - T_L_I.translation()).norm(), 1e-12) << link->name;
      Eigen::Matrix3d I;
      const auto& in = *link->inertial;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      EXPECT_LT((body.inertia_L - T_L_I.linear() * I * T_L_I.linear().transpose()).norm(), 1e-12) << link->name;
    } else {
      EXPECT_EQ(body.mass, 0.0) << link->name;
    }
    EXPECT_EQ(body.shapes.size(), link->collision_array.size()) << link->name;
    if (const auto& j = link->parent_joint) {
      EXPECT_EQ(body.joint_name, j->name);
      EXPECT_LT((body.T_P_J.matrix() - urdf_pose(j->parent_to_joint_origin_transform).matrix()).norm(), 1e-12)
          << j->name;
      if (j->type == urdf::Joint::REVOLUTE) {
        EXPECT_EQ(body.joint, JointKind::Revolute);
        EXPECT_LT((body.axis_J - Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z)).norm(), 1e-12);
        EXPECT_DOUBLE_EQ(body.lower, j->limits->lower);
        EXPECT_DOUBLE_EQ(body.upper, j->limits->upper);
        EXPECT_DOUBLE_EQ(body.effort_limit, j->limits->effort);
        EXPECT_DOUBLE_EQ(body.velocity_limit, j->limits->velocity);
      } else {
        EXPECT_EQ(body.joint, JointKind::Fixed) << j->name;
      }
    }
  }
  // The UR5 data sheet limits reach the servo: 150 N·m on joints 1–3, 28 N·m on 4–6, π rad/s.
  for (std::size_t k = 0; k < 6; ++k) {
    const BodySpec& b = spec.bodies[static_cast<std::size_t>(spec.arm_joints[k])];
    EXPECT_DOUBLE_EQ(b.effort_limit, k < 3 ? 150.0 : 28.0);
    EXPECT_NEAR(b.velocity_limit, M_PI, 1e-12);
  }
}

TEST(UrdfToSpec, BadUrdfsAreRefusedWithTheFileAndTheReason) {
  EXPECT_THROW(load_urdf("/nonexistent.urdf"), RobotError);
  const std::string path = std::string(::testing::TempDir()) + "bad_mesh.urdf";
  std::ofstream(path)
      << R"(<robot name="r"><link name="a"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <link name="b"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision><geometry><mesh filename="x.stl"/></geometry></collision></link></robot>)";
  try {
    load_urdf(path);
    FAIL() << "a mesh collision must be refused";
  } catch (const RobotError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'b'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mesh"), std::string::npos) << e.what();
  }
  std::ofstream(path) << "<robot name='r'><link name='a'>";  // truncated XML
  EXPECT_THROW(load_urdf(path), RobotError);
}

SoftHandParams hand_params() {
  SoftHandParams hp;
  hp.mass_kg = 0.53;
  hp.cog_E = {0.003, -0.002, 0.065};
  return hp;
}

TEST(SoftHand, WeighsExactlyTheConfiguredMassAtTheConfiguredCentreOfGravity) {
  RobotSpec spec = load_urdf(asset("urdf/ur5.urdf"));
  const SoftHandLayout layout = add_soft_hand(spec, hand_params());
  double m = 0;
  Eigen::Vector3d cog;
  subtree_mass(spec, layout.hand_body, m, cog);
  EXPECT_NEAR(m, 0.53, 1e-12);
  EXPECT_LT((cog - Eigen::Vector3d(0.003, -0.002, 0.065)).norm(), 1e-12);
  EXPECT_TRUE(layout.compliant_wrist);
  EXPECT_EQ(layout.fingers.size(), 6u) << "two finger pairs and a thumb, two phalanges each";
  SoftHandParams light = hand_params();
  light.mass_kg = 0.1;
  RobotSpec spec2 = load_urdf(asset("urdf/ur5.urdf"));
  EXPECT_THROW(add_soft_hand(spec2, light), RobotError) << "lighter than its fingers";
}

TEST(SoftHand, SynergySpringPullsTowardsTheClosureAndIsTorqueLimited) {
  SoftHandParams p;
  p.finger_damping = 0.01;
  p.finger_max_torque = 0.3;
  const FingerJoint f{0, 1.2, 0.5};
  EXPECT_NEAR(finger_torque(f, p, 0.5, 0.2, 0.0), 0.5 * (0.6 - 0.2), 1e-12);
  EXPECT_NEAR(finger_torque(f, p, 0.5, 0.6, 2.0), -0.02, 1e-12) << "damping opposes the motion";
  EXPECT_NEAR(finger_torque(f, p, 1.0, -1.0, 0.0), 0.3, 1e-12) << "clamped";
  EXPECT_NEAR(finger_torque(f, p, 7.0, 1.2, 0.0), 0.0, 1e-12) << "g_r is clamped to [0, 1]";
}

// A URDF whose link inertia is rotated and not diagonal: Bullet must receive it diagonalised.
const char* kRotatedInertiaUrdf = R"(<robot name="r">
  <link name="base_link"/>
  <joint name="j1" type="revolute"><parent link="base_link"/><child link="arm"/><origin xyz="0 0 0.1" rpy="0.2 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="50" velocity="2"/></joint>
  <link name="arm"><inertial><origin xyz="0.1 0.02 -0.03" rpy="0.3 -0.2 0.5"/><mass value="2.0"/>
    <inertia ixx="0.05" ixy="0.004" ixz="-0.003" iyy="0.03" iyz="0.002" izz="0.02"/></inertial>
    <collision><origin xyz="0.1 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.03" length="0.2"/></geometry></collision></link>
  <joint name="j2" type="revolute"><parent link="arm"/><child link="wrist"/><origin xyz="0.2 0 0"/>
    <axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
  <link name="wrist"><inertial><mass value="0.3"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="f1" type="fixed"><parent link="wrist"/><child link="tool0"/></joint>
  <link name="tool0"/>
  <joint name="f2" type="fixed"><parent link="tool0"/><child link="ft_sensor"/><origin xyz="0 0 0.03"/></joint>
  <link name="ft_sensor"><inertial><mass value="0.2"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="f3" type="fixed"><parent link="ft_sensor"/><child link="hand"/></joint>
  <link name="hand"><inertial><origin xyz="0 0 0.06"/><mass value="0.5"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial></link>
</robot>)";

TEST(SpecToMultibody, RotatedNonDiagonalInertiaReachesBulletDiagonalisedWithTheSameTensor) {
  const std::string path = std::string(::testing::TempDir()) + "rotated_inertia.urdf";
  std::ofstream(path) << kRotatedInertiaUrdf;
  RobotSpec spec = load_urdf(path);
  SoftHandLayout hand = add_soft_hand(spec, hand_params());
  Simulation sim(spec, hand, scene::empty_scene(), SimSettings{});
  sim.reset_arm({0.7, 0.0});  // the arm link alone on its Bullet link: the wrist joint separates it
  const ReferenceArm ref(path);
  const Eigen::Isometry3d T_B_arm = ref.frame("arm", (Vec6() << 0.7, 0, 0, 0, 0, 0).finished());
  // The tensor as the URDF states it, rotated into B by the independent kinematics.
  const auto& in = *ref.urdf().getLink("arm")->inertial;
  Eigen::Matrix3d I_I;
  I_I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Eigen::Isometry3d T_L_I = urdf_pose(in.origin);
  const Eigen::Matrix3d R_B_I = T_B_arm.linear() * T_L_I.linear();
  const Eigen::Matrix3d I_B = R_B_I * I_I * R_B_I.transpose();
  bool found = false;
  for (const auto& l : sim.bullet_links()) {
    if (l.bodies.size() != 1 || spec.bodies[static_cast<std::size_t>(l.bodies[0])].name != "arm") continue;
    found = true;
    EXPECT_NEAR(l.mass, 2.0, 1e-12);
    EXPECT_LT((l.inertia_B - I_B).norm(), 1e-10) << "got\n" << l.inertia_B << "\nwant\n" << I_B;
    EXPECT_LT((l.com_B - T_B_arm * T_L_I.translation()).norm(), 1e-10);
    EXPECT_LT((l.axis_B - T_B_arm.linear() * Eigen::Vector3d::UnitY()).norm(), 1e-10);
  }
  EXPECT_TRUE(found);
  EXPECT_LT((sim.T_B_L(spec.find("arm")).matrix() - T_B_arm.matrix()).norm(), 1e-10);
}

TEST(SpecToMultibody, Ur5LinksCarryTheUrdfMassesAndFramesAtRandomConfigurations) {
  const std::string path = asset("urdf/ur5.urdf");
  RobotSpec spec = load_urdf(path);
  const SoftHandLayout hand = add_soft_hand(spec, hand_params());
  Simulation sim(spec, hand, scene::empty_scene(), SimSettings{});
  const ReferenceArm ref(path);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  double total_bullet = 0, total_spec = 0;
  for (const auto& b : sim.spec().bodies) total_spec += b.mass;
  for (int trial = 0; trial < 5; ++trial) {
    Vec6 q;
    for (int j = 0; j < 6; ++j) q[j] = u(rng);
    sim.reset_arm(std::vector<double>(q.data(), q.data() + 6));
    const auto T_ref = ref.frames(q);
    for (std::size_t i = 0; i < ref.links().size(); ++i) {
      const int b = sim.body_index(ref.links()[i].name);
      ASSERT_GE(b, 0);
      EXPECT_LT((sim.T_B_L(b).matrix() - T_ref[i].matrix()).norm(), 1e-9) << ref.links()[i].name << " trial " << trial;
    }
    total_bullet = 0;
    for (const auto& l : sim.bullet_links()) {
      total_bullet += l.mass;
      double m = 0;
      Eigen::Vector3d moment = Eigen::Vector3d::Zero();
      bool all_urdf = true;
      for (const int b : l.bodies) {
        const BodySpec& body = sim.spec().bodies[static_cast<std::size_t>(b)];
        m += body.mass;
        moment += body.mass * (sim.T_B_L(b) * body.com_L);
        all_urdf = all_urdf && body.group != BodyGroup::Hand;
      }
      EXPECT_NEAR(l.mass, m, 1e-12);
      if (m > 0) {
        EXPECT_LT((l.com_B - moment / m).norm(), 1e-9);
      }
      if (all_urdf && l.bodies.size() == 1 &&
          ref.urdf().getLink(sim.spec().bodies[static_cast<std::size_t>(l.bodies[0])].name)) {
        // A plain arm link: mass and CoM straight from the URDF through the reference kinematics.
        const auto& name = sim.spec().bodies[static_cast<std::size_t>(l.bodies[0])].name;
        const auto link = ref.urdf().getLink(name);
        if (link->inertial) {
          EXPECT_DOUBLE_EQ(l.mass, link->inertial->mass) << name;
          const Eigen::Vector3d c = ref.frame(name, q) * urdf_pose(link->inertial->origin).translation();
          EXPECT_LT((l.com_B - c).norm(), 1e-9) << name;
        }
        if (const auto& j = link->parent_joint; j && j->type == urdf::Joint::REVOLUTE) {
          const Eigen::Vector3d axis_B = ref.frame(name, q).linear() * Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
          EXPECT_LT((l.axis_B - axis_B).norm(), 1e-9) << name;
        }
      }
    }
  }
  EXPECT_NEAR(total_bullet, total_spec, 1e-9) << "no mass lost or added in the merge of fixed links";
}

// ---- laws -----------------------------------------------------------------------------------------

TEST(JointFriction, IsThePapersSigmoidPlusViscous) {
  const JointFriction f{7.8, 0.5, 50.0};
  for (double qd : {-0.5, -0.02, 0.0, 0.01, 0.3}) {
    const double paper = 2.0 * 7.8 / (1.0 + std::exp(-50.0 * qd)) - 7.8;  // Eq. 12 as printed
    EXPECT_NEAR(f.torque(qd), paper + 0.5 * qd, 1e-12) << qd;
  }
  EXPECT_NEAR(f.torque(100.0), 7.8 + 50.0, 1e-9) << "no overflow far out";
}

TEST(BackendConfig, MismatchAlternatesInSignOverTheJoints) {
  const JointArray n{10, 10, 10, 10, 10, 10};
  const JointArray t = apply_mismatch(n, 0.05);
  EXPECT_DOUBLE_EQ(t[0], 10.5);
  EXPECT_DOUBLE_EQ(t[1], 9.5);
  EXPECT_DOUBLE_EQ(t[4], 10.5);
  EXPECT_DOUBLE_EQ(t[5], 9.5);
}

TEST(ArmServo, RampsTheSetPointAndHoldsTheReference) {
  ArmServo::Limits lim;
  lim.velocity.fill(1.0);
  lim.max_accel = 10.0;
  lim.position_gain = 20.0;
  ArmServo dut(lim);
  std::array<double, 6> q{};
  dut.hold_at(q);
  dut.command(ArmServo::Mode::Velocity, {0.5, 3.0, 0, 0, 0, 0});
  const auto& v = dut.update(0.01, q);
  EXPECT_NEAR(dut.setpoint_velocity()[0], 0.1, 1e-12) << "10 rad/s² × 10 ms";
  EXPECT_NEAR(v[0], 0.1 + 20.0 * 0.001, 1e-12) << "set-point + K_p (q_ref − q)";
  for (int i = 0; i < 50; ++i) dut.update(0.01, q);
  EXPECT_NEAR(dut.setpoint_velocity()[0], 0.5, 1e-12);
  EXPECT_NEAR(dut.setpoint_velocity()[1], 1.0, 1e-12) << "clamped to the joint's velocity limit";
  dut.brake(q);
  dut.command(ArmServo::Mode::Velocity, {1, 1, 0, 0, 0, 0});
  EXPECT_EQ(dut.mode(), ArmServo::Mode::Brake) << "a brake is final";
}

TEST(ProtectiveStop, NeedsASustainedExcessAndSaysWhichLimit) {
  ProtectiveStopMonitor dut(ProtectiveStopMonitor::Limits{150.0, {42, 42, 42, 10, 10, 10}, 0.004});
  std::array<double, 6> tau{};
  EXPECT_FALSE(dut.update(0.001, 400.0, tau)) << "one 1 ms spike is filtered";
  for (int i = 0; i < 3; ++i) dut.update(0.001, 0.0, tau);
  EXPECT_FALSE(dut.tripped());
  tau[4] = -11.0;
  bool tripped = false;
  for (int i = 0; i < 100 && !tripped; ++i) tripped = dut.update(0.001, 0.0, tau);
  ASSERT_TRUE(tripped);
  EXPECT_EQ(std::string(dut.detail()).rfind("joint 5 torque 10.", 0), 0u) << dut.detail();
  EXPECT_NE(std::string(dut.detail()).find("N·m > 10"), std::string::npos) << dut.detail();
  EXPECT_FALSE(dut.update(0.001, 0.0, tau)) << "reports the trip once";
}

}  // namespace
}  // namespace haptel::bullet::testing
