// One synthetic person: the traits that differ between participants, drawn once from documented
// population distributions. The same subject seed is the same person in every condition of a study.
#pragma once

#include <cstdint>
#include <string>

namespace haptel::op {

// A trait's distribution across healthy adults: normal(mean, sd), clipped to [lo, hi].
struct Trait {
  double mean, sd, lo, hi;
};

struct Population {
  // Simple reaction to a vibrotactile cue 150-200 ms; telling which band and motor (8 alternatives,
  // Hick-Hyman) adds to it: 150-300 ms across people.
  Trait touch_reaction_s{0.21, 0.035, 0.15, 0.30};
  // The video pipeline's delay between the robot and the screen: 100-200 ms.
  Trait visual_delay_s{0.15, 0.025, 0.10, 0.20};
  // Simple visual reaction time: 200-250 ms.
  Trait visual_reaction_s{0.22, 0.025, 0.18, 0.30};
  // Peak hand speed of one sub-movement while teleoperating among obstacles (ours: slow, careful
  // reaching, the paper's trials took 105 +- 60 s; movement speeds vary 15-30 % SD/mean between adults).
  Trait peak_speed_m_s{0.07, 0.015, 0.04, 0.12};
  // How strongly the person answers a contact: backs off further, slows more (ours, 0..1).
  Trait caution{0.5, 0.15, 0.1, 0.9};
  // Physiological tremor amplitude at 8-12 Hz, sub-millimetre.
  Trait tremor_m{0.0006, 0.0002, 0.0002, 0.0012};
  // Lowest motor intensity felt on the arm, of an eccentric-mass motor's full scale: a few to ~10 %.
  Trait detection_threshold{0.06, 0.02, 0.02, 0.12};
  // How far off the person's idea of the target's location is, from the rendering before the trial (ours).
  Trait prior_error_m{0.02, 0.008, 0.005, 0.04};
};

struct Subject {
  uint64_t seed = 0;
  double touch_reaction_s = 0, visual_delay_s = 0, visual_reaction_s = 0, peak_speed_m_s = 0, caution = 0, tremor_m = 0,
         tremor_hz = 0, detection_threshold = 0, prior_error_m = 0;
  std::string describe() const;  // one line for the decision log
};

// Deterministic in the seed alone.
Subject draw_subject(uint64_t subject_seed, const Population& population);

}  // namespace haptel::op
