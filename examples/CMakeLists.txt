# Examples: small programs that use only wirewave's installed public headers. Inside the project
# they build against its targets and run as tests; alone they build against an installed package:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/where/wirewave/is/installed
cmake_minimum_required(VERSION 3.25)
project(wirewave_examples LANGUAGES CXX)
if(NOT TARGET wirewave::core)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  find_package(wirewave 0.1 REQUIRED)
endif()

# build a scene in code and step it, pushing on the pantograph head between steps
add_executable(step_with_external_force step_with_external_force.cpp)
target_link_libraries(step_with_external_force PRIVATE wirewave::core)
# load a scene file, run it, print the statistics
add_executable(run_scene_file run_scene_file.cpp)
target_link_libraries(run_scene_file PRIVATE wirewave::core)

if(TARGET wirewave_tests)
  add_test(NAME "example: step_with_external_force" COMMAND step_with_external_force)
  add_test(NAME "example: run_scene_file" COMMAND run_scene_file ${CMAKE_CURRENT_SOURCE_DIR}/../scenes/paper_simple_single_250.toml)
  set_tests_properties("example: step_with_external_force" PROPERTIES LABELS "slow;example")
  set_tests_properties("example: run_scene_file" PROPERTIES LABELS "fast;example")
endif()
