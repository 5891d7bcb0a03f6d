// GroundTruth: FK of q -> FCL per-link contacts -> channels, merged with the simulation's true contacts.
#include "truth/ground_truth.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string_view>

#include "truth/geometry_sources.hpp"

namespace haptel::truth {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string_view fixed_name(const char (&text)[HAPTEL_NAME_LEN]) {
  return std::string_view(text, strnlen(text, HAPTEL_NAME_LEN));
}

std::string join(const std::vector<std::string>& xs) {
  std::string out;
  for (const auto& x : xs) out += (out.empty() ? "" : ", ") + x;
  return out;
}

}  // namespace

GroundTruth::GroundTruth(const model::RobotModel& model, const std::string& urdf_path, const std::string& scene_path,
                         const config::Values& values)
    : model_(model), config_(read_truth_config(values)) {
  names_ = model_.link_names();
  world_ = std::make_unique<ContactWorld>(robot_shapes_from_urdf(urdf_path, names_),
                                          scene_shapes_from_file(scene_path, &target_), static_cast<int>(names_.size()),
                                          config_.world);
  setup();
}

GroundTruth::GroundTruth(const model::RobotModel& model, std::vector<RobotShape> robot, std::vector<SceneShape> scene,
                         const TruthConfig& config)
    : model_(model), config_(config) {
  names_ = model_.link_names();
  world_ = std::make_unique<ContactWorld>(std::move(robot), std::move(scene), static_cast<int>(names_.size()),
                                          config_.world);
  setup();
}

GroundTruth::~GroundTruth() = default;

int GroundTruth::link_index(std::string_view name) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return static_cast<int>(i);
  return -1;
}

void GroundTruth::setup() {
  using config::ConfigError;
  const int hand_from = link_index(config_.hand_from_link);
  if (hand_from < 0)
    throw ConfigError("truth.hand_from_link: expected a link of the robot's chain (" + join(names_) + "), got '" +
                      config_.hand_from_link + "'");
  channels_.assign(names_.size(), Channel::Arm);
  for (std::size_t i = static_cast<std::size_t>(hand_from); i < names_.size(); ++i) channels_[i] = Channel::Hand;
  for (const auto& name : config_.ignore_links) {
    const int link = link_index(name);
    if (link < 0)
      throw ConfigError("truth.ignore_links: expected links of the robot's chain (" + join(names_) + "), got '" + name +
                        "'");
    channels_[static_cast<std::size_t>(link)] = Channel::None;
    world_->ignore(link, -1);
  }
  for (const auto& [link_name, object_name] : config_.ignore_pairs) {
    const int link = link_index(link_name);
    if (link < 0)
      throw ConfigError("truth.ignore_pairs: expected link:object with a link of the robot's chain (" + join(names_) +
                        "), got '" + link_name + ":" + object_name + "'");
    const int object = world_->find_object(object_name);
    if (object >= 0) world_->ignore(link, object);  // a scene without that object has nothing to ignore
  }
  T_B_L_.reserve(names_.size());
  links_.reserve(names_.size());
}

void GroundTruth::set_object_position(const std::string& object, const Eigen::Vector3d& p_B) {
  const int o = world_->find_object(object);
  if (o < 0 || !p_B.allFinite()) return;
  // Only the position is known (haptel_task_state): keep the object's orientation.
  Eigen::Isometry3d T = world_->object_pose(o);
  T.translation() = p_B;
  world_->set_object_pose(o, T);
}

void GroundTruth::set_target_position(const Eigen::Vector3d& p_B) {
  // Only when it moved (a millimetre): the broadphase re-inserts the object on every move.
  if (target_.empty() || !p_B.allFinite()) return;
  if (target_p_B_.allFinite() && (p_B - target_p_B_).norm() < 1e-3) return;
  target_p_B_ = p_B;
  set_object_position(target_, p_B);
}

void GroundTruth::update(const Eigen::Matrix<double, 6, 1>& q, std::span<const haptel_true_contact> sim_contacts) {
  model_.link_poses(q, T_B_L_);
  world_->query(T_B_L_, links_);
  combine(sim_contacts);
}

void GroundTruth::combine(std::span<const haptel_true_contact> sim_contacts) {
  TruthSample s;
  s.forces_known = forces_known_;
  s.min_distance = world_->options().distance_cutoff;
  double deepest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const LinkContacts& lc = links_[i];
    const Channel ch = channels_[i];
    if (ch == Channel::None) continue;
    s.min_distance = std::min(s.min_distance, lc.min_distance);
    if (!lc.in_contact) continue;
    const int link = static_cast<int>(i);
    (ch == Channel::Arm ? s.geometric_arm : s.geometric_hand) = true;
    s.link = std::max(s.link, link);
    if (ch == Channel::Arm) s.arm_link = std::max(s.arm_link, link);
    if (lc.n_points > 0 && lc.points[0].distance < deepest) {
      deepest = lc.points[0].distance;
      s.p_B = lc.points[0].p_B;
      s.n_B = lc.points[0].n_B;
    }
  }

  if (forces_known_) {
    double strongest = 0.0;
    Eigen::Vector3d n_arm = Eigen::Vector3d::Zero(), n_hand = Eigen::Vector3d::Zero();
    for (const auto& c : sim_contacts) {
      const int link = link_index(fixed_name(c.link));
      if (link < 0) {
        ++s.unmapped_contacts;
        continue;
      }
      const Channel ch = channels_[static_cast<std::size_t>(link)];
      if (ch == Channel::None) continue;
      const std::string_view other = fixed_name(c.other);
      bool pair_ignored = false;
      for (int o = 0; o < world_->n_objects(); ++o)
        if (world_->object_name(o) == other && world_->ignored(link, o)) pair_ignored = true;
      if (pair_ignored) continue;
      const Eigen::Vector3d f(c.f_B[0], c.f_B[1], c.f_B[2]);
      const Eigen::Vector3d n(c.n_B[0], c.n_B[1], c.n_B[2]);
      const double fn = f.norm();
      if (!(fn > 1e-9) || !f.allFinite()) continue;  // a manifold point that carried no force this step
      if (ch == Channel::Arm) {
        s.sim_arm = true;
        s.f_arm_B += f;
        n_arm += fn * n;
        s.arm_link = std::max(s.arm_link, link);
      } else {
        s.sim_hand = true;
        s.f_hand_B += f;
        n_hand += fn * n;
      }
      s.link = std::max(s.link, link);
      if (fn > strongest) {
        strongest = fn;
        s.p_B = Eigen::Vector3d(c.p_B[0], c.p_B[1], c.p_B[2]);
        s.n_B = n;
      }
    }
    if (n_arm.norm() > 1e-12) s.n_arm_B = n_arm.normalized();
    if (n_hand.norm() > 1e-12) s.n_hand_B = n_hand.normalized();
    s.f_total_N = (s.f_arm_B + s.f_hand_B).norm();
  }
  s.arm = s.geometric_arm || s.sim_arm;
  s.hand = s.geometric_hand || s.sim_hand;
  sample_ = s;
}

void GroundTruth::update(const Eigen::Matrix<double, 6, 1>& q, std::span<const haptel_true_contact> sim_contacts,
                         log::LogRow& row) {
  update(q, sim_contacts);
  const TruthSample& s = sample_;
  row[log::col::gt_arm] = s.arm ? 1.0 : 0.0;
  row[log::col::gt_hand] = s.hand ? 1.0 : 0.0;
  row[log::col::gt_link] = s.link;
  const bool any = s.arm || s.hand;
  for (int i = 0; i < 3; ++i) {
    row[log::col::gt_px + i] = any ? s.p_B[i] : kNaN;
    row[log::col::gt_nx + i] = any ? s.n_B[i] : kNaN;
  }
  row[log::col::gt_f] = s.forces_known ? s.f_total_N : kNaN;
  row[log::col::gt_dist] = s.min_distance;
}

Eigen::Matrix<double, 6, 1> true_arm_torque(const GroundTruth& gt, std::span<const haptel_true_contact> contacts) {
  Eigen::Matrix<double, 6, 1> tau = Eigen::Matrix<double, 6, 1>::Zero();
  const auto& poses = gt.link_poses();
  for (const auto& c : contacts) {
    const int link = gt.link_index(std::string_view(c.link, strnlen(c.link, HAPTEL_NAME_LEN)));
    if (link <= 0 || gt.channel_of(link) != Channel::Arm) continue;
    const Eigen::Vector3d p(c.p_B[0], c.p_B[1], c.p_B[2]);
    const Eigen::Vector3d f(c.f_B[0], c.f_B[1], c.f_B[2]);
    for (int j = 1; j <= std::min(link, model::kJoints); ++j) {
      const Eigen::Isometry3d& T = poses[static_cast<std::size_t>(j)];
      tau[j - 1] += T.linear().col(2).cross(p - T.translation()).dot(f);
    }
  }
  return tau;
}

}  // namespace haptel::truth
