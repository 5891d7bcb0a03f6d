# A trial's report: the timeline figure and the self-contained HTML page (`haptel report DIR --html`).
haptel_core_library(haptel_report trial_timeline.cpp html_report.cpp)
target_link_libraries(haptel_report PUBLIC haptel_log PRIVATE haptel_plot haptel_study PkgConfig::PLPLOT
  nlohmann_json::nlohmann_json)
