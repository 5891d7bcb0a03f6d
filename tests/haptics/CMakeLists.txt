# Haptic output (issue 7): armband wire format, the armband_serial plug-in on real ptys, the virtual
# armband. Plug-ins are loaded as the real .so files through dlopen.
haptel_add_test(haptics_wire_format_test SOURCES armband_wire_format_test.cpp
  LIBRARIES haptel_armband_wire_format)

haptel_add_test(haptics_armband_serial_test SOURCES armband_serial_pty_test.cpp
  LIBRARIES haptel::sdk haptel_armband_wire_format haptel_test_support util ${CMAKE_DL_LIBS} Threads::Threads)
target_compile_definitions(haptics_armband_serial_test PRIVATE
  HAPTEL_ARMBAND_SERIAL_SO="$<TARGET_FILE:haptic_armband_serial>")
add_dependencies(haptics_armband_serial_test haptic_armband_serial)

haptel_add_test(haptics_virtual_armband_test
  SOURCES virtual_armband_test.cpp ${PROJECT_SOURCE_DIR}/plugins/haptic_virtual/armband_display.cpp
  LIBRARIES haptel::sdk haptel_test_support util ${CMAKE_DL_LIBS} Threads::Threads)
target_include_directories(haptics_virtual_armband_test PRIVATE ${PROJECT_SOURCE_DIR}/plugins/haptic_virtual)
target_compile_definitions(haptics_virtual_armband_test PRIVATE
  HAPTEL_VIRTUAL_ARMBAND_SO="$<TARGET_FILE:haptic_virtual>")
add_dependencies(haptics_virtual_armband_test haptic_virtual)

haptel_add_test(haptics_tools_test SOURCES haptics_tools_test.cpp LIBRARIES haptel_haptics_tools)
add_dependencies(haptics_tools_test haptic_virtual)
