// A simulated study (STUDY.yaml, e.g. assets/studies/paper.yaml): the trial config every trial starts
// from, the factors and their levels, how many subjects and repetitions, and what each level changes in
// the trial config. `expand_design` turns it into the list of trials, in each subject's randomised order.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace haptel::study {

struct StudyError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct StudySpec {
  std::string file;  // as given
  std::string name, description;
  std::string trial_config;  // resolved path of the base trial config
  int subjects = 12;
  int repetitions = 2;
  uint64_t seed = 1;
  double duration_s = 90;
  std::vector<std::string> feedback{"W", "N"};
  std::vector<std::string> environments{"soft", "hard"};
  std::vector<std::string> targets{"A", "B"};
  std::map<std::string, std::map<std::string, std::string>> scenes;  // environment -> target -> scene file
  std::map<std::string, std::vector<std::string>> target_sets;       // target -> key=value overrides
  std::vector<std::string> sets;                                     // overrides of every trial
};

struct PlannedTrial {
  int index = 0;  // position in the whole study (subject-major, then order): what --shard splits
  int subject = 0, order = 0, repetition = 0;
  std::string feedback, environment, target;
  uint64_t seed = 0;
  std::string dir;                     // relative to the study folder
  std::vector<std::string> overrides;  // --set key=value for `haptel run`
};

// Reads and checks STUDY.yaml; errors name the file, the line and the key.
StudySpec load_study(const std::string& path, const std::string& asset_dir);
// Applies --set-style overrides ("subjects=4", "repetitions=1", "seed=3", "duration_s=60").
void override_study(StudySpec& spec, const std::vector<std::string>& sets);
// Every trial of the design, each subject's conditions x repetitions shuffled by a seeded generator.
std::vector<PlannedTrial> expand_design(const StudySpec& spec, const std::vector<std::string>& extra_sets);
// A text that changes with anything that changes the trials: shards of different designs never merge.
std::string design_fingerprint(const StudySpec& spec, const std::vector<std::string>& extra_sets);

}  // namespace haptel::study
