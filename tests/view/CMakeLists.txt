# The view channels (JSON messages in the Foxglove and haptel schemas), the publisher's ring, the MCAP
# writer and reader.
set(_urdf "HAPTEL_UR5_URDF=\"${PROJECT_SOURCE_DIR}/assets/urdf/ur5.urdf\"")
haptel_add_test(test_view_channels SOURCES test_view_channels.cpp LIBRARIES haptel_view nlohmann_json::nlohmann_json)
target_compile_definitions(test_view_channels PRIVATE ${_urdf}
  "HAPTEL_SCENE=\"${PROJECT_SOURCE_DIR}/assets/scenes/soft_target_a.yaml\"")
haptel_add_test(test_mcap SOURCES test_mcap.cpp LIBRARIES haptel_view)
haptel_add_test(test_mcap_replay SOURCES test_mcap_replay.cpp LIBRARIES haptel_view)

# Checked by a real third-party reader: Foxglove's @mcap/core under node (tests/js/mcap, `npm ci` by
# cmake/install-deps.sh), against the log and forward kinematics computed in JS from the URDF.
find_program(HAPTEL_NODE node)
if(HAPTEL_NODE)
  add_test(NAME mcap_third_party_reader
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_mcap.sh $<TARGET_FILE:haptel> ${PROJECT_SOURCE_DIR} ${HAPTEL_NODE})
  set_tests_properties(mcap_third_party_reader PROPERTIES ENVIRONMENT "HAPTEL_PLUGIN_PATH=" TIMEOUT 300)
endif()

# A real trial with view sinks (the loop's fixture plug-ins, the fake backend); its own binary: it replaces
# the global operator new to count the loop thread's allocations.
haptel_add_test(test_view_loop SOURCES test_view_loop.cpp LIBRARIES haptel_test_alloc_counter haptel_loop nlohmann_json::nlohmann_json)
add_dependencies(test_view_loop loopfix_scripted_input loopfix_capture_haptic fake_backend)
target_compile_definitions(test_view_loop PRIVATE
  HAPTEL_LOOP_FIXTURE_DIR="${PROJECT_BINARY_DIR}/tests/loop/fixtures" HAPTEL_BUILD_PLUGIN_DIR="${HAPTEL_PLUGIN_OUTPUT_DIR}"
  HAPTEL_URDF="${PROJECT_SOURCE_DIR}/assets/urdf/ur5.urdf")

# The real executable killed (SIGKILL) while it records.
haptel_add_test(test_mcap_killed_run SOURCES test_mcap_killed_run.cpp LIBRARIES haptel_view)
add_dependencies(test_mcap_killed_run haptel bullet_backend haptic_virtual haptel_input_recorded)
target_compile_definitions(test_mcap_killed_run PRIVATE HAPTEL_EXE="$<TARGET_FILE:haptel>" HAPTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The /camera channel: JPEG decoded by OpenCV; a real trial with the Bullet wrist camera on (EGL, llvmpipe).
haptel_add_test(test_camera_channel SOURCES test_camera_channel.cpp LIBRARIES haptel_view nlohmann_json::nlohmann_json ${OpenCV_LIBS})
add_dependencies(test_camera_channel haptel bullet_backend bullet_camera haptic_virtual haptel_input_recorded)
target_compile_definitions(test_camera_channel PRIVATE HAPTEL_EXE="$<TARGET_FILE:haptel>" HAPTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
