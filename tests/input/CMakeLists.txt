# Input plug-ins: the Leap conversion and Eq. 1, recordings, and both plug-ins loaded as real
# .so files with dlopen and driven through their C vtables; the Leap one against a WebSocket emulator.

# The Leap service emulator: C++17 because websocketpp 0.8.2 is not valid C++20 (see its header).
find_package(websocketpp REQUIRED)
add_library(haptel_leap_emulator STATIC leap_emulator.cpp)
target_include_directories(haptel_leap_emulator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(haptel_leap_emulator SYSTEM PRIVATE ${WEBSOCKETPP_INCLUDE_DIR})
target_compile_definitions(haptel_leap_emulator PRIVATE ASIO_STANDALONE)
target_link_libraries(haptel_leap_emulator PUBLIC Threads::Threads)
set_target_properties(haptel_leap_emulator PROPERTIES CXX_STANDARD 17)
haptel_warnings(haptel_leap_emulator)

haptel_add_test(test_input_leap_conversion SOURCES test_leap_conversion.cpp
  LIBRARIES haptel_leap_frame nlohmann_json::nlohmann_json)

haptel_add_test(test_input_recording SOURCES test_recording.cpp
  LIBRARIES haptel_recording nlohmann_json::nlohmann_json)

haptel_add_test(test_input_recorded_plugin SOURCES test_recorded_plugin.cpp
  LIBRARIES haptel_recording haptel::sdk haptel_test_support nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_definitions(test_input_recorded_plugin PRIVATE
  HAPTEL_RECORDED_PLUGIN="$<TARGET_FILE:haptel_input_recorded>"
  HAPTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_input_recorded_plugin haptel_input_recorded)

haptel_add_test(test_input_leap_plugin SOURCES test_leap_plugin.cpp
  LIBRARIES haptel_leap_emulator haptel::sdk haptel_test_support nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_definitions(test_input_leap_plugin PRIVATE HAPTEL_LEAP_PLUGIN="$<TARGET_FILE:haptel_input_leap>")
add_dependencies(test_input_leap_plugin haptel_input_leap)

haptel_add_test(test_input_tools SOURCES test_input_tools.cpp
  LIBRARIES haptel_input_tools haptel_leap_emulator nlohmann_json::nlohmann_json)
add_dependencies(test_input_tools haptel_input_recorded haptel_input_leap)
target_compile_definitions(test_input_tools PRIVATE HAPTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A stand-in libLeapC.so (the LeapC C API at the hardware edge), in a folder of its own the plug-in
# searches, as it would search for Ultraleap's.
add_library(fake_leapc MODULE fake_leapc.cpp)
target_include_directories(fake_leapc PRIVATE ${PROJECT_SOURCE_DIR}/plugins/input_leap)
set_target_properties(fake_leapc PROPERTIES OUTPUT_NAME LeapC PREFIX lib CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fake_leapc)
haptel_warnings(fake_leapc)

haptel_add_test(test_input_leapc SOURCES test_leapc.cpp
  LIBRARIES haptel_leap_frame haptel_leap_emulator haptel::sdk haptel_test_support ${CMAKE_DL_LIBS})
target_compile_definitions(test_input_leapc PRIVATE
  HAPTEL_LEAP_PLUGIN="$<TARGET_FILE:haptel_input_leap>"
  HAPTEL_FAKE_LEAPC="$<TARGET_FILE:fake_leapc>"
  HAPTEL_FAKE_LEAPC_DIR="$<TARGET_FILE_DIR:fake_leapc>")
add_dependencies(test_input_leapc haptel_input_leap fake_leapc)
