# The synthetic operator: perception (touch, vision), the hand, the behaviour and the subject model,
# as a library the tests use directly, and the plug-in. Both link the SDK alone: the operator can reach
# nothing a person could not perceive.
add_library(haptel_operator STATIC subject.cpp touch.cpp vision.cpp hand_motion.cpp mind.cpp decision_log.cpp)
target_include_directories(haptel_operator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(haptel_operator PUBLIC haptel::sdk)
set_target_properties(haptel_operator PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
haptel_warnings(haptel_operator)

haptel_add_plugin(haptel_input_operator KIND input SOURCES synthetic_operator.cpp LIBRARIES haptel_operator)
target_link_options(haptel_input_operator PRIVATE "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map")
set_property(TARGET haptel_input_operator APPEND PROPERTY LINK_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/exports.map")
