haptel_core_library(haptel_plugin loader.cpp instances.cpp host_services.cpp)
target_link_libraries(haptel_plugin PUBLIC haptel_config PRIVATE ${CMAKE_DL_LIBS} yaml-cpp)
