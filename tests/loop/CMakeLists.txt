# Loop tests: the real runtime (run_trial) with the fake backend and two fixture plug-ins, all real .so
# files found through HAPTEL_PLUGIN_PATH; plus a signal test against the real `haptel` executable.
set(loop_fixture_dir ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
foreach(f scripted_input capture_haptic)
  add_library(loopfix_${f} MODULE ${f}.cpp)
  target_link_libraries(loopfix_${f} PRIVATE haptel::sdk)
  set_target_properties(loopfix_${f} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${loop_fixture_dir} CXX_VISIBILITY_PRESET hidden)
  haptel_warnings(loopfix_${f})
endforeach()
haptel_add_test(loop_test SOURCES loop_test.cpp LIBRARIES haptel_loop)
add_dependencies(loop_test loopfix_scripted_input loopfix_capture_haptic fake_backend haptel)
target_compile_definitions(loop_test PRIVATE
  HAPTEL_LOOP_FIXTURE_DIR="${loop_fixture_dir}"
  HAPTEL_BUILD_PLUGIN_DIR="${HAPTEL_PLUGIN_OUTPUT_DIR}"
  HAPTEL_EXE="$<TARGET_FILE:haptel>"
  HAPTEL_URDF="${PROJECT_SOURCE_DIR}/assets/urdf/ur5.urdf")
haptel_add_test(terminal_clutch_test SOURCES terminal_clutch_test.cpp LIBRARIES haptel_loop util)
haptel_add_test(loop_alloc_test SOURCES loop_alloc_test.cpp LIBRARIES haptel_test_alloc_counter haptel_loop)
add_dependencies(loop_alloc_test loopfix_scripted_input loopfix_capture_haptic fake_backend)
target_compile_definitions(loop_alloc_test PRIVATE
  HAPTEL_LOOP_FIXTURE_DIR="${loop_fixture_dir}" HAPTEL_BUILD_PLUGIN_DIR="${HAPTEL_PLUGIN_OUTPUT_DIR}"
  HAPTEL_URDF="${PROJECT_SOURCE_DIR}/assets/urdf/ur5.urdf")
haptel_add_test(haptic_lane_test SOURCES haptic_lane_test.cpp LIBRARIES haptel_loop)
add_dependencies(haptic_lane_test loopfix_capture_haptic)
target_compile_definitions(haptic_lane_test PRIVATE HAPTEL_LOOP_FIXTURE_DIR="${loop_fixture_dir}")
haptel_add_test(truth_worker_test SOURCES truth_worker_test.cpp LIBRARIES haptel_loop)
target_compile_definitions(truth_worker_test PRIVATE
  HAPTEL_UR5_URDF="${PROJECT_SOURCE_DIR}/assets/urdf/ur5.urdf" HAPTEL_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
haptel_add_test(test_trial_parts SOURCES test_trial_parts.cpp LIBRARIES haptel_loop)
