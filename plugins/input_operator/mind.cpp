#include "mind.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace haptel::op {

namespace {
std::string vec(const Eigen::Vector3d& v) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.3f %.3f %.3f)", v.x(), v.y(), v.z());
  return text;
}
std::string num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", v);
  return text;
}
const Eigen::Vector3d kUp_B(0.0, 0.0, 1.0);
}  // namespace

Mind::Mind(const Subject& subject, const TaskPlan& plan, const MindParams& params, const LeapVolume& volume,
           const Eigen::Vector3d& palm_E, HandMotion& hand, Vision& vision, Touch& touch, DecisionLog& log)
    : subject_(subject),
      plan_(plan),
      params_(params),
      volume_(volume),
      palm_E_(palm_E),
      hand_(hand),
      vision_(vision),
      touch_(touch),
      log_(log) {}

double Mind::speed_factor() const {
  double f = 1.0;
  if (forearm_felt_) f = std::min(f, 0.7 - 0.4 * subject_.caution);  // a soft push: on, but slower
  if (contact_seen_) f = std::min(f, 0.7);
  return f;
}

Eigen::Vector3d Mind::pregrasp_point() const { return grasp_point() + kUp_B * (plan_.approach_height_m + raised_m_); }

Eigen::Vector3d Mind::current_goal() const {
  if (goal_index_ < plan_.route_B.size()) return plan_.route_B[goal_index_] + kUp_B * raised_m_;
  return goal_index_ == plan_.route_B.size() ? pregrasp_point() : grasp_point();
}

void Mind::step(double t) {
  const SeenState& seen = vision_.at(t);
  TouchPercept p;
  while (touch_.next(t, p)) on_touch(t, p, seen);
  if (!seen.valid) return;  // nothing on the screen yet
  if (seen.seen_t_s != last_picture_t_) {
    last_picture_t_ = seen.seen_t_s;
    on_picture(t, seen);
  }
  if (phase_ == Phase::Start) {
    Eigen::Vector3d shown;
    if (plan_.have_target_guess)
      target_belief_ = plan_.target_guess_B;
    else if (vision_.initial_target(shown))
      target_belief_ = shown;
    // The rendering shows the target's location only roughly.
    const double a = 2.0 * M_PI * std::fmod(static_cast<double>(subject_.seed) * 0.618034, 1.0);
    target_belief_ += subject_.prior_error_m * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
    initial_target_z_ = target_belief_.z();
    log_.add(
        t, "plan",
        "target believed at " + vec(target_belief_) + ", " + std::to_string(plan_.route_B.size()) + " route points");
    phase_ = Phase::Reach;
    engage(t, seen);
    return;
  }
  if (t < busy_until_ || hand_.moving(t) || hand_.grasping(t)) return;
  decide(t, seen);
}

void Mind::engage(double t, const SeenState& seen) {
  hand_.set_clutch(true);
  R_L_H0_ = hand_.R_L_H(t);
  R_B_E0_ = seen.T_B_E.linear();
  mode_ = Mode::Engaging;
  busy_until_ = t + 0.25;
}

void Mind::decide(double t, const SeenState& seen) {
  switch (mode_) {
    case Mode::Moving:
      mode_ = Mode::Watching;  // look at what the movement did, once the picture shows it
      busy_until_ = t + subject_.visual_delay_s + 0.1;
      return;
    case Mode::Watching:
      evaluate_movement(t, seen);
      return;
    case Mode::Releasing:  // the clutch is off: bring the hand back to the middle of the volume
      mode_ = Mode::Returning;
      hand_.move(t, volume_.centre_L, 0.7);
      return;
    case Mode::Returning:
      engage(t, seen);
      return;
    case Mode::BackingOff:
    case Mode::Engaging:
    case Mode::Idle:
      mode_ = Mode::Idle;
      break;
  }
  switch (phase_) {
    case Phase::Reach:
      plan_reach(t, seen);
      return;
    case Phase::Confirm:
      start_close(t, "the palm is over the ball (seen)");
      return;
    case Phase::Close:
      phase_ = Phase::Lift;
      log_.add(t, "lift", "hand closed (" + num(seen.T_B_E.translation().z()) + " m), lifting");
      move_robot(t, kUp_B * plan_.lift_m, 0.5, Mode::Moving);
      return;
    case Phase::Lift:
      phase_ = Phase::Hold;
      log_.add(t, "hold", "holding the ball up");
      return;
    case Phase::Hold:
      // A ball still seen on the table after the lift was missed: open and try again.
      if (seen.target_in_view && seen.target_B.z() < initial_target_z_ + 0.02 &&
          grasp_attempts_ < plan_.max_grasp_attempts) {
        log_.add(t, "retry", "the ball is still on the table " + vec(seen.target_B));
        target_belief_ = seen.target_B;
        hand_.grasp(t, plan_.g_open, 0.8);
        goal_index_ = plan_.route_B.size();
        phase_ = Phase::Reach;
      }
      return;
    case Phase::Start:
      return;
  }
}

void Mind::plan_reach(double t, const SeenState& seen) {
  const Eigen::Vector3d palm = palm_B(seen);
  const Eigen::Vector3d r = current_goal() - palm;
  const bool at_grasp = goal_index_ > plan_.route_B.size();
  if (r.norm() < (at_grasp ? params_.grasp_tolerance_m : params_.waypoint_tolerance_m)) {
    if (at_grasp) {
      phase_ = Phase::Confirm;  // a person looks a moment longer before closing on sight alone
      busy_until_ = t + params_.visual_confirm_s;
      log_.add(t, "reached", "grasp point " + vec(current_goal()) + " (seen)");
      return;
    }
    log_.add(t, "reached", "goal " + std::to_string(goal_index_) + " " + vec(current_goal()));
    ++goal_index_;
    return;
  }
  const double step = std::min(r.norm(), params_.max_step_m);
  // Towards the ball people slow down (the target is small, Fitts' law), and more so the more cautious.
  const double approach = final_approach() ? 1.0 - 0.5 * subject_.caution : 1.0;
  move_robot(t, r.normalized() * step, speed_factor() * approach, Mode::Moving);
}

bool Mind::move_robot(double t, const Eigen::Vector3d& delta_B, double speed_factor, Mode mode) {
  const Eigen::Vector3d now_L = hand_.planned_L(t);
  const Eigen::Vector3d step_L = R_L_H0_ * R_B_E0_.transpose() * delta_B;
  // The stroke keeps its direction and ends at the volume's wall; with no room left, re-clutch.
  const double share = volume_.reach(now_L, step_L);
  if (share * step_L.norm() < 0.01) {
    hand_.set_clutch(false);
    mode_ = Mode::Releasing;
    busy_until_ = t + 0.2;
    log_.add(t, "reclutch", "hand at the edge of the tracker's volume " + vec(now_L));
    return false;
  }
  const Eigen::Vector3d end_L = now_L + share * step_L;
  const double distance = (end_L - now_L).norm();
  const double duration = std::max(0.25, 1.875 * distance / (subject_.peak_speed_m_s * speed_factor));
  hand_.move(t, end_L, duration);
  intended_B_ = R_B_E0_ * R_L_H0_.transpose() * (end_L - now_L);
  start_palm_B_ = palm_B(vision_.at(t));
  move_start_L_ = now_L;
  blocked_seen_ = false;
  mode_ = mode;
  return true;
}

void Mind::evaluate_movement(double t, const SeenState& seen) {
  mode_ = Mode::Idle;
  const double intended = intended_B_.norm();
  if (phase_ != Phase::Reach || intended < 0.015) return;
  const double progress = (palm_B(seen) - start_palm_B_).dot(intended_B_) / (intended * intended);
  if (progress >= params_.stall_progress) return;
  // Stuck in the final approach is the ball or the table under the palm: close.
  if (final_approach() && (grasp_point() - palm_B(seen)).norm() < params_.grasp_feel_m) {
    start_close(t, "the hand stopped at the ball (seen)");
    return;
  }
  ++stalls_;
  back_off(t, seen, -intended_B_.normalized(), "stuck (seen): moved " + num(progress * 100.0) + " % of the movement");
}

// Where the robot hand should be in the picture, given what the person's own hand did by the time the
// picture shows, against where it is: a robot hand that falls behind is blocked.
void Mind::watch_motion(double t, const SeenState& seen) {
  const bool watching = mode_ == Mode::Moving || mode_ == Mode::Watching;
  if (!watching || phase_ != Phase::Reach || intended_B_.norm() < 1e-6) return;
  const Eigen::Vector3d commanded_B = R_B_E0_ * R_L_H0_.transpose() * (hand_.planned_L(seen.shown_t_s) - move_start_L_);
  const double lag = (commanded_B - (palm_B(seen) - start_palm_B_)).dot(intended_B_.normalized());
  // A person who has just felt a strong buzz looks for it: half the lag is enough to tell.
  if (lag > params_.blocked_lag_m * (strong_felt_ ? 0.5 : 1.0)) {
    if (!blocked_seen_) {
      blocked_seen_ = true;
      blocked_since_ = t;
      if (strong_felt_) react_hard(t, seen);  // felt it already: now it is clear the thing does not give
    } else if (t >= blocked_since_ + subject_.visual_reaction_s) {
      ++stalls_;
      back_off(t, seen, -intended_B_.normalized(),
               "blocked (seen): the robot hand is " + num(lag * 100.0) + " cm behind the movement");
    }
  } else {
    blocked_seen_ = false;
  }
}

void Mind::on_picture(double t, const SeenState& seen) {
  watch_motion(t, seen);
  if (seen.target_in_view && (phase_ == Phase::Reach || phase_ == Phase::Confirm))
    target_belief_ += 0.3 * (seen.target_B - target_belief_);
  const bool seen_contact = seen.hand_contacts_in_view > 0;
  if (seen_contact != contact_seen_)
    log_.add(t, seen_contact ? "see_contact" : "see_clear",
             "the camera shows the robot hand " + std::string(seen_contact ? "touching" : "free"));
  contact_seen_ = seen_contact;
}

void Mind::on_touch(double t, const TouchPercept& p, const SeenState& seen) {
  const bool reaching = phase_ == Phase::Reach || phase_ == Phase::Confirm;
  if (p.site == kUpperArm) {
    const bool onset = p.felt && (!arm_felt_ || p.intensity > last_upper_ + 0.15);
    arm_felt_ = p.felt;
    last_upper_ = p.felt ? p.intensity : 0.0;
    if (onset && reaching && seen.valid) react_arm(t, p, seen);
    return;
  }
  if (!p.felt) {
    if (forearm_felt_) log_.add(t, "feel_clear", "forearm quiet");
    forearm_felt_ = strong_felt_ = false;
    return;
  }
  const bool onset = !forearm_felt_;
  forearm_felt_ = true;
  felt_push_E_ = p.push_E;
  if (!reaching || !seen.valid) return;
  if (final_approach() && (grasp_point() - palm_B(seen)).norm() < params_.grasp_feel_m) {
    start_close(t, "felt the ball on the palm (forearm " + num(p.intensity) + ")");
    return;
  }
  const bool strong = p.intensity >= params_.strong_level;
  if (strong && !strong_felt_ && blocked_seen_) {
    strong_felt_ = true;
    react_hard(t, seen);
    return;
  }
  strong_felt_ = strong_felt_ || strong;
  if (onset)
    log_.add(t, "feel_soft", "forearm " + num(p.intensity) + ", the robot hand still moves: pushing on, slower");
}

void Mind::back_off(double t, const SeenState& seen, const Eigen::Vector3d& away_B, const std::string& why) {
  hand_.hold(t);
  const double distance = params_.backoff_m * (1.0 + subject_.caution);
  Eigen::Vector3d delta = away_B * distance + kUp_B * params_.raise_m;
  log_.add(t, "back_off", why + "; backing off " + vec(delta));
  reroute(params_.reroute_raise_m);
  // Blocked on the way to the ball: over the obstacle, to above the ball, then down.
  if (final_approach()) goal_index_ = plan_.route_B.size();
  move_robot(t, delta, 1.0, Mode::BackingOff);
  (void)seen;
}

void Mind::reroute(double raise_m) { raised_m_ = std::min(params_.reroute_cap_m, raised_m_ + raise_m); }

void Mind::react_arm(double t, const TouchPercept& p, const SeenState& seen) {
  Eigen::Vector3d away = seen.T_B_E.linear() * Eigen::Vector3d(p.push_E.x(), p.push_E.y(), 0.0);
  away.z() = std::max(0.0, away.z());
  if (away.norm() > 1e-6) away.normalize();
  back_off(t, seen, away, "upper arm " + num(p.intensity) + ": the arm hit something");
}

void Mind::react_hard(double t, const SeenState& seen) {
  const Eigen::Vector3d away = seen.T_B_E.linear() * Eigen::Vector3d(felt_push_E_.x(), felt_push_E_.y(), 0.0);
  back_off(t, seen, away.norm() > 1e-6 ? away.normalized() : Eigen::Vector3d(-intended_B_.normalized()),
           "forearm strong and the robot hand stopped: a hard obstacle");
  // Turn the hand away from the obstacle about the vertical (Fig. 10b), within +-2 turns.
  const double sign = felt_push_E_.y() >= 0 ? 1.0 : -1.0;
  if (std::abs(turned_rad_ + sign * params_.turn_rad) <= 2.0 * params_.turn_rad + 1e-9) {
    turned_rad_ += sign * params_.turn_rad;
    const Eigen::Vector3d axis_H0 = R_B_E0_.transpose() * kUp_B;  // a turn in H0 is the same turn in E0
    const Eigen::Matrix3d R_L_H = R_L_H0_ * Eigen::AngleAxisd(turned_rad_, axis_H0).toRotationMatrix();
    hand_.turn(t, R_L_H, 0.6);
    log_.add(t, "turn", "hand turned to " + num(turned_rad_) + " rad about the vertical");
  }
}

void Mind::start_close(double t, const std::string& why) {
  hand_.hold(t);
  ++grasp_attempts_;
  phase_ = Phase::Close;
  mode_ = Mode::Idle;
  hand_.grasp(t, plan_.g_closed, 1.2);
  busy_until_ = t + 1.7;
  log_.add(t, "close", why);
}

}  // namespace haptel::op
