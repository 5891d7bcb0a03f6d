// Episode planning for the contact benchmark. Randomness comes from the SDK's generator
// (haptel/sdk/random.hpp) seeded by (seed, index), with our own uniform mapping (not std::
// distributions, whose output is implementation-defined), so a plan is the same on every machine and in
// every shard.
#include "bench/episode_plan.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "haptel/sdk/random.hpp"
#include "truth/contact_world.hpp"

namespace haptel::bench {

namespace {

constexpr double kPi = std::numbers::pi;

using sdk::splitmix64;

// The SDK's xoshiro256** with the draws a plan needs.
class Rng {
 public:
  // Seeded by chaining splitmix64 (each state word the hash of the one before), not by the generator's
  // own seeding: every plan drawn so far, and the benchmark figures measured on them, came from this state.
  explicit Rng(uint64_t seed) : gen_(chained_state(seed)) {}
  double uniform() { return gen_.uniform(); }  // [0, 1)
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  int below(int n) { return static_cast<int>(uniform() * n) % n; }
  bool chance(double p) { return uniform() < p; }
  Eigen::Vector3d unit() {
    const double z = uniform(-1.0, 1.0), phi = uniform(0.0, 2.0 * kPi), r = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
  }
  // Index drawn with the given weights.
  int weighted(const std::vector<double>& w) {
    double total = 0.0;
    for (double x : w) total += x;
    double u = uniform() * total;
    for (std::size_t i = 0; i < w.size(); ++i) {
      if (u < w[i]) return static_cast<int>(i);
      u -= w[i];
    }
    return static_cast<int>(w.size()) - 1;
  }

 private:
  static sdk::Xoshiro256ss::State chained_state(uint64_t seed) {
    sdk::Xoshiro256ss::State s{};
    for (auto& word : s) word = seed = splitmix64(seed);
    return s;
  }
  sdk::Xoshiro256ss gen_;
};

double minjerk(double u) { return u * u * u * (10.0 + u * (-15.0 + 6.0 * u)); }
double minjerk_dot(double u) { return 30.0 * u * u * (1.0 - u) * (1.0 - u); }

// A unit vector orthogonal to n.
Eigen::Vector3d any_orthogonal(const Eigen::Vector3d& n) {
  const Eigen::Vector3d a = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return n.cross(a).normalized();
}

// Farthest point of a primitive (at T_B_G) in direction d (unit, B).
Eigen::Vector3d support_point(const truth::Primitive& p, const Eigen::Isometry3d& T_B_G, const Eigen::Vector3d& d) {
  const Eigen::Vector3d d_G = T_B_G.linear().transpose() * d;
  Eigen::Vector3d s_G = Eigen::Vector3d::Zero();
  switch (p.kind) {
    case truth::Primitive::Box:
      for (int i = 0; i < 3; ++i) s_G[i] = (d_G[i] >= 0 ? 0.5 : -0.5) * p.size[i];
      break;
    case truth::Primitive::Cylinder:
    case truth::Primitive::Capsule: {
      const double r = p.size.x(), h = p.size.y();
      Eigen::Vector3d radial(d_G.x(), d_G.y(), 0.0);
      if (radial.norm() > 1e-9) radial = r * radial.normalized();
      s_G = radial + Eigen::Vector3d(0, 0, (d_G.z() >= 0 ? 0.5 : -0.5) * h);
      if (p.kind == truth::Primitive::Capsule) s_G = Eigen::Vector3d(0, 0, (d_G.z() >= 0 ? 0.5 : -0.5) * h) + r * d_G;
      break;
    }
    case truth::Primitive::Sphere:
      s_G = p.size.x() * d_G;
      break;
  }
  return T_B_G * s_G;
}

// A random point on a primitive's surface (in G) with its outward normal, area-weighted.
void surface_point(Rng& rng, const truth::Primitive& p, Eigen::Vector3d& x_G, Eigen::Vector3d& n_G) {
  switch (p.kind) {
    case truth::Primitive::Box: {
      const Eigen::Vector3d s = p.size;
      const double areas[3] = {s.y() * s.z(), s.x() * s.z(), s.x() * s.y()};
      const int axis = rng.weighted({areas[0], areas[1], areas[2]});
      const double sign = rng.chance(0.5) ? 1.0 : -1.0;
      for (int i = 0; i < 3; ++i) x_G[i] = rng.uniform(-0.5, 0.5) * s[i];
      x_G[axis] = sign * 0.5 * s[axis];
      n_G = Eigen::Vector3d::Zero();
      n_G[axis] = sign;
      return;
    }
    case truth::Primitive::Cylinder:
    case truth::Primitive::Capsule: {
      const double r = p.size.x(), h = p.size.y();
      const double side = 2 * kPi * r * h, cap = kPi * r * r;
      const double th = rng.uniform(0.0, 2 * kPi);
      if (rng.weighted({side, 2 * cap}) == 0 || p.kind == truth::Primitive::Capsule) {
        n_G = Eigen::Vector3d(std::cos(th), std::sin(th), 0.0);
        x_G = r * n_G + Eigen::Vector3d(0, 0, rng.uniform(-0.5, 0.5) * h);
      } else {
        const double sign = rng.chance(0.5) ? 1.0 : -1.0;
        const double rr = r * std::sqrt(rng.uniform());
        x_G = Eigen::Vector3d(rr * std::cos(th), rr * std::sin(th), sign * 0.5 * h);
        n_G = Eigen::Vector3d(0, 0, sign);
      }
      return;
    }
    case truth::Primitive::Sphere:
      n_G = rng.unit();
      x_G = p.size.x() * n_G;
      return;
  }
}

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string vec(const Eigen::Vector3d& v) { return "[" + fmt(v.x()) + ", " + fmt(v.y()) + ", " + fmt(v.z()) + "]"; }

// URDF rpy (R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation.
Eigen::Vector3d rpy_of(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d ypr = R.eulerAngles(2, 1, 0);
  return {ypr[2], ypr[1], ypr[0]};
}

}  // namespace

const char* kind_name(EpisodeKind kind) {
  switch (kind) {
    case EpisodeKind::Scripted:
      return "scripted";
    case EpisodeKind::Obstacle:
      return "obstacle";
    case EpisodeKind::Free:
      return "free";
  }
  return "?";
}

double Move::s(double t) const {
  const double tau = t - t0;
  if (tau <= 0.0) return 0.0;
  if (tau >= duration) return 1.0;
  if (!sudden_stop) return minjerk(tau / duration);
  if (tau < ramp) return cruise * (0.5 * tau - ramp / (2 * kPi) * std::sin(kPi * tau / ramp));
  return cruise * (0.5 * ramp + (tau - ramp));
}

double Move::s_dot(double t) const {
  const double tau = t - t0;
  if (tau < 0.0 || tau >= duration) return 0.0;
  if (!sudden_stop) return minjerk_dot(tau / duration) / duration;
  if (tau < ramp) return cruise * 0.5 * (1.0 - std::cos(kPi * tau / ramp));
  return cruise;
}

Vector6 Move::run_on(double t) const {
  if (!sudden_stop || !(brake_accel > 0.0)) return qb;
  const double tau = std::max(0.0, t - end());
  const Vector6 v = cruise * (qb - qa);
  Vector6 q = qb;
  for (int j = 0; j < 6; ++j) {
    const double stop = std::abs(v[j]) / brake_accel;
    const double s = std::min(tau, stop);
    q[j] += v[j] * s - (v[j] >= 0 ? 0.5 : -0.5) * brake_accel * s * s;
  }
  return q;
}

Vector6 EpisodePlan::velocity(double t) const {
  for (const auto& m : moves)
    if (t >= m.t0 && t < m.end()) return m.s_dot(t) * (m.qb - m.qa);
  return Vector6::Zero();
}

Vector6 EpisodePlan::position(double t) const {
  const Move* last = nullptr;
  for (const auto& m : moves) {
    if (t < m.t0) return last ? last->run_on(t) : q0;  // resting (or still running on) before this move
    if (t < m.end()) return m.qa + m.s(t) * (m.qb - m.qa);
    last = &m;
  }
  return last ? last->run_on(t) : q0;
}

uint64_t EpisodePlan::backend_seed() const {
  return splitmix64(seed ^ splitmix64(static_cast<uint64_t>(index) + 0x5EEDull));
}

struct EpisodePlanner::Impl {
  const model::RobotModel& model;
  std::vector<truth::RobotShape> shapes;
  truth::SceneShape table;
  PlannerSettings cfg;
  std::unique_ptr<truth::ContactWorld> table_world;
  int n_links = 0;
  int hand_link = -1;
  mutable std::vector<Eigen::Isometry3d> poses;
  mutable std::vector<truth::LinkContacts> contacts;

  Impl(const model::RobotModel& m, std::vector<truth::RobotShape> s, truth::SceneShape t, const PlannerSettings& c)
      : model(m), shapes(std::move(s)), table(std::move(t)), cfg(c) {
    const auto names = model.link_names();
    n_links = static_cast<int>(names.size());
    for (int i = 0; i < n_links; ++i)
      if (names[static_cast<std::size_t>(i)] == "hand") hand_link = i;
    table_world = make_world({table});
  }

  std::unique_ptr<truth::ContactWorld> make_world(std::vector<truth::SceneShape> scene) const {
    truth::WorldOptions opt;
    opt.epsilon = 0.0;
    opt.distance_cutoff = 0.15;
    auto w = std::make_unique<truth::ContactWorld>(shapes, std::move(scene), n_links, opt);
    // As the ground truth's defaults: the base stands on the table, the shoulder housing rests at its top.
    w->ignore(0, -1);
    const int t = w->find_object("table");
    if (t >= 0) w->ignore(1, t);
    return w;
  }

  const std::vector<Eigen::Isometry3d>& fk(const Vector6& q) const {
    model.link_poses(q, poses);
    return poses;
  }

  // Smallest signed distance from the robot to the world's objects (saturated at the cutoff); the link
  // that is nearest in `link`.
  double clearance(truth::ContactWorld& w, const Vector6& q, int* link = nullptr) const {
    w.query(fk(q), contacts);
    double best = w.options().distance_cutoff;
    for (int i = 0; i < n_links; ++i)
      if (!w.ignored(i, -1) && contacts[static_cast<std::size_t>(i)].min_distance < best) {
        best = contacts[static_cast<std::size_t>(i)].min_distance;
        if (link) *link = i;
      }
    return best;
  }

  // Linear Jacobian (3 x 6, B) of a point p_B fixed to `link`: column j = z_j × (p − o_j) for the joints
  // up to the link (every joint turns about +z of its child link frame).
  Eigen::Matrix<double, 3, 6> point_jacobian(const Vector6& q, int link, const Eigen::Vector3d& p_B) const {
    const auto& T = fk(q);
    const auto& links = model.links();
    Eigen::Matrix<double, 3, 6> J = Eigen::Matrix<double, 3, 6>::Zero();
    for (int i = 1; i <= link && i < n_links; ++i) {
      const int j = links[static_cast<std::size_t>(i)].joint_index;
      if (j < 0) continue;
      const Eigen::Vector3d z = T[static_cast<std::size_t>(i)].linear().col(2);
      J.col(j) = z.cross(p_B - T[static_cast<std::size_t>(i)].translation());
    }
    return J;
  }

  bool config_ok(truth::ContactWorld& w, const Vector6& q) const {
    const Eigen::Isometry3d T_B_E = model.pose(model::Frame::Tip, q);
    const Eigen::Vector3d p = T_B_E.translation();
    if (p.x() < 0.12 || p.x() > 0.85 || std::abs(p.y()) > 0.55 || p.z() < 0.10 || p.z() > 0.75) return false;
    const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(model.jacobian(model::Frame::Tip, q));
    if (svd.singularValues()(5) < 0.03) return false;
    if (clearance(w, q) < cfg.clearance_m) return false;
    // Links three or more apart in the chain (closer ones touch at their joints by design).
    return w.self_distance(poses, 3) >= 0.01;
  }

  Vector6 random_config(Rng& rng) const {
    Vector6 q;
    q[0] = rng.uniform(-1.4, 1.4);
    q[1] = rng.uniform(-2.5, -0.6);
    do q[2] = rng.uniform(-2.6, 2.6);
    while (std::abs(q[2]) < 0.35);
    q[3] = rng.uniform(-3.2, 1.0);
    do q[4] = rng.uniform(-2.8, 2.8);
    while (std::abs(std::sin(q[4])) < 0.35);
    q[5] = rng.uniform(-kPi, kPi);
    return q;
  }

  // Peak |end-effector velocity| per unit ds/dt along qa -> qa + d.
  double ee_gain(const Vector6& qa, const Vector6& d) const {
    double g = 0.0;
    for (int k = 0; k <= 10; ++k) {
      const Vector6 q = qa + (k / 10.0) * d;
      g = std::max(g, (model.jacobian(model::Frame::Tip, q).topRows<3>() * d).norm());
    }
    return g;
  }

  bool path_clear(truth::ContactWorld& w, const Vector6& qa, const Vector6& qb, double margin) const {
    const double span = (qb - qa).cwiseAbs().maxCoeff();
    const int n = std::max(2, static_cast<int>(std::ceil(span / 0.04)));
    for (int k = 0; k <= n; ++k)
      if (clearance(w, qa + (static_cast<double>(k) / n) * (qb - qa)) < margin) return false;
    return true;
  }

  // Times a move qa -> qb starting at t0, peak end-effector speed ~ v (m/s).
  Move time_move(const Vector6& qa, const Vector6& qb, double t0, double v, bool sudden) const {
    Move m;
    m.t0 = t0;
    m.qa = qa;
    m.qb = qb;
    const Vector6 d = qb - qa;
    const double span = std::max(d.cwiseAbs().maxCoeff(), 1e-6);
    const double gain = std::max(ee_gain(qa, d), 1e-6);
    const double qd_max = 2.5;  // rad/s, below the UR5's π rad/s
    if (!sudden) {
      const double T_v = 1.875 * gain / v;
      const double T_a = std::sqrt(5.7735 * span / cfg.joint_accel_max);
      const double T_j = 1.875 * span / qd_max;
      m.duration = std::max({T_v, T_a, T_j, 0.25});
    } else {
      m.sudden_stop = true;
      m.cruise = std::min(v / gain, qd_max / span);
      m.ramp = std::max(0.05, m.cruise * kPi * span / (2.0 * cfg.joint_accel_max));
      m.duration = 1.0 / m.cruise + 0.5 * m.ramp;
      if (m.duration < m.ramp) {  // too short a move to reach cruise speed: make it smooth instead
        return time_move(qa, qb, t0, v, false);
      }
    }
    m.brake_accel = m.sudden_stop ? cfg.servo_accel : 0.0;
    m.q_rest = rest_after(m);
    return m;
  }

  // Where a sudden stop's arm comes to rest: each joint brakes from v_j at the servo's ramp.
  Vector6 rest_after(const Move& m) const {
    if (!m.sudden_stop) return m.qb;
    const Vector6 v = m.cruise * (m.qb - m.qa);
    return m.qb + v.cwiseProduct(v.cwiseAbs()) / (2.0 * cfg.servo_accel);
  }

  // A random free move from qa in world w; false if none was found.
  bool free_move(Rng& rng, truth::ContactWorld& w, const Vector6& qa, double t0, Move& out) const {
    static const double reach[6] = {0.9, 0.7, 0.9, 1.2, 1.2, 1.5};
    for (int attempt = 0; attempt < 40; ++attempt) {
      Vector6 qb = qa;
      for (int j = 0; j < 6; ++j) qb[j] += rng.uniform(-reach[j], reach[j]);
      if ((qb - qa).cwiseAbs().maxCoeff() < 0.15) continue;
      if (!config_ok(w, qb)) continue;
      const bool sudden = rng.chance(cfg.sudden_stop_share);
      const double v = rng.uniform(cfg.ee_speed_min, cfg.ee_speed_max);
      Move m = time_move(qa, qb, t0, v, sudden);
      const Vector6 rest = rest_after(m);
      if (!path_clear(w, qa, rest, 0.5 * cfg.clearance_m)) continue;
      if (sudden && !config_ok(w, rest)) continue;
      out = m;
      return true;
    }
    return false;
  }

  // Fills moves from t until the episode's end with free motion in world w, starting at q.
  void fill_free(Rng& rng, truth::ContactWorld& w, EpisodePlan& plan, double t, Vector6 q) const {
    const double end = plan.duration_s - 0.15;
    while (t < end - 0.3) {
      if (rng.chance(0.25)) {
        t += rng.uniform(0.05, 0.3);
        continue;
      }
      Move m;
      if (!free_move(rng, w, q, t, m) || m.end() > end) {
        t += 0.2;
        continue;
      }
      plan.moves.push_back(m);
      q = rest_after(m);
      if (m.sudden_stop) plan.stop_times.push_back(m.end());
      // After a sudden stop the arm rests for a while: the estimators' stop transient is watched.
      t = m.end() + (m.sudden_stop ? rng.uniform(0.3, 0.6) : rng.uniform(0.0, 0.25));
    }
  }

  // Scripted forces on random links at random points of their surface, pushing inwards.
  void add_forces(Rng& rng, EpisodePlan& plan) const {
    const std::vector<int> links = {1, 2, 3, 4, 5, 6, hand_link};
    const std::vector<double> weights = {0.5, 1.0, 1.0, 1.0, 0.8, 0.6, 3.0};
    const int n_forces = rng.chance(0.7) ? 1 : 2;
    const double dt = cfg.period_s;
    auto align = [dt](double t) { return std::round(t / dt) * dt; };
    for (int f = 0; f < n_forces; ++f) {
      bool placed = false;
      // The link first, then points, directions and magnitudes until the torques allow them (redrawing
      // the link would skew the mix towards links with long lever arms to spare).
      const int link = links[static_cast<std::size_t>(rng.weighted(weights))];
      for (int attempt = 0; attempt < 60 && !placed; ++attempt) {
        std::vector<int> own;
        for (int i = 0; i < static_cast<int>(shapes.size()); ++i)
          if (shapes[static_cast<std::size_t>(i)].link == link) own.push_back(i);
        if (own.empty()) continue;
        const auto& shape =
            shapes[static_cast<std::size_t>(own[static_cast<std::size_t>(rng.below(static_cast<int>(own.size())))])];
        Eigen::Vector3d x_G = Eigen::Vector3d::Zero(), n_G = Eigen::Vector3d::UnitZ();
        surface_point(rng, shape.primitive, x_G, n_G);
        const Eigen::Vector3d p_L = shape.T_L_G * x_G;
        const Eigen::Vector3d n_L = shape.T_L_G.linear() * n_G;
        // After 30 refusals the magnitude comes from the lower half of the range.
        const double magnitude =
            rng.uniform(cfg.force_min_N, attempt < 30 ? cfg.force_max_N : 0.5 * (cfg.force_min_N + cfg.force_max_N));
        const double tilt = rng.uniform(0.0, 50.0 * kPi / 180.0);
        const Eigen::Vector3d t1 = any_orthogonal(n_L);
        const double spin = rng.uniform(0.0, 2 * kPi);
        const Eigen::Vector3d tangent = std::cos(spin) * t1 + std::sin(spin) * n_L.cross(t1);
        const Eigen::Vector3d dir_L = -(std::cos(tilt) * n_L + std::sin(tilt) * tangent);  // into the surface
        const double start = align(rng.uniform(plan.warmup_s + 0.2, plan.duration_s - 0.35));
        const double end = align(
            std::min(start + rng.uniform(cfg.force_duration_min_s, cfg.force_duration_max_s), plan.duration_s - 0.1));
        if (end - start < cfg.force_duration_min_s - 1e-9) continue;
        // The force is constant in B: fix its direction from the link's pose at the onset.
        const Eigen::Isometry3d T_B_L0 = fk(plan.position(start))[static_cast<std::size_t>(link)];
        PlannedForce pf;
        pf.link = model.link_names()[static_cast<std::size_t>(link)];
        pf.link_index = link;
        pf.p_L = p_L;
        pf.f_B = magnitude * (T_B_L0.linear() * dir_L);
        pf.start_s = start;
        pf.end_s = end;
        // Planned external torques (with the forces already placed) stay below the protective stop.
        bool ok = true;
        for (int k = 0; k <= 6 && ok; ++k) {
          const double t = start + (end - start) * k / 6.0;
          const Vector6 q = plan.position(t);
          Vector6 tau = Vector6::Zero();
          std::vector<const PlannedForce*> active = {&pf};
          for (const auto& other : plan.forces)
            if (t >= other.start_s && t < other.end_s) active.push_back(&other);
          for (const PlannedForce* a : active) {
            const Eigen::Vector3d p_B = fk(q)[static_cast<std::size_t>(a->link_index)] * a->p_L;
            tau += point_jacobian(q, a->link_index, p_B).transpose() * a->f_B;
          }
          for (int j = 0; j < 6; ++j)
            if (std::abs(tau[j]) > cfg.torque_share * cfg.torque_limits[static_cast<std::size_t>(j)]) ok = false;
        }
        if (!ok) continue;
        plan.forces.push_back(pf);
        placed = true;
      }
    }
  }

  // An approach into a soft box placed in the path of a random link, pressing `depth` into it, holding,
  // and backing off. Returns false when no such approach was found from q (the caller falls back to
  // free motion).
  bool add_obstacle(Rng& rng, EpisodePlan& plan, double& t, Vector6& q) const {
    const std::vector<int> links = {1, 2, 3, 4, 5, 6, hand_link};
    const std::vector<double> weights = {0.3, 1.0, 1.0, 0.8, 0.6, 0.5, 1.8};
    for (int attempt = 0; attempt < 40; ++attempt) {
      static const double reach[6] = {0.9, 0.7, 0.9, 1.2, 1.2, 1.5};
      Vector6 qb = q;
      for (int j = 0; j < 6; ++j) qb[j] += rng.uniform(-reach[j], reach[j]);
      if ((qb - q).cwiseAbs().maxCoeff() < 0.3 || !config_ok(*table_world, qb)) continue;
      const Vector6 d = qb - q;
      const int link = links[static_cast<std::size_t>(rng.weighted(weights))];
      std::vector<int> own;
      for (int i = 0; i < static_cast<int>(shapes.size()); ++i)
        if (shapes[static_cast<std::size_t>(i)].link == link) own.push_back(i);
      if (own.empty()) continue;
      const double s_star = rng.uniform(0.35, 0.75);
      const Vector6 q_star = q + s_star * d;
      const auto& T = fk(q_star);
      // The link's leading point: the support point, over its shapes, in the direction its centre moves.
      const Eigen::Isometry3d T_B_L = T[static_cast<std::size_t>(link)];
      const Eigen::Vector3d centre = T_B_L.translation();
      Eigen::Vector3d v = point_jacobian(q_star, link, centre) * d;
      if (v.norm() < 0.05) continue;  // barely moving (per unit of s): a poor approach
      Eigen::Vector3d dir = v.normalized(), lead = centre;
      for (int pass = 0; pass < 2; ++pass) {
        double best = -1e9;
        for (int i : own) {
          const auto& s = shapes[static_cast<std::size_t>(i)];
          const Eigen::Vector3d p = support_point(s.primitive, T_B_L * s.T_L_G, dir);
          if (p.dot(dir) > best) {
            best = p.dot(dir);
            lead = p;
          }
        }
        const Eigen::Vector3d vp = point_jacobian(q_star, link, lead) * d;
        if (vp.norm() < 0.05) break;
        dir = vp.normalized();
      }
      PlannedObstacle ob;
      ob.name = "obstacle";
      ob.material = "soft";
      ob.aimed_link = link;
      const double thickness = rng.uniform(0.04, 0.12);
      ob.size = Eigen::Vector3d(rng.uniform(0.05, 0.14), rng.uniform(0.05, 0.14), thickness);
      Eigen::Matrix3d R;
      const Eigen::Vector3d x = any_orthogonal(dir);
      R.col(2) = dir;
      R.col(0) = x;
      R.col(1) = dir.cross(x);
      R = R * Eigen::AngleAxisd(rng.uniform(0.0, kPi), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      ob.T_B_O.linear() = R;
      const Eigen::Vector3d offset =
          R.col(0) * rng.uniform(-0.2, 0.2) * ob.size.x() + R.col(1) * rng.uniform(-0.2, 0.2) * ob.size.y();
      ob.T_B_O.translation() = lead + 0.5 * thickness * dir + offset;
      truth::SceneShape shape;
      shape.name = ob.name;
      shape.primitive = {truth::Primitive::Box, ob.size};
      shape.T_B_O = ob.T_B_O;
      auto obstacle_world = make_world({shape});
      // Where along the line the robot first touches it, and reaches the planned depth.
      const int n = 200;
      double s_touch = -1.0;
      int touching = -1;
      for (int k = 0; k <= n; ++k) {
        int l = -1;
        if (clearance(*obstacle_world, q + (static_cast<double>(k) / n) * d, &l) <= 0.0) {
          s_touch = static_cast<double>(k) / n;
          touching = l;
          break;
        }
      }
      if (s_touch < 0.15 || s_touch > 0.9) continue;
      // The box stands in the scene from the first cycle: the start pose and any motion before the
      // approach must stay clear of it too (the sensor's bias is taken at the start, unloaded).
      bool before_clear = true;
      for (double tau = 0.0; tau <= t && before_clear; tau += 0.5 * cfg.period_s)
        before_clear = clearance(*obstacle_world, plan.position(tau)) >= 0.5 * cfg.clearance_m;
      if (!before_clear) continue;
      const double depth = rng.uniform(cfg.depth_min_m, cfg.depth_max_m);
      double s_press = -1.0;
      for (double s = s_touch; s <= 1.0; s += 0.5 / n)
        if (clearance(*obstacle_world, q + s * d) <= -depth) {
          s_press = s;
          break;
        }
      if (s_press < 0.0) continue;
      const Vector6 q_press = q + s_press * d;
      const Vector6 q_back = q + 0.7 * s_touch * d;
      if (!path_clear(*table_world, q, q_press, 0.5 * cfg.clearance_m)) continue;
      // Everything after the approach avoids the box.
      std::vector<truth::SceneShape> with_box = {table, shape};
      auto world = make_world(with_box);
      if (clearance(*world, q_back) < 0.5 * cfg.clearance_m) continue;
      ob.aimed_link = touching >= 0 ? touching : link;
      ob.depth_m = depth;
      const double speed = rng.uniform(std::max(0.08, cfg.ee_speed_min), cfg.approach_speed_max);
      Move in = time_move(q, q_press, t, speed, false);
      const double hold = rng.uniform(cfg.hold_min_s, cfg.hold_max_s);
      Move out = time_move(q_press, q_back, in.end() + hold,
                           rng.uniform(std::max(0.08, cfg.ee_speed_min), cfg.approach_speed_max), false);
      if (out.end() > plan.duration_s - 0.3) continue;
      plan.moves.push_back(in);
      plan.moves.push_back(out);
      plan.obstacles.push_back(ob);
      t = out.end() + rng.uniform(0.0, 0.2);
      q = q_back;
      return true;
    }
    return false;
  }
};

EpisodePlanner::EpisodePlanner(const model::RobotModel& model, std::vector<truth::RobotShape> robot_shapes,
                               truth::SceneShape table, const PlannerSettings& settings)
    : impl_(std::make_unique<Impl>(model, std::move(robot_shapes), std::move(table), settings)) {}

EpisodePlanner::~EpisodePlanner() = default;

const PlannerSettings& EpisodePlanner::settings() const { return impl_->cfg; }

EpisodePlan EpisodePlanner::plan(uint64_t seed, int index, int attempt) const {
  const Impl& p = *impl_;
  Rng rng(splitmix64(seed) ^ splitmix64(0xC0A7AC7ull + static_cast<uint64_t>(index)) ^
          (attempt > 0 ? splitmix64(0xA77E3D7ull + static_cast<uint64_t>(attempt)) : 0ull));
  EpisodePlan plan;
  plan.index = index;
  plan.seed = seed;
  plan.duration_s = p.cfg.episode_s;
  plan.warmup_s = p.cfg.warmup_s;
  const double u = rng.uniform();
  plan.kind = u < p.cfg.share_scripted                          ? EpisodeKind::Scripted
              : u < p.cfg.share_scripted + p.cfg.share_obstacle ? EpisodeKind::Obstacle
                                                                : EpisodeKind::Free;
  for (int draw = 0;; ++draw) {
    plan.q0 = p.random_config(rng);
    if (p.config_ok(*p.table_world, plan.q0)) break;
    if (draw > 2000) throw std::runtime_error("bench: no valid start configuration found");
  }
  double t = plan.warmup_s;
  Vector6 q = plan.q0;
  if (plan.kind == EpisodeKind::Obstacle) {
    // Some free motion first (a contact-free stretch), then the approach.
    Move m;
    if (rng.chance(0.6) && p.free_move(rng, *p.table_world, q, t, m) && m.end() < 0.45 * plan.duration_s) {
      plan.moves.push_back(m);
      q = p.rest_after(m);
      if (m.sudden_stop) plan.stop_times.push_back(m.end());
      t = m.end() + (m.sudden_stop ? 0.3 : 0.05);
    }
    if (!p.add_obstacle(rng, plan, t, q)) plan.kind = EpisodeKind::Free;
    std::vector<truth::SceneShape> scene = {p.table};
    for (const auto& ob : plan.obstacles) {
      truth::SceneShape s;
      s.name = ob.name;
      s.primitive = {truth::Primitive::Box, ob.size};
      s.T_B_O = ob.T_B_O;
      scene.push_back(s);
    }
    auto world = p.make_world(scene);
    p.fill_free(rng, *world, plan, t, q);
  } else {
    p.fill_free(rng, *p.table_world, plan, t, q);
  }
  if (plan.kind == EpisodeKind::Scripted) p.add_forces(rng, plan);
  return plan;
}

std::string scene_yaml(const EpisodePlan& plan, const truth::SceneShape& table) {
  std::ostringstream y;
  y << "# haptel bench contacts, episode " << plan.index << " (seed " << plan.seed << ", " << kind_name(plan.kind)
    << "); generated, not edited by hand\n";
  y << "name: bench_contacts_" << plan.index << "\n";
  y << "table:\n  size: " << vec(table.primitive.size) << "\n  pose: {xyz: " << vec(table.T_B_O.translation())
    << ", rpy: " << vec(rpy_of(table.T_B_O.linear())) << "}\n";
  y << "robot:\n  q0: [";
  for (int j = 0; j < 6; ++j) y << (j ? ", " : "") << fmt(plan.q0[j]);
  y << "]\n";
  if (!plan.obstacles.empty()) {
    y << "objects:\n";
    for (const auto& o : plan.obstacles)
      y << "  - {name: " << o.name << ", shape: box, size: " << vec(o.size)
        << ", pose: {xyz: " << vec(o.T_B_O.translation()) << ", rpy: " << vec(rpy_of(o.T_B_O.linear()))
        << "}, material: " << o.material << ", static: true}\n";
  }
  if (!plan.forces.empty()) {
    y << "forces:\n";
    for (const auto& f : plan.forces)
      y << "  - {link: " << f.link << ", point: " << vec(f.p_L) << ", force: " << vec(f.f_B)
        << ", start: " << fmt(f.start_s) << ", end: " << fmt(f.end_s) << "}\n";
  }
  return y.str();
}

}  // namespace haptel::bench
