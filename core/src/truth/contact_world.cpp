// FCL side of the ground truth. Exact FCL queries are made only where they can change the answer: per
// link, every (shape, object) pair gets a cheap conservative lower bound on its distance (the larger of
// the AABB gap and the bounding-sphere gap, from the current poses); the pairs are visited in order of
// increasing bound and the visit stops once the bound exceeds max(best exact distance so far, ε). So
// every pair closer than ε (a contact) is still queried, the link's minimum distance and nearest object
// are those of the exhaustive computation (query_exhaustive(), which the tests compare against), and far
// pairs cost a few flops instead of a GJK. A link in free space typically costs one or two GJK calls.
#include "truth/contact_world.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace haptel::truth {

namespace {

std::shared_ptr<fcl::CollisionGeometryd> make_geometry(const Primitive& p) {
  switch (p.kind) {
    case Primitive::Box:
      return std::make_shared<fcl::Boxd>(p.size.x(), p.size.y(), p.size.z());
    case Primitive::Cylinder:
      return std::make_shared<fcl::Cylinderd>(p.size.x(), p.size.y());
    case Primitive::Sphere:
      return std::make_shared<fcl::Sphered>(p.size.x());
    case Primitive::Capsule:
      return std::make_shared<fcl::Capsuled>(p.size.x(), p.size.y());
  }
  throw TruthError("unknown primitive kind");
}

// The point of a primitive (at T_B_G) deepest along n_B (unit), i.e. its support point. Where that is
// not unique (a face or a straight edge square to n), the free coordinates come from `hint_B` (the
// narrowphase's contact point), clamped to the primitive: a box pressed flat on a table touches under
// the contact, not at an arbitrary corner.
Eigen::Vector3d deepest_point(const Primitive& p, const Eigen::Isometry3d& T_B_G, const Eigen::Vector3d& n_B,
                              const Eigen::Vector3d& hint_B) {
  constexpr double kFlat = 1e-3;  // |n| component below which a coordinate is free
  const Eigen::Vector3d n = T_B_G.linear().transpose() * n_B;
  const Eigen::Vector3d h = T_B_G.inverse() * hint_B;
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  switch (p.kind) {
    case Primitive::Box:
      for (int i = 0; i < 3; ++i) {
        const double half = 0.5 * p.size[i];
        x[i] = std::abs(n[i]) > kFlat ? (n[i] > 0 ? half : -half) : std::clamp(h[i], -half, half);
      }
      break;
    case Primitive::Cylinder:
    case Primitive::Capsule: {
      const double r = p.size.x(), half = 0.5 * p.size.y();
      const Eigen::Vector2d n_xy(n.x(), n.y());
      const double axial = std::abs(n.z()) > kFlat ? (n.z() > 0 ? half : -half) : std::clamp(h.z(), -half, half);
      if (p.kind == Primitive::Capsule) {
        x = Eigen::Vector3d(0, 0, axial) + r * n;
      } else if (n_xy.norm() > kFlat) {
        x = Eigen::Vector3d(r * n_xy.x() / n_xy.norm(), r * n_xy.y() / n_xy.norm(), axial);
      } else {  // a cap flat on the object: anywhere on the disc, under the contact
        Eigen::Vector2d radial(h.x(), h.y());
        if (radial.norm() > r) radial *= r / radial.norm();
        x = Eigen::Vector3d(radial.x(), radial.y(), axial);
      }
      break;
    }
    case Primitive::Sphere:
      x = p.size.x() * n;
      break;
  }
  return T_B_G * x;
}

// Radius of the smallest sphere about the primitive's origin that holds it (FCL centres its shapes).
double bounding_radius(const Primitive& p) {
  switch (p.kind) {
    case Primitive::Box:
      return 0.5 * p.size.norm();
    case Primitive::Cylinder:
      return std::hypot(p.size.x(), 0.5 * p.size.y());
    case Primitive::Sphere:
      return p.size.x();
    case Primitive::Capsule:
      return p.size.x() + 0.5 * p.size.y();
  }
  return 0.0;
}

// A pair waiting for its exact query, with its lower bound.
struct Candidate {
  double bound = 0.0;
  int shape = -1, object = -1;
};

}  // namespace

struct ContactWorld::Impl {
  std::vector<RobotShape> robot;
  std::vector<SceneShape> scene;
  int n_links = 0;
  WorldOptions options;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> robot_objects, scene_objects;
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> robot_geometry;
  std::vector<double> robot_radius, scene_radius;  // bounding spheres about the shapes' origins
  std::vector<std::vector<int>> link_shapes;       // [link] -> robot shape indices
  std::vector<Candidate> candidates;               // capacity: the most pairs a link has (no allocation per query)
  std::vector<char> pair_ignored;                  // [link * n_objects + object]
  std::vector<char> link_ignored;
  // Narrowphase, two cases:
  //  - apart: distance with nearest points by FCL's own GJK (GST_INDEP), tolerance well below the default
  //    1e-6 so the direction between nearest points (the normal) is good to ~1e-3 rad even a few mm
  //    apart; allocation-free (libccd's wrappers allocate their shape objects on every call), so
  //    free-space cycles never touch the heap;
  //  - overlapping: collision with one contact (depth, normal, point) by libccd's MPR. Not FCL's signed
  //    distance: its EPA (libccd_extension) aborts on an assertion in degenerate touching poses (e.g.
  //    exactly parallel faces), and the ground truth must never take the runtime down.
  fcl::DistanceRequestd apart_request{true, false, 0.0, 0.0, 1e-9, fcl::GST_INDEP};
  fcl::CollisionRequestd overlap_request{1, true, 1, false, true, fcl::GST_LIBCCD};

  bool pair_off(int link, int object) const {
    return link_ignored[static_cast<std::size_t>(link)] != 0 ||
           pair_ignored[static_cast<std::size_t>(link * static_cast<int>(scene.size()) + object)] != 0;
  }

  static void add_point(LinkContacts& lc, const ContactPoint& cp) {
    // Keep the kMaxPointsPerLink deepest, sorted by distance (insertion into a tiny fixed array).
    int n = lc.n_points;
    if (n == kMaxPointsPerLink) {
      if (cp.distance >= lc.points[kMaxPointsPerLink - 1].distance) return;
      --n;
    }
    int i = n;
    while (i > 0 && lc.points[static_cast<std::size_t>(i - 1)].distance > cp.distance) {
      lc.points[static_cast<std::size_t>(i)] = lc.points[static_cast<std::size_t>(i - 1)];
      --i;
    }
    lc.points[static_cast<std::size_t>(i)] = cp;
    lc.n_points = n + 1;
  }

  // A contact's normal when neither query gives one (touching within the solvers' tolerance): from the
  // object's nearest point towards the primitive's centre.
  static Eigen::Vector3d fallback_normal(const fcl::CollisionObjectd& link_obj, const Eigen::Vector3d& p_obj) {
    const Eigen::Vector3d d = link_obj.getTranslation() - p_obj;
    return d.norm() > 1e-12 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitZ();
  }

  // Lower bound on the distance between placed robot shape `shape` and scene object `object`: neither
  // the AABB gap nor the gap between the bounding spheres can exceed the true distance.
  double lower_bound(int shape, int object) const {
    const auto& a = *robot_objects[static_cast<std::size_t>(shape)];
    const auto& b = *scene_objects[static_cast<std::size_t>(object)];
    const double aabb = a.getAABB().distance(b.getAABB());
    const double sphere = (a.getTranslation() - b.getTranslation()).norm() -
                          robot_radius[static_cast<std::size_t>(shape)] -
                          scene_radius[static_cast<std::size_t>(object)];
    return std::max(aabb, sphere);
  }

  // The exact query of one pair (both placed), folded into the link's result: its distance (signed),
  // and a contact point when closer than ε.
  void evaluate_pair(int shape, int object, LinkContacts& lc) {
    const fcl::CollisionObjectd* link_obj = robot_objects[static_cast<std::size_t>(shape)].get();
    const fcl::CollisionObjectd* obj = scene_objects[static_cast<std::size_t>(object)].get();
    const double eps = options.epsilon;
    fcl::DistanceResultd res;
    fcl::distance(link_obj, obj, apart_request, res);
    ContactPoint cp;
    double d = res.min_distance;
    if (d > 0.0) {
      cp.p_B = res.nearest_points[0];                              // on o1 = the link (FCL 0.7: world frame)
      const Eigen::Vector3d gap = cp.p_B - res.nearest_points[1];  // object -> link
      cp.n_B =
          gap.norm() > 1e-9 ? Eigen::Vector3d(gap.normalized()) : fallback_normal(*link_obj, res.nearest_points[1]);
    } else {
      // Overlapping (the unsigned query reports no distance then). FCL's contact: depth, normal from o1
      // (the link) to o2 (the object), point midway between the two surfaces.
      fcl::CollisionResultd cres;
      fcl::collide(link_obj, obj, overlap_request, cres);
      if (cres.numContacts() > 0 && cres.getContact(0).normal.norm() > 0.5) {
        const auto& c = cres.getContact(0);
        const Eigen::Vector3d n = c.normal.normalized();
        d = -std::max(0.0, c.penetration_depth);
        cp.n_B = -n;
        // The link's deepest point inside the object, along the normal into the object.
        cp.p_B = deepest_point(robot[static_cast<std::size_t>(shape)].primitive, link_obj->getTransform(), n, c.pos);
      } else {
        d = 0.0;  // touching within the solvers' tolerance
        cp.p_B = res.nearest_points[0];
        cp.n_B = fallback_normal(*link_obj, res.nearest_points[1]);
      }
    }
    if (d < lc.min_distance) {
      lc.min_distance = d;
      lc.nearest_object = object;
    }
    if (d < eps) {
      cp.distance = d;
      cp.object = object;
      cp.shape = shape;
      lc.in_contact = true;
      add_point(lc, cp);
    }
  }

  // Places the link's shapes at T_B_L and resets its result.
  void place_link(int link, const Eigen::Isometry3d& T_B_L, LinkContacts& lc) {
    lc.in_contact = false;
    lc.n_points = 0;
    lc.min_distance = options.distance_cutoff;
    lc.nearest_object = -1;
    for (int i : link_shapes[static_cast<std::size_t>(link)]) {
      auto& obj = *robot_objects[static_cast<std::size_t>(i)];
      obj.setTransform(T_B_L * robot[static_cast<std::size_t>(i)].T_L_G);
      obj.computeAABB();
    }
  }
};

ContactWorld::ContactWorld(std::vector<RobotShape> robot, std::vector<SceneShape> scene, int n_links,
                           const WorldOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& w = *impl_;
  if (!(options.epsilon >= 0.0) || !std::isfinite(options.epsilon))
    throw TruthError("truth.epsilon: expected a distance >= 0 m, got " + std::to_string(options.epsilon));
  if (!(options.distance_cutoff > 0.0) || !std::isfinite(options.distance_cutoff))
    throw TruthError("truth.distance_cutoff: expected a positive distance in m, got " +
                     std::to_string(options.distance_cutoff));
  if (n_links <= 0) throw TruthError("ground truth: the robot has no links");
  for (const auto& s : robot)
    if (s.link < 0 || s.link >= n_links)
      throw TruthError("ground truth: a collision shape names link index " + std::to_string(s.link) + " of " +
                       std::to_string(n_links));
  w.robot = std::move(robot);
  w.scene = std::move(scene);
  w.n_links = n_links;
  w.options = options;
  w.link_shapes.resize(static_cast<std::size_t>(n_links));
  std::size_t most_shapes = 0;
  for (std::size_t i = 0; i < w.robot.size(); ++i) {
    w.robot_geometry.push_back(make_geometry(w.robot[i].primitive));
    w.robot_objects.push_back(std::make_unique<fcl::CollisionObjectd>(w.robot_geometry.back()));
    w.robot_radius.push_back(bounding_radius(w.robot[i].primitive));
    auto& shapes = w.link_shapes[static_cast<std::size_t>(w.robot[i].link)];
    shapes.push_back(static_cast<int>(i));
    most_shapes = std::max(most_shapes, shapes.size());
  }
  for (std::size_t i = 0; i < w.scene.size(); ++i) {
    auto o = std::make_unique<fcl::CollisionObjectd>(make_geometry(w.scene[i].primitive), w.scene[i].T_B_O);
    o->computeAABB();
    w.scene_objects.push_back(std::move(o));
    w.scene_radius.push_back(bounding_radius(w.scene[i].primitive));
  }
  w.candidates.reserve(most_shapes * w.scene.size());
  w.pair_ignored.assign(static_cast<std::size_t>(n_links) * w.scene.size(), 0);
  w.link_ignored.assign(static_cast<std::size_t>(n_links), 0);
}

ContactWorld::~ContactWorld() = default;

int ContactWorld::n_links() const { return impl_->n_links; }
int ContactWorld::n_objects() const { return static_cast<int>(impl_->scene.size()); }
const std::string& ContactWorld::object_name(int object) const {
  return impl_->scene.at(static_cast<std::size_t>(object)).name;
}
int ContactWorld::find_object(const std::string& name) const {
  for (std::size_t i = 0; i < impl_->scene.size(); ++i)
    if (impl_->scene[i].name == name) return static_cast<int>(i);
  return -1;
}
const WorldOptions& ContactWorld::options() const { return impl_->options; }

void ContactWorld::ignore(int link, int object) {
  Impl& w = *impl_;
  if (link < 0 || link >= w.n_links) return;
  if (object < 0) {
    w.link_ignored[static_cast<std::size_t>(link)] = 1;
  } else if (object < n_objects()) {
    w.pair_ignored[static_cast<std::size_t>(link * n_objects() + object)] = 1;
  }
}

bool ContactWorld::ignored(int link, int object) const {
  if (link < 0 || link >= impl_->n_links) return true;
  if (object < 0) return impl_->link_ignored[static_cast<std::size_t>(link)] != 0;
  return impl_->pair_off(link, object);
}

void ContactWorld::set_object_pose(int object, const Eigen::Isometry3d& T_B_O) {
  Impl& w = *impl_;
  if (object < 0 || object >= n_objects()) return;
  auto& o = *w.scene_objects[static_cast<std::size_t>(object)];
  o.setTransform(T_B_O);
  o.computeAABB();
}

Eigen::Isometry3d ContactWorld::object_pose(int object) const {
  return impl_->scene_objects.at(static_cast<std::size_t>(object))->getTransform();
}

void ContactWorld::query(const std::vector<Eigen::Isometry3d>& T_B_L, std::vector<LinkContacts>& out) {
  query_impl(T_B_L, out, false);
}

void ContactWorld::query_exhaustive(const std::vector<Eigen::Isometry3d>& T_B_L, std::vector<LinkContacts>& out) {
  query_impl(T_B_L, out, true);
}

void ContactWorld::query_impl(const std::vector<Eigen::Isometry3d>& T_B_L, std::vector<LinkContacts>& out,
                              bool exhaustive) {
  Impl& w = *impl_;
  if (static_cast<int>(T_B_L.size()) < w.n_links)
    throw TruthError("ground truth: " + std::to_string(T_B_L.size()) + " link poses for " + std::to_string(w.n_links) +
                     " links");
  out.resize(static_cast<std::size_t>(w.n_links));
  const double cutoff = w.options.distance_cutoff, eps = w.options.epsilon;
  const int n_objects = static_cast<int>(w.scene.size());
  for (int link = 0; link < w.n_links; ++link) {
    LinkContacts& lc = out[static_cast<std::size_t>(link)];
    w.place_link(link, T_B_L[static_cast<std::size_t>(link)], lc);
    if (w.link_ignored[static_cast<std::size_t>(link)] || n_objects == 0) continue;
    if (exhaustive) {  // every pair not ignored, no bound (the reference the tests compare against)
      for (int i : w.link_shapes[static_cast<std::size_t>(link)])
        for (int o = 0; o < n_objects; ++o)
          if (!w.pair_off(link, o)) w.evaluate_pair(i, o, lc);
      continue;
    }
    // The pairs that may lie within the cutoff (or ε), nearest bound first.
    w.candidates.clear();
    for (int i : w.link_shapes[static_cast<std::size_t>(link)])
      for (int o = 0; o < n_objects; ++o) {
        if (w.pair_off(link, o)) continue;
        const double bound = w.lower_bound(i, o);
        if (bound <= std::max(cutoff, eps)) w.candidates.push_back({bound, i, o});
      }
    std::sort(w.candidates.begin(), w.candidates.end(),
              [](const Candidate& a, const Candidate& b) { return a.bound < b.bound; });
    for (const Candidate& c : w.candidates) {
      // Past this bound no pair can be nearer than the best found nor closer than ε.
      if (c.bound > std::max(lc.min_distance, eps)) break;
      w.evaluate_pair(c.shape, c.object, lc);
    }
  }
}

double ContactWorld::self_distance(const std::vector<Eigen::Isometry3d>& T_B_L, int min_link_gap) const {
  const Impl& w = *impl_;
  const double cutoff = w.options.distance_cutoff;
  double best = cutoff;
  std::vector<fcl::CollisionObjectd> placed;
  placed.reserve(w.robot.size());
  for (std::size_t i = 0; i < w.robot.size(); ++i) {
    placed.emplace_back(w.robot_geometry[i], T_B_L.at(static_cast<std::size_t>(w.robot[i].link)) * w.robot[i].T_L_G);
    placed.back().computeAABB();
  }
  // Unsigned, FCL's own GJK: overlapping pairs report <= 0, which is all a planner needs (and it avoids
  // the signed-distance EPA, see overlap_request).
  fcl::DistanceRequestd req(false, false, 0.0, 0.0, 1e-6, fcl::GST_INDEP);
  for (std::size_t i = 0; i < placed.size(); ++i)
    for (std::size_t j = i + 1; j < placed.size(); ++j) {
      if (std::abs(w.robot[i].link - w.robot[j].link) < min_link_gap) continue;
      if (placed[i].getAABB().distance(placed[j].getAABB()) > best) continue;
      fcl::DistanceResultd res;
      fcl::distance(&placed[i], &placed[j], req, res);
      best = std::min(best, res.min_distance);
    }
  return best;
}

}  // namespace haptel::truth
