// `haptel haptics discrimination`: the paper's pre-experiment check (Sec. IV-B: "Each motor was made
// vibrate separately, and the subject was asked to determine from which bracelet and motor the vibration
// originated. Subjects replied correctly 92% of the times."). A random motor of a random armband
// vibrates; the subject answers; the result is the percentage correct and the confusion matrix.
//
// Answer layout (one line, Enter): the armband's letter and the motor's number, in either order, e.g.
// "f3" or "3f" = forearm motor 3, "u1" = upper-arm motor 1 (the letter is the first letter of the site
// name; with a single armband the number alone is enough). "r" replays the vibration, "q" ends early.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "haptics_tools/haptic_rig.hpp"

namespace haptel::haptics_tools {

struct Stimulus {
  std::size_t site = 0;
  uint32_t motor = 0;  // 0-based
  bool operator==(const Stimulus&) const = default;
};

// `n` stimuli: each a uniformly random armband, then a uniformly random motor of it. Same seed, same
// sequence on every platform (own integer mapping, not std::uniform_int_distribution).
std::vector<Stimulus> draw_stimuli(const std::vector<SiteRef>& sites, int n, uint64_t seed);

// The letter that names each site in answers; throws std::invalid_argument if two sites share one.
std::vector<char> site_letters(const std::vector<SiteRef>& sites);

struct ParsedAnswer {
  enum Kind { Answer, Replay, Quit, Invalid } kind = Invalid;
  Stimulus answer;
  std::string problem;  // for Invalid: what was wrong, shown to the subject
};
ParsedAnswer parse_answer(std::string_view line, const std::vector<SiteRef>& sites);

struct TrialRecord {
  int trial = 0;  // 1-based
  Stimulus presented;
  Stimulus answered;
  double response_s = 0;  // from the end of the vibration to the answer
  bool correct() const { return presented == answered; }
};

struct DiscriminationResult {
  std::vector<std::string> site_names;
  std::vector<std::string> labels;          // "forearm:1", ... one per (site, motor), site-major
  std::vector<std::vector<int>> confusion;  // [presented][answered], counts
  std::vector<TrialRecord> trials;
  double percent_correct() const;          // both armband and motor right
  double percent_armband_correct() const;  // the armband right, whatever the motor
};

// Index of (site, motor) in labels/confusion.
std::size_t cell_index(const std::vector<SiteRef>& sites, const Stimulus& s);

DiscriminationResult score(const std::vector<SiteRef>& sites, const std::vector<TrialRecord>& trials);

struct DiscriminationOptions {
  int trials = 20;
  uint64_t seed = 1;
  double intensity = 1.0;  // [0, 1]
  double on_s = 1.0;       // vibration length per stimulus
};

// Runs the session: prompts on `out`, answers from `in` (a line each). Ends after options.trials answers,
// on "q" or at end of input.
DiscriminationResult run_discrimination(HapticOutput& rig, std::istream& in, std::ostream& out,
                                        const DiscriminationOptions& options);

// The trials, one row each: trial,presented_site,presented_motor,answered_site,answered_motor,correct,response_s
void write_trials_csv(const std::string& path, const DiscriminationResult& r);
// The confusion matrix: a header row of answered labels, then one row per presented label.
void write_confusion_csv(const std::string& path, const DiscriminationResult& r);
// Human-readable summary: percentages and the confusion matrix.
void print_report(std::ostream& out, const DiscriminationResult& r);

}  // namespace haptel::haptics_tools
