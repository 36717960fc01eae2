# The quadrotor problem plugin, built out of tree against an installed gaintune:
#   cmake -S examples/quadrotor -B build/quadrotor -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build/quadrotor
#   PREFIX/bin/gaintune --plugin build/quadrotor/quadrotor.so tune --problem quadrotor --optimizer cmaes ...
cmake_minimum_required(VERSION 3.25)
project(gaintune_quadrotor LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(gaintune 0.1 REQUIRED)
gaintune_add_plugin(quadrotor SOURCES quadrotor.cpp)
target_compile_options(quadrotor PRIVATE -Wall -Wextra -Wno-psabi)

# Tests: the model's derivatives and allocation, and the plugin through the installed CLI.
enable_testing()
add_executable(test_dynamics test_dynamics.cpp)
target_link_libraries(test_dynamics PRIVATE gaintune::problems)
target_compile_options(test_dynamics PRIVATE -Wall -Wextra -ffp-contract=off)
add_test(NAME "quadrotor: analytic derivatives and allocation" COMMAND test_dynamics)
add_test(NAME "quadrotor: through the installed CLI"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check.sh ${gaintune_EXECUTABLE} $<TARGET_FILE:quadrotor> ${CMAKE_CURRENT_BINARY_DIR}/check)
