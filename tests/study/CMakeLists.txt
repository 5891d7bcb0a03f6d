# `haptel study`: the design, trials.csv, and a small study run whole and in shards through the real
# executable (the merged shards must equal the single run).
haptel_add_test(study_runner_test SOURCES test_study_design.cpp LIBRARIES haptel_study)
haptel_add_test(study_cli_test SOURCES test_study_cli.cpp LIBRARIES haptel_study haptel_test_support)
add_dependencies(study_cli_test haptel haptel_input_operator bullet_backend haptic_virtual)
target_compile_definitions(study_cli_test PRIVATE HAPTEL_EXE="$<TARGET_FILE:haptel>" HAPTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(study_runner_test PRIVATE HAPTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
