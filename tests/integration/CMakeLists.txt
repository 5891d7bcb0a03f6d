# End to end through the real `haptel` executable: the shipped default trial, the CLI's contracts.
haptel_add_test(test_cli SOURCES test_cli.cpp LIBRARIES nlohmann_json::nlohmann_json haptel_test_support)
add_dependencies(test_cli haptel)
target_compile_definitions(test_cli PRIVATE HAPTEL_EXE="$<TARGET_FILE:haptel>" HAPTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

haptel_add_test(test_armband_trial SOURCES test_armband_trial.cpp LIBRARIES util)
add_dependencies(test_armband_trial haptel haptic_armband_serial fake_backend loopfix_scripted_input)
target_include_directories(test_armband_trial PRIVATE ${PROJECT_SOURCE_DIR}/plugins/haptic_armband_serial)
target_compile_definitions(test_armband_trial PRIVATE HAPTEL_EXE="$<TARGET_FILE:haptel>"
  HAPTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HAPTEL_LOOP_FIXTURE_DIR="${PROJECT_BINARY_DIR}/tests/loop/fixtures")

haptel_add_test(test_bullet_push_trial SOURCES test_bullet_push_trial.cpp LIBRARIES haptel_test_support)
add_dependencies(test_bullet_push_trial haptel bullet_backend haptic_virtual haptel_input_recorded)
target_compile_definitions(test_bullet_push_trial PRIVATE HAPTEL_EXE="$<TARGET_FILE:haptel>" HAPTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

haptel_add_test(test_golden_log SOURCES test_golden_log.cpp LIBRARIES haptel_test_support)
add_dependencies(test_golden_log haptel fake_backend bullet_backend haptic_virtual haptel_input_recorded
  haptel_input_operator)
target_compile_definitions(test_golden_log PRIVATE HAPTEL_EXE="$<TARGET_FILE:haptel>" HAPTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The Markdown files' map of the tree: every repository path they name exists (reads the source tree).
haptel_add_test(test_readme_paths SOURCES test_readme_paths.cpp LIBRARIES haptel_test_support)
target_compile_definitions(test_readme_paths PRIVATE HAPTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# GCC 12 with the sanitizers reports -Wmaybe-uninitialized inside libstdc++'s <regex> (a false positive in
# the std::function its automaton copies; nothing of ours): a warning there, not an error.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(test_readme_paths PRIVATE -Wno-error=maybe-uninitialized)
endif()

haptel_add_test(test_fig6_trial SOURCES test_fig6_trial.cpp LIBRARIES haptel_test_support ${OpenCV_LIBS})
add_dependencies(test_fig6_trial haptel bullet_backend haptic_virtual haptel_input_recorded)
target_compile_definitions(test_fig6_trial PRIVATE HAPTEL_EXE="$<TARGET_FILE:haptel>" HAPTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Every C/C++ source git tracks is formatted with the tree's .clang-format (cmake/format.sh).
find_program(HAPTEL_CLANG_FORMAT clang-format)
if(HAPTEL_CLANG_FORMAT AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  add_test(NAME source_format COMMAND bash cmake/format.sh --check WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

haptel_add_test(test_trial_output SOURCES test_trial_output.cpp LIBRARIES nlohmann_json::nlohmann_json haptel_test_support)
add_dependencies(test_trial_output haptel fake_backend haptel_input_recorded haptic_virtual)
target_compile_definitions(test_trial_output PRIVATE HAPTEL_EXE="$<TARGET_FILE:haptel>" HAPTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

haptel_add_test(test_hostile_inputs SOURCES test_hostile_inputs.cpp LIBRARIES haptel_test_support)
add_dependencies(test_hostile_inputs haptel fake_backend)
target_compile_definitions(test_hostile_inputs PRIVATE HAPTEL_EXE="$<TARGET_FILE:haptel>")
