find_package(benchmark REQUIRED)
add_executable(bench_pvtol bench_pvtol.cpp)
target_link_libraries(bench_pvtol PRIVATE gaintune_problems benchmark::benchmark OpenMP::OpenMP_CXX)
add_executable(bench_optimizers bench_optimizers.cpp)
target_link_libraries(bench_optimizers PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,gaintune_problems>"
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,gaintune_optimizers>" benchmark::benchmark OpenMP::OpenMP_CXX)
add_executable(bench_pid bench_pid.cpp)
target_link_libraries(bench_pid PRIVATE gaintune_problems benchmark::benchmark)
# bench/bench_python.py's C++ baseline: the same batch without the binding.
add_executable(bench_batch bench_batch.cpp)
target_link_libraries(bench_batch PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,gaintune_problems>" OpenMP::OpenMP_CXX)
