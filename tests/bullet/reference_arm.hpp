// An independent model of the arm for checking the simulation: read straight from the URDF with
// urdfdom, forward kinematics by chaining the joint origins, gravity torques as the gradient of the
// potential energy (central differences), and J(p)ᵀ f by differentiating a point's position. Nothing
// here shares code with the backend.
#pragma once

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace haptel::bullet::testing {

using Vec6 = Eigen::Matrix<double, 6, 1>;

class ReferenceArm {
 public:
  struct Link {
    std::string name;
    Eigen::Isometry3d T_P_J = Eigen::Isometry3d::Identity();
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    bool movable = false;
    double mass = 0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
  };

  explicit ReferenceArm(const std::string& path, const std::string& tip = "hand") {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    model_ = urdf::parseURDF(ss.str());
    if (!model_) throw std::runtime_error("bad URDF " + path);
    // Walk from the tip to the root, then reverse.
    std::vector<Link> rev;
    for (auto link = model_->getLink(tip); link; link = link->getParent()) {
      Link l;
      l.name = link->name;
      if (link->inertial) {
        l.mass = link->inertial->mass;
        l.com = {link->inertial->origin.position.x, link->inertial->origin.position.y,
                 link->inertial->origin.position.z};
      }
      if (const auto& j = link->parent_joint) {
        const auto& o = j->parent_to_joint_origin_transform;
        double x, y, z, w;
        o.rotation.getQuaternion(x, y, z, w);
        l.T_P_J.linear() = Eigen::Quaterniond(w, x, y, z).toRotationMatrix();
        l.T_P_J.translation() = Eigen::Vector3d(o.position.x, o.position.y, o.position.z);
        l.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
        l.movable = j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS;
      }
      rev.push_back(l);
    }
    links_.assign(rev.rbegin(), rev.rend());
  }

  const std::vector<Link>& links() const { return links_; }
  const urdf::ModelInterface& urdf() const { return *model_; }
  int index(const std::string& name) const {
    for (std::size_t i = 0; i < links_.size(); ++i)
      if (links_[i].name == name) return static_cast<int>(i);
    throw std::runtime_error("no link " + name);
  }

  // T_B_L of every chain link at q.
  std::vector<Eigen::Isometry3d> frames(const Vec6& q) const {
    std::vector<Eigen::Isometry3d> T(links_.size(), Eigen::Isometry3d::Identity());
    int j = 0;
    for (std::size_t i = 1; i < links_.size(); ++i) {
      Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
      if (links_[i].movable) M.linear() = Eigen::AngleAxisd(q[j++], links_[i].axis).toRotationMatrix();
      T[i] = T[i - 1] * links_[i].T_P_J * M;
    }
    return T;
  }
  Eigen::Isometry3d frame(const std::string& name, const Vec6& q) const {
    return frames(q)[static_cast<std::size_t>(index(name))];
  }

  // Potential energy V(q) = −Σ m_i g·p_i of the chain with the `hand` link replaced by a point mass.
  double potential(const Vec6& q, double hand_mass, const Eigen::Vector3d& hand_cog, const Eigen::Vector3d& g_B) const {
    const auto T = frames(q);
    double V = 0;
    for (std::size_t i = 0; i < links_.size(); ++i) {
      const bool hand = links_[i].name == "hand";
      const double m = hand ? hand_mass : links_[i].mass;
      const Eigen::Vector3d c = hand ? hand_cog : links_[i].com;
      V -= m * g_B.dot(T[i] * c);
    }
    return V;
  }
  // Holding torques g(q) = ∂V/∂q.
  Vec6 gravity(const Vec6& q, double hand_mass, const Eigen::Vector3d& hand_cog, const Eigen::Vector3d& g_B) const {
    Vec6 out;
    const double h = 1e-6;
    for (int j = 0; j < 6; ++j) {
      Vec6 a = q, b = q;
      a[j] += h;
      b[j] -= h;
      out[j] = (potential(a, hand_mass, hand_cog, g_B) - potential(b, hand_mass, hand_cog, g_B)) / (2 * h);
    }
    return out;
  }
  // Generalised force of a force f_B at point p_L of `link`: τ_j = f · ∂p/∂q_j.
  Vec6 generalised_force(const Vec6& q, const std::string& link, const Eigen::Vector3d& p_L,
                         const Eigen::Vector3d& f_B) const {
    Vec6 out;
    const double h = 1e-6;
    for (int j = 0; j < 6; ++j) {
      Vec6 a = q, b = q;
      a[j] += h;
      b[j] -= h;
      out[j] = f_B.dot(frame(link, a) * p_L - frame(link, b) * p_L) / (2 * h);
    }
    return out;
  }
  // 6×6 geometric Jacobian of a point of `link` (linear rows) and the link's rotation (angular rows), by
  // differences.
  Eigen::Matrix<double, 6, 6> jacobian(const Vec6& q, const std::string& link, const Eigen::Vector3d& p_L) const {
    Eigen::Matrix<double, 6, 6> J;
    const double h = 1e-6;
    const Eigen::Isometry3d T0 = frame(link, q);
    for (int j = 0; j < 6; ++j) {
      Vec6 a = q;
      a[j] += h;
      const Eigen::Isometry3d T1 = frame(link, a);
      J.block<3, 1>(0, j) = (T1 * p_L - T0 * p_L) / h;
      const Eigen::AngleAxisd d(T1.linear() * T0.linear().transpose());
      J.block<3, 1>(3, j) = d.axis() * d.angle() / h;
    }
    return J;
  }

 private:
  urdf::ModelInterfaceSharedPtr model_;
  std::vector<Link> links_;
};

}  // namespace haptel::bullet::testing
