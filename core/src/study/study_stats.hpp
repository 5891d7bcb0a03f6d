// The simulated study's analysis as the paper did it (Sec. IV): per metric, each subject's trials in a
// condition (feedback W/N × environment soft/hard; the two targets pooled) averaged first, then a
// two-way repeated-measures ANOVA on those means, Shapiro–Wilk on each condition, mean ± SD; written as
// stats.json (for programs) and stats.md (for people, beside the paper's reported values).
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "study/stats.hpp"
#include "study/trial_record.hpp"

namespace haptel::study {

// The four conditions in the paper's order; factor A of the ANOVA is feedback (W, N), factor B the
// environment (soft, hard).
inline constexpr std::array<const char*, 4> kConditionLabels = {"SW", "SN", "HW", "HN"};

struct Exclusion {
  int subject;
  std::string reason;
};

// One condition of one metric, over the subjects that entered the metric's ANOVA.
struct CellSummary {
  std::string label;       // "SW", "SN", "HW", "HN"
  std::size_t n_subjects;  // subject means in the cell
  double mean;             // of the subject means, untransformed (a rate in [0, 1] for success)
  double sd;               // sample SD of the subject means, untransformed
  ShapiroWilk normality;   // on the values the ANOVA saw (asin(sqrt(rate)) for success)
};

struct MetricSummary {
  std::string name;           // "success", "max_tau_k_norm", "max_f_w_norm", "completion_time_s", "true_..."
  std::string title;          // for people: "success rate", "max ‖τ_k‖ (estimated)", ...
  std::string unit;           // SI: "N·m", "N", "s"; "" for the success rate
  bool arcsine = false;       // the ANOVA and Shapiro–Wilk ran on asin(sqrt(rate))
  std::size_t n_trials = 0;   // trials that entered the ANOVA (of the included subjects)
  std::vector<int> subjects;  // the subjects in the ANOVA, ascending
  std::vector<Exclusion> excluded;
  std::array<CellSummary, 4> cells;  // in kConditionLabels order
  // Over the trials themselves rather than subject means (excluded subjects' trials too): the paper's
  // completion time is given this way.
  std::size_t trials_n = 0;
  double trials_mean = 0;
  double trials_sd = 0;
  std::optional<RmAnova2> anova;  // a = feedback, b = environment; empty when it could not be run
  std::string anova_note;         // why there is no ANOVA
};

struct StudyStats {
  std::size_t n_trials = 0;
  std::size_t n_subjects = 0;
  std::vector<MetricSummary> metrics;  // success, max_tau_k_norm, max_f_w_norm, completion_time_s, then the
                                       // true-force twins when any trial knows them
  double success_rate_W = 0;           // mean over the success metric's subjects and both environments
  double success_rate_N = 0;
  std::optional<double> success_change_percent;  // (W - N) / N × 100; empty when N's rate is 0
};

// Throws std::invalid_argument for a record whose feedback is not W/N or environment not soft/hard.
StudyStats analyse_study(const std::vector<TrialRecord>& records);

// The metric called `name`, or nullptr.
const MetricSummary* find_metric(const StudyStats& stats, const std::string& name);

// stats.json's text: one object per metric (cells, effects, exclusions, the paper's values).
std::string stats_json(const StudyStats& stats);

// stats.md's text: per metric the table of cells and the table of effects beside the paper's values.
std::string render_markdown(const StudyStats& stats);

// Writes <folder>/stats.json and <folder>/stats.md, creating the folder; throws std::runtime_error
// when a file cannot be written.
void write_stats(const std::filesystem::path& folder, const StudyStats& stats);

}  // namespace haptel::study
