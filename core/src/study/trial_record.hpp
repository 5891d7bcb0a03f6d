// One trial of a simulated study, as trials.csv holds it: the design cell it belongs to and what the
// trial's summary.json and log.csv say about it. The statistics and the figures read only these.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace haptel::study {

struct TrialRecord {
  int subject = 0;                  // 1-based subject number
  int order = 0;                    // position of the trial in the subject's randomised sequence, 1-based
  std::string feedback;             // "W" (the armband frames reach the operator) or "N" (they do not)
  std::string environment;          // "soft" or "hard"
  std::string target;               // "A" or "B"
  int repetition = 0;               // 1-based
  uint64_t seed = 0;                // the trial's run.seed
  std::string outcome;              // summary.json outcome: success, protective_stop, timeout, fault, ...
  bool success = false;             // the paper's rule: the ball grasped and lifted
  std::string stop_cause;           // the protective stop's detail ("" when none)
  double completion_time_s = -1;    // successful trials only; -1 otherwise
  double max_tau_k_norm = 0;        // N·m, from the estimates (Fig. 9b)
  double max_f_w_norm = 0;          // N, from the estimates (Fig. 9c)
  double true_max_tau_k_norm = -1;  // N·m, from the simulation's true contact forces; -1 unknown
  double true_max_f_w_norm = -1;    // N; -1 unknown
  int gt_arm_contacts = 0;          // ground truth: onsets of an arm-link contact (gt_arm 0 -> 1)
  int gt_hand_contacts = 0;         // ground truth: onsets of a hand/wrist contact (gt_hand 0 -> 1)
  std::string dir;                  // the trial's folder, relative to the study folder
};

// The paper's condition label of a record: S/H for the environment then W/N for feedback ("SW", "HN").
inline std::string condition_label(const TrialRecord& r) {
  return std::string(r.environment == "soft" ? "S" : "H") + r.feedback;
}

}  // namespace haptel::study
