#include "playback_clock.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace haptel::recorded {
namespace {
std::string fmt(double v) {
  std::ostringstream os;
  os.precision(9);
  os << v;
  return os.str();
}
}  // namespace

PlaybackClock::PlaybackClock(double rec_begin_s, double rec_end_s, const PlaybackOptions& options)
    : begin_s_(rec_begin_s + options.start_offset_s), end_s_(rec_end_s), opt_(options) {
  if (!(opt_.speed > 0.0) || !std::isfinite(opt_.speed))
    throw std::invalid_argument("speed: expected a number > 0, got " + fmt(opt_.speed));
  if (!(opt_.soft_start_s >= 0.0) || !std::isfinite(opt_.soft_start_s))
    throw std::invalid_argument("soft_start_s: expected a number >= 0, got " + fmt(opt_.soft_start_s));
  if (!(opt_.start_offset_s >= 0.0))
    throw std::invalid_argument("start_offset_s: expected a number >= 0, got " + fmt(opt_.start_offset_s));
  if (begin_s_ > end_s_)
    throw std::invalid_argument("start_offset_s: " + fmt(opt_.start_offset_s) +
                                " s is past the end of the recording (" + fmt(rec_end_s - rec_begin_s) + " s long)");
  const double span = end_s_ - begin_s_;  // recording seconds to play
  const double T = opt_.soft_start_s, v = opt_.speed;
  double play_s;  // runtime seconds from the end of the hold to the end of the recording
  if (T == 0.0)
    play_s = span / v;
  else if (span >= v * T / 2.0)
    play_s = span / v + T / 2.0;
  else
    play_s = std::sqrt(2.0 * T * span / v);  // the recording ends while still easing in
  pass_s_ = T + play_s;
}

PlaybackPoint PlaybackClock::at(double elapsed_s) const {
  double e = elapsed_s > 0.0 ? elapsed_s : 0.0;
  if (opt_.loop && pass_s_ > 0.0) e = std::fmod(e, pass_s_);
  const double T = opt_.soft_start_s, v = opt_.speed;
  if (e < T) return {begin_s_, true};
  const double u = e - T;
  double r = (T > 0.0 && u < T) ? v * u * u / (2.0 * T) : v * (u - T / 2.0);
  const double t = begin_s_ + r;
  return {t < end_s_ ? t : end_s_, false};
}

}  // namespace haptel::recorded
