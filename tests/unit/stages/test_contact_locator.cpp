// The contact locator (stages/contact_locator.hpp): surface sampling against the primitives' geometry,
// and the located force against forces placed by hand on the UR5, whose joint torques are computed here
// by a second method (virtual work: τ_i = f · ∂p/∂q_i, the point's motion from finite differences of the
// link poses, no Jacobian).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "model/robot_model.hpp"
#include "stage_test_util.hpp"
#include "stages/contact_locator.hpp"
#include "stages/estimator_static.hpp"

namespace {

using namespace stage_test;
using haptel::model::Primitive;
using haptel::stages::ContactLocator;
using haptel::stages::ContactLocatorConfig;
using haptel::stages::SurfacePoint;

double area(const Primitive& p) {
  const double r = p.size.x(), h = p.size.y();
  switch (p.kind) {
    case Primitive::Box:
      return 2 * (p.size.x() * p.size.y() + p.size.y() * p.size.z() + p.size.x() * p.size.z());
    case Primitive::Cylinder:
      return 2 * kPi * r * h + 2 * kPi * r * r;
    case Primitive::Capsule:
      return 2 * kPi * r * h + 4 * kPi * r * r;
    case Primitive::Sphere:
      return 4 * kPi * r * r;
  }
  return 0;
}

// Distance of x from the primitive's surface, and whether n is the outward normal there.
void expect_on_surface(const Primitive& p, const SurfacePoint& s) {
  const Vector3d& x = s.p_L;
  ASSERT_NEAR(s.n_L.norm(), 1.0, 1e-12);
  const double r = p.size.x(), h = p.size.y();
  switch (p.kind) {
    case Primitive::Box: {
      const Vector3d half = 0.5 * p.size;
      int on_face = 0;
      for (int i = 0; i < 3; ++i)
        if (std::abs(s.n_L[i]) > 0.5) {
          EXPECT_NEAR(x[i], std::copysign(half[i], s.n_L[i]), 1e-12);
          ++on_face;
        } else {
          EXPECT_LE(std::abs(x[i]), half[i] + 1e-12);
        }
      EXPECT_EQ(on_face, 1);
      break;
    }
    case Primitive::Cylinder:
      if (std::abs(s.n_L.z()) > 0.5) {  // a cap
        EXPECT_NEAR(x.z(), std::copysign(0.5 * h, s.n_L.z()), 1e-12);
        EXPECT_LE(std::hypot(x.x(), x.y()), r + 1e-12);
      } else {
        EXPECT_NEAR(std::hypot(x.x(), x.y()), r, 1e-12);
        EXPECT_LE(std::abs(x.z()), 0.5 * h + 1e-12);
        EXPECT_NEAR((x - Vector3d(0, 0, x.z())).normalized().dot(s.n_L), 1.0, 1e-12);
      }
      break;
    case Primitive::Capsule: {
      const Vector3d axis_point(0, 0, std::clamp(x.z(), -0.5 * h, 0.5 * h));
      EXPECT_NEAR((x - axis_point).norm(), r, 1e-12);
      EXPECT_NEAR((x - axis_point).normalized().dot(s.n_L), 1.0, 1e-12);
      break;
    }
    case Primitive::Sphere:
      EXPECT_NEAR(x.norm(), r, 1e-12);
      EXPECT_NEAR(x.normalized().dot(s.n_L), 1.0, 1e-12);
      break;
  }
}

TEST(ContactLocator, SamplesLieOnEachPrimitivesSurfaceWithOutwardNormalsAtTheRequestedDensity) {
  const double spacing = 0.02;
  const Primitive shapes[] = {{Primitive::Box, Vector3d(0.3, 0.1, 0.05)},
                              {Primitive::Cylinder, Vector3d(0.04, 0.39, 0)},
                              {Primitive::Capsule, Vector3d(0.05, 0.2, 0)},
                              {Primitive::Sphere, Vector3d(0.07, 0, 0)}};
  for (const Primitive& p : shapes) {
    SCOPED_TRACE(static_cast<int>(p.kind));
    const auto samples = haptel::stages::sample_surface(p, spacing);
    for (const auto& s : samples) expect_on_surface(p, s);
    // One sample per ~spacing² of area: within a factor 2 either way (cells round up on short edges).
    const double expected = area(p) / (spacing * spacing);
    EXPECT_GT(static_cast<double>(samples.size()), 0.5 * expected);
    EXPECT_LT(static_cast<double>(samples.size()), 2.0 * expected);
    // Evenly spread: the centroid of a closed symmetric surface's samples is its centre.
    Vector3d mean = Vector3d::Zero();
    for (const auto& s : samples) mean += s.p_L;
    EXPECT_LT((mean / static_cast<double>(samples.size())).norm(), 0.1 * spacing);
  }
  EXPECT_THROW(haptel::stages::sample_surface(shapes[0], 0.0), std::invalid_argument);
}

TEST(ContactLocator, InsideTellsInteriorPointsFromSurfaceAndOutsidePoints) {
  const Primitive cyl{Primitive::Cylinder, Vector3d(0.05, 0.2, 0)};
  EXPECT_TRUE(haptel::stages::inside(cyl, Vector3d(0.02, 0.0, 0.05), 1e-3));
  EXPECT_FALSE(haptel::stages::inside(cyl, Vector3d(0.05, 0.0, 0.0), 1e-3));  // on the mantle
  EXPECT_FALSE(haptel::stages::inside(cyl, Vector3d(0.0, 0.0, 0.11), 1e-3));  // beyond a cap
  const Primitive box{Primitive::Box, Vector3d(0.2, 0.1, 0.1)};
  EXPECT_TRUE(haptel::stages::inside(box, Vector3d(0.09, 0.0, 0.0), 1e-3));
  EXPECT_FALSE(haptel::stages::inside(box, Vector3d(0.0995, 0.0, 0.0), 1e-3));  // within the margin
  const Primitive sphere{Primitive::Sphere, Vector3d(0.1, 0, 0)};
  EXPECT_TRUE(haptel::stages::inside(sphere, Vector3d(0.05, 0.05, 0.05), 1e-3));
  EXPECT_FALSE(haptel::stages::inside(sphere, Vector3d(0.1, 0.01, 0.0), 1e-3));
}

// A push on the UR5 and what the locator is given for it.
struct Push {
  Vector6 q;
  SurfacePoint c;  // the candidate pushed at
  Vector3d p_B, f_B;
  Vector6 tau;  // by virtual work
  Matrix6 J;    // J_B_E
  Vector3d p_E;
};

struct Ur5 {
  haptel::model::RobotModel model{ur5_spec()};
  ContactLocatorConfig config;
  ContactLocator locator = haptel::stages::make_contact_locator(model, config);

  // τ of force f_B at point p_L of link `link` by virtual work: τ_i = f · ∂p/∂q_i (central differences).
  Vector6 torques(const Vector6& q, int link, const Vector3d& p_L, const Vector3d& f_B) const {
    std::vector<Isometry3d> plus, minus;
    Vector6 tau;
    const double h = 1e-6;
    for (int i = 0; i < 6; ++i) {
      Vector6 dq = Vector6::Zero();
      dq[i] = h;
      model.link_poses(q + dq, plus);
      model.link_poses(q - dq, minus);
      const Vector3d dp =
          (plus[static_cast<std::size_t>(link)] * p_L - minus[static_cast<std::size_t>(link)] * p_L) / (2 * h);
      tau[i] = f_B.dot(dp);
    }
    return tau;
  }

  // 30 N along the inward normal at a random candidate of `joint`, in a random configuration (every
  // link's pose in T_B_L).
  Push random_push(int joint, std::mt19937& rng, std::vector<Isometry3d>& T_B_L) const {
    std::uniform_real_distribution<double> U(-2.5, 2.5);
    const auto& cands = locator.candidates(joint);
    Push push;
    for (int i = 0; i < 6; ++i) push.q[i] = U(rng);
    push.c = cands[std::uniform_int_distribution<std::size_t>(0, cands.size() - 1)(rng)];
    model.link_poses(push.q, T_B_L);
    const Isometry3d& T = T_B_L[static_cast<std::size_t>(push.c.link)];
    push.p_B = T * push.c.p_L;
    push.f_B = -30.0 * (T.linear() * push.c.n_L);
    push.tau = torques(push.q, push.c.link, push.c.p_L, push.f_B);
    push.J = model.jacobian(haptel::model::Frame::Tip, push.q);
    push.p_E = model.pose(haptel::model::Frame::Tip, push.q).translation();
    return push;
  }
};

TEST(ContactLocator, CandidatesCoverTheArmUpToTheSensorAndNothingTheSensorMeasures) {
  Ur5 u;
  const auto names = u.model.link_names();
  for (int j = 1; j <= 6; ++j) {
    ASSERT_FALSE(u.locator.candidates(j).empty()) << "joint " << j;
    for (const auto& s : u.locator.candidates(j)) {
      const auto& info = u.model.links()[static_cast<std::size_t>(s.link)];
      EXPECT_NE(names[static_cast<std::size_t>(s.link)], "hand");
      // The link moves with joint j and with no joint beyond it.
      if (info.joint_index >= 0) {
        EXPECT_EQ(info.joint_index + 1, j);
      }
    }
  }
  // The sensor's own housing is on the robot side of its measuring face: a joint-6 candidate.
  bool housing = false;
  for (const auto& s : u.locator.candidates(6))
    housing = housing || names[static_cast<std::size_t>(s.link)] == "ft_sensor";
  EXPECT_TRUE(housing);
}

// A push along the normal at a candidate point, 30 N, in random configurations. Links 5 and 6 carry at
// least as many joint torques as a point force on a surface has unknowns (3 + 2): the contact is found
// (point, magnitude, direction). Links 1-4 carry fewer, so several points explain τ_k; the force found
// must still explain τ_k.
TEST(ContactLocator, RecoversAHandPlacedNormalPushFromItsJointTorques) {
  Ur5 u;
  std::mt19937 rng(7);
  std::vector<Isometry3d> T_B_L;
  for (int joint = 1; joint <= 6; ++joint) {
    SCOPED_TRACE("joint " + std::to_string(joint));
    int located = 0, tried = 0;
    double worst_fit = 0.0;
    for (int trial = 0; trial < 40; ++trial) {
      const Push push = u.random_push(joint, rng, T_B_L);
      const auto& [q, c, p_B, f_B, tau, J, p_E] = push;
      const Isometry3d& T = T_B_L[static_cast<std::size_t>(c.link)];
      if (tau.cwiseAbs().maxCoeff() < 1.0) continue;  // a push the joints hardly feel
      ++tried;
      for (int i = joint; i < 6; ++i) ASSERT_NEAR(tau[i], 0.0, 1e-6);  // nothing beyond the contact's link
      const auto r = u.locator.locate(joint, T_B_L, J, p_E, tau).on_isolated_link;
      ASSERT_TRUE(r.found);
      EXPECT_LT(r.n_B.dot(r.f_B), 0.0);  // a push
      // The found force's torques, by the second method at the found point (on a link that moves with
      // the true one: only joints 1..joint move either).
      const Vector3d p_found_L = T.inverse(Eigen::Isometry) * r.p_B;
      const Vector6 tau_found = u.torques(q, c.link, p_found_L, r.f_B);
      worst_fit = std::max(worst_fit, (tau_found - tau).cwiseAbs().maxCoeff() / tau.cwiseAbs().maxCoeff());
      if (joint >= 5) {
        const bool exact = (r.p_B - p_B).norm() < 1e-9;
        if (exact) {
          ++located;
          EXPECT_NEAR(r.f_B.norm(), 30.0, 2.0);  // the force prior (σ_f = 30 N) shrinks short levers' forces a little
          EXPECT_GT(r.f_B.normalized().dot(f_B.normalized()), std::cos(2.0 * kPi / 180.0));
        } else {
          // Another candidate fitted as well (near-degenerate levers): a neighbour of the true point.
          EXPECT_LT((r.p_B - p_B).norm(), 0.06);
        }
      }
    }
    // Every force found explains the joint torques (a sign or frame error would leave ~2x |τ|).
    EXPECT_LT(worst_fit, 0.25);
    if (joint >= 5) {
      EXPECT_GE(tried, 30);
      EXPECT_GE(located, tried * 3 / 4) << "the true point was found in " << located << " of " << tried;
    }
  }
}

// The same pushes on the wrist (links of joints 5 and 6), located as if only joint 2 had passed its
// isolation threshold: the isolated link's candidate is on link 2, where the push is not; the best
// candidate beyond it is, in most cases, the push (point, magnitude, direction), for the wrist joints'
// torques rule out every proximal candidate; otherwise a force that explains the torques as well.
TEST(ContactLocator, FindsAPushBeyondTheIsolatedLinkFromTheDistalJointsTorques) {
  Ur5 u;
  std::mt19937 rng(11);
  std::vector<Isometry3d> T_B_L;
  const auto& link2 = u.locator.candidates(2);
  // The estimator, isolating joint 2 only (the wrist's thresholds out of reach).
  haptel::stages::StaticEstimatorConfig config;
  config.arm_wrench_map = haptel::stages::ArmWrenchMap::ContactPoint;
  config.contact_direction = haptel::stages::ContactDirection::BestPoint;
  config.isolation_threshold = v6(0.5, 0.5, 1e9, 1e9, 1e9, 1e9);
  haptel::stages::StaticEstimator estimator(config);
  haptel::stages::StaticEstimatorConfig mean_config = config;
  mean_config.contact_direction = haptel::stages::ContactDirection::EvidenceMean;
  haptel::stages::StaticEstimator mean_estimator(mean_config);
  ContactLocatorConfig mean_locator_config = u.config;
  mean_locator_config.evidence_mean = true;
  const ContactLocator mean_locator = haptel::stages::make_contact_locator(u.model, mean_locator_config);
  int rendered = 0;
  for (int joint = 5; joint <= 6; ++joint) {
    SCOPED_TRACE("joint " + std::to_string(joint));
    int located = 0, tried = 0;
    for (int trial = 0; trial < 40; ++trial) {
      const Push push = u.random_push(joint, rng, T_B_L);
      const auto& [q, c, p_B, f_B, tau, J, p_E] = push;
      if (tau.cwiseAbs().maxCoeff() < 1.0) continue;
      ++tried;
      const auto r = u.locator.locate(2, T_B_L, J, p_E, tau);
      ASSERT_TRUE(r.on_isolated_link.found);
      ASSERT_TRUE(r.beyond.found);
      EXPECT_TRUE(std::any_of(link2.begin(), link2.end(),
                              [&](const SurfacePoint& s) { return s.link == r.on_isolated_link.link; }));
      // What the contact_point map renders: the isolated link's magnitude along the beyond candidate's
      // direction, in E.
      if (std::abs(tau[1]) > 0.5) {
        haptel::stages::EstimatorInput in;
        in.J_B_E = J;
        in.T_B_E = u.model.pose(haptel::model::Frame::Tip, q);
        in.locator = &u.locator;
        in.T_B_L = &T_B_L;
        haptel::stages::ContactEstimate out;
        out.tau_k = tau;
        estimator.finish_arm(in, out);
        ASSERT_EQ(out.isolation, 2);
        const Vector3d f_E = out.w_k_E.head<3>();
        EXPECT_NEAR(f_E.norm(), r.on_isolated_link.f_B.norm(), 1e-9);
        EXPECT_GT(f_E.normalized().dot(in.T_B_E.linear().transpose() * r.beyond.f_B.normalized()), 1.0 - 1e-12);
        EXPECT_EQ(out.w_k_E.tail<3>().norm(), 0.0);
        // With the evidence-weighted mean (the default): the same magnitude along the mean force.
        haptel::stages::EstimatorInput mean_in = in;
        mean_in.locator = &mean_locator;
        haptel::stages::ContactEstimate mean_out;
        mean_out.tau_k = tau;
        mean_estimator.finish_arm(mean_in, mean_out);
        const Vector3d f_mean_B = mean_locator.locate(2, T_B_L, J, p_E, tau).f_mean_B;
        ASSERT_GT(f_mean_B.norm(), 0.0);
        const Vector3d f_mean_E = mean_out.w_k_E.head<3>();
        EXPECT_NEAR(f_mean_E.norm(), r.on_isolated_link.f_B.norm(), 1e-9);
        EXPECT_GT(f_mean_E.normalized().dot(in.T_B_E.linear().transpose() * f_mean_B.normalized()), 1.0 - 1e-12);
        // The surface normal a display may show instead: the beyond candidate's, pointing into the arm
        // (against its outward normal), in E; where the push was found exactly, the push's own direction.
        const Vector3d n_E = out.n_k_E;
        EXPECT_NEAR(n_E.norm(), 1.0, 1e-12);
        EXPECT_GT(n_E.dot(-(in.T_B_E.linear().transpose() * r.beyond.n_B)), 1.0 - 1e-12);
        if ((r.beyond.p_B - p_B).norm() < 1e-9) {
          EXPECT_GT(n_E.dot(in.T_B_E.linear().transpose() * f_B.normalized()), 1.0 - 1e-9);
        }
        ++rendered;
      }
      if ((r.beyond.p_B - p_B).norm() < 1e-9) {
        ++located;
        EXPECT_EQ(r.beyond.link, c.link);
        EXPECT_NEAR(r.beyond.f_B.norm(), 30.0, 2.0);
        EXPECT_GT(r.beyond.f_B.normalized().dot(f_B.normalized()), std::cos(2.0 * kPi / 180.0));
      } else {
        // Its torques by the second method, at the found point of the found link.
        const Isometry3d& T_found = T_B_L[static_cast<std::size_t>(r.beyond.link)];
        const Vector6 tau_found =
            u.torques(q, r.beyond.link, T_found.inverse(Eigen::Isometry) * r.beyond.p_B, r.beyond.f_B);
        EXPECT_LT((tau_found - tau).cwiseAbs().maxCoeff(), 0.25 * tau.cwiseAbs().maxCoeff());
      }
    }
    EXPECT_GE(tried, 30);
    EXPECT_GE(located, tried * 3 / 4) << "the true point was found in " << located << " of " << tried;
  }
  EXPECT_GE(rendered, 20);
}

// Hand-worked: weights 1 and 3 (log 0 and log 3) give (f1 + 3 f2) / 4, whatever constant every log-weight
// is shifted by (exp(±1000) alone would overflow / underflow), and in any order.
TEST(EvidenceMean, WeighsByTheExponentOfTheLogWeightWithoutOverflow) {
  const Vector3d f1(4, 0, -8), f2(0, 8, 4), expected(1, 6, 1);
  for (double shift : {0.0, 1000.0, -1000.0}) {
    haptel::stages::EvidenceMean a, b;
    a.add(shift, f1);
    a.add(shift + std::log(3.0), f2);
    b.add(shift + std::log(3.0), f2);
    b.add(shift, f1);
    EXPECT_LT((a.mean() - expected).norm(), 1e-12) << "shift " << shift;
    EXPECT_LT((b.mean() - expected).norm(), 1e-12) << "shift " << shift;
  }
  haptel::stages::EvidenceMean c;
  EXPECT_TRUE(c.empty());
  EXPECT_EQ(c.mean(), Vector3d::Zero());
  c.add(-std::numeric_limits<double>::infinity(), f1);  // weight 0: nothing
  c.add(std::numeric_limits<double>::quiet_NaN(), f1);
  EXPECT_TRUE(c.empty());
  c.add(-5.0, f2);  // a single weight, however small: its force
  EXPECT_LT((c.mean() - f2).norm(), 1e-12);
}

// The locator's mean force. On the wrist (links of joints 5 and 6, whose torques pin the contact down)
// it points along the push at the default temperature and near zero (where the candidate of largest
// evidence takes all the weight); on the upper arm (joint 2: two torques for a point and a force), where
// many points explain τ_k, it still leans the push's way in most configurations (a sign or frame error
// would turn it against the push).
TEST(ContactLocator, TheEvidenceMeanFollowsAWellDeterminedPushAndExplainsAnUnderdeterminedOne) {
  Ur5 u;
  ContactLocatorConfig warm = u.config, cold = u.config;
  warm.evidence_mean = cold.evidence_mean = true;
  cold.evidence_temperature = 1e-6;
  const ContactLocator locator = haptel::stages::make_contact_locator(u.model, warm);
  const ContactLocator cold_locator = haptel::stages::make_contact_locator(u.model, cold);
  std::mt19937 rng(5);
  std::vector<Isometry3d> T_B_L;
  int wrist = 0, wrist_aligned = 0, cold_aligned = 0, upper = 0, upper_same_side = 0;
  const double ten_degrees = std::cos(10.0 * kPi / 180.0);
  for (int joint : {2, 5, 6}) {
    SCOPED_TRACE("joint " + std::to_string(joint));
    for (int trial = 0; trial < 30; ++trial) {
      const Push push = u.random_push(joint, rng, T_B_L);
      const auto& [q, c, p_B, f_B, tau, J, p_E] = push;
      if (tau.cwiseAbs().maxCoeff() < 1.0) continue;
      const auto r = locator.locate(joint, T_B_L, J, p_E, tau);
      ASSERT_TRUE(r.beyond.found);
      ASSERT_GT(r.f_mean_B.norm(), 0.0);
      EXPECT_EQ(u.locator.locate(joint, T_B_L, J, p_E, tau).f_mean_B, Vector3d::Zero());  // off unless asked
      if (joint >= 5) {
        ++wrist;
        if (r.f_mean_B.normalized().dot(f_B.normalized()) > ten_degrees) ++wrist_aligned;
        const auto r_cold = cold_locator.locate(joint, T_B_L, J, p_E, tau);
        if (r_cold.f_mean_B.normalized().dot(f_B.normalized()) > ten_degrees) ++cold_aligned;
      } else {
        ++upper;
        if (r.f_mean_B.dot(f_B) > 0.0) ++upper_same_side;
      }
    }
  }
  EXPECT_GE(wrist, 40);
  EXPECT_GE(wrist_aligned, wrist * 9 / 10) << wrist_aligned << " of " << wrist;
  EXPECT_GE(cold_aligned, wrist * 3 / 4) << cold_aligned << " of " << wrist;
  EXPECT_GE(upper, 15);
  EXPECT_GE(upper_same_side, upper * 3 / 4) << upper_same_side << " of " << upper;
}

TEST(ContactLocator, TheContactPointMapRefusesToRunWithoutALocator) {
  haptel::stages::StaticEstimatorConfig config;
  config.arm_wrench_map = haptel::stages::ArmWrenchMap::ContactPoint;
  haptel::stages::StaticEstimator estimator(config);
  haptel::stages::EstimatorInput in;
  haptel::stages::ContactEstimate out;
  out.tau_k = v6(5, 0, 0, 0, 0, 0);  // above joint 1's isolation threshold
  EXPECT_THROW(estimator.finish_arm(in, out), std::logic_error);
}

}  // namespace
