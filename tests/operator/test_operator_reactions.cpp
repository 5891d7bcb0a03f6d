// The operator's reactions, in a kinematic world where the robot hand follows the clutch mapping exactly
// (Eq. 5, no dynamics): a scripted arm contact makes the operator who feels the armbands back off within
// its reaction time plus one cycle; the one who does not feel them carries on.
#include <gtest/gtest.h>

#include <cstring>

#include "mind.hpp"

namespace op = haptel::op;

namespace {

constexpr double kDt = 0.008;

struct Trial {
  op::Subject subject;
  op::LeapVolume volume;
  op::DecisionLog log;
  op::HandMotion hand;
  op::Vision vision;
  op::Touch touch;
  op::Mind mind;
  Eigen::Isometry3d T_B_E, T_B_E0, T_L_H0;
  bool was_clutched = false;
  double wall_y = -1e9;  // an immovable wall: the robot hand cannot go below this y

  static op::Subject person() {
    op::Subject s;
    s.touch_reaction_s = 0.2;
    s.visual_delay_s = 0.15;
    s.visual_reaction_s = 0.22;
    s.peak_speed_m_s = 0.12;
    s.caution = 0.5;
    s.detection_threshold = 0.06;
    return s;
  }
  static op::TaskPlan plan() {
    op::TaskPlan p;
    p.route_B = {Eigen::Vector3d(0.5, -0.30, 0.35)};  // a long move to the robot's right
    p.have_target_guess = true;
    p.target_guess_B = Eigen::Vector3d(0.5, -0.35, 0.05);
    return p;
  }
  static Eigen::Isometry3d start_pose() {  // palm down, fingers forward (the study's start pose)
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear().col(0) = Eigen::Vector3d(0, 0, -1);
    T.linear().col(1) = Eigen::Vector3d(0, 1, 0);
    T.linear().col(2) = Eigen::Vector3d(1, 0, 0);
    T.translation() = Eigen::Vector3d(0.5, 0.0, 0.35);
    return T;
  }
  static Eigen::Matrix3d palm_down_L() {
    Eigen::Matrix3d R;
    R.col(0) = Eigen::Vector3d(1, 0, 0);
    R.col(1) = Eigen::Vector3d(0, 0, -1);
    R.col(2) = Eigen::Vector3d(0, 1, 0);
    return R;
  }

  Trial()
      : subject(person()),
        hand(Eigen::Vector3d(0, 0, 0.25), palm_down_L(), 0.1, 0.0, 10.0),
        vision(op::CameraModel{}, subject.visual_delay_s, 0.0, 1),
        touch(subject.detection_threshold, subject.touch_reaction_s, op::paper_confusion(1.0),
              {Eigen::Vector2d(1, 0), Eigen::Vector2d(-1, 0), Eigen::Vector2d(0, 1), Eigen::Vector2d(0, -1)}, 2),
        mind(subject, plan(), op::MindParams{}, volume, Eigen::Vector3d(0.06, 0, 0.14), hand, vision, touch, log),
        T_B_E(start_pose()) {}

  // One cycle as the runtime runs it: the operator's sample, the robot follows, the screen shows it.
  void cycle(double t) {
    mind.step(t);
    Eigen::Isometry3d T_L_H = Eigen::Isometry3d::Identity();
    T_L_H.linear() = hand.R_L_H(t);
    T_L_H.translation() = hand.tracked_L(t);
    if (hand.clutch() && !was_clutched) {
      T_B_E0 = T_B_E;
      T_L_H0 = T_L_H;
    }
    was_clutched = hand.clutch();
    if (hand.clutch()) T_B_E = T_B_E0 * (T_L_H0.inverse() * T_L_H);
    T_B_E.translation().y() = std::max(T_B_E.translation().y(), wall_y);
    haptel_operator_view v{};
    v.struct_size = sizeof v;
    v.t_ns = static_cast<int64_t>(std::llround(t * 1e9));
    Eigen::Map<Eigen::Matrix4d>(v.T_B_E) = T_B_E.matrix();
    vision.see(v);
  }

  double first_event(const std::string& event, double after) const {
    for (const auto& row : log.rows()) {
      const double t = std::stod(row.substr(0, row.find(',')));
      if (t >= after && row.find("," + event + ",") != std::string::npos) return t;
    }
    return -1;
  }
};

haptel_haptic_frame arm_frame(double t) {  // upper-arm motor 3: the arm is pushed towards +y_E
  haptel_haptic_frame f{};
  f.struct_size = sizeof f;
  f.t_ns = static_cast<int64_t>(std::llround(t * 1e9));
  std::snprintf(f.site, sizeof f.site, "upper_arm");
  f.n_actuators = 4;
  f.intensity[2] = 0.6;
  return f;
}

// Runs 6 s; from t_contact the runtime sends upper-arm frames every 0.2 s, delivered only with feedback.
void run(Trial& trial, bool feedback, double t_contact, double& y_at_contact, double& y_after) {
  for (int k = 0; k * kDt < 6.0; ++k) {
    const double t = k * kDt;
    trial.cycle(t);
    if (std::abs(t - t_contact) < 1e-9) y_at_contact = trial.T_B_E.translation().y();
    const double since = t - t_contact;
    if (feedback && since > -1e-9 && std::fmod(since + 1e-9, 0.2) < kDt) trial.touch.feel(arm_frame(t));
    if (std::abs(t - (t_contact + 1.0)) < 1e-9) y_after = trial.T_B_E.translation().y();
  }
}

}  // namespace

TEST(OperatorReactions, AnArmContactFeltOnTheUpperArmMakesTheOperatorBackOffWithinItsReactionTime) {
  const double t_contact = 2.0 + 25 * kDt;  // moving towards -y by then
  Trial with;
  double y0 = 0, y1 = 0;
  run(with, true, t_contact, y0, y1);
  const double t_react = with.first_event("back_off", t_contact);
  ASSERT_GT(t_react, 0) << "no back-off after the arm contact";
  EXPECT_GE(t_react, t_contact + with.subject.touch_reaction_s - 1e-9);
  EXPECT_LE(t_react, t_contact + with.subject.touch_reaction_s + kDt + 1e-9);
  // The felt push is +y_E = +y_B at this pose: the robot hand goes back towards +y.
  EXPECT_GT(y1, y0 + 0.01) << "the robot did not back off along the felt direction";
}

TEST(OperatorReactions, WithoutTheArmbandsTheOperatorDoesNotReactToAnArmContact) {
  const double t_contact = 2.0 + 25 * kDt;
  Trial without;
  double y0 = 0, y1 = 0;
  run(without, false, t_contact, y0, y1);
  EXPECT_LT(without.first_event("back_off", t_contact), 0);
  EXPECT_LT(y1, y0 - 0.01) << "the operator should carry on towards the goal (-y)";
}

TEST(OperatorReactions, TheSamePersonMovesTheSameWayUntilTheFirstFeltContact) {
  const double t_contact = 2.0 + 25 * kDt;
  Trial a, b;
  for (int k = 0; k * kDt < t_contact + 0.15; ++k) {
    a.cycle(k * kDt);
    b.cycle(k * kDt);
    ASSERT_TRUE(a.T_B_E.isApprox(b.T_B_E, 1e-12)) << "at t = " << k * kDt;
  }
}

namespace {

// When a free run's robot hand reaches y = -0.05 (it moves towards -y): where the tests put a wall.
double time_at_wall() {
  Trial free;
  for (int k = 0; k * kDt < 6.0; ++k) {
    free.cycle(k * kDt);
    if (free.T_B_E.translation().y() <= -0.05) return k * kDt;
  }
  return -1;
}

haptel_haptic_frame forearm_frame(double t, double level) {
  haptel_haptic_frame f{};
  f.struct_size = sizeof f;
  f.t_ns = static_cast<int64_t>(std::llround(t * 1e9));
  std::snprintf(f.site, sizeof f.site, "forearm");
  f.n_actuators = 4;
  f.intensity[2] = level;
  return f;
}

// Runs 5 s; from t_contact strong forearm frames every 0.2 s if `feel`.
void run_forearm(Trial& trial, bool feel, double t_contact) {
  for (int k = 0; k * kDt < 5.0; ++k) {
    const double t = k * kDt;
    trial.cycle(t);
    const double since = t - t_contact;
    if (feel && since > -1e-9 && std::fmod(since + 1e-9, 0.2) < kDt) trial.touch.feel(forearm_frame(t, 0.7));
  }
}

bool logged(const Trial& trial, const std::string& text) {
  for (const auto& row : trial.log.rows())
    if (row.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(OperatorReactions, AStrongForearmContactWithTheHandSeenStoppedIsHardOneThatGivesIsPushedThrough) {
  const double t_wall = time_at_wall();
  ASSERT_GT(t_wall, 0.5);
  Trial hard, soft;
  hard.wall_y = -0.05;  // the obstacle does not give
  run_forearm(hard, true, t_wall);
  run_forearm(soft, true, t_wall);  // felt as strongly, but the robot hand moves on: it gives
  EXPECT_TRUE(logged(hard, "a hard obstacle")) << "no hard-obstacle reaction";
  EXPECT_GT(hard.first_event("turn", t_wall), 0);
  EXPECT_LT(soft.first_event("back_off", t_wall), 0);
  EXPECT_GT(soft.first_event("feel_soft", t_wall), 0);
}

TEST(OperatorReactions, WithoutTheArmbandsABlockIsOnlySeenAndLater) {
  const double t_wall = time_at_wall();
  Trial felt, blind;
  felt.wall_y = blind.wall_y = -0.05;
  run_forearm(felt, true, t_wall);
  run_forearm(blind, false, t_wall);
  const double t_felt = felt.first_event("back_off", t_wall), t_blind = blind.first_event("back_off", t_wall);
  ASSERT_GT(t_blind, 0) << "the blocked robot hand was never noticed";
  EXPECT_TRUE(logged(blind, "blocked (seen)"));
  EXPECT_FALSE(logged(blind, "a hard obstacle"));
  ASSERT_GT(t_felt, 0);
  // Seeing alone needs the visual delay, the lag to show and a visual reaction time; feeling it too
  // answers as soon as the stop is visible.
  EXPECT_LT(t_felt, t_blind);

  EXPECT_GE(t_blind - t_wall, blind.subject.visual_delay_s + blind.subject.visual_reaction_s);
}
