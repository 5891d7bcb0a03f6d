// Fig. 10's material from a study folder: a representative soft and hard trial with feedback (a
// successful one whose hand touched something, of median completion time; else any with feedback),
// its hand path and armband contacts from log.csv, and the obstacles of its scene file.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "study/figures.hpp"
#include "study/trial_record.hpp"

namespace haptel::study {

// Index into `trials` of the representative trial of an environment, or -1 if it has none.
int representative_trial(const std::vector<TrialRecord>& trials, const std::string& environment);
// The path (E_x, E_y, E_z) and the contacts (where fa_on / ua_on were on) of a trial's log.csv.
Fig10Trial fig10_trial_from_log(const std::string& log_path, const std::string& title);
// The scene's objects but the table and the target (the scene file the trial's summary.json names).
std::vector<FigObstacle> obstacles_of_scene(const std::string& scene_path);
// The scene file of a finished trial, as its summary.json records the effective config ("" for none).
std::string scene_of_trial(const std::filesystem::path& trial_dir);
// Writes fig10.svg/png of a study folder; draws an empty panel for an environment without trials.
void write_fig10_of_study(const std::string& dir, const std::vector<TrialRecord>& trials);

}  // namespace haptel::study
