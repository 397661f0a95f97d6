# A consumer of the installed dcmwalk package: configure with the install prefix on CMAKE_PREFIX_PATH,
#   cmake -S examples/cpp -B build/walk_example -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build/walk_example
cmake_minimum_required(VERSION 3.22)
project(dcmwalk_walk_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(dcmwalk REQUIRED)

add_executable(walk_example main.cpp)
target_link_libraries(walk_example PRIVATE dcmwalk::dcmwalk)
# The robot configs and presets of the installed package (used unless DCMWALK_DATA_DIR is set at run time).
target_compile_definitions(walk_example PRIVATE WALK_EXAMPLE_DATA_DIR="${dcmwalk_DATA_DIR}")
