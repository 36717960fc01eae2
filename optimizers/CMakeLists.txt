# optimizers: the algorithms; depend on core only. Each registers itself from its own source
# file; the library is linked as a whole archive so those registrations survive static linking.
find_package(NLopt REQUIRED)
find_package(Ceres REQUIRED)
add_library(gaintune_optimizers STATIC
  random_search.cpp
  nsga2.cpp
  moead.cpp
  reference_point.cpp
  firefly.cpp
  pso.cpp
  cmaes.cpp
  nlopt_adapter.cpp
  ceres_refine.cpp
  pagmo_adapter.cpp
  sweep.cpp
)
target_link_libraries(gaintune_optimizers PUBLIC gaintune_core)
target_link_libraries(gaintune_optimizers PRIVATE NLopt::nlopt Ceres::ceres Pagmo::pagmo)

# The example run-time plugin (not linked into anything; loaded with --plugin).
add_library(gaintune_plugin_de MODULE plugins/differential_evolution.cpp)
target_link_libraries(gaintune_plugin_de PRIVATE gaintune_core)
set_target_properties(gaintune_plugin_de PROPERTIES PREFIX "" OUTPUT_NAME "de"
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/plugins")
