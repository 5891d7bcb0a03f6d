// FCL 0.7 collision world of the ground truth: one collision object per robot collision primitive, placed
// at the links' poses each query, against the scene's objects. Per link, exact queries only for the pairs
// whose cheap lower bound (AABB / bounding-sphere gap) says they can change the answer (contact_world.cpp).
//
// Per link a query reports: in contact or not (penetrating, or closer than ε to an object), up to
// kMaxPointsPerLink contact points with their normals and objects (deepest first), and otherwise the
// minimum distance to the scene (saturated at distance_cutoff: beyond it no narrowphase runs, so far-away
// links cost one AABB test).
//
// Distances are signed (negative = penetration depth). Apart: FCL's own GJK with nearest points on the
// surfaces (allocation-free). Overlapping: libccd's MPR penetration (depth, normal), the link's point then
// being its deepest one inside the object. Conventions of a ContactPoint: p_B is the point on (or, when
// penetrating, the deepest point of) the ROBOT link; n_B is the unit normal pointing from the object into
// the link, i.e. the direction in which the object pushes the link (the same convention as
// haptel_true_contact::n_B). Heap: none while every primitive is apart from the scene; FCL allocates
// inside its narrowphase when shapes overlap (its contact list).
//
// No FCL type appears here (FCL's headers are costly to compile): the world lives behind a pimpl.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "truth/primitives.hpp"

namespace haptel::truth {

inline constexpr int kMaxPointsPerLink = 4;

struct ContactPoint {
  Eigen::Vector3d p_B = Eigen::Vector3d::Zero();  // m, on the robot link's surface, in B
  Eigen::Vector3d n_B = Eigen::Vector3d::Zero();  // unit, from the object into the link, in B
  double distance = 0.0;                          // m, signed: < 0 is penetration depth
  int object = -1;                                // scene shape index
  int shape = -1;                                 // robot shape index
};

struct LinkContacts {
  bool in_contact = false;
  int n_points = 0;
  std::array<ContactPoint, kMaxPointsPerLink> points{};  // the n_points deepest, deepest first
  double min_distance = 0.0;  // m, signed, to the nearest object; = distance_cutoff when none is nearer
  int nearest_object = -1;    // -1 when nothing is within distance_cutoff
};

struct WorldOptions {
  double epsilon = 0.001;        // m: closer than this counts as contact
  double distance_cutoff = 0.1;  // m: distances beyond this are reported as the cutoff itself
};

class ContactWorld {
 public:
  // `n_links` = number of robot links (RobotShape::link < n_links). Throws TruthError for a bad option.
  ContactWorld(std::vector<RobotShape> robot, std::vector<SceneShape> scene, int n_links, const WorldOptions& options);
  ~ContactWorld();
  ContactWorld(const ContactWorld&) = delete;
  ContactWorld& operator=(const ContactWorld&) = delete;

  int n_links() const;
  int n_objects() const;
  const std::string& object_name(int object) const;
  int find_object(const std::string& name) const;  // -1 if absent
  const WorldOptions& options() const;

  // The pair (link, object) never counts as a contact and is left out of min_distance (a base standing
  // on the table). object = -1: the link is left out of every query.
  void ignore(int link, int object);
  bool ignored(int link, int object) const;
  // Moves a scene object (e.g. the ball, from the simulation's task state).
  void set_object_pose(int object, const Eigen::Isometry3d& T_B_O);
  Eigen::Isometry3d object_pose(int object) const;

  // Places each link at T_B_L[link] (n_links poses) and fills out[link] for every link. `out` is resized
  // to n_links (allocates only the first time when the same vector is passed every cycle).
  void query(const std::vector<Eigen::Isometry3d>& T_B_L, std::vector<LinkContacts>& out);
  // The same answer from an exact query of every pair not ignored (no pruning): the reference the tests
  // hold query() to. Slow; not for the loop.
  void query_exhaustive(const std::vector<Eigen::Isometry3d>& T_B_L, std::vector<LinkContacts>& out);

  // Smallest distance between the shapes of two links at least `min_link_gap` apart in the chain (self
  // collision check for planners; adjacent links overlap at their joints by design). Saturates at the
  // cutoff like query(). Call after query() placed the links, or pass the poses here.
  double self_distance(const std::vector<Eigen::Isometry3d>& T_B_L, int min_link_gap) const;

 private:
  void query_impl(const std::vector<Eigen::Isometry3d>& T_B_L, std::vector<LinkContacts>& out, bool exhaustive);

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace haptel::truth
