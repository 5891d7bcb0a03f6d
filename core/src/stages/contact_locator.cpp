#include "stages/contact_locator.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace haptel::stages {

namespace {

constexpr double kPi = 3.14159265358979323846;

int count(double length, double spacing) { return std::max(1, static_cast<int>(std::ceil(length / spacing - 1e-9))); }

// Cell centres of a disc of radius r in the plane z = z0 (normal ±z), rings about `s` apart.
void disc(double r, double z0, double nz, double s, std::vector<SurfacePoint>& out) {
  const int rings = count(r, s);
  for (int k = 0; k < rings; ++k) {
    const double rk = (k + 0.5) * r / rings;
    const int n = count(2 * kPi * rk, s);
    for (int i = 0; i < n; ++i) {
      const double th = 2 * kPi * (i + 0.5 * (k % 2)) / n;
      out.push_back({-1, Vector3d(rk * std::cos(th), rk * std::sin(th), z0), Vector3d(0, 0, nz)});
    }
  }
}

// The side of a cylinder of radius r and length h about local z, cell centres.
void mantle(double r, double h, double s, std::vector<SurfacePoint>& out) {
  const int around = std::max(8, count(2 * kPi * r, s));
  const int along = count(h, s);
  for (int k = 0; k < along; ++k) {
    const double z = -0.5 * h + (k + 0.5) * h / along;
    for (int i = 0; i < around; ++i) {
      const double th = 2 * kPi * (i + 0.5 * (k % 2)) / around;
      const Vector3d n(std::cos(th), std::sin(th), 0.0);
      out.push_back({-1, r * n + Vector3d(0, 0, z), n});
    }
  }
}

// A sphere's surface (Fibonacci lattice, about s apart), centred at c; `half` > 0 keeps z ≥ 0 only,
// < 0 z ≤ 0 only (a capsule's ends).
void sphere(double r, const Vector3d& c, int half, double s, std::vector<SurfacePoint>& out) {
  const int n = std::max(12, count(4 * kPi * r * r, s * s));
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    if ((half > 0 && z < 0) || (half < 0 && z > 0)) continue;
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Vector3d d(rho * std::cos(golden * i), rho * std::sin(golden * i), z);
    out.push_back({-1, c + r * d, d});
  }
}

}  // namespace

std::vector<SurfacePoint> sample_surface(const model::Primitive& p, double s) {
  if (!(s > 0.0)) throw std::invalid_argument("sample_surface: expected a positive spacing");
  std::vector<SurfacePoint> out;
  switch (p.kind) {
    case model::Primitive::Box:
      for (int axis = 0; axis < 3; ++axis) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        const int nu = count(p.size[u], s), nv = count(p.size[v], s);
        for (double sign : {-1.0, 1.0})
          for (int a = 0; a < nu; ++a)
            for (int b = 0; b < nv; ++b) {
              SurfacePoint sp;
              sp.p_L[axis] = sign * 0.5 * p.size[axis];
              sp.p_L[u] = (-0.5 + (a + 0.5) / nu) * p.size[u];
              sp.p_L[v] = (-0.5 + (b + 0.5) / nv) * p.size[v];
              sp.n_L = Vector3d::Zero();
              sp.n_L[axis] = sign;
              out.push_back(sp);
            }
      }
      break;
    case model::Primitive::Cylinder:
      mantle(p.size.x(), p.size.y(), s, out);
      disc(p.size.x(), 0.5 * p.size.y(), 1.0, s, out);
      disc(p.size.x(), -0.5 * p.size.y(), -1.0, s, out);
      break;
    case model::Primitive::Capsule:
      mantle(p.size.x(), p.size.y(), s, out);
      sphere(p.size.x(), Vector3d(0, 0, 0.5 * p.size.y()), 1, s, out);
      sphere(p.size.x(), Vector3d(0, 0, -0.5 * p.size.y()), -1, s, out);
      break;
    case model::Primitive::Sphere:
      sphere(p.size.x(), Vector3d::Zero(), 0, s, out);
      break;
  }
  return out;
}

bool inside(const model::Primitive& p, const Vector3d& x, double m) {
  switch (p.kind) {
    case model::Primitive::Box:
      return ((0.5 * p.size - x.cwiseAbs()).array() > m).all();
    case model::Primitive::Cylinder:
      return std::hypot(x.x(), x.y()) < p.size.x() - m && std::abs(x.z()) < 0.5 * p.size.y() - m;
    case model::Primitive::Capsule: {
      const double z = std::clamp(x.z(), -0.5 * p.size.y(), 0.5 * p.size.y());
      return (x - Vector3d(0, 0, z)).norm() < p.size.x() - m;
    }
    case model::Primitive::Sphere:
      return x.norm() < p.size.x() - m;
  }
  return false;
}

void EvidenceMean::add(double log_w, const Vector3d& f) {
  if (!std::isfinite(log_w)) return;
  if (log_w > log_w_max_) {
    const double scale = std::exp(log_w_max_ - log_w);  // 0 for the first weight
    f_sum_ *= scale;
    w_sum_ *= scale;
    log_w_max_ = log_w;
  }
  const double w = std::exp(log_w - log_w_max_);
  f_sum_ += w * f;
  w_sum_ += w;
}

ContactLocator::ContactLocator(const std::vector<model::LinkShape>& shapes, const std::vector<int>& joint_of_link,
                               const ContactLocatorConfig& config)
    : config_(config), by_joint_(static_cast<std::size_t>(kJoints)) {
  if (!(config.spacing_m > 0.0) || !(config.tangential_sigma_N > 0.0) || !(config.force_sigma_N > 0.0) ||
      !(config.torque_sigma_Nm.array() > 0.0).all() || !(config.evidence_temperature > 0.0))
    throw std::invalid_argument(
        "contact locator: spacing, force scales, torque noise and evidence temperature must be positive");
  for (const auto& shape : shapes) {
    if (shape.link < 0 || static_cast<std::size_t>(shape.link) >= joint_of_link.size()) continue;
    const int joint = joint_of_link[static_cast<std::size_t>(shape.link)];
    if (joint < 1 || joint > kJoints) continue;
    for (SurfacePoint sp : sample_surface(shape.primitive, config.spacing_m)) {
      const Vector3d p_L = shape.T_L_G * sp.p_L;
      // A point inside another shape of the same link is inside the link: it cannot be touched.
      bool covered = false;
      for (const auto& other : shapes)
        if (&other != &shape && other.link == shape.link &&
            inside(other.primitive, other.T_L_G.inverse(Eigen::Isometry) * p_L, 1e-3))
          covered = true;
      if (covered) continue;
      by_joint_[static_cast<std::size_t>(joint - 1)].push_back({shape.link, p_L, shape.T_L_G.linear() * sp.n_L});
    }
  }
  for (int j = 1; j <= kJoints; ++j)
    if (by_joint_[static_cast<std::size_t>(j - 1)].empty())
      throw std::invalid_argument("contact locator: the links moved by joint " + std::to_string(j) +
                                  " have no collision shape to place a contact on");
}

ContactLocator make_contact_locator(const model::RobotModel& model, const ContactLocatorConfig& config) {
  const std::vector<std::string> names = model.link_names();
  const auto& links = model.links();
  std::vector<int> joint_of_link(links.size(), 0);
  int joint = 0;
  bool beyond_sensor = false;
  for (std::size_t l = 0; l < links.size(); ++l) {
    if (links[l].joint_index >= 0) joint = links[l].joint_index + 1;
    joint_of_link[l] = beyond_sensor ? 0 : joint;
    if (names[l] == model.spec().sensor_link) beyond_sensor = true;
  }
  return ContactLocator(model::collision_shapes_from_urdf(model.spec().urdf_path, names), joint_of_link, config);
}

const std::vector<SurfacePoint>& ContactLocator::candidates(int joint) const {
  return by_joint_.at(static_cast<std::size_t>(joint - 1));
}

LocatedContacts ContactLocator::locate(int joint, const std::vector<Isometry3d>& T_B_L, const Matrix6& J_B_E,
                                       const Vector3d& p_E_B, const Vector6& tau_k) const {
  LocatedContacts out;
  if (joint < 1 || joint > kJoints) return out;
  const double beta = 1.0 / (config_.tangential_sigma_N * config_.tangential_sigma_N);
  const double gamma = 1.0 / (config_.force_sigma_N * config_.force_sigma_N);
  Vector6 w;
  double tau_sq = 0.0;  // |W τ|² over all six joints
  for (int i = 0; i < kJoints; ++i) {
    w[i] = 1.0 / config_.torque_sigma_Nm[i];
    tau_sq += w[i] * w[i] * tau_k[i] * tau_k[i];
  }
  double best_on_link = std::numeric_limits<double>::infinity(), best = best_on_link;
  const double inv_temperature = 1.0 / config_.evidence_temperature;
  std::array<EvidenceMean, kJoints> mean_by_joint{};  // per joint group
  int best_joint = 0;
  for (int link_joint = joint; link_joint <= kJoints; ++link_joint) {
    for (const SurfacePoint& sp : candidates(link_joint)) {
      const Isometry3d& T = T_B_L[static_cast<std::size_t>(sp.link)];
      const Vector3d p = T * sp.p_L;
      const Vector3d n = T.linear() * sp.n_L;
      const Vector3d r = p - p_E_B;
      Matrix3d M = beta * (Matrix3d::Identity() - n * n.transpose()) + gamma * Matrix3d::Identity();
      Vector3d b = Vector3d::Zero();
      for (int i = 0; i < link_joint; ++i) {  // joints beyond the candidate's link feel nothing of it
        const Vector3d a = w[i] * point_jacobian_column(J_B_E, i, r);
        M += a * a.transpose();
        b += a * (w[i] * tau_k[i]);
      }
      const Vector3d f = M.ldlt().solve(b);
      if (!(n.dot(f) < 0.0)) continue;  // the environment pushes on the robot, it never pulls
      // |W(Af − τ)|² + β|f_t|² + γ|f|² at the minimum equals |Wτ|² − bᵀf.
      const double cost = tau_sq - b.dot(f);
      if (config_.evidence_mean) {
        const double log_evidence = -0.5 * cost - 0.5 * std::log(M.determinant());
        mean_by_joint[static_cast<std::size_t>(link_joint - 1)].add(inv_temperature * log_evidence, f);
      }
      const LocatedContact found{true, f, p, n, sp.link};
      if (link_joint == joint && cost < best_on_link) {
        best_on_link = cost;
        out.on_isolated_link = found;
      }
      if (cost < best) {
        best = cost;
        out.beyond = found;
        best_joint = link_joint;
      }
    }
  }
  if (best_joint > 0) out.f_mean_B = mean_by_joint[static_cast<std::size_t>(best_joint - 1)].mean();
  return out;
}

}  // namespace haptel::stages
