# Ground truth of the robot's contacts (FCL 0.7 + the simulation's true contacts). Only the runtime's
# logger and the benchmark link it; the estimator and controller libraries never do.
haptel_core_library(haptel_truth geometry_sources.cpp contact_world.cpp ground_truth.cpp truth_schema.cpp)
target_link_libraries(haptel_truth PUBLIC haptel_model haptel_config haptel_log Eigen3::Eigen
  PRIVATE haptel::scene fcl ccd)
