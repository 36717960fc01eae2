# optimizers: the algorithms; depend on core only. Each registers itself from its own source
# file; the library is linked as a whole archive so those registrations survive static linking.
find_package(NLopt REQUIRED)
find_package(Ceres REQUIRED)
add_library(gaintune_optimizers STATIC
  random_search.cpp
  firefly.cpp
  cmaes.cpp
  nlopt_adapter.cpp
  ceres_refine.cpp
)
target_link_libraries(gaintune_optimizers PUBLIC gaintune_core)
target_link_libraries(gaintune_optimizers PRIVATE NLopt::nlopt Ceres::ceres)
