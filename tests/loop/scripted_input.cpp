// Loop-test input fixture: a hand that holds still, then (while the clutch is engaged between
// clutch_on_s and clutch_off_s) moves at a constant velocity in its own frame H. Tracking can drop out
// for a window. Deterministic in the runtime's time.
#include <algorithm>
#include <cmath>

#include "haptel/sdk/plugin.hpp"

namespace {
constexpr haptel_param_spec kParams[] = {
    {"clutch_on_s", HAPTEL_PARAM_NUMBER, "s", "0.1", "clutch engages"},
    {"clutch_off_s", HAPTEL_PARAM_NUMBER, "s", "1e9", "clutch releases"},
    {"velocity_H", HAPTEL_PARAM_NUMBER_LIST, "m/s", "0.05,0,0", "hand velocity while clutched, in H"},
    {"tracking_lost_from_s", HAPTEL_PARAM_NUMBER, "s", "-1", "tracking invalid from (-1: never)"},
    {"tracking_lost_to_s", HAPTEL_PARAM_NUMBER, "s", "-1", "tracking invalid until"},
    {"g_h", HAPTEL_PARAM_NUMBER, "rad", "0", "grasp angle"},
};

class ScriptedInput final : public haptel::sdk::InputDevice {
 public:
  ScriptedInput(const haptel::sdk::Host&, const haptel::sdk::Params& p)
      : on_(p.number("clutch_on_s")),
        off_(p.number("clutch_off_s")),
        v_(p.numbers("velocity_H")),
        lost_from_(p.number("tracking_lost_from_s")),
        lost_to_(p.number("tracking_lost_to_s")),
        g_h_(p.number("g_h")) {
    if (v_.size() != 3) throw haptel::sdk::ConfigError("velocity_H: expected 3 numbers");
  }
  static std::span<const haptel_param_spec> params() { return kParams; }
  haptel_status start() override { return HAPTEL_OK; }
  void stop() noexcept override {}
  haptel_status sample(int64_t t_ns, haptel_hand_sample& out) override {
    const double t = static_cast<double>(t_ns) * 1e-9;
    const double moving = std::clamp(std::min(t, off_) - on_, 0.0, 1e9);
    for (int i = 0; i < 16; ++i) out.T_L_H[i] = (i % 5 == 0) ? 1.0 : 0.0;
    // H is L's identity rotation here, so motion along H equals motion along L.
    out.T_L_H[12] = 0.0 + v_[0] * moving;
    out.T_L_H[13] = 0.2 + v_[1] * moving;
    out.T_L_H[14] = 0.0 + v_[2] * moving;
    out.t_ns = t_ns;
    out.g_h = g_h_;
    out.clutch = t >= on_ && t < off_;
    out.tracking_valid = !(t >= lost_from_ && t < lost_to_);
    return HAPTEL_OK;
  }

 private:
  double on_, off_;
  std::vector<double> v_;
  double lost_from_, lost_to_, g_h_;
};
}  // namespace

HAPTEL_EXPORT_INPUT(ScriptedInput, "scripted_input", "1.0.0")
