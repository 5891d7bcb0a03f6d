# Ground truth (FCL) against hand-placed cases and in shipped scenes. The contact benchmark built on it:
# tests/bench.
set(_urdf "HAPTEL_UR5_URDF=\"${PROJECT_SOURCE_DIR}/assets/urdf/ur5.urdf\"")
haptel_add_test(test_ground_truth SOURCES test_ground_truth.cpp LIBRARIES haptel_truth)
target_compile_definitions(test_ground_truth PRIVATE ${_urdf})
# The pruned ground-truth query against the exhaustive one, in shipped scenes.
haptel_add_test(test_truth_pruning SOURCES test_truth_pruning.cpp LIBRARIES haptel_truth)
target_compile_definitions(test_truth_pruning PRIVATE ${_urdf} "HAPTEL_ASSET_DIR=\"${PROJECT_SOURCE_DIR}/assets\"")
