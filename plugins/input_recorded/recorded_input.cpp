// INPUT plug-in "recorded_poses": plays a recording of the operator's hand at the runtime's clock, so
// --fast runs are deterministic (same file, same options, same samples). See README.md.
//
// The whole file is loaded and checked in the constructor: a bad file makes create() fail with the
// file, line and column, and nothing half-loads. sample() only interpolates (no allocation, no I/O).
#include <cstdio>
#include <filesystem>
#include <haptel/sdk/plugin.hpp>
#include <haptel/sdk/types.hpp>
#include <optional>

#include "playback_clock.hpp"
#include "recording.hpp"
#include "recording_sampler.hpp"

namespace {

using haptel::sdk::ConfigError;
namespace rec = haptel::recorded;
namespace leap = haptel::leap;
namespace fs = std::filesystem;

constexpr haptel_param_spec kParams[] = {
    {"file", HAPTEL_PARAM_STRING, "", nullptr,
     "recording to play: absolute, or relative to the config's folder, the asset folder, the working "
     "directory (e.g. recordings/reach_clutch.csv)"},
    {"format", HAPTEL_PARAM_STRING, "", "auto", "auto (by extension), csv or leap_jsonl"},
    {"start_offset_s", HAPTEL_PARAM_NUMBER, "s", "0", "skip this much of the recording"},
    {"speed", HAPTEL_PARAM_NUMBER, "", "1", "recording seconds per runtime second (> 0)"},
    {"loop", HAPTEL_PARAM_BOOL, "", "false", "start again after the end (else hold the last sample)"},
    {"soft_start_s", HAPTEL_PARAM_NUMBER, "s", "0",
     "hold (clutch released) then ease in over this long before each pass; make it several control periods"},
    {"clutch_source", HAPTEL_PARAM_STRING, "", "auto",
     "auto (csv: column, leap_jsonl: always), column, pinch (Leap frames) or always (engaged while tracked)"},
    {"quaternion_tolerance", HAPTEL_PARAM_NUMBER, "", "1e-3", "CSV quaternions with |norm - 1| above this are refused"},
    {"hand", HAPTEL_PARAM_STRING, "", "right", "Leap frames: right, left or first"},
    {"min_confidence", HAPTEL_PARAM_NUMBER, "", "0.2", "Leap frames: hands below this confidence are untracked"},
    {"pinch_threshold", HAPTEL_PARAM_NUMBER, "", "0.8", "Leap frames: clutch_source pinch engages above this"},
};

double number_in(const haptel::sdk::Params& p, const char* key, double lo, double hi) {
  const double v = p.number(key);
  if (!(v >= lo && v <= hi))
    throw ConfigError(std::string(key) + ": expected a number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                      "], got " + p.string(key));
  return v;
}

class RecordedInput final : public haptel::sdk::InputDevice {
 public:
  RecordedInput(const haptel::sdk::Host& host, const haptel::sdk::Params& p) : host_(host) {
    const std::string path = host.find_file("file", p.string("file"));
    rec::RecordingFormat format;
    try {
      format = rec::parse_format(p.string("format"), path);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(std::string("format: ") + e.what());
    }
    rec::LoadOptions load;
    load.quaternion_tolerance = number_in(p, "quaternion_tolerance", 0.0, 0.5);
    load.leap.min_confidence = number_in(p, "min_confidence", 0.0, 1.0);
    load.leap.pinch_threshold = number_in(p, "pinch_threshold", 0.0, 1.0);
    try {
      load.leap.hand = leap::parse_hand_choice(p.string("hand"));
    } catch (const std::invalid_argument& e) {
      throw ConfigError(std::string("hand: ") + e.what());
    }
    const std::string clutch = p.string("clutch_source");
    if (clutch == "auto")
      load.clutch = format == rec::RecordingFormat::Csv ? rec::ClutchFrom::Column : rec::ClutchFrom::Always;
    else if (clutch == "column")
      load.clutch = rec::ClutchFrom::Column;
    else if (clutch == "pinch")
      load.clutch = rec::ClutchFrom::Pinch;
    else if (clutch == "always")
      load.clutch = rec::ClutchFrom::Always;
    else
      throw ConfigError("clutch_source: expected auto, column, pinch or always, got '" + clutch + "'");

    try {
      recording_ = rec::load_recording(path, format, load);
    } catch (const rec::RecordingError& e) {
      throw ConfigError(e.what());
    }

    rec::PlaybackOptions play;
    play.start_offset_s = p.number("start_offset_s");
    play.speed = p.number("speed");
    play.loop = p.boolean("loop");
    play.soft_start_s = p.number("soft_start_s");
    try {
      clock_.emplace(recording_.samples.front().t_s, recording_.samples.back().t_s, play);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(e.what());
    }
    // Looping without a hold would jump back to the first pose with the clutch engaged on both sides
    // of the wrap, and Eq. 5 would carry that jump to the robot.
    if (play.loop && play.soft_start_s == 0.0) {
      const bool clutched_at_start =
          rec::sample_recording(recording_.samples, recording_.samples.front().t_s + play.start_offset_s).clutch;
      if (clutched_at_start && recording_.samples.back().clutch)
        throw ConfigError("loop: '" + path +
                          "' is clutched at both its start and its end, so each wrap would jump "
                          "the robot; set soft_start_s > 0 (a released hold before every pass) or release the clutch "
                          "at the end of the recording");
    }
    char length[32];
    std::snprintf(length, sizeof length, "%.3f", recording_.samples.back().t_s - recording_.samples.front().t_s);
    host_.info("playing " + path + ": " + std::to_string(recording_.samples.size()) + " samples, " + length + " s" +
               (play.loop ? ", looped" : ""));
  }

  static std::span<const haptel_param_spec> params() { return kParams; }

  haptel_status start() override {
    started_ = true;
    origin_ns_.reset();  // playback time 0 is the first sample() after start()
    return HAPTEL_OK;
  }

  void stop() noexcept override { started_ = false; }

  haptel_status sample(int64_t t_ns, haptel_hand_sample& out) override {
    if (!started_) return fail(HAPTEL_E_STATE, "sample() called before start()");
    if (!origin_ns_) origin_ns_ = t_ns;
    const double elapsed_s = static_cast<double>(t_ns - *origin_ns_) * 1e-9;
    const rec::PlaybackPoint at = clock_->at(elapsed_s);
    const rec::RecordedSample s = rec::sample_recording(recording_.samples, at.t_rec_s);
    Eigen::Isometry3d T_L_H = Eigen::Isometry3d::Identity();
    T_L_H.linear() = s.q_L_H.toRotationMatrix();
    T_L_H.translation() = s.p_L_m;
    out.t_ns = t_ns;
    haptel::sdk::from_isometry(T_L_H, out.T_L_H);
    out.g_h = s.g_h;
    out.tracking_valid = s.tracking ? 1 : 0;
    out.clutch = s.tracking && s.clutch && !at.holding ? 1 : 0;
    return HAPTEL_OK;
  }

 private:
  haptel::sdk::Host host_;
  rec::Recording recording_;
  std::optional<rec::PlaybackClock> clock_;
  bool started_ = false;
  std::optional<int64_t> origin_ns_;
};

}  // namespace

HAPTEL_EXPORT_INPUT(RecordedInput, "recorded_poses", "1.0.0")
