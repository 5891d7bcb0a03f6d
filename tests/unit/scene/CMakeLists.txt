# The scene file reader, through the library plug-ins link (haptel::scene), without any simulation.
haptel_add_test(test_scene_file SOURCES test_scene_file.cpp LIBRARIES haptel::scene)
target_compile_definitions(test_scene_file PRIVATE "HAPTEL_ASSET_DIR=\"${PROJECT_SOURCE_DIR}/assets\"")
