# Haptic output: armband wire format, the armband_serial plug-in on real ptys, the virtual
# armband. Plug-ins are loaded as the real .so files through dlopen.
haptel_add_test(test_haptics_wire_format SOURCES test_armband_wire_format.cpp
  LIBRARIES haptel_armband_wire_format)

haptel_add_test(test_haptics_armband_serial SOURCES test_armband_serial_pty.cpp
  LIBRARIES haptel::sdk haptel_armband_wire_format haptel_test_support util ${CMAKE_DL_LIBS} Threads::Threads)
target_compile_definitions(test_haptics_armband_serial PRIVATE
  HAPTEL_ARMBAND_SERIAL_SO="$<TARGET_FILE:haptic_armband_serial>")
add_dependencies(test_haptics_armband_serial haptic_armband_serial)

haptel_add_test(test_haptics_virtual_armband
  SOURCES test_virtual_armband.cpp ${PROJECT_SOURCE_DIR}/plugins/haptic_virtual/armband_display.cpp
  LIBRARIES haptel::sdk haptel_test_support util ${CMAKE_DL_LIBS} Threads::Threads)
target_include_directories(test_haptics_virtual_armband PRIVATE ${PROJECT_SOURCE_DIR}/plugins/haptic_virtual)
target_compile_definitions(test_haptics_virtual_armband PRIVATE
  HAPTEL_VIRTUAL_ARMBAND_SO="$<TARGET_FILE:haptic_virtual>")
add_dependencies(test_haptics_virtual_armband haptic_virtual)

haptel_add_test(test_haptics_tools SOURCES test_haptics_tools.cpp LIBRARIES haptel_haptics_tools)
add_dependencies(test_haptics_tools haptic_virtual)
