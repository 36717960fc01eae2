# optimizers: the algorithms; depend on core only. Each registers itself from its own source
# file; a shared library, so loading it registers them all (no whole-archive linking).
find_package(NLopt REQUIRED)
find_package(Ceres REQUIRED)
add_library(gaintune_optimizers SHARED
  random_search.cpp
  nsga2.cpp
  moead.cpp
  reference_point.cpp
  firefly.cpp
  pso.cpp
  cmaes.cpp
  lqcmaes.cpp
  nlopt_adapter.cpp
  ceres_refine.cpp
  pagmo_adapter.cpp
  sweep.cpp
)
target_link_libraries(gaintune_optimizers PUBLIC gaintune_core)
target_link_libraries(gaintune_optimizers PRIVATE NLopt::nlopt Ceres::ceres Pagmo::pagmo)
set_target_properties(gaintune_optimizers PROPERTIES EXPORT_NAME optimizers)
target_link_options(gaintune_optimizers PRIVATE -Wl,-Bsymbolic-functions)
# Programs reach the algorithms through the registry only: keep the library (no --as-needed).
target_link_options(gaintune_optimizers INTERFACE "LINKER:--no-as-needed")

# The example run-time plugin (not linked into anything; loaded with --plugin).
add_library(gaintune_plugin_de MODULE plugins/differential_evolution.cpp)
target_link_libraries(gaintune_plugin_de PRIVATE gaintune_core)
set_target_properties(gaintune_plugin_de PROPERTIES PREFIX "" OUTPUT_NAME "de"
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/plugins")
