# cli: the `gaintune` command line — one thin file per command over the suite library.
add_library(gaintune_cli
  cli.cpp
  errors.cpp
  flags.cpp
  globals.cpp
  cmd_simulate.cpp
  cmd_list.cpp
  cmd_tune.cpp
  cmd_catalog.cpp
  cmd_rerun.cpp
  cmd_run.cpp
  cmd_report.cpp
  cmd_compare.cpp
  cmd_results.cpp
)
target_link_libraries(gaintune_cli PUBLIC gaintune_suites CLI11::CLI11 PRIVATE tomlplusplus::tomlplusplus)

add_executable(gaintune main.cpp)
target_link_libraries(gaintune PRIVATE gaintune_cli)
