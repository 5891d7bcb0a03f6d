// A trial's report as one self-contained HTML page (opens from disk, no network): the summary table,
// the timeline (trial_timeline.hpp), the end effector's path through the scene's objects with the
// contacts marked by armband (top and side view), and the wrist camera's last frame when it was on.
// The figures are inlined as SVG; with `png` they are also written as PNG files beside it.
#pragma once

#include <stdexcept>
#include <string>

namespace haptel::report {

struct ReportError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Reads dir/summary.json and dir/log.csv; writes dir/report.html, dir/timeline.svg, dir/paths.svg (and
// their .png). Returns the report's path. Throws ReportError naming the file that is missing or wrong.
std::string write_html_report(const std::string& dir, bool png);

}  // namespace haptel::report
