// `haptel study run / merge`: runs every trial of a study as an ordinary `haptel run` (a child process
// of this executable, its own folder with log.csv and summary.json, so any trial can be replayed and
// inspected), --jobs of them at once; collects trials.csv; and, for a whole study, writes the
// statistics and the figures. A shard runs every N-th trial; merging the shards gives exactly the files
// of the single run.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "study/study_spec.hpp"
#include "study/trial_record.hpp"

namespace haptel::study {

struct RunStudyOptions {
  std::string out_dir;
  int jobs = 1;
  int shard_k = 1, shard_n = 1;         // this shard of N (1-based)
  std::vector<std::string> trial_sets;  // --set for every trial's `haptel run`
  bool progress = false;                // a progress bar on stderr
};

// Runs the study; returns the number of trials that ended in a fault (their rows say so).
int run_study(const StudySpec& spec, const RunStudyOptions& options, std::ostream& out);

// Merges shard folders into `out_dir` (trial folders are hard-linked, not copied).
void merge_studies(const std::vector<std::string>& dirs, const std::string& out_dir, std::ostream& out);

// stats.json, stats.md, fig9.*, fig10.* of a complete study folder.
void write_study_results(const std::string& dir, const std::vector<TrialRecord>& trials);

}  // namespace haptel::study
