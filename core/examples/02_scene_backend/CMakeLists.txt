# A simulation plug-in built out of tree that reads scene files with the installed scene reader.
cmake_minimum_required(VERSION 3.25)
project(haptel_scene_backend LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(haptel 0.1 REQUIRED)
haptel_add_plugin(scene_backend KIND backend SOURCES scene_backend.cpp LIBRARIES haptel::scene)
