# problems: the closed-loop layer (closed_loop/: lanes, lockstep batches, metrics, the problem
# adapter — public headers, installed), the PVTOL and PID closed loops and the benchmark
# functions; depends on core only. A shared library: loading it registers the built-in problems
# (no whole-archive linking), and a problem plugin that links it (gaintune::problems) shares the
# copy the program loaded, so nothing registers twice.
add_library(gaintune_problems SHARED
  closed_loop/time_grid.cpp
  closed_loop/parameters.cpp
  closed_loop/problem.cpp
  closed_loop/simd.cpp
  closed_loop/vecmath_avx.cpp
  closed_loop/vecmath_avx512.cpp
  pvtol/params.cpp
  pvtol/trajectory.cpp
  pvtol/disturbance.cpp
  pvtol/scenario.cpp
  pvtol/simulator.cpp
  pvtol/kernel.cpp
  pvtol/problem.cpp
  pvtol/robust.cpp
  pvtol/dispatch.cpp
  pvtol/report.cpp
  benchmarks/bbob.cpp
  benchmarks/bbob_functions.cpp
  benchmarks/bbob_biobj.cpp
  benchmarks/textbook.cpp
  benchmarks/constrained.cpp
  benchmarks/multiobjective.cpp
  linear_loop/plant.cpp
  linear_loop/loop.cpp
  linear_loop/loop_batch.cpp
  linear_loop/loop_metrics.cpp
  linear_loop/rules.cpp
  pid/problem.cpp
  lti/model.cpp
  lti/plant_file.cpp
  lti/problem.cpp
  lti/mimo.cpp
  fmu/fmu.cpp
  fmu/supervisor.cpp
  fmu/problem.cpp
  catalog.cpp
)
target_link_libraries(gaintune_problems PUBLIC gaintune_core Eigen3::Eigen PkgConfig::SLEEF PRIVATE Boost::headers tomlplusplus::tomlplusplus
                      PkgConfig::LIBZIP pugixml::pugixml ${CMAKE_DL_LIBS})
# The lanes give the scalar bits only without FMA contraction: so for every user of the layer.
target_compile_options(gaintune_problems INTERFACE -ffp-contract=off)
set_target_properties(gaintune_problems PROPERTIES EXPORT_NAME problems)
# Calls inside the library bind to its own functions (no PLT hop in the closed loop).
target_link_options(gaintune_problems PRIVATE -Wl,-Bsymbolic-functions)
# A program that only reaches the built-in problems through the registry still needs the library
# loaded: no --as-needed for its users (the linker would drop a library nothing calls directly).
target_link_options(gaintune_problems INTERFACE "LINKER:--no-as-needed")
# SLEEF's 4- and 8-lane functions are declared for AVX / AVX-512 builds only: their wrappers
# are compiled for those instruction sets, alone in their files (closed_loop/vecmath.hpp).
set_source_files_properties(closed_loop/vecmath_avx.cpp PROPERTIES COMPILE_OPTIONS -mavx)
set_source_files_properties(closed_loop/vecmath_avx512.cpp PROPERTIES COMPILE_OPTIONS -mavx512f)
# The lane kernels' vector helpers are inlined into one function per target (AVX2, AVX-512),
# never called across targets: GCC's note that their ABI would differ there does not apply.
# -fno-math-errno: sqrt need not set errno (its result is the same), so it can stay in registers.
set_source_files_properties(pvtol/kernel.cpp linear_loop/loop_batch.cpp PROPERTIES COMPILE_OPTIONS "-Wno-psabi;-fno-math-errno")
