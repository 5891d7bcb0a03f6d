# Stage tests: one file per stage file (fixed inputs, hand-worked outputs), and the whole cycle on the
# real UR5 model. One binary keeps the build lean; the allocation test needs its own (it replaces
# operator new).
set(_urdf "HAPTEL_UR5_URDF=\"${PROJECT_SOURCE_DIR}/assets/urdf/ur5.urdf\"")
haptel_add_test(test_stages
  SOURCES test_clutch.cpp test_pose_map.cpp test_grasp_map.cpp test_ik_dls.cpp test_limits.cpp
          test_estimator_static.cpp test_momentum_observer.cpp test_isolation.cpp test_contact_locator.cpp test_haptic_map.cpp
          test_safety_monitor.cpp test_stage_config.cpp test_pipeline.cpp
          test_hand_inertia.cpp test_observer_estimator.cpp test_momentum_observer2.cpp
  LIBRARIES haptel_stages)
target_compile_definitions(test_stages PRIVATE ${_urdf})
haptel_add_test(test_stages_alloc SOURCES test_pipeline_alloc.cpp LIBRARIES haptel_test_alloc_counter haptel_stages)
target_compile_definitions(test_stages_alloc PRIVATE ${_urdf})
