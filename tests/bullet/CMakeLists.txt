# Bullet backend tests. The plug-in is driven through dlopen and its C vtable (as the runtime does);
# the URDF conversion and the world are also checked directly through the backend's library.
set(_bullet_defs "HAPTEL_BULLET_PLUGIN=\"$<TARGET_FILE:bullet_backend>\"" "HAPTEL_ASSET_DIR=\"${PROJECT_SOURCE_DIR}/assets\"")

haptel_add_test(test_bullet_plugin SOURCES test_bullet_plugin.cpp LIBRARIES urdfdom::urdfdom_model Eigen3::Eigen haptel::sdk haptel_test_support ${CMAKE_DL_LIBS})
target_compile_definitions(test_bullet_plugin PRIVATE ${_bullet_defs})
add_dependencies(test_bullet_plugin bullet_backend)

haptel_add_test(test_bullet_model SOURCES test_bullet_model.cpp LIBRARIES haptel_bullet_sim urdfdom::urdfdom_model)
target_compile_definitions(test_bullet_model PRIVATE ${_bullet_defs})

haptel_add_test(test_bullet_camera SOURCES test_bullet_camera.cpp LIBRARIES Eigen3::Eigen haptel::sdk haptel_test_support ${OpenCV_LIBS} ${CMAKE_DL_LIBS})
target_compile_definitions(test_bullet_camera PRIVATE ${_bullet_defs})
add_dependencies(test_bullet_camera bullet_backend)

# Own binary: it replaces the global operator new to count allocations.
haptel_add_test(test_bullet_alloc SOURCES test_bullet_alloc.cpp LIBRARIES haptel_test_alloc_counter Eigen3::Eigen haptel::sdk haptel_test_support ${CMAKE_DL_LIBS})
target_compile_definitions(test_bullet_alloc PRIVATE ${_bullet_defs})
add_dependencies(test_bullet_alloc bullet_backend)
