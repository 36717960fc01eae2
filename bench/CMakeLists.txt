find_package(benchmark REQUIRED)
add_executable(bench_pvtol bench_pvtol.cpp)
target_link_libraries(bench_pvtol PRIVATE gaintune_problems benchmark::benchmark OpenMP::OpenMP_CXX)
add_executable(bench_optimizers bench_optimizers.cpp)
target_link_libraries(bench_optimizers PRIVATE gaintune_problems gaintune_optimizers benchmark::benchmark OpenMP::OpenMP_CXX)
add_executable(bench_pid bench_pid.cpp)
target_link_libraries(bench_pid PRIVATE gaintune_problems benchmark::benchmark)
# bench/bench_python.py's C++ baseline: the same batch without the binding.
add_executable(bench_batch bench_batch.cpp)
target_link_libraries(bench_batch PRIVATE gaintune_problems OpenMP::OpenMP_CXX)
# A plugin's kernel against the same source compiled into the tree (examples/quadrotor/quadrotor.cpp
# with the tree's flags; the plugin is loaded from GAINTUNE_BENCH_PLUGIN). The example includes
# <gaintune/...> as an installed project does: an include directory whose gaintune/ is the source tree.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/include)
file(CREATE_LINK ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/include/gaintune SYMBOLIC)
add_executable(bench_plugin_kernel bench_plugin_kernel.cpp ${PROJECT_SOURCE_DIR}/examples/quadrotor/quadrotor.cpp)
target_include_directories(bench_plugin_kernel PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/include)
target_compile_options(bench_plugin_kernel PRIVATE -Wno-psabi)
target_link_libraries(bench_plugin_kernel PRIVATE gaintune_problems benchmark::benchmark)
add_executable(bench_lti bench_lti.cpp)
target_link_libraries(bench_lti PRIVATE gaintune_problems benchmark::benchmark)
add_executable(bench_fmu bench_fmu.cpp)
target_link_libraries(bench_fmu PRIVATE gaintune_problems benchmark::benchmark)
add_dependencies(bench_fmu test_fmus)
