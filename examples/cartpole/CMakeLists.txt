# The cart-pole problem plugin, a user's first closed loop (docs/extending.md, "Your first
# problem"), built out of tree against an installed gaintune:
#   cmake -S examples/cartpole -B build/cartpole -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build/cartpole
#   PREFIX/bin/gaintune --plugin build/cartpole/cartpole.so tune --problem cartpole --optimizer cmaes --budget 500 --out results/cp
cmake_minimum_required(VERSION 3.25)
project(gaintune_cartpole LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(gaintune 0.1 REQUIRED)
gaintune_add_plugin(cartpole SOURCES cartpole.cpp)
target_compile_options(cartpole PRIVATE -Wall -Wextra -Wno-psabi)

enable_testing()
add_test(NAME "cartpole: through the installed CLI"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check.sh ${gaintune_EXECUTABLE} $<TARGET_FILE:cartpole> ${CMAKE_CURRENT_BINARY_DIR}/check)
