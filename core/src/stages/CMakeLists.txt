# The paper's control and estimation chain (one equation group per file) and the Pipeline that runs it.
haptel_core_library(haptel_stages
  clutch.cpp pose_map.cpp grasp_map.cpp ik_dls.cpp limits.cpp
  estimator_static.cpp momentum_observer.cpp isolation.cpp contact_locator.cpp haptic_map.cpp safety_monitor.cpp
  hand_inertia.cpp observer_estimator.cpp momentum_observer2.cpp observer2_estimator.cpp stage_config.cpp stage_schema.cpp pipeline.cpp)
target_link_libraries(haptel_stages PUBLIC haptel_model haptel_config PRIVATE haptel_kdl)
# "stages/..." resolves against core/src (haptel_core_library's src dir is relative to the caller).
target_include_directories(haptel_stages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
