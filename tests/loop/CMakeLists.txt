# Loop tests: the real runtime (run_trial) with the fake backend and two fixture plug-ins, all real .so
# files found through HAPTEL_PLUGIN_PATH; plus a signal test against the real `haptel` executable.
set(loop_fixture_dir ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
foreach(f scripted_input capture_haptic)
  add_library(loopfix_${f} MODULE ${f}.cpp)
  target_link_libraries(loopfix_${f} PRIVATE haptel::sdk)
  set_target_properties(loopfix_${f} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${loop_fixture_dir} CXX_VISIBILITY_PRESET hidden)
  haptel_warnings(loopfix_${f})
endforeach()
haptel_add_test(test_loop SOURCES test_loop.cpp LIBRARIES haptel_loop)
add_dependencies(test_loop loopfix_scripted_input loopfix_capture_haptic fake_backend haptel)
target_compile_definitions(test_loop PRIVATE
  HAPTEL_LOOP_FIXTURE_DIR="${loop_fixture_dir}"
  HAPTEL_BUILD_PLUGIN_DIR="${HAPTEL_PLUGIN_OUTPUT_DIR}"
  HAPTEL_EXE="$<TARGET_FILE:haptel>"
  HAPTEL_URDF="${PROJECT_SOURCE_DIR}/assets/urdf/ur5.urdf")
haptel_add_test(test_terminal_clutch SOURCES test_terminal_clutch.cpp LIBRARIES haptel_loop util)
haptel_add_test(test_loop_alloc SOURCES test_loop_alloc.cpp LIBRARIES haptel_test_alloc_counter haptel_loop)
add_dependencies(test_loop_alloc loopfix_scripted_input loopfix_capture_haptic fake_backend)
target_compile_definitions(test_loop_alloc PRIVATE
  HAPTEL_LOOP_FIXTURE_DIR="${loop_fixture_dir}" HAPTEL_BUILD_PLUGIN_DIR="${HAPTEL_PLUGIN_OUTPUT_DIR}"
  HAPTEL_URDF="${PROJECT_SOURCE_DIR}/assets/urdf/ur5.urdf")
haptel_add_test(test_haptic_lane SOURCES test_haptic_lane.cpp LIBRARIES haptel_loop)
add_dependencies(test_haptic_lane loopfix_capture_haptic)
target_compile_definitions(test_haptic_lane PRIVATE HAPTEL_LOOP_FIXTURE_DIR="${loop_fixture_dir}")
haptel_add_test(test_truth_worker SOURCES test_truth_worker.cpp LIBRARIES haptel_loop)
target_compile_definitions(test_truth_worker PRIVATE
  HAPTEL_UR5_URDF="${PROJECT_SOURCE_DIR}/assets/urdf/ur5.urdf" HAPTEL_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
haptel_add_test(test_trial_parts SOURCES test_trial_parts.cpp LIBRARIES haptel_loop)
