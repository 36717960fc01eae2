# problems: the PVTOL closed loop (and, later, benchmark functions); depends on core only.
add_library(gaintune_problems
  pvtol/params.cpp
  pvtol/trajectory.cpp
  pvtol/disturbance.cpp
  pvtol/scenario.cpp
  pvtol/simulator.cpp
  pvtol/cost.cpp
)
target_link_libraries(gaintune_problems PUBLIC gaintune_core Eigen3::Eigen)
