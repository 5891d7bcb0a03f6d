# Robot model: urdfdom -> KDL chain; FK, Jacobian, g(q), M(q), C(q,qd)qd. Owned by the model work.
# inspect.cpp is the library half of `haptel inspect`.
haptel_core_library(haptel_model robot_model.cpp collision_shapes.cpp inspect.cpp)
target_link_libraries(haptel_model PUBLIC Eigen3::Eigen
  PRIVATE haptel_kdl urdfdom::urdfdom_model nlohmann_json::nlohmann_json)
# "model/robot_model.hpp" resolves against core/src. (haptel_core_library adds
# ${CMAKE_CURRENT_SOURCE_DIR}/src, which inside a function is the caller's folder: core/src/model/src.)
target_include_directories(haptel_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
