# Leap Motion input: the frame model + conversion (shared with plugins/input_recorded for recorded Leap
# frames), the WebSocket client, and the plug-in itself.

# Leap v6 JSON frames -> frames L/H and g_h. Static, hidden visibility: linked into plug-in modules whose
# only export must stay haptel_plugin_entry.
add_library(haptel_leap_frame STATIC leap_frame.cpp leap_to_runtime.cpp hand_reading.cpp leapc_frame.cpp)
target_include_directories(haptel_leap_frame PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(haptel_leap_frame PUBLIC Eigen3::Eigen PRIVATE haptel::sdk nlohmann_json::nlohmann_json)
target_compile_features(haptel_leap_frame PUBLIC cxx_std_20)
set_target_properties(haptel_leap_frame PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
haptel_warnings(haptel_leap_frame)

# websocketpp 0.8.2 (Debian 12) is not valid C++20 (template-id constructors), so the one translation
# unit that includes it is C++17; its header exposes only the standard library.
find_package(websocketpp REQUIRED)
add_library(haptel_ws_client STATIC ws_client.cpp)
target_include_directories(haptel_ws_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(haptel_ws_client SYSTEM PRIVATE ${WEBSOCKETPP_INCLUDE_DIR})
target_compile_definitions(haptel_ws_client PRIVATE ASIO_STANDALONE)
target_link_libraries(haptel_ws_client PUBLIC Threads::Threads)
set_target_properties(haptel_ws_client PROPERTIES CXX_STANDARD 17 CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
haptel_warnings(haptel_ws_client)

# The optional LeapC transport dlopens Ultraleap's libLeapC.so at run time (no SDK needed to build).
haptel_add_plugin(haptel_input_leap KIND input SOURCES leap_input.cpp leapc_client.cpp
  LIBRARIES haptel_leap_frame haptel_ws_client ${CMAKE_DL_LIBS})
target_link_options(haptel_input_leap PRIVATE "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map")
set_property(TARGET haptel_input_leap APPEND PROPERTY LINK_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/exports.map")
