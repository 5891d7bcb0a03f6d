# Robot model tests: FK/Jacobian/dynamics against independent models, inspect, allocation-freedom.
set(_urdf "HAPTEL_UR5_URDF=\"${PROJECT_SOURCE_DIR}/assets/urdf/ur5.urdf\"")
haptel_add_test(test_robot_model SOURCES test_robot_model.cpp LIBRARIES haptel_model urdfdom::urdfdom_model haptel_kdl)
target_compile_definitions(test_robot_model PRIVATE ${_urdf})
haptel_add_test(test_model_inspect SOURCES test_inspect.cpp LIBRARIES haptel_model nlohmann_json::nlohmann_json)
target_compile_definitions(test_model_inspect PRIVATE ${_urdf})
# Own binary: it replaces the global operator new to count allocations.
haptel_add_test(test_model_alloc SOURCES test_model_alloc.cpp LIBRARIES haptel_test_alloc_counter haptel_model)
target_compile_definitions(test_model_alloc PRIVATE ${_urdf})
# The real CLI binary, run as a subprocess.
haptel_add_test(test_model_cli SOURCES test_model_cli.cpp LIBRARIES nlohmann_json::nlohmann_json haptel_test_support)
target_compile_definitions(test_model_cli PRIVATE ${_urdf} "HAPTEL_BINARY=\"$<TARGET_FILE:haptel>\"")
add_dependencies(test_model_cli haptel)
