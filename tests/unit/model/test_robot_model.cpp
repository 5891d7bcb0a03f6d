// RobotModel against values obtained another way: UR's DH table (ur5_dh.hpp), finite differences of FK
// and of the potential and kinetic energy, and a 2-link arm worked by hand.
#include <gtest/gtest.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>
#include <kdl/chain.hpp>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "model/robot_model.hpp"
#include "ur5_dh.hpp"

using haptel::model::Frame;
using haptel::model::Matrix6;
using haptel::model::ModelError;
using haptel::model::ModelSpec;
using haptel::model::RobotModel;
using haptel::model::Vector6;

namespace {

constexpr double kG = 9.81;

ModelSpec ur5_spec() {
  ModelSpec s;
  s.urdf_path = HAPTEL_UR5_URDF;
  return s;
}

std::vector<Vector6> random_configurations(int n, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-ur5_dh::kPi, ur5_dh::kPi);
  std::vector<Vector6> out;
  for (int k = 0; k < n; ++k) {
    Vector6 q;
    for (int i = 0; i < 6; ++i) q(i) = u(rng);
    out.push_back(q);
  }
  return out;
}

// Rotation angle between two rotation matrices.
double angle_between(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

// A temporary directory holding URDFs written by a test.
class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("haptel_model_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

 private:
  static inline int counter_ = 0;
  std::filesystem::path path_;
};

}  // namespace

// ---- forward kinematics -------------------------------------------------------------------------------

TEST(RobotModelFK, FlangeAtZeroIsTheDHReachTurnedIntoBaseLink) {
  const RobotModel model(ur5_spec());
  const Eigen::Isometry3d T_B_F = model.pose(Frame::Flange, Vector6::Zero());
  // Standard DH at q = 0: x = a2 + a3, y = -(d4 + d6), z = d1 - d5 in UR's base; base_link = Rot_z(pi) of
  // it, so x and y change sign: (0.81725, 0.19145, -0.005491).
  const auto& T = ur5_dh::kDH;
  const Eigen::Vector3d expected(-(T[1].a + T[2].a), T[3].d + T[5].d, T[0].d - T[4].d);
  EXPECT_NEAR((T_B_F.translation() - expected).norm(), 0.0, 1e-12) << T_B_F.translation().transpose();
  EXPECT_NEAR(T_B_F.translation().x(), 0.81725, 1e-9);
  // Tool axis along +y of base_link, tool0 y up.
  EXPECT_NEAR((T_B_F.linear().col(2) - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((T_B_F.linear().col(1) - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
}

TEST(RobotModelFK, FlangeMatchesStandardDHAtRandomConfigurations) {
  const RobotModel model(ur5_spec());
  for (const Vector6& q : random_configurations(50)) {
    const Eigen::Isometry3d T_B_F = model.pose(Frame::Flange, q);
    const Eigen::Isometry3d T_B_6 = ur5_dh::frames(q)[5];
    EXPECT_NEAR((T_B_F.translation() - T_B_6.translation()).norm(), 0.0, 1e-12) << q.transpose();
    EXPECT_NEAR(angle_between(T_B_F.linear(), T_B_6.linear()), 0.0, 1e-9) << q.transpose();
  }
}

TEST(RobotModelFK, SensorAndHandSitAlongTheToolAxis) {
  const RobotModel model(ur5_spec());
  for (const Vector6& q : random_configurations(10)) {
    const Eigen::Isometry3d T_B_6 = ur5_dh::frames(q)[5];
    const Eigen::Isometry3d T_B_S = model.pose(Frame::Sensor, q);
    const Eigen::Isometry3d T_B_E = model.pose(Frame::Tip, q);
    const Eigen::Vector3d p_S = T_B_6 * Eigen::Vector3d(0, 0, ur5_dh::kSensorThickness);
    EXPECT_NEAR((T_B_S.translation() - p_S).norm(), 0.0, 1e-12);
    EXPECT_NEAR(angle_between(T_B_S.linear(), T_B_6.linear()), 0.0, 1e-9);
    EXPECT_NEAR((T_B_E.translation() - p_S).norm(), 0.0, 1e-12);
    EXPECT_NEAR(angle_between(T_B_E.linear(), T_B_6.linear()), 0.0, 1e-9);
  }
  EXPECT_TRUE(model.T_S_E().isApprox(Eigen::Isometry3d::Identity()));
}

TEST(RobotModelFK, LinkPosesCoverEveryLinkInOrder) {
  const RobotModel model(ur5_spec());
  const std::vector<std::string> expected = {"base_link",    "shoulder_link", "upper_arm_link", "forearm_link",
                                             "wrist_1_link", "wrist_2_link",  "wrist_3_link",   "tool0",
                                             "ft_sensor",    "hand"};
  EXPECT_EQ(model.link_names(), expected);
  ASSERT_EQ(model.links().size(), expected.size());
  EXPECT_EQ(model.links()[1].joint, "shoulder_pan_joint");
  EXPECT_EQ(model.links()[1].joint_index, 0);
  EXPECT_EQ(model.links()[7].joint_type, "fixed");
  EXPECT_EQ(model.links()[7].joint_index, -1);
  // The KDL chain behind it (used by the benchmark's LMA baseline): one segment per link after the base.
  ASSERT_EQ(model.kdl_chain().getNrOfSegments(), expected.size() - 1);
  EXPECT_EQ(model.kdl_chain().getNrOfJoints(), 6u);
  EXPECT_EQ(model.kdl_chain().getSegment(8).getName(), "hand");

  const Vector6 q = random_configurations(1, 3)[0];
  std::vector<Eigen::Isometry3d> poses;
  model.link_poses(q, poses);
  ASSERT_EQ(poses.size(), expected.size());
  EXPECT_TRUE(poses[0].isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_TRUE(poses[7].isApprox(model.pose(Frame::Flange, q), 1e-12));
  EXPECT_TRUE(poses[8].isApprox(model.pose(Frame::Sensor, q), 1e-12));
  EXPECT_TRUE(poses[9].isApprox(model.pose(Frame::Tip, q), 1e-12));
  // Link frames sit on their joints: link i's origin is DH frame i-1's origin moved by d_i along z_{i-1}
  // (standard DH places the joint-i axis along z_{i-1}).
  const auto F = ur5_dh::frames(q);
  for (int i = 1; i < 6; ++i) {
    const Eigen::Vector3d z_prev = F[i - 1].linear().col(2);
    const Eigen::Vector3d joint_point = F[i - 1].translation() + ur5_dh::kDH[i].d * z_prev;
    EXPECT_NEAR((poses[i + 1].translation() - joint_point).norm(), 0.0, 1e-12) << "link " << i + 1;
    EXPECT_NEAR((poses[i + 1].linear().col(2) - z_prev).norm(), 0.0, 1e-12) << "joint axis " << i + 1;
  }
}

TEST(RobotModelFK, CentresOfMassAreWhereURPutsThemInItsDHFrames) {
  // Every link's URDF CoM, carried to the base by the model, must land on UR's CoM carried by the DH
  // chain. (Gravity alone cannot see the shoulder's CoM: joint 1's axis is vertical.)
  const RobotModel model(ur5_spec());
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(HAPTEL_UR5_URDF);
  ASSERT_TRUE(urdf);
  const auto names = model.link_names();
  for (const Vector6& q : random_configurations(5, 9)) {
    std::vector<Eigen::Isometry3d> poses;
    model.link_poses(q, poses);
    const auto F = ur5_dh::frames(q);
    for (int i = 0; i < 6; ++i) {
      const auto link = urdf->getLink(names[static_cast<std::size_t>(i + 1)]);
      ASSERT_TRUE(link && link->inertial) << names[static_cast<std::size_t>(i + 1)];
      const auto& p = link->inertial->origin.position;
      const Eigen::Vector3d c_B = poses[static_cast<std::size_t>(i + 1)] * Eigen::Vector3d(p.x, p.y, p.z);
      EXPECT_NEAR((c_B - F[i] * ur5_dh::kCoM[i]).norm(), 0.0, 1e-12) << link->name;
      EXPECT_DOUBLE_EQ(link->inertial->mass, ur5_dh::kMass[i]) << link->name;
    }
  }
}

TEST(RobotModelFK, ArmInertiasAreCylindersAlongTheTubes) {
  // The approximated inertias must be long cylinders lying along the upper arm (joint 2 -> 3) and the
  // forearm (joint 3 -> 4): their smallest principal axis points along the tube.
  const RobotModel model(ur5_spec());
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(HAPTEL_UR5_URDF);
  ASSERT_TRUE(urdf);
  const Vector6 q = random_configurations(1, 10)[0];
  std::vector<Eigen::Isometry3d> poses;
  model.link_poses(q, poses);
  for (int k : {2, 3}) {  // upper_arm_link, forearm_link
    const auto& in = *urdf->getLink(model.link_names()[static_cast<std::size_t>(k)])->inertial;
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::Matrix3d R =
        poses[static_cast<std::size_t>(k)].linear() *
        Eigen::Quaterniond(in.origin.rotation.w, in.origin.rotation.x, in.origin.rotation.y, in.origin.rotation.z)
            .toRotationMatrix();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(R * I * R.transpose());
    const Eigen::Vector3d axis = eig.eigenvectors().col(0);  // smallest eigenvalue first
    Eigen::Vector3d tube =
        poses[static_cast<std::size_t>(k + 1)].translation() - poses[static_cast<std::size_t>(k)].translation();
    tube -= tube.dot(poses[static_cast<std::size_t>(k)].linear().col(2)) *
            poses[static_cast<std::size_t>(k)].linear().col(2);
    EXPECT_NEAR(std::abs(axis.dot(tube.normalized())), 1.0, 1e-9) << in.mass;
  }
}

TEST(RobotModelFK, CollisionShapesArePrimitivesAboveTheMountingPlane) {
  // Bullet and FCL build from cylinders and boxes only; every physical link has one. At the straight pose
  // the arm up to wrist 1 stays above the base's mounting face (z = 0), where a table would be; from
  // wrist 2 on the real arm does reach below it (the tool axis is at d1 - d5 = -5.5 mm).
  const RobotModel model(ur5_spec());
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(HAPTEL_UR5_URDF);
  ASSERT_TRUE(urdf);
  std::vector<Eigen::Isometry3d> poses;
  model.link_poses(Vector6::Zero(), poses);
  const auto names = model.link_names();
  for (std::size_t k = 0; k < names.size(); ++k) {
    const auto link = urdf->getLink(names[k]);
    if (names[k] == "tool0") {
      EXPECT_TRUE(link->collision_array.empty());
      continue;
    }
    EXPECT_FALSE(link->collision_array.empty()) << names[k];
    for (const auto& c : link->collision_array) {
      ASSERT_TRUE(c->geometry) << names[k];
      const auto type = c->geometry->type;
      ASSERT_TRUE(type == urdf::Geometry::CYLINDER || type == urdf::Geometry::BOX) << names[k];
      const auto& o = c->origin;
      Eigen::Isometry3d T_L_C = Eigen::Isometry3d::Identity();
      T_L_C.translate(Eigen::Vector3d(o.position.x, o.position.y, o.position.z));
      T_L_C.rotate(Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z));
      const Eigen::Isometry3d T_B_C = poses[k] * T_L_C;
      // Lowest point: for a box, sum of |R_z| * half sizes; for a cylinder along its local z, the caps'
      // rims: half-length * |z_z| + radius * sqrt(1 - z_z^2).
      double reach = 0;
      if (type == urdf::Geometry::BOX) {
        const auto& b = static_cast<const urdf::Box&>(*c->geometry);
        const Eigen::Vector3d half(b.dim.x / 2, b.dim.y / 2, b.dim.z / 2);
        reach = T_B_C.linear().row(2).cwiseAbs().dot(half);
      } else {
        const auto& cyl = static_cast<const urdf::Cylinder&>(*c->geometry);
        const double zz = std::abs(T_B_C.linear()(2, 2));
        reach = cyl.length / 2 * zz + cyl.radius * std::sqrt(std::max(0.0, 1 - zz * zz));
      }
      if (k <= 4) {  // base_link .. wrist_1_link
        EXPECT_GE(T_B_C.translation().z() - reach, -1e-9) << names[k];
      }
    }
  }
}

// ---- Jacobian -------------------------------------------------------------------------------------------

TEST(RobotModelJacobian, MatchesFiniteDifferencesOfFK) {
  const RobotModel model(ur5_spec());
  const double h = 1e-6;
  for (Frame frame : {Frame::Flange, Frame::Sensor, Frame::Tip}) {
    for (const Vector6& q : random_configurations(8, 11)) {
      const Matrix6 J = model.jacobian(frame, q);
      Matrix6 J_fd;
      for (int i = 0; i < 6; ++i) {
        Vector6 qp = q, qm = q;
        qp(i) += h;
        qm(i) -= h;
        const Eigen::Isometry3d Tp = model.pose(frame, qp), Tm = model.pose(frame, qm);
        J_fd.block<3, 1>(0, i) = (Tp.translation() - Tm.translation()) / (2 * h);
        const Eigen::AngleAxisd dR(Tp.linear() * Tm.linear().transpose());  // rotation in base axes
        J_fd.block<3, 1>(3, i) = dR.angle() * dR.axis() / (2 * h);
      }
      EXPECT_LT((J - J_fd).cwiseAbs().maxCoeff(), 1e-7) << "q = " << q.transpose() << "\nJ =\n"
                                                        << J << "\nJ_fd =\n"
                                                        << J_fd;
    }
  }
}

TEST(RobotModelJacobian, TransposeMapsAWrenchAtTheSensorToJointTorques) {
  // Virtual work, computed independently: a force f at point p gives tau_i = z_i . ((p - o_i) x f) on a
  // revolute joint whose axis z_i passes through o_i.
  const RobotModel model(ur5_spec());
  const Vector6 q = random_configurations(1, 5)[0];
  std::vector<Eigen::Isometry3d> poses;
  model.link_poses(q, poses);
  const Eigen::Vector3d f(3.0, -4.0, 12.0), m(0.5, 0.2, -0.7);
  const Eigen::Vector3d p = model.pose(Frame::Sensor, q).translation();
  Vector6 w;
  w << f, m;
  const Vector6 tau = model.jacobian(Frame::Sensor, q).transpose() * w;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d z = poses[i + 1].linear().col(2), o = poses[i + 1].translation();
    EXPECT_NEAR(tau(i), z.dot((p - o).cross(f) + m), 1e-10) << "joint " << i + 1;
  }
}

// ---- gravity ------------------------------------------------------------------------------------------

TEST(RobotModelGravity, ArmAloneMatchesURsCoMsInTheDHConvention) {
  // Tip tool0: only the six links. U(q) uses UR's CoMs exactly as printed, in DH frames.
  ModelSpec spec = ur5_spec();
  spec.tip_link = "tool0";
  spec.sensor_link.clear();
  const RobotModel model(spec);
  for (const Vector6& q : random_configurations(20, 21)) {
    const Vector6 g_fd =
        ur5_dh::gravity_from_potential(q, [](const ur5_dh::Vec6& x) { return ur5_dh::potential(x, false); });
    EXPECT_LT((model.gravity(q) - g_fd).cwiseAbs().maxCoeff(), 1e-6)
        << "q = " << q.transpose() << "\nmodel " << model.gravity(q).transpose() << "\nDH    " << g_fd.transpose();
  }
}

TEST(RobotModelGravity, IncludesSensorAndHand) {
  const RobotModel model(ur5_spec());
  for (const Vector6& q : random_configurations(20, 22)) {
    const Vector6 g_fd =
        ur5_dh::gravity_from_potential(q, [](const ur5_dh::Vec6& x) { return ur5_dh::potential(x, true); });
    EXPECT_LT((model.gravity(q) - g_fd).cwiseAbs().maxCoeff(), 1e-6) << "q = " << q.transpose();
  }
  // At q = 0 the arm is horizontal: joint 1 (vertical axis) carries nothing, and the 0.755 kg after the
  // flange hangs 0.81725 m out from joint 2.
  ModelSpec arm = ur5_spec();
  arm.tip_link = "tool0";
  arm.sensor_link.clear();
  const Vector6 g_full = model.gravity(Vector6::Zero());
  const Vector6 g_arm = RobotModel(arm).gravity(Vector6::Zero());
  EXPECT_NEAR(g_full(0), 0.0, 1e-9);
  EXPECT_NEAR(std::abs(g_full(1) - g_arm(1)), (ur5_dh::kSensorMass + ur5_dh::kHandMass) * kG * 0.81725, 1e-9);
  EXPECT_GT((g_full(1) - g_arm(1)) * g_arm(1), 0.0) << "the payload must load joint 2 the same way as the arm";
}

TEST(RobotModelGravity, HandMassAndCoGOverride) {
  ModelSpec spec = ur5_spec();
  spec.hand_mass_kg = 1.3;
  spec.hand_cog_E = Eigen::Vector3d(0.01, -0.02, 0.09);
  const RobotModel model(spec);
  EXPECT_DOUBLE_EQ(model.hand_mass_kg(), 1.3);
  EXPECT_TRUE(model.hand_cog_E().isApprox(spec.hand_cog_E));
  EXPECT_TRUE(model.hand_cog_S().isApprox(spec.hand_cog_E));  // T_S_E = I in ur5.urdf
  const Eigen::Vector3d cog_6 = spec.hand_cog_E + Eigen::Vector3d(0, 0, ur5_dh::kSensorThickness);
  for (const Vector6& q : random_configurations(10, 23)) {
    const Vector6 g_fd = ur5_dh::gravity_from_potential(
        q, [&](const ur5_dh::Vec6& x) { return ur5_dh::potential(x, true, kG, 1.3, cog_6); });
    EXPECT_LT((model.gravity(q) - g_fd).cwiseAbs().maxCoeff(), 1e-6) << "q = " << q.transpose();
  }
  // Default: the URDF's 0.5 kg at 0.06 m.
  const RobotModel plain(ur5_spec());
  EXPECT_DOUBLE_EQ(plain.hand_mass_kg(), ur5_dh::kHandMass);
  EXPECT_TRUE(plain.hand_cog_E().isApprox(Eigen::Vector3d(0, 0, ur5_dh::kHandCoGFromSensorFace)));
}

TEST(RobotModelGravity, FollowsTheConfiguredGravityVector) {
  ModelSpec spec = ur5_spec();
  spec.gravity_B = Eigen::Vector3d(0, 0, -2 * kG);
  const RobotModel doubled(spec);
  const RobotModel model(ur5_spec());
  const Vector6 q = random_configurations(1, 24)[0];
  EXPECT_LT((doubled.gravity(q) - 2 * model.gravity(q)).cwiseAbs().maxCoeff(), 1e-9);
}

// ---- a 2-link arm worked by hand ---------------------------------------------------------------------

namespace {

// Two links in the x-z plane turning about +y (positive q tips the link down: x -> (cos q, 0, -sin q)),
// then a 4-joint massless wrist at the end of link 2 carrying a tip body of mass m3 on all its axes.
// The tip body's inertia is given in a frame turned by rpy (0, pi/2, 0), i.e. diag(a, b, c) about
// axes (z, y, -x) of the tip frame: in the tip frame its diagonal is (c, b, a).
constexpr double l1 = 0.7, l2 = 0.5, m1 = 3.0, m2 = 2.0, m3 = 0.8, r1 = 0.3, r2 = 0.2;
constexpr double Iy1 = 0.05, Iy2 = 0.03, Ia = 0.011, Ib = 0.007, Ic = 0.002;

std::string two_link_urdf(bool rotated_inertial) {
  std::ostringstream u;
  u << R"(<?xml version="1.0"?>
<robot name="two_link">
  <link name="base"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" velocity="2" effort="100"/></joint>
  <link name="l1"><inertial><origin xyz=")"
    << r1 << R"( 0 0"/><mass value=")" << m1 << R"("/>
    <inertia ixx="0.001" iyy=")"
    << Iy1 << R"(" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz=")"
    << l1 << R"( 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" velocity="2" effort="100"/></joint>
  <link name="l2"><inertial><origin xyz=")"
    << r2 << R"( 0 0"/><mass value=")" << m2 << R"("/>
    <inertia ixx="0.001" iyy=")"
    << Iy2 << R"(" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="w1"/>
    <origin xyz=")"
    << l2 << R"( 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" velocity="2" effort="10"/></joint>
  <link name="w1"/>
  <joint name="j4" type="revolute"><parent link="w1"/><child link="w2"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" velocity="2" effort="10"/></joint>
  <link name="w2"/>
  <joint name="j5" type="continuous"><parent link="w2"/><child link="w3"/><axis xyz="1 0 0"/>
    <limit velocity="2" effort="10"/></joint>
  <link name="w3"/>
  <joint name="j6" type="revolute"><parent link="w3"/><child link="tip"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="2" effort="10"/></joint>
  <link name="tip"><inertial>)";
  if (rotated_inertial) {
    u << R"(<origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/><mass value=")" << m3 << R"("/>
    <inertia ixx=")"
      << Ia << R"(" iyy=")" << Ib << R"(" izz=")" << Ic << R"(" ixy="0" ixz="0" iyz="0"/>)";
  } else {  // the same body with its inertia written directly in the tip frame
    u << R"(<origin xyz="0 0 0" rpy="0 0 0"/><mass value=")" << m3 << R"("/>
    <inertia ixx=")"
      << Ic << R"(" iyy=")" << Ib << R"(" izz=")" << Ia << R"(" ixy="0" ixz="0" iyz="0"/>)";
  }
  u << R"(</inertial></link>
</robot>
)";
  return u.str();
}

ModelSpec two_link_spec(const std::string& path) {
  ModelSpec s;
  s.urdf_path = path;
  s.base_link = "base";
  s.flange_link = "tip";
  s.sensor_link = "tip";
  s.tip_link = "tip";
  return s;
}

}  // namespace

TEST(RobotModelTwoLink, GravityByHand) {
  TempDir dir;
  const RobotModel model(two_link_spec(dir.write("two_link.urdf", two_link_urdf(true))));
  for (double q1 : {0.0, 0.4, -1.1, 2.5}) {
    for (double q2 : {0.0, 0.9, -0.3}) {
      Vector6 q = Vector6::Zero();
      q << q1, q2, 0.3, -0.2, 0.7, 1.1;
      // Holding torque = dU/dq with heights z1 = -r1 sin q1, z2 = -l1 sin q1 - r2 sin(q1+q2), z3 = ... l2.
      const double c1 = std::cos(q1), c12 = std::cos(q1 + q2);
      Vector6 expected = Vector6::Zero();
      expected(0) = -kG * ((m1 * r1 + (m2 + m3) * l1) * c1 + (m2 * r2 + m3 * l2) * c12);
      expected(1) = -kG * (m2 * r2 + m3 * l2) * c12;
      EXPECT_LT((model.gravity(q) - expected).cwiseAbs().maxCoeff(), 1e-12)
          << "q1 " << q1 << " q2 " << q2 << ": " << model.gravity(q).transpose();
    }
  }
}

TEST(RobotModelTwoLink, MassMatrixByHandIncludingARotatedInertial) {
  TempDir dir;
  const RobotModel rotated(two_link_spec(dir.write("rotated.urdf", two_link_urdf(true))));
  const RobotModel direct(two_link_spec(dir.write("direct.urdf", two_link_urdf(false))));
  for (double q2 : {0.0, 0.8, -2.0}) {
    Vector6 q = Vector6::Zero();
    q(0) = 0.3;
    q(1) = q2;
    const Matrix6 M = rotated.mass(q);
    // Planar 2-link with a point-like tip body whose inertia about y (tip frame, q3..q6 = 0) is Ib.
    const double c2 = std::cos(q2);
    const double M22 = Iy2 + m2 * r2 * r2 + m3 * l2 * l2 + Ib;
    const double M12 = M22 + (m2 * r2 + m3 * l2) * l1 * c2;
    const double M11 = Iy1 + m1 * r1 * r1 + (m2 + m3) * l1 * l1 + 2 * (m2 * r2 + m3 * l2) * l1 * c2 + M22;
    EXPECT_NEAR(M(0, 0), M11, 1e-12);
    EXPECT_NEAR(M(0, 1), M12, 1e-12);
    EXPECT_NEAR(M(1, 1), M22, 1e-12);
    // Joint 6 turns the tip body about the tip's z: the inertia about it is the rotated frame's x entry.
    EXPECT_NEAR(M(5, 5), Ia, 1e-12);
    EXPECT_LT((M - direct.mass(q)).cwiseAbs().maxCoeff(), 1e-12);
  }
}

// ---- mass matrix and Coriolis, UR5 -------------------------------------------------------------------

TEST(RobotModelDynamics, MassMatrixIsSymmetricPositiveDefinite) {
  const RobotModel model(ur5_spec());
  for (const Vector6& q : random_configurations(20, 31)) {
    const Matrix6 M = model.mass(q);
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::SelfAdjointEigenSolver<Matrix6> eig(M);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 1e-6) << "q = " << q.transpose();
  }
}

TEST(RobotModelDynamics, MassMatrixGivesTheKineticEnergyOfTheLinks) {
  // Kinetic energy computed link by link: link velocities from finite differences of link poses, inertias
  // read from the URDF with urdfdom and turned into the base frame here (second method, no KDL).
  const RobotModel model(ur5_spec());
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(HAPTEL_UR5_URDF);
  ASSERT_TRUE(urdf);
  const auto names = model.link_names();
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (const Vector6& q : random_configurations(10, 32)) {
    Vector6 qd;
    for (int i = 0; i < 6; ++i) qd(i) = u(rng);
    const double h = 1e-6;
    std::vector<Eigen::Isometry3d> Tp, Tm, T0;
    model.link_poses(q + h * qd, Tp);
    model.link_poses(q - h * qd, Tm);
    model.link_poses(q, T0);
    double T_kin = 0;
    for (std::size_t k = 0; k < names.size(); ++k) {
      const auto link = urdf->getLink(names[k]);
      if (!link->inertial) continue;
      const auto& in = *link->inertial;
      const Eigen::Vector3d c(in.origin.position.x, in.origin.position.y, in.origin.position.z);
      const Eigen::Matrix3d R_o =
          Eigen::Quaterniond(in.origin.rotation.w, in.origin.rotation.x, in.origin.rotation.y, in.origin.rotation.z)
              .toRotationMatrix();
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      const Eigen::Vector3d v = (Tp[k] * c - Tm[k] * c) / (2 * h);
      const Eigen::AngleAxisd dR(Tp[k].linear() * Tm[k].linear().transpose());
      const Eigen::Vector3d w = dR.angle() * dR.axis() / (2 * h);
      const Eigen::Matrix3d R = T0[k].linear() * R_o;
      T_kin += 0.5 * in.mass * v.squaredNorm() + 0.5 * w.dot(R * I * R.transpose() * w);
    }
    const double T_model = 0.5 * qd.dot(model.mass(q) * qd);
    EXPECT_NEAR(T_model, T_kin, 1e-7 * std::max(1.0, T_kin)) << "q = " << q.transpose();
  }
}

TEST(RobotModelDynamics, CoriolisMatchesChristoffelSymbolsOfTheMassMatrix) {
  // c_i = sum_j dM_ij/dt qd_j - 1/2 qd^T (dM/dq_i) qd, with dM/dt = sum_k dM/dq_k qd_k, all from finite
  // differences of M(q). This also gives qd^T c = 1/2 qd^T dM/dt qd (skew symmetry of dM/dt - 2C).
  const RobotModel model(ur5_spec());
  std::mt19937 rng(51);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const double h = 1e-5;
  for (const Vector6& q : random_configurations(10, 33)) {
    Vector6 qd;
    for (int i = 0; i < 6; ++i) qd(i) = u(rng);
    std::array<Matrix6, 6> dM;
    for (int k = 0; k < 6; ++k) {
      Vector6 qp = q, qm = q;
      qp(k) += h;
      qm(k) -= h;
      dM[k] = (model.mass(qp) - model.mass(qm)) / (2 * h);
    }
    Matrix6 Mdot = Matrix6::Zero();
    for (int k = 0; k < 6; ++k) Mdot += dM[k] * qd(k);
    Vector6 expected;
    for (int i = 0; i < 6; ++i) expected(i) = (Mdot * qd)(i)-0.5 * qd.dot(dM[i] * qd);
    const Vector6 c = model.coriolis(q, qd);
    EXPECT_LT((c - expected).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, expected.cwiseAbs().maxCoeff()))
        << "q = " << q.transpose() << "\nc        " << c.transpose() << "\nexpected " << expected.transpose();
    EXPECT_NEAR(qd.dot(c), 0.5 * qd.dot(Mdot * qd), 1e-6 * std::max(1.0, std::abs(qd.dot(c))));
    // Quadratic in qd and free of gravity.
    EXPECT_LT((model.coriolis(q, 2 * qd) - 4 * c).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, c.norm()));
    EXPECT_LT(model.coriolis(q, Vector6::Zero()).norm(), 1e-12);
  }
}

// ---- limits -------------------------------------------------------------------------------------------

TEST(RobotModelLimits, PublishedUR5Limits) {
  const RobotModel model(ur5_spec());
  const auto& lim = model.joint_limits();
  ASSERT_EQ(lim.size(), 6u);
  const char* names[] = {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                         "wrist_1_joint",      "wrist_2_joint",       "wrist_3_joint"};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(lim[i].name, names[i]);
    EXPECT_DOUBLE_EQ(lim[i].lower_rad, -2 * ur5_dh::kPi);
    EXPECT_DOUBLE_EQ(lim[i].upper_rad, 2 * ur5_dh::kPi);
    EXPECT_DOUBLE_EQ(lim[i].velocity_rad_s, ur5_dh::kPi);
    EXPECT_DOUBLE_EQ(lim[i].effort_Nm, i < 3 ? 150.0 : 28.0);
  }
}

TEST(RobotModelLimits, ContinuousJointHasInfiniteRange) {
  TempDir dir;
  const RobotModel model(two_link_spec(dir.write("two_link.urdf", two_link_urdf(true))));
  EXPECT_TRUE(std::isinf(model.joint_limits()[4].upper_rad));
  EXPECT_LT(model.joint_limits()[4].lower_rad, 0);
  EXPECT_DOUBLE_EQ(model.joint_limits()[4].velocity_rad_s, 2.0);
}

// ---- bad input ----------------------------------------------------------------------------------------

namespace {

// The ModelError message for `spec`, with stdout and stderr captured: urdfdom's complaints must end up in
// the message, not on the console.
std::string error_of(const ModelSpec& spec, std::string* console = nullptr) {
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  std::string message;
  try {
    RobotModel model(spec);
  } catch (const ModelError& e) {
    message = e.what();
  }
  const std::string printed = testing::internal::GetCapturedStdout() + testing::internal::GetCapturedStderr();
  if (console != nullptr) *console = printed;
  return message;
}

}  // namespace

TEST(RobotModelErrors, MissingFile) {
  ModelSpec spec;
  spec.urdf_path = "/nonexistent/robot.urdf";
  const std::string msg = error_of(spec);
  EXPECT_NE(msg.find("/nonexistent/robot.urdf"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot open"), std::string::npos) << msg;
}

TEST(RobotModelErrors, XmlSyntaxErrorNamesTheLine) {
  TempDir dir;
  const std::string path =
      dir.write("broken.urdf", "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n");
  const std::string msg = error_of(two_link_spec(path));
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("line "), std::string::npos) << msg;
  EXPECT_NE(msg.find("XML syntax error"), std::string::npos) << msg;
}

TEST(RobotModelErrors, UrdfdomComplaintIsCapturedAndLocated) {
  TempDir dir;
  std::string text = two_link_urdf(true);
  // Joint j3's child link does not exist.
  const std::string from = R"(<child link="w1"/>)";
  text.replace(text.find(from), from.size(), R"(<child link="nowhere"/>)");
  const std::string path = dir.write("dangling.urdf", text);
  std::string console;
  const std::string msg = error_of(two_link_spec(path), &console);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("nowhere"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line "), std::string::npos) << msg;
  EXPECT_EQ(console, "") << "urdfdom's message leaked to the console";
}

TEST(RobotModelErrors, MalformedInertialIsAnErrorNotAZeroMass) {
  // urdfdom logs this and still returns a model with mass 0: the model must refuse it.
  TempDir dir;
  std::string text = two_link_urdf(true);
  const std::string from = R"(<mass value="3")";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), R"(<mass value="3kg")");
  std::string console;
  const std::string msg = error_of(two_link_spec(dir.write("mass.urdf", text)), &console);
  EXPECT_NE(msg.find("3kg"), std::string::npos) << msg;
  EXPECT_NE(msg.find("link 'l1'"), std::string::npos) << msg;
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(text.find("\"l1\"><inertial")), '\n');
  EXPECT_NE(msg.find("line " + std::to_string(line) + " "), std::string::npos) << msg;
  EXPECT_EQ(console, "");
}

TEST(RobotModelErrors, PhysicallyImpossibleLinksAndLimitsAreRefusedNamingThem) {
  TempDir dir;
  const std::string base = two_link_urdf(true);
  const auto error_with = [&](const std::string& from, const std::string& to, const std::string& file) {
    std::string text = base;
    EXPECT_NE(text.find(from), std::string::npos) << from;
    text.replace(text.find(from), from.size(), to);
    return error_of(two_link_spec(dir.write(file, text)));
  };
  const std::string zero_mass = error_with(R"(<mass value="3")", R"(<mass value="0")", "zero_mass.urdf");
  EXPECT_NE(zero_mass.find("link 'l1': <inertial> has mass 0 on a link a joint moves"), std::string::npos) << zero_mass;
  const std::string negative = error_with(R"(<inertia ixx="0.001")", R"(<inertia ixx="-0.5")", "negative.urdf");
  EXPECT_NE(negative.find("link 'l1': <inertia> is not positive semi-definite"), std::string::npos) << negative;
  const std::string inverted = error_with(R"(<limit lower="-3" upper="3" velocity="2" effort="100"/>)",
                                          R"(<limit lower="3" upper="-3" velocity="2" effort="100"/>)", "limits.urdf");
  EXPECT_NE(inverted.find("joint 'j1': <limit> lower 3.000000 is above upper -3.000000"), std::string::npos)
      << inverted;
}

TEST(RobotModelErrors, UnknownLinksAndWrongChains) {
  TempDir dir;
  const std::string path = dir.write("two_link.urdf", two_link_urdf(true));
  ModelSpec spec = two_link_spec(path);
  spec.tip_link = "nope";
  EXPECT_NE(error_of(spec).find("tip link 'nope' not found"), std::string::npos) << error_of(spec);

  spec = two_link_spec(path);
  spec.base_link = "l2";
  spec.flange_link = spec.sensor_link = "";
  EXPECT_NE(error_of(spec).find("has 4 moving joints (expected 6)"), std::string::npos) << error_of(spec);

  spec = two_link_spec(path);
  spec.sensor_link = "base";  // the base is not a segment of the chain
  EXPECT_NE(error_of(spec).find("ModelSpec::sensor_link"), std::string::npos) << error_of(spec);

  spec = two_link_spec(path);
  spec.base_link = "tip";
  spec.tip_link = "l1";
  EXPECT_NE(error_of(spec).find("is not below base link 'tip'"), std::string::npos) << error_of(spec);
}

TEST(RobotModelErrors, AKinematicLoopIsAnErrorNotAHang) {
  // a and b are each other's parent: walking up from a never reaches the base.
  TempDir dir;
  const std::string urdf =
      dir.write("loop.urdf",
                "<robot name='loop'><link name='base_link'/><link name='a'/><link name='b'/><link name='c'/>"
                "<joint name='j0' type='fixed'><parent link='base_link'/><child link='c'/></joint>"
                "<joint name='j1' type='revolute'><parent link='a'/><child link='b'/><axis xyz='0 0 1'/>"
                "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint>"
                "<joint name='j2' type='revolute'><parent link='b'/><child link='a'/><axis xyz='0 0 1'/>"
                "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>");
  ModelSpec spec;
  spec.urdf_path = urdf;
  spec.flange_link = spec.sensor_link = "";
  spec.tip_link = "a";
  const std::string msg = error_of(spec);
  EXPECT_NE(msg.find("kinematic loop"), std::string::npos) << msg;
  EXPECT_NE(msg.find(urdf), std::string::npos) << msg;
}

TEST(RobotModelErrors, UnsupportedJointTypeNamesTheJoint) {
  TempDir dir;
  std::string text = two_link_urdf(true);
  const std::string from = R"(<joint name="j4" type="revolute">)";
  text.replace(text.find(from), from.size(), R"(<joint name="j4" type="floating">)");
  const std::string msg = error_of(two_link_spec(dir.write("floating.urdf", text)));
  EXPECT_NE(msg.find("joint 'j4'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("floating"), std::string::npos) << msg;
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(text.find("\"j4\"")), '\n');
  EXPECT_NE(msg.find("line " + std::to_string(line) + " "), std::string::npos) << msg;
}

TEST(RobotModelWithHandMass, TheArmWithoutTheHandLacksExactlyTheHandsGravityAndInertia) {
  auto spec = ur5_spec();
  spec.hand_mass_kg = 0.5;
  spec.hand_cog_E = Eigen::Vector3d(0.01, -0.02, 0.06);
  const RobotModel full(spec);
  const RobotModel arm = full.with_hand_mass(0.0);
  const RobotModel same = full.with_hand_mass(0.5);
  EXPECT_EQ(arm.hand_mass_kg(), 0.0);
  for (const Vector6& q : random_configurations(10, 21)) {
    // The hand's weight at its CoG, mapped by the CoG's linear Jacobian: V = −m g_Bᵀ p_cog, so
    // g_full − g_arm = ∂V/∂q = −m J_cogᵀ g_B, with J_cog = J_E shifted from E's origin to the CoG.
    const Eigen::Isometry3d T_B_E = full.pose(Frame::Tip, q);
    const Matrix6 J_E = full.jacobian(Frame::Tip, q);
    const Eigen::Vector3d r = T_B_E.linear() * spec.hand_cog_E;
    Eigen::Matrix<double, 3, 6> J_cog = J_E.topRows<3>();
    for (int i = 0; i < 6; ++i) J_cog.col(i) += Eigen::Vector3d(J_E.block<3, 1>(3, i)).cross(r);
    const Vector6 expected = -0.5 * J_cog.transpose() * Eigen::Vector3d(0, 0, -kG);
    EXPECT_LT((full.gravity(q) - arm.gravity(q) - expected).norm(), 1e-9) << q.transpose();
    // The inertia the hand adds is positive semi-definite and at least its point mass's m J_cogᵀ J_cog.
    const Matrix6 dM = full.mass(q) - arm.mass(q) - 0.5 * J_cog.transpose() * J_cog;
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix6>(0.5 * (dM + dM.transpose())).eigenvalues().minCoeff(), -1e-9);
    // Same mass: the same model, without reading the URDF again.
    EXPECT_LT((same.gravity(q) - full.gravity(q)).norm(), 1e-12);
    EXPECT_LT((same.mass(q) - full.mass(q)).norm(), 1e-12);
    // Kinematics unchanged.
    EXPECT_TRUE(arm.pose(Frame::Tip, q).isApprox(T_B_E, 1e-12));
  }
  EXPECT_THROW(full.with_hand_mass(-1.0), ModelError);
}

TEST(RobotModelLinkCog, IsTheUrdfInertialOrigin) {
  const RobotModel model(ur5_spec());
  // assets/urdf/ur5.urdf: upper_arm_link's inertial origin (UR's CoM of link 2, in the ROS link frame).
  const auto names = model.link_names();
  const auto at = std::find(names.begin(), names.end(), "upper_arm_link") - names.begin();
  std::ifstream in(HAPTEL_UR5_URDF);
  std::stringstream text;
  text << in.rdbuf();
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(text.str());
  ASSERT_TRUE(urdf);
  const auto& o = urdf->getLink("upper_arm_link")->inertial->origin.position;
  EXPECT_LT((model.link_cog(static_cast<std::size_t>(at)) - Eigen::Vector3d(o.x, o.y, o.z)).norm(), 1e-12);
  EXPECT_EQ(model.link_cog(0).norm(), 0.0);  // the base is no chain segment
}
