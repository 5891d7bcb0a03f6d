# haptel::scene, the scene file reader (assets/scenes/*.yaml; header haptel/scene/scene.hpp). The core's
# ground truth, the Bullet backend and out-of-tree simulation plug-ins all link it, so it is installed and
# exported with the SDK. Static and hidden: it is linked into each consumer, and a plug-in that links it
# still exports nothing but its entry point.
add_library(haptel_scene STATIC scene.cpp)
add_library(haptel::scene ALIAS haptel_scene)
target_include_directories(haptel_scene PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(haptel_scene PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)
target_compile_features(haptel_scene PUBLIC cxx_std_20)
set_target_properties(haptel_scene PROPERTIES EXPORT_NAME scene POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
haptel_warnings(haptel_scene)
install(TARGETS haptel_scene EXPORT haptelTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
