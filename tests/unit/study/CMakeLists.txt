# The study's statistics (core/src/study): Shapiro–Wilk against R's shapiro.test and the 1965 tables,
# the repeated-measures ANOVA against hand-worked sums of squares, the study analysis on hand-countable
# records.
haptel_add_test(test_study_stats SOURCES test_stats.cpp LIBRARIES haptel_study_stats nlohmann_json::nlohmann_json)

# Fig. 9 and Fig. 10 (core/src/study/figures.cpp): SVG text, PNG pixels against synthetic data.
haptel_add_test(test_study_figures SOURCES test_figures.cpp LIBRARIES haptel_study_figures ${OpenCV_LIBS})
