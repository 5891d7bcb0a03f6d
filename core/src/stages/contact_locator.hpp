// Where on the arm a contact is, and the force there, from the arm's contact torques τ_k — ours, beyond
// the paper (whose Eq. 13 maps τ_k to an end-effector wrench), in the spirit of Manuelli and Tedrake's
// contact particle filter (IROS 2016) without the filter: a force f at a point p of link j produces
// τ_i = (z_i × (p − o_i)) · f on joints i ≤ j and nothing beyond, so among the points of link j's surface
// some explain τ_k and most cannot.
//
// Candidates are points sampled over the URDF collision shapes of the links moved by joint j (the most
// distal joint with significant τ_k, i.e. contact isolation), each with its outward normal n. For each,
// with A the rows z_i × (p − o_i) of joints 1..j, whitened by the joint torque noise σ_i:
//     f_p = argmin |W (A f − τ_k)|² + |(I − n nᵀ) f|² / σ_t² + |f|² / σ_f²,
// the force best explaining τ_k that pushes mostly along the normal (σ_t, the tangential force's scale,
// lets friction tilt it) and is of the size contacts have (σ_f: a point next to a joint axis would
// explain any torque with an enormous force). Candidates whose force would pull (n · f ≥ 0) are
// discarded: the environment only pushes. On links 4-6, whose torques outnumber a point force's unknowns,
// the candidate with the smallest minimum is the contact; on links 1-3 several points explain τ_k about
// equally, and the priors (a push along the normal, of ordinary size) pick among them. Measured on the
// contact benchmark against the weighted mean over candidates (a likelihood over the surface): the mean's
// magnitude, pulled up by candidates near a joint axis, raised five times as many false alarms for no
// gain in recall or direction.
//
// Isolation bounds the contact's link from below only: a push on the wrist, whose own joints see it
// through levers of a few centimetres, often stays under their thresholds while joint 2 sees it through
// half a metre. So two candidates are kept: the best on the isolated link (the contact where τ_k says it
// must be at least), and the best over that link and every link beyond it up to the sensor, each of them
// fitted on all six joints' torques (a candidate predicts none beyond its own link, so a distal candidate
// must also explain what the distal joints read, and a proximal one leaves it unexplained).
//
// On links 1-3 the best point is one of many that explain τ_k about equally, and the force it implies
// leans wherever that point's normal does. The direction the armband renders can instead average over
// them: each candidate's force f_p weighted by its evidence, the Gaussian marginal likelihood of τ_k given
// the point under the same priors, p(τ_k | p) ∝ exp(−cost_p / 2) / sqrt(det M_p) (the prior's determinant
// is the same for every normal), among the candidates of the best point's joint group (the links that
// joint moves: what isolation and the distal torques agree on). The evidence is flattened by a
// temperature T (weights exp(log p / T)): the σ's are rough scales, not calibrated noise, and at T = 1
// one point takes nearly all the weight. Measured on the contact benchmark (200 episodes), the arm's
// direction against the true force: seed 1, 86.5 % with the best point, 88.0 % at T = 1, 89.2 % at
// T = 10, 89.0 % at T = 30, 85.7 % for the plain mean (T → ∞), 86.8-88.3 % averaging over every joint
// group; but seed 11, 87.0 % with the best point, 85.9 / 86.2 / 86.0 % at T = 1 / 3 / 10, and 1,000
// episodes of seed 1, 88.51 % against 88.50 % at T = 10. The gain does not carry over, so the best
// point stays the default (estimation.contact_direction). What limits both:
// on link 2 two joint torques see the force, and the component along the unseen direction (roughly the
// link's axis) is what the priors guess, not what τ_k says.
#pragma once

#include <limits>
#include <vector>

#include "model/collision_shapes.hpp"
#include "model/robot_model.hpp"
#include "stages/stage_types.hpp"

namespace haptel::stages {

struct ContactLocatorConfig {
  double spacing_m = 0.02;           // distance between candidate points on a surface
  double tangential_sigma_N = 10.0;  // σ_t: scale of the friction (tangential) force the fit allows
  double force_sigma_N = 30.0;       // σ_f: scale of contact forces (a cobot stops at ~150 N)
  // σ_i: the joint torque noise τ_k carries without contact (the calibrated joint model's residual).
  Vector6 torque_sigma_Nm = (Vector6() << 0.4, 0.4, 0.4, 0.1, 0.1, 0.1).finished();
  bool evidence_mean = false;          // compute LocatedContacts::f_mean_B (otherwise left zero)
  double evidence_temperature = 10.0;  // T of the evidence-weighted mean force (see above)
};

// Σ w_k f_k / Σ w_k for weights given by their logarithm, w_k = exp(log_w_k), without overflow or
// underflow however large or small log_w is (the sums are kept relative to the largest log_w so far).
class EvidenceMean {
 public:
  void add(double log_w, const Vector3d& f);
  bool empty() const { return !(w_sum_ > 0.0); }
  Vector3d mean() const { return empty() ? Vector3d::Zero() : Vector3d(f_sum_ / w_sum_); }

 private:
  Vector3d f_sum_ = Vector3d::Zero();
  double w_sum_ = 0.0;
  double log_w_max_ = -std::numeric_limits<double>::infinity();
};

// A candidate contact: a point on a link's collision surface, with the outward normal, in the link frame.
struct SurfacePoint {
  int link = -1;  // index into RobotModel::link_names()
  Vector3d p_L = Vector3d::Zero();
  Vector3d n_L = Vector3d::UnitZ();
};

// Points spread over the surface of one primitive, about `spacing_m` apart, with outward normals, in the
// primitive's own frame G (link = -1).
std::vector<SurfacePoint> sample_surface(const model::Primitive& primitive, double spacing_m);
// True when p_G lies inside the primitive by more than `margin_m` (a point another shape of the same
// link covers is not on the link's surface).
bool inside(const model::Primitive& primitive, const Vector3d& p_G, double margin_m);

struct LocatedContact {
  bool found = false;               // false: no candidate explains τ_k with a pushing force
  Vector3d f_B = Vector3d::Zero();  // N, the contact force on the robot, in B
  Vector3d p_B = Vector3d::Zero();  // m, the located contact point, in B
  Vector3d n_B = Vector3d::Zero();  // its outward normal
  int link = -1;                    // its link (RobotModel::link_names() index)
};

struct LocatedContacts {
  LocatedContact on_isolated_link;  // the best candidate on the links of the isolated joint
  LocatedContact beyond;            // the best on those links and every arm link beyond them
  // N, in B: the evidence-weighted mean force over the pushing candidates of `beyond`'s joint group (the
  // links its joint moves); zero when nothing was found or the config's evidence_mean is off.
  Vector3d f_mean_B = Vector3d::Zero();
};

class ContactLocator {
 public:
  // `shapes`: the robot's collision shapes; `joint_of_link[l]`: the joint (1..6) whose motion moves link
  // l and that is the most distal one to do so, 0 for links that are not candidates (the base, and
  // whatever the wrist sensor measures). Throws std::invalid_argument if a joint's links have no shape.
  ContactLocator(const std::vector<model::LinkShape>& shapes, const std::vector<int>& joint_of_link,
                 const ContactLocatorConfig& config);

  // The contacts explaining τ_k given the isolated `joint` (1..6), on its links and beyond (see above).
  // T_B_L: every link's pose (link_poses() order); J_B_E and p_E_B: the end effector's Jacobian (columns
  // v_i = z_i × (p_E − o_i), z_i) and position, from which every point's Jacobian follows.
  LocatedContacts locate(int joint, const std::vector<Isometry3d>& T_B_L, const Matrix6& J_B_E, const Vector3d& p_E_B,
                         const Vector6& tau_k) const;

  const std::vector<SurfacePoint>& candidates(int joint) const;

 private:
  ContactLocatorConfig config_;
  std::vector<std::vector<SurfacePoint>> by_joint_;  // index joint - 1
};

// The locator of a robot model: the URDF collision surfaces of every link the arm's joints move, up to
// the wrist sensor's link (what lies beyond it, the sensor measures). Throws model::ModelError for an
// unreadable URDF, std::invalid_argument if a joint's links have no collision shape.
ContactLocator make_contact_locator(const model::RobotModel& model, const ContactLocatorConfig& config);

}  // namespace haptel::stages
