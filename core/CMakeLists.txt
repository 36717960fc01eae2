# core: interfaces (problem, optimizer, evaluation context, registry, plugins, RNG streams,
# options), Pareto utilities (the hypervolume is pagmo2's); depends on
# nothing of ours. A shared library, so that run-time plugins use the same registry and
# context as the program that loads them.
add_library(gaintune_core SHARED
  parse.cpp
  problem.cpp
  point_report.cpp
  evaluation.cpp
  interrupt.cpp
  pooled_evaluation.cpp
  optimizer.cpp
  options.cpp
  registry.cpp
  plugin.cpp
  plugin_guard.cpp
  toml_options.cpp
  pareto.cpp
  goals.cpp
)
# The generated version header (cmake/version.hpp.in): #include "gaintune_version.hpp".
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/gaintune_version.hpp @ONLY)
# Installed: PREFIX/include/gaintune/{core,problems/closed_loop}/*.hpp and gaintune_version.hpp;
# users include <gaintune/core/problem.hpp>; the public headers include each other by relative
# paths ("problem.hpp", "../../core/problem.hpp"), so only PREFIX/include is on a user's path
# (cmake/install.cmake; tests/install_package.sh checks both).
target_include_directories(gaintune_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:include>)
set_target_properties(gaintune_core PROPERTIES EXPORT_NAME core)
target_compile_features(gaintune_core PUBLIC cxx_std_20)
target_link_libraries(gaintune_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json PRIVATE tomlplusplus::tomlplusplus Pagmo::pagmo ${CMAKE_DL_LIBS})
