// The view channels of a trial and their messages: from one Frame (a finished cycle) the JSON message of
// each channel, in the Foxglove schemas a 3D view draws and haptel's plottable ones (schemas.hpp).
//
// Frames: every pose is in the robot base frame B, named by the URDF's base link ("base_link"); /tf
// names each link by its URDF name and the measured end-effector pose (the log's E columns) "E".
// Arrows show a force on the robot: the arrow's tip is at the point of application and it points along
// the force (foxglove.ArrowPrimitive points along its pose's +x from the tail), 0.01 m per N, at most
// 0.5 m; forces below 0.2 N are not drawn (sensor noise at rest).
//   /robot/links         foxglove.SceneUpdate     one entity per link: its URDF collision primitives at the
//                                                 measured q (FK of the robot model); a link without
//                                                 primitives (a URDF of meshes) is a 5 cm marker sphere
//   /scene/objects       foxglove.SceneUpdate     the table and the scene's objects at their configured
//                                                 poses; the task's target where the backend reports it
//   /tf                  foxglove.FrameTransforms base_link -> every link, base_link -> E
//   /contacts/estimated  foxglove.SceneUpdate     the hand/wrist force f_w (forearm channel) at E, the arm
//                                                 contact force f_k (upper-arm channel) at the origin of
//                                                 the link the isolation names (E when none)
//   /contacts/true       foxglove.SceneUpdate     the ground truth's main contact (gt_* columns: along its
//                                                 normal, scaled by gt_f, at least 5 cm; 10 cm when the
//                                                 force is unknown) and the simulation's contact forces
//   /wrench/w_w, /wrench/w_k  haptel.Wrench       the log's ww_* and wk_* (frame E)
//   /tau_k               haptel.JointTorques      the log's tau_k1..6
//   /armbands            haptel.Armbands          the motor values as sent (fa_m, ua_m) and the channels' state
//   /safety              haptel.Safety            safety code, clutch, tracking, g_h, g_r
//   /camera              foxglove.CompressedImage a backend's camera frames (camera_channel.hpp), JPEG; only
//                                                 in a trial whose backend announced a camera, at its rate
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "haptel/scene/scene.hpp"
#include "model/collision_shapes.hpp"
#include "model/robot_model.hpp"
#include "view/frame.hpp"
#include "view/sink.hpp"

namespace haptel::view {

enum ChannelId : uint32_t {
  kRobotLinks = 1,
  kSceneObjects,
  kTf,
  kContactsEstimated,
  kContactsTrue,
  kWrenchWw,
  kWrenchWk,
  kTauK,
  kArmbands,
  kSafety,
  kLastChannel = kSafety
};

inline constexpr double kArrowMPerN = 0.01;
inline constexpr double kArrowMaxM = 0.5;
inline constexpr double kArrowMinN = 0.2;

// The channels every trial advertises, ids 1..kLastChannel.
std::vector<Channel> trial_channels();

// Encodes frames; holds its own copy of the robot model (a model's queries are not thread-safe), so it
// lives on the view thread.
class Encoder {
 public:
  // Throws model::ModelError when the URDF's collision shapes cannot be read.
  Encoder(const model::RobotModel& model, scene::Scene scene);

  // The message of `channel` (a ChannelId) for `frame`, JSON text.
  std::string encode(uint32_t channel, const Frame& frame);
  // T_B_<link> of the frame's q (the poses /robot/links and /tf show), link_names() order.
  const std::vector<Eigen::Isometry3d>& link_poses(const Frame& frame);
  const model::RobotModel& model() const { return model_; }

 private:
  std::string robot_links(const Frame& frame);
  std::string scene_objects(const Frame& frame) const;
  std::string transforms(const Frame& frame);
  std::string estimated_contacts(const Frame& frame);
  std::string true_contacts(const Frame& frame) const;

  model::RobotModel model_;
  std::vector<std::string> link_names_;
  std::vector<model::LinkShape> shapes_;
  scene::Scene scene_;
  std::vector<Eigen::Isometry3d> poses_;
  model::Vector6 poses_q_ = model::Vector6::Zero();
  bool poses_valid_ = false;
};

}  // namespace haptel::view
