# experiments: the runner and the `gaintune` command line; depends on everything.
add_library(gaintune_experiments
  cli.cpp
  cmd_simulate.cpp
  cmd_list.cpp
  pvtol_report.cpp
  run_io.cpp
  cmd_tune.cpp
  cmd_catalog.cpp
  cmd_rerun.cpp
)
# The self-registering libraries are linked whole: their registrars are never referenced.
target_link_libraries(gaintune_experiments PUBLIC
  gaintune_core
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,gaintune_problems>"
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,gaintune_optimizers>"
  gaintune_analysis
  CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(gaintune main.cpp)
target_link_libraries(gaintune PRIVATE gaintune_experiments)
