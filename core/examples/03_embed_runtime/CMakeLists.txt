# A C program that runs trials through the installed runtime library (haptel::runtime).
cmake_minimum_required(VERSION 3.25)
project(haptel_embed_runtime LANGUAGES C)
find_package(haptel 0.1 REQUIRED)
add_executable(embed_runtime main.c)
target_link_libraries(embed_runtime PRIVATE haptel::runtime)
