find_package(Catch2 2 REQUIRED)
include(Catch)

# Catch2's main, compiled once.
add_library(gaintune_catch_main OBJECT catch_main.cpp)
target_link_libraries(gaintune_catch_main PUBLIC Catch2::Catch2)

# gaintune_add_test(NAME SOURCES... LIBS ... [LABELS ...]): one executable, one ctest entry per
# Catch2 test case. Label "fast" = also run under the sanitizer preset.
function(gaintune_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE gaintune_catch_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE GAINTUNE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  catch_discover_tests(${name} TEST_PREFIX "${name}: " PROPERTIES LABELS "${T_LABELS}")
endfunction()

gaintune_add_test(test_core SOURCES test_core.cpp LIBS gaintune_core gaintune_analysis Eigen3::Eigen LABELS fast)
gaintune_add_test(test_pvtol_model SOURCES test_pvtol_model.cpp LIBS gaintune_problems LABELS fast)
gaintune_add_test(test_pvtol_closed_loop SOURCES test_pvtol_closed_loop.cpp
  LIBS gaintune_problems OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json LABELS fast)
gaintune_add_test(test_cli SOURCES test_cli.cpp LIBS gaintune_experiments LABELS fast)
gaintune_add_test(test_benchmarks SOURCES test_benchmarks.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,gaintune_problems>" nlohmann_json::nlohmann_json LABELS fast)
set(GAINTUNE_ALL_LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,gaintune_problems>"
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,gaintune_optimizers>" gaintune_analysis)
gaintune_add_test(test_framework SOURCES test_framework.cpp LIBS ${GAINTUNE_ALL_LIBS} LABELS fast)
gaintune_add_test(test_optimizers SOURCES test_optimizers.cpp LIBS ${GAINTUNE_ALL_LIBS} LABELS optimizers)
