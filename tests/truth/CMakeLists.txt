# Ground truth (FCL) against hand-placed cases, and the contact benchmark's scoring, shard/merge and a
# small benchmark run.
set(_urdf "HAPTEL_UR5_URDF=\"${PROJECT_SOURCE_DIR}/assets/urdf/ur5.urdf\"")
haptel_add_test(test_ground_truth SOURCES test_ground_truth.cpp LIBRARIES haptel_truth)
target_compile_definitions(test_ground_truth PRIVATE ${_urdf})
haptel_add_test(test_bench_scoring SOURCES test_bench_scoring.cpp LIBRARIES haptel_bench)
# Drives the real Bullet plug-in through the loader; the planner test reads the scene format directly.
haptel_add_test(test_bench_run SOURCES test_bench_run.cpp LIBRARIES haptel_bench haptel::scene)
target_compile_definitions(test_bench_run PRIVATE ${_urdf} "HAPTEL_PLUGIN_DIR=\"${HAPTEL_PLUGIN_OUTPUT_DIR}\"")
add_dependencies(test_bench_run bullet_backend)
# The real `haptel` binary, run as a subprocess.
haptel_add_test(test_bench_cli SOURCES test_bench_cli.cpp LIBRARIES nlohmann_json::nlohmann_json haptel_test_support)
target_compile_definitions(test_bench_cli PRIVATE "HAPTEL_BINARY=\"$<TARGET_FILE:haptel>\"")
add_dependencies(test_bench_cli haptel bullet_backend)
# The pruned ground-truth query against the exhaustive one, in shipped scenes.
haptel_add_test(test_truth_pruning SOURCES test_truth_pruning.cpp LIBRARIES haptel_truth)
target_compile_definitions(test_truth_pruning PRIVATE ${_urdf} "HAPTEL_ASSET_DIR=\"${PROJECT_SOURCE_DIR}/assets\"")
