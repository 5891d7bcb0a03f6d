# End to end through the real `haptel` executable: the shipped default trial, the CLI's contracts.
haptel_add_test(cli_test SOURCES cli_test.cpp LIBRARIES nlohmann_json::nlohmann_json haptel_test_support)
add_dependencies(cli_test haptel)
target_compile_definitions(cli_test PRIVATE HAPTEL_EXE="$<TARGET_FILE:haptel>" HAPTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

haptel_add_test(armband_trial_test SOURCES armband_trial_test.cpp LIBRARIES util)
add_dependencies(armband_trial_test haptel haptic_armband_serial fake_backend loopfix_scripted_input)
target_include_directories(armband_trial_test PRIVATE ${PROJECT_SOURCE_DIR}/plugins/haptic_armband_serial)
target_compile_definitions(armband_trial_test PRIVATE HAPTEL_EXE="$<TARGET_FILE:haptel>"
  HAPTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HAPTEL_LOOP_FIXTURE_DIR="${PROJECT_BINARY_DIR}/tests/loop/fixtures")

haptel_add_test(bullet_push_trial_test SOURCES bullet_push_trial_test.cpp LIBRARIES haptel_test_support)
add_dependencies(bullet_push_trial_test haptel bullet_backend haptic_virtual haptel_input_recorded)
target_compile_definitions(bullet_push_trial_test PRIVATE HAPTEL_EXE="$<TARGET_FILE:haptel>" HAPTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

haptel_add_test(golden_log_test SOURCES golden_log_test.cpp LIBRARIES haptel_test_support)
add_dependencies(golden_log_test haptel fake_backend bullet_backend haptic_virtual haptel_input_recorded
  haptel_input_operator)
target_compile_definitions(golden_log_test PRIVATE HAPTEL_EXE="$<TARGET_FILE:haptel>" HAPTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

haptel_add_test(test_fig6_trial SOURCES test_fig6_trial.cpp LIBRARIES haptel_test_support ${OpenCV_LIBS})
add_dependencies(test_fig6_trial haptel bullet_backend haptic_virtual haptel_input_recorded)
target_compile_definitions(test_fig6_trial PRIVATE HAPTEL_EXE="$<TARGET_FILE:haptel>" HAPTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
