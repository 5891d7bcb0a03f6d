# Calibration (core/src/calib): the excitation motion, the joint-model and payload fits on synthetic data
# from planted parameters, and the calibration file round trip. Against the simulated robot: tests/bench.
set(_urdf "HAPTEL_UR5_URDF=\"${PROJECT_SOURCE_DIR}/assets/urdf/ur5.urdf\"")
haptel_add_test(test_calibration SOURCES test_calibration.cpp LIBRARIES haptel_calib)
target_compile_definitions(test_calibration PRIVATE ${_urdf})
