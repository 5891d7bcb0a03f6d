// trials.csv: one row per trial of a study (the column names are a public contract), and how a row is
// made from a finished trial's folder (summary.json and log.csv).
#pragma once

#include <string>
#include <vector>

#include "study/study_spec.hpp"
#include "study/trial_record.hpp"

namespace haptel::study {

// The header row of trials.csv.
const std::vector<std::string>& trial_columns();

void write_trials_csv(const std::string& path, const std::vector<TrialRecord>& trials);
// Throws StudyError naming the file and line of a malformed row.
std::vector<TrialRecord> read_trials_csv(const std::string& path);

// A record of the trial's design cell alone (no result yet).
TrialRecord planned_record(const PlannedTrial& planned);

// The record of a trial that has run in `study_dir / planned.dir`: its summary's outcome and metrics,
// and from its log the ground truth's contact onsets. Throws StudyError when the folder holds no result.
TrialRecord record_of(const std::string& study_dir, const PlannedTrial& planned);

}  // namespace haptel::study
