# The synthetic operator: its perception and reactions (library-level), and the plug-in's isolation and
# blindness to the ground truth (through the real executable).
haptel_add_test(test_operator SOURCES test_operator_perception.cpp test_operator_reactions.cpp LIBRARIES haptel_operator)
haptel_add_test(test_operator_plugin SOURCES test_operator_plugin.cpp LIBRARIES haptel_test_support)
add_dependencies(test_operator_plugin haptel haptel_input_operator bullet_backend haptic_virtual)
target_compile_definitions(test_operator_plugin PRIVATE HAPTEL_EXE="$<TARGET_FILE:haptel>"
  HAPTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HAPTEL_OPERATOR_SO="$<TARGET_FILE:haptel_input_operator>")
