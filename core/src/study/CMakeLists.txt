# The simulated study's statistics (`haptel study report`): Shapiro–Wilk, the two-way repeated-measures
# ANOVA, and the analysis of trials.csv's records into stats.json and stats.md.
haptel_core_library(haptel_study_stats stats.cpp study_stats.cpp)
target_link_libraries(haptel_study_stats PRIVATE nlohmann_json::nlohmann_json Boost::headers)

# The simulated study's figures (Fig. 9 and Fig. 10 of the paper).
haptel_core_library(haptel_study_figures figures.cpp)
target_link_libraries(haptel_study_figures PRIVATE haptel_plot PkgConfig::PLPLOT)

# `haptel study run / merge / report`: the design, the trials as child `haptel run`s, trials.csv, and the
# results of a whole study (statistics and figures).
haptel_core_library(haptel_study study_spec.cpp trial_table.cpp study_runner.cpp fig10_trials.cpp)
target_link_libraries(haptel_study PUBLIC haptel_study_stats haptel_study_figures
  PRIVATE haptel_loop haptel_log haptel::scene nlohmann_json::nlohmann_json yaml-cpp)
