# All third-party dependencies, from Debian 12 packages (see cmake/apt-packages.txt), as imported targets.
# Pitfalls measured in ../shared/design/build-notes.md: no versions for urdfdom/ccd, Bullet's float64
# build only through pkg-config, KDL has no imported target.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost REQUIRED)
find_package(CLI11 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_package(ccd REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)

if(NOT TARGET haptel_kdl)
  add_library(haptel_kdl INTERFACE)
  target_include_directories(haptel_kdl SYSTEM INTERFACE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(haptel_kdl INTERFACE ${orocos_kdl_LIBRARIES} Eigen3::Eigen)
endif()

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
endif()
