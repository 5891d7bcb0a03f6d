#include "subject.hpp"

#include <algorithm>
#include <cstdio>
#include <random>

namespace haptel::op {

namespace {
double draw(std::mt19937_64& rng, const Trait& t) {
  std::normal_distribution<double> normal(t.mean, t.sd);
  return std::clamp(normal(rng), t.lo, t.hi);
}
}  // namespace

Subject draw_subject(uint64_t subject_seed, const Population& p) {
  // A fixed salt keeps the person independent of any other stream seeded with the same number.
  std::mt19937_64 rng(subject_seed * 0x9E3779B97F4A7C15ull + 0x5EED5EEDull);
  Subject s;
  s.seed = subject_seed;
  s.touch_reaction_s = draw(rng, p.touch_reaction_s);
  s.visual_delay_s = draw(rng, p.visual_delay_s);
  s.visual_reaction_s = draw(rng, p.visual_reaction_s);
  s.peak_speed_m_s = draw(rng, p.peak_speed_m_s);
  s.caution = draw(rng, p.caution);
  s.tremor_m = draw(rng, p.tremor_m);
  s.tremor_hz = std::uniform_real_distribution<double>(8.0, 12.0)(rng);
  s.detection_threshold = draw(rng, p.detection_threshold);
  s.prior_error_m = draw(rng, p.prior_error_m);
  return s;
}

std::string Subject::describe() const {
  char text[320];
  std::snprintf(text, sizeof text,
                "subject %llu: touch reaction %.3f s, visual delay %.3f s, visual reaction %.3f s, peak speed "
                "%.3f m/s, caution %.2f, tremor %.2f mm at %.1f Hz, detection threshold %.3f, prior error %.3f m",
                static_cast<unsigned long long>(seed), touch_reaction_s, visual_delay_s, visual_reaction_s,
                peak_speed_m_s, caution, tremor_m * 1e3, tremor_hz, detection_threshold, prior_error_m);
  return text;
}

}  // namespace haptel::op
