# The `bullet` backend: a simulated UR5 + ATI Gamma + soft hand in a cluttered scene (Bullet 3,
# double precision). Everything but the plug-in entry point lives in a static library so the tests can
# also reach the pieces (URDF conversion, the world) directly; the plug-in itself is tested the way the
# runtime uses it, through dlopen and the C vtable. The scene file is read by haptel::scene, the SDK's
# reader, as any simulation plug-in reads it.
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL GLOBAL)

add_library(haptel_bullet_sim STATIC
  robot_spec.cpp
  soft_hand.cpp
  simulation.cpp
  servo_constraint.cpp
  backend_config.cpp
  camera_module.cpp
  async_camera.cpp)
target_include_directories(haptel_bullet_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(haptel_bullet_sim
  PUBLIC haptel::sdk haptel::scene PkgConfig::BULLET Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model Threads::Threads ${CMAKE_DL_LIBS})
# Linked into a MODULE: position-independent and hidden, so the plug-in exports its entry point only.
set_target_properties(haptel_bullet_sim PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
haptel_warnings(haptel_bullet_sim)

haptel_add_plugin(bullet_backend KIND backend SOURCES bullet_backend.cpp LIBRARIES haptel_bullet_sim)

# The wrist camera (OpenGL on EGL, video and PNG through OpenCV) as a module of its own, dlopened by the
# plug-in only when the camera is on (camera_module.hpp): OpenCV's dependencies cost ~190 ms to load.
# It sits in a `bullet/` sub-folder of the plug-in folder, where the plug-in registry (which dlopens
# every .so of the folder itself) does not look.
add_library(bullet_camera MODULE camera_entry.cpp wrist_camera.cpp)
target_include_directories(bullet_camera PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bullet_camera PRIVATE haptel::sdk Eigen3::Eigen ${OpenCV_LIBS} OpenGL::OpenGL OpenGL::EGL Threads::Threads)
set_target_properties(bullet_camera PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
if(HAPTEL_PLUGIN_OUTPUT_DIR)
  set_target_properties(bullet_camera PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${HAPTEL_PLUGIN_OUTPUT_DIR}/bullet")
endif()
haptel_warnings(bullet_camera)
install(TARGETS bullet_camera LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/haptel/plugins/bullet)
# Building the plug-in builds its camera.
add_dependencies(bullet_backend bullet_camera)
