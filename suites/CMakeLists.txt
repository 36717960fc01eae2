# suites: the suite library — suites and studies (the TOML data of experiments/), the runner
# with its cohorts, MPI ranks and schedule, the run driver of `tune` and `rerun`, result rows and
# the report of a suite's output. Namespace gaintune::suites; the CLI (cli/) and the Python
# package (python/) call it.
add_library(gaintune_suites
  point_report_io.cpp
  points.cpp
  run_io.cpp
  plugins.cpp
  inputs.cpp
  run_driver.cpp
  suite.cpp
  study.cpp
  results.cpp
  runner.cpp
  ranks.cpp
  cohorts.cpp
  schedule.cpp
  report.cpp
)
# The revision the binary is built from, for suite manifests: regenerated at every build
# (cmake/git_revision.cmake), so a build after a commit never records an older revision.
set(GAINTUNE_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_target(gaintune_git_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${GAINTUNE_GENERATED}/git_revision.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${GAINTUNE_GENERATED}/git_revision.hpp
  VERBATIM)
add_dependencies(gaintune_suites gaintune_git_revision)
target_include_directories(gaintune_suites PRIVATE ${GAINTUNE_GENERATED})
# `report`, `simulate` and `tune` run the plot scripts of analysis/ with Debian's interpreter (matplotlib, numpy).
set_source_files_properties(point_report_io.cpp PROPERTIES COMPILE_DEFINITIONS
  "GAINTUNE_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";GAINTUNE_PYTHON=\"${Python3_EXECUTABLE}\"")
# The self-registering libraries are linked whole: their registrars are never referenced.
target_link_libraries(gaintune_suites PUBLIC
  gaintune_core
  gaintune_problems
  gaintune_optimizers
  gaintune_analysis
  gaintune_results
  gaintune_util
  nlohmann_json::nlohmann_json PRIVATE tomlplusplus::tomlplusplus Boost::headers)

if(MPI_CXX_FOUND)
  target_link_libraries(gaintune_suites PUBLIC MPI::MPI_CXX)
  target_compile_definitions(gaintune_suites PRIVATE GAINTUNE_WITH_MPI)
endif()
