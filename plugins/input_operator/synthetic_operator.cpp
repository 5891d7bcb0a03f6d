// INPUT plug-in "synthetic_operator": a simulated study participant. It is the hand the tracker sees
// and the person who wears the armbands and watches the screen: it feels the frames the runtime sends
// (feel), sees what the screen shows (see), and moves its hand, clutch and fingers (sample). What it
// perceives is limited as a person's is (touch.hpp, vision.hpp); how it behaves is mind.hpp; who it is
// comes from subject_seed (subject.hpp). It links nothing but the SDK: it cannot reach the ground truth,
// the log or the estimator. See README.md.
#include <haptel/sdk/plugin.hpp>
#include <haptel/sdk/types.hpp>
#include <memory>
#include <sstream>

#include "decision_log.hpp"
#include "hand_motion.hpp"
#include "mind.hpp"
#include "subject.hpp"
#include "touch.hpp"
#include "vision.hpp"

namespace {

using haptel::sdk::ConfigError;
namespace op = haptel::op;

constexpr haptel_param_spec kParams[] = {
    {"subject_seed", HAPTEL_PARAM_INT, "", "1",
     "draws the person (subject.hpp): the same seed is the same person in every condition"},
    // The population each person is drawn from: mean, SD, lowest, highest of a clipped normal.
    {"population_touch_reaction_s", HAPTEL_PARAM_NUMBER_LIST, "s", "0.21,0.035,0.15,0.30",
     "reaction to a vibrotactile cue: simple RT 150-200 ms, longer when naming 1 of 8 motors (Hick-Hyman)"},
    {"population_visual_delay_s", HAPTEL_PARAM_NUMBER_LIST, "s", "0.15,0.025,0.10,0.20",
     "camera-to-screen latency of a video pipeline: 100-200 ms"},
    {"population_visual_reaction_s", HAPTEL_PARAM_NUMBER_LIST, "s", "0.22,0.025,0.18,0.30",
     "simple visual reaction time: 200-250 ms"},
    {"population_peak_speed_m_s", HAPTEL_PARAM_NUMBER_LIST, "m/s", "0.07,0.015,0.04,0.12",
     "peak hand speed of a sub-movement among obstacles (ours: careful; the paper's trials took 105 +- 60 s; 15-30 % "
     "spread)"},
    {"population_caution", HAPTEL_PARAM_NUMBER_LIST, "", "0.5,0.15,0.1,0.9",
     "how far a contact makes the person back off and slow (ours)"},
    {"population_tremor_m", HAPTEL_PARAM_NUMBER_LIST, "m", "0.0006,0.0002,0.0002,0.0012",
     "physiological tremor amplitude, 8-12 Hz: sub-millimetre"},
    {"population_detection_threshold", HAPTEL_PARAM_NUMBER_LIST, "", "0.06,0.02,0.02,0.12",
     "lowest motor intensity felt on the arm, of full scale: a few to ~10 % for eccentric-mass motors"},
    {"population_prior_error_m", HAPTEL_PARAM_NUMBER_LIST, "m", "0.02,0.008,0.005,0.04",
     "how far off the person's idea of the target's location is from the rendering (ours)"},
    {"route_B", HAPTEL_PARAM_STRING, "m", "",
     "the route past the obstacles the participant had in mind before the trial: palm waypoints x,y,z;x,y,z in B "
     "(ours, per scene)"},
    {"target_guess_B", HAPTEL_PARAM_STRING, "m", "",
     "where the participant believes the ball is, x,y,z in B; empty: the rendering's (paper Fig. 8b), with the "
     "subject's prior error"},
    {"grasp_offset_B", HAPTEL_PARAM_NUMBER_LIST, "m", "0,0,0",
     "where the grasp centre goes relative to the believed ball (ours)"},
    {"approach_height_m", HAPTEL_PARAM_NUMBER, "m", "0",
     "pre-grasp point above the grasp point; 0: the last leg of the route goes straight to the ball, pushing what is "
     "in the way (ours)"},
    {"lift_m", HAPTEL_PARAM_NUMBER, "m", "0.15",
     "how far the ball is lifted (paper: lifted from the table; success needs 5 cm)"},
    {"g_open_rad", HAPTEL_PARAM_NUMBER, "rad", "0.1", "grasp angle of the open hand, Eq. 1"},
    {"g_closed_rad", HAPTEL_PARAM_NUMBER, "rad", "2.513", "grasp angle of the closed hand, Eq. 1 (0.8 pi)"},
    {"grasp_centre_E", HAPTEL_PARAM_NUMBER_LIST, "m", "0.06,0,0.14",
     "where the ball sits in the closing SoftHand, in E: the point the person steers onto the ball (ours: the default "
     "trial's successful grasp)"},
    {"start_L", HAPTEL_PARAM_NUMBER_LIST, "m", "0,0,0.25",
     "the hand's start above the tracker, L (ours: low in its comfortable volume)"},
    {"leap_centre_L", HAPTEL_PARAM_NUMBER_LIST, "m", "0,0,0.30",
     "centre of the tracker's comfortable volume (Leap: 0.2-0.5 m above the device)"},
    {"leap_half_size_m", HAPTEL_PARAM_NUMBER, "m", "0.15",
     "half the side of that volume (~0.3 m box): strokes end at its wall, then re-clutch"},
    {"discrimination", HAPTEL_PARAM_NUMBER, "", "0.92",
     "share of felt motors named right (paper Sec. IV-B: 92 %); the rest spread evenly"},
    {"confusion", HAPTEL_PARAM_NUMBER_LIST, "", "",
     "8x8 confusion matrix, row-major (rows: motor that vibrated, forearm 1-4 then upper arm 1-4; columns: motor "
     "named), e.g. from `haptel haptics discrimination`; overrides discrimination"},
    {"motor_directions_E", HAPTEL_PARAM_STRING, "", "+x,-x,+y,-y",
     "the direction of E each motor stands for as worn (haptic_map's *_motors)"},
    {"vision_noise_m", HAPTEL_PARAM_NUMBER, "m", "0.005", "error of positions read off the screen (ours: a few mm)"},
    {"camera_rate_hz", HAPTEL_PARAM_NUMBER, "Hz", "30", "the wrist camera's frame rate (ours: a USB camera's 30 Hz)"},
    {"camera_fov_deg", HAPTEL_PARAM_NUMBER, "deg", "70",
     "the camera's field of view (backends/bullet wrist camera: 70)"},
    {"camera_E", HAPTEL_PARAM_NUMBER_LIST, "m", "-0.06,0,-0.06",
     "the camera's position in E; it looks along +z_E, the hand in front (paper Fig. 8a: behind the hand)"},
    {"camera_pitch_deg", HAPTEL_PARAM_NUMBER, "deg", "35",
     "the camera looks this far down from the tool axis, towards the palm side (backends/bullet wrist camera: 36)"},
    {"grasp_feel_m", HAPTEL_PARAM_NUMBER, "m", "0.03",
     "a forearm contact felt this near the believed ball is the ball: close (ours)"},
    {"max_step_m", HAPTEL_PARAM_NUMBER, "m", "0.08", "longest sub-movement of the robot hand (ours)"},
    {"strong_level", HAPTEL_PARAM_NUMBER, "", "0.45",
     "forearm intensity felt as strong: with the robot hand seen stopped, a hard obstacle (ours)"},
    {"blocked_lag_m", HAPTEL_PARAM_NUMBER, "m", "0.02",
     "the robot hand seen this far behind the hand's movement is blocked (ours)"},
    {"visual_confirm_s", HAPTEL_PARAM_NUMBER, "s", "0.6", "dwell before closing the hand on sight alone (ours)"},
};

Eigen::Vector3d vec3(const haptel::sdk::Params& p, const char* key) {
  const auto v = p.numbers(key);
  if (v.size() != 3) throw ConfigError(std::string(key) + ": expected x,y,z, got '" + p.string(key) + "'");
  return {v[0], v[1], v[2]};
}

op::Trait trait(const haptel::sdk::Params& p, const char* key) {
  const auto v = p.numbers(key);
  if (v.size() != 4 || !(v[1] >= 0) || !(v[2] <= v[0] && v[0] <= v[3]))
    throw ConfigError(std::string(key) +
                      ": expected mean,sd,lowest,highest with sd >= 0 and lowest <= mean <= highest, got '" +
                      p.string(key) + "'");
  return {v[0], v[1], v[2], v[3]};
}

op::Population population(const haptel::sdk::Params& p) {
  op::Population pop;
  pop.touch_reaction_s = trait(p, "population_touch_reaction_s");
  pop.visual_delay_s = trait(p, "population_visual_delay_s");
  pop.visual_reaction_s = trait(p, "population_visual_reaction_s");
  pop.peak_speed_m_s = trait(p, "population_peak_speed_m_s");
  pop.caution = trait(p, "population_caution");
  pop.tremor_m = trait(p, "population_tremor_m");
  pop.detection_threshold = trait(p, "population_detection_threshold");
  pop.prior_error_m = trait(p, "population_prior_error_m");
  if (!(pop.peak_speed_m_s.lo > 0)) throw ConfigError("population_peak_speed_m_s: the lowest speed must be above 0");
  return pop;
}

std::vector<Eigen::Vector3d> points(const std::string& key, const std::string& text) {
  std::vector<Eigen::Vector3d> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ';')) {
    if (item.find_first_not_of(" \t") == std::string::npos) continue;
    double x, y, z;
    char tail = 0;
    if (std::sscanf(item.c_str(), " %lf , %lf , %lf %c", &x, &y, &z, &tail) != 3)
      throw ConfigError(key + ": expected x,y,z;x,y,z;... in metres, got '" + item + "'");
    out.emplace_back(x, y, z);
  }
  return out;
}

std::array<Eigen::Vector2d, 4> motor_directions(const std::string& text) {
  std::array<Eigen::Vector2d, 4> out;
  std::stringstream ss(text);
  std::string item;
  for (auto& d : out) {
    if (!std::getline(ss, item, ',') || item.size() != 2 || (item[0] != '+' && item[0] != '-') ||
        (item[1] != 'x' && item[1] != 'y'))
      throw ConfigError("motor_directions_E: expected four of +x,-x,+y,-y, got '" + text + "'");
    const double s = item[0] == '+' ? 1.0 : -1.0;
    d = item[1] == 'x' ? Eigen::Vector2d(s, 0.0) : Eigen::Vector2d(0.0, s);
  }
  return out;
}

op::Confusion confusion_from(const haptel::sdk::Params& p) {
  if (p.string("confusion").empty()) {
    const double correct = p.number("discrimination");
    if (!(correct > 0.0 && correct <= 1.0)) throw ConfigError("discrimination: expected a share in (0, 1]");
    return op::paper_confusion(correct);
  }
  const auto v = p.numbers("confusion");
  if (v.size() != 64)
    throw ConfigError("confusion: expected 64 numbers (8x8, row-major), got " + std::to_string(v.size()));
  op::Confusion c{};
  for (std::size_t i = 0; i < 64; ++i) {
    if (!(v[i] >= 0.0)) throw ConfigError("confusion: entries must be >= 0");
    c[i / 8][i % 8] = v[i];
  }
  return c;
}

class SyntheticOperator final : public haptel::sdk::InputDevice {
 public:
  SyntheticOperator(const haptel::sdk::Host& host, const haptel::sdk::Params& p)
      : host_(host), subject_(op::draw_subject(static_cast<uint64_t>(p.integer("subject_seed")), population(p))) {
    op::TaskPlan plan;
    plan.route_B = points("route_B", p.string("route_B"));
    if (!p.string("target_guess_B").empty()) {
      const auto guess = points("target_guess_B", p.string("target_guess_B"));
      if (guess.size() != 1) throw ConfigError("target_guess_B: expected one point x,y,z");
      plan.have_target_guess = true;
      plan.target_guess_B = guess[0];
    }
    plan.grasp_offset_B = vec3(p, "grasp_offset_B");
    plan.approach_height_m = p.number("approach_height_m");
    plan.lift_m = p.number("lift_m");
    plan.g_open = p.number("g_open_rad");
    plan.g_closed = p.number("g_closed_rad");
    op::MindParams mind;
    mind.max_step_m = p.number("max_step_m");
    mind.strong_level = p.number("strong_level");
    mind.blocked_lag_m = p.number("blocked_lag_m");
    mind.visual_confirm_s = p.number("visual_confirm_s");
    mind.grasp_feel_m = p.number("grasp_feel_m");
    if (!(mind.max_step_m > 0.005)) throw ConfigError("max_step_m: expected more than 5 mm");
    volume_.centre_L = vec3(p, "leap_centre_L");
    volume_.half_size_m = p.number("leap_half_size_m");
    const Eigen::Vector3d start_L = vec3(p, "start_L");
    if (!volume_.contains(start_L))
      throw ConfigError("start_L: outside the tracker's volume (leap_centre_L +- leap_half_size_m)");
    op::CameraModel camera;
    camera.T_E_C.translation() = vec3(p, "camera_E");
    camera.T_E_C.linear() =
        Eigen::AngleAxisd(p.number("camera_pitch_deg") * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
    camera.fov_deg = p.number("camera_fov_deg");
    camera.rate_hz = p.number("camera_rate_hz");
    camera.palm_E = vec3(p, "grasp_centre_E");
    if (!(camera.rate_hz > 0 && camera.fov_deg > 0 && camera.fov_deg < 180))
      throw ConfigError("camera_rate_hz / camera_fov_deg: expected a positive rate and a field of view in (0, 180)");
    // Palm down, fingers forward (the tracker's y): the pose a participant starts in.
    Eigen::Matrix3d R_L_H;
    R_L_H.col(0) = Eigen::Vector3d(1, 0, 0);
    R_L_H.col(1) = Eigen::Vector3d(0, 0, -1);
    R_L_H.col(2) = Eigen::Vector3d(0, 1, 0);
    // The trial's own randomness (what is felt and seen) differs per trial; the person does not.
    const uint64_t trial_seed = host.seed() * 0xD1B54A32D192ED03ull ^ subject_.seed;
    hand_ = std::make_unique<op::HandMotion>(start_L, R_L_H, plan.g_open, subject_.tremor_m, subject_.tremor_hz);
    vision_ = std::make_unique<op::Vision>(camera, subject_.visual_delay_s, p.number("vision_noise_m"), trial_seed + 1);
    touch_ = std::make_unique<op::Touch>(subject_.detection_threshold, subject_.touch_reaction_s, confusion_from(p),
                                         motor_directions(p.string("motor_directions_E")), trial_seed + 2);
    mind_ = std::make_unique<op::Mind>(subject_, plan, mind, volume_, camera.palm_E, *hand_, *vision_, *touch_, log_);
    log_.add(0.0, "subject", subject_.describe());
  }

  static std::span<const haptel_param_spec> params() { return kParams; }

  haptel_status start() override { return HAPTEL_OK; }

  void stop() noexcept override {
    if (written_ || host_.out_dir().empty()) return;
    written_ = true;
    std::string why;
    if (!log_.write(host_.out_dir() + "/operator.csv", why)) host_.warn("decision log: " + why);
  }

  haptel_status sample(int64_t t_ns, haptel_hand_sample& out) override {
    const double t = static_cast<double>(t_ns) * 1e-9;
    mind_->step(t);
    Eigen::Isometry3d T_L_H = Eigen::Isometry3d::Identity();
    T_L_H.linear() = hand_->R_L_H(t);
    T_L_H.translation() = hand_->tracked_L(t);
    haptel::sdk::from_isometry(T_L_H, out.T_L_H);
    out.t_ns = t_ns;
    out.g_h = hand_->g_h(t);
    out.tracking_valid = volume_.contains(T_L_H.translation(), -0.05) ? 1 : 0;
    out.clutch = hand_->clutch() ? 1 : 0;
    return HAPTEL_OK;
  }

  void feel(const haptel_haptic_frame& frame) override { touch_->feel(frame); }
  void see(const haptel_operator_view& view) override { vision_->see(view); }

 private:
  haptel::sdk::Host host_;
  op::Subject subject_;
  op::LeapVolume volume_;
  op::DecisionLog log_;
  std::unique_ptr<op::HandMotion> hand_;
  std::unique_ptr<op::Vision> vision_;
  std::unique_ptr<op::Touch> touch_;
  std::unique_ptr<op::Mind> mind_;
  bool written_ = false;
};

}  // namespace

HAPTEL_EXPORT_INPUT(SyntheticOperator, "synthetic_operator", "0.1.0")
