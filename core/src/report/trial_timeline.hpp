// A trial over time, drawn like the paper's Fig. 6: the arm's and the hand's estimated contact loads
// against the ground truth's contact intervals, the two armbands' channels and motor values, and the
// clutch, isolation and safety state.
#pragma once

#include <string>

#include "log/log_reader.hpp"

namespace haptel::report {

// Writes dir/timeline.svg (and dir/timeline.png when `png`). The log needs the columns of log_row.hpp;
// the gt_* columns may be empty (a run without ground truth), the truth's traces are then left out.
void write_trial_timeline(const log::LogTable& log, const std::string& dir, bool png);

}  // namespace haptel::report
