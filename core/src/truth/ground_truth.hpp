// Ground truth of the robot's contacts, backend-independent: it works from the measured joint
// positions q and the scene description alone, so it runs the same beside the real robot (a measured
// table layout) as beside the simulation; in simulation it also takes the backend's true contact forces.
//
// Each cycle: the links go to the forward-kinematics poses of q, FCL reports per link whether it is in
// contact (penetrating or closer than truth.epsilon), where, with which object and how far the scene is
// otherwise (contact_world.hpp). Links map to the two haptic channels as in the paper: what is distal to
// the wrist force-torque sensor is `hand`, felt on the forearm armband; the rest is `arm`, felt on the
// upper-arm armband. "Distal to the sensor" means what loads its measuring face: the `hand` link and
// anything after it (`truth.hand_from_link`). The sensor's own housing (`ft_sensor`, between the flange
// and the measuring origin, model-frames.md) is on the robot side: a push on it loads the joints, not the
// sensor, so it is `arm`. The base is not a contact (it stands on the table): `truth.ignore_links` and
// `truth.ignore_pairs` leave such pairs out.
//
// This header is for the runtime's logger and the benchmark only. The estimator and controller headers
// never include it (the estimator must not be able to peek at the answer).
#pragma once

#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "config/values.hpp"
#include "haptel/backend_abi.h"
#include "log/log_row.hpp"
#include "model/robot_model.hpp"
#include "truth/contact_world.hpp"

namespace haptel::truth {

enum class Channel { None = 0, Arm = 1, Hand = 2 };

struct TruthConfig {
  bool enabled = true;
  WorldOptions world;
  std::string hand_from_link = "hand";
  std::vector<std::string> ignore_links = {"base_link"};
  std::vector<std::pair<std::string, std::string>> ignore_pairs = {{"shoulder_link", "table"}};
};

// The truth.* keys (type, unit, default, doc), for the trial config's schema.
std::span<const config::SchemaEntry> truth_schema();
// Reads truth.* (every key of truth_schema() must be present; the loader fills defaults). Throws
// config::ConfigError "key: expected ..., got ...".
TruthConfig read_truth_config(const config::Values& values);
// A Values holding every truth_schema() default (tests, benchmarks).
config::Values default_truth_values();

// The cycle's ground truth, summed over links and channels.
struct TruthSample {
  bool arm = false;                                    // an arm link is in contact (geometry or a true contact force)
  bool hand = false;                                   // the hand side is in contact
  bool geometric_arm = false, geometric_hand = false;  // the same from FCL alone
  bool sim_arm = false, sim_hand = false;              // the same from the simulation's true contacts alone
  int link = 0;      // most distal link in contact (RobotModel::link_names() index), 0 none
  int arm_link = 0;  // most distal ARM link in contact, 0 none (scores isolation)
  Eigen::Vector3d p_B = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());  // main contact
  Eigen::Vector3d n_B = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());  // its normal
  // Simulation only (NaN / zero when the forces are unknown): resultant true force per channel, N, in B,
  // and the force-weighted mean contact normal per channel (unit, object -> robot).
  bool forces_known = false;
  Eigen::Vector3d f_arm_B = Eigen::Vector3d::Zero(), f_hand_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_arm_B = Eigen::Vector3d::Zero(), n_hand_B = Eigen::Vector3d::Zero();
  double f_total_N = std::numeric_limits<double>::quiet_NaN();  // |resultant of every true force|
  int unmapped_contacts = 0;                                    // true contacts on a link the model does not know
  double min_distance = 0.0;  // m, signed, over every link not ignored (saturates at the cutoff)
};

class GroundTruth {
 public:
  // From the model's link list, the URDF's collision shapes and the scene file ("" = the default
  // scene: the table alone). Throws TruthError / config::ConfigError.
  GroundTruth(const model::RobotModel& model, const std::string& urdf_path, const std::string& scene_path,
              const config::Values& values);
  // From given geometry (tests, the benchmark's planner).
  GroundTruth(const model::RobotModel& model, std::vector<RobotShape> robot, std::vector<SceneShape> scene,
              const TruthConfig& config);
  ~GroundTruth();
  GroundTruth(const GroundTruth&) = delete;
  GroundTruth& operator=(const GroundTruth&) = delete;

  // Whether the backend provides true contact forces (a simulation). Off by default: then gt_f is empty
  // and only geometry decides.
  void set_forces_known(bool known) { forces_known_ = known; }
  bool forces_known() const { return forces_known_; }
  // Moves a scene object (e.g. the ball from haptel_task_state::object_p_B). Unknown names are ignored.
  void set_object_position(const std::string& object, const Eigen::Vector3d& p_B);
  // The scene's task object (the ball; "" if none or built from given geometry), and moving it: the
  // simulation reports where it is (haptel_task_state), so a ball held in the hand stays a hand contact.
  const std::string& target() const { return target_; }
  void set_target_position(const Eigen::Vector3d& p_B);

  // One cycle at the measured q. `sim_contacts` are the backend's true contacts of this cycle (empty for
  // a real robot). Fills the gt_* columns of `row`. Allocation-free once the first cycle has run, except
  // inside FCL's narrowphase when shapes touch (libccd's penetration solver).
  void update(const Eigen::Matrix<double, 6, 1>& q, std::span<const haptel_true_contact> sim_contacts,
              log::LogRow& row);
  void update(const Eigen::Matrix<double, 6, 1>& q, std::span<const haptel_true_contact> sim_contacts);

  const TruthSample& sample() const { return sample_; }
  const std::vector<LinkContacts>& links() const { return links_; }
  const std::vector<Eigen::Isometry3d>& link_poses() const { return T_B_L_; }
  Channel channel_of(int link) const { return channels_.at(static_cast<std::size_t>(link)); }
  int link_index(std::string_view name) const;  // -1 if absent; never allocates
  const std::vector<std::string>& link_names() const { return names_; }
  const ContactWorld& world() const { return *world_; }
  ContactWorld& world() { return *world_; }
  const TruthConfig& config() const { return config_; }

 private:
  void setup();
  void combine(std::span<const haptel_true_contact> sim_contacts);

  const model::RobotModel& model_;
  TruthConfig config_;
  std::vector<std::string> names_;
  std::vector<Channel> channels_;
  std::unique_ptr<ContactWorld> world_;
  std::vector<Eigen::Isometry3d> T_B_L_;
  std::vector<LinkContacts> links_;
  TruthSample sample_;
  bool forces_known_ = false;
  std::string target_;
  Eigen::Vector3d target_p_B_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
};

// The joint torques the true arm contacts exert (what τ_k estimates), from the simulation's contacts at
// the links' current poses (gt.update() must have run this cycle): for each contact on an arm link,
// τ_j += (z_j × (p − o_j)) · f for the joints j proximal to that link (every joint turns about +z of its
// child link, model-frames.md). Contacts on the hand side and unknown links are left out.
Eigen::Matrix<double, 6, 1> true_arm_torque(const GroundTruth& gt, std::span<const haptel_true_contact> contacts);

}  // namespace haptel::truth
