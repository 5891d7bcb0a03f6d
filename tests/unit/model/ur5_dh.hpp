// An independent UR5 model for the tests, written straight from UR's published table in UR's own
// convention (standard DH, CoMs in the DH frame of each link) — no URDF, no KDL. The URDF must agree
// with it once the ROS base rotation (180 deg about z) is applied.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cmath>

namespace ur5_dh {

inline constexpr double kPi = 3.14159265358979323846;

struct Row {
  double a, d, alpha;
};
// UR5 (CB3), "DH parameters for calculations of kinematics and dynamics".
inline constexpr std::array<Row, 6> kDH = {{
    {0.0, 0.089159, kPi / 2},
    {-0.42500, 0.0, 0.0},
    {-0.39225, 0.0, 0.0},
    {0.0, 0.10915, kPi / 2},
    {0.0, 0.09465, -kPi / 2},
    {0.0, 0.0823, 0.0},
}};
inline constexpr std::array<double, 6> kMass = {3.7, 8.393, 2.33, 1.219, 1.219, 0.1879};
inline const std::array<Eigen::Vector3d, 6> kCoM = {
    Eigen::Vector3d(0, -0.02561, 0.00193), Eigen::Vector3d(0.2125, 0, 0.11336), Eigen::Vector3d(0.15, 0, 0.0265),
    Eigen::Vector3d(0, -0.0018, 0.01634),  Eigen::Vector3d(0, 0.0018, 0.01634), Eigen::Vector3d(0, 0, -0.001159)};

// The payload after the flange as the issue specifies it: ATI Gamma 0.255 kg, 33.3 mm thick, CoG at its
// middle; hand 0.5 kg with CoG 0.06 m beyond the sensor's tool-side face. Positions in DH frame 6.
inline constexpr double kSensorMass = 0.255;
inline constexpr double kSensorThickness = 0.0333;
inline constexpr double kHandMass = 0.5;
inline constexpr double kHandCoGFromSensorFace = 0.06;

using Vec6 = Eigen::Matrix<double, 6, 1>;

// Standard DH link transform: Rot_z(theta) Trans_z(d) Trans_x(a) Rot_x(alpha).
inline Eigen::Isometry3d dh(const Row& r, double theta) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
  T.translate(Eigen::Vector3d(0, 0, r.d));
  T.translate(Eigen::Vector3d(r.a, 0, 0));
  T.rotate(Eigen::AngleAxisd(r.alpha, Eigen::Vector3d::UnitX()));
  return T;
}

// ROS base_link is UR's DH base turned 180 deg about z: T_B_DH0 = Rot_z(pi).
inline Eigen::Isometry3d T_B_DH0() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()));
  return T;
}

// T_B_DHi for i = 1..6 (index i-1), in base_link.
inline std::array<Eigen::Isometry3d, 6> frames(const Vec6& q) {
  std::array<Eigen::Isometry3d, 6> out;
  Eigen::Isometry3d T = T_B_DH0();
  for (int i = 0; i < 6; ++i) {
    T = T * dh(kDH[i], q(i));
    out[i] = T;
  }
  return out;
}

// Gravitational potential energy U(q) = -sum m_i g_B . p_i(q) of the arm (and, optionally, the sensor
// and a hand of mass m_hand with CoG hand_cog in DH frame 6), g_B = (0, 0, -g).
inline double potential(
    const Vec6& q, bool with_payload, double g = 9.81, double m_hand = kHandMass,
    const Eigen::Vector3d& hand_cog_6 = Eigen::Vector3d(0, 0, kSensorThickness + kHandCoGFromSensorFace)) {
  const auto F = frames(q);
  double U = 0;
  for (int i = 0; i < 6; ++i) U += kMass[i] * g * (F[i] * kCoM[i]).z();
  if (with_payload) {
    U += kSensorMass * g * (F[5] * Eigen::Vector3d(0, 0, kSensorThickness / 2)).z();
    U += m_hand * g * (F[5] * hand_cog_6).z();
  }
  return U;
}

// g(q) = dU/dq by central differences: the torques that hold the arm still.
template <class Potential>
inline Vec6 gravity_from_potential(const Vec6& q, Potential&& U, double h = 1e-6) {
  Vec6 g;
  for (int i = 0; i < 6; ++i) {
    Vec6 qp = q, qm = q;
    qp(i) += h;
    qm(i) -= h;
    g(i) = (U(qp) - U(qm)) / (2 * h);
  }
  return g;
}

}  // namespace ur5_dh
