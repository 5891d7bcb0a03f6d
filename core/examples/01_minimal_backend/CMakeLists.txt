# A plug-in built the way a user builds one: a separate CMake project against an installed haptel.
cmake_minimum_required(VERSION 3.25)
project(haptel_minimal_backend LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(haptel 0.1 REQUIRED)
haptel_add_plugin(minimal_backend KIND backend SOURCES minimal_backend.cpp)
