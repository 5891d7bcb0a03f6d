# Shared test support. haptel_test_alloc_counter: link it into a test binary to count its heap allocations.
add_library(haptel_test_alloc_counter OBJECT alloc_counter.cpp)
target_include_directories(haptel_test_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
haptel_warnings(haptel_test_alloc_counter)
# haptel_test_support: header-only helpers (run_command.hpp: run the real executable through the shell).
add_library(haptel_test_support INTERFACE)
target_include_directories(haptel_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
