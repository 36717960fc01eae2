find_package(benchmark REQUIRED)
add_executable(bench_pvtol bench_pvtol.cpp)
target_link_libraries(bench_pvtol PRIVATE gaintune_problems benchmark::benchmark OpenMP::OpenMP_CXX)
