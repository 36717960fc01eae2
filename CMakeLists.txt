cmake_minimum_required(VERSION 3.25)
project(gaintune VERSION 0.1.0 LANGUAGES CXX)

# Results must not depend on the machine: no -march=native, no -ffast-math, and no
# floating-point contraction (FMA would change the last bits of every simulation).
# -fno-math-errno only stops libm calls from setting errno (nothing here reads it); it lets the
# compiler treat them as pure, which makes the closed loop ~30 % faster with bit-identical results
# (docs/performance.md).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Installed binaries keep the build's external library directories (MPI's) in their run path,
# next to $ORIGIN-relative ones (cmake/install.cmake).
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-math-errno)
# Eigen must not start its own OpenMP threads inside our parallel batches.
add_compile_definitions(EIGEN_DONT_PARALLELIZE)

option(GAINTUNE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GAINTUNE_BUILD_TESTS "Build the tests" ON)
option(GAINTUNE_BUILD_BENCH "Build the benchmarks" ON)
if(GAINTUNE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen falls back to its own aligned allocator under ASan (it does not trust ASan's malloc to
  # align to 16 bytes; on x86-64 it does). Libraries built without ASan (pagmo2, Ceres) allocate
  # Eigen members with plain malloc, and a destructor inlined here would free them with Eigen's
  # handmade free (a heap-buffer-overflow in pagmo::cmaes' destructor): one allocator for all.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SLEEF REQUIRED IMPORTED_TARGET sleef)  # the closed loop's deterministic vector libm
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)  # FMUs: unpacking the archive (problems/fmu)
find_package(pugixml REQUIRED)  # FMUs: modelDescription.xml
find_package(pagmo 2.18 REQUIRED)  # pagmo2: the exact hypervolume, and the nsga2 / moead anchors
find_package(OpenSSL 3 REQUIRED)  # libcrypto: SHA-256 of the COMPLETE markers (sha256sum-checkable)
find_package(MPI COMPONENTS CXX)  # optional: `mpirun -np K gaintune run SUITE` spreads a suite over ranks  # Boost.Math: distributions and quadrature of the statistics

# The plot scripts need Debian's interpreter (matplotlib, numpy), not the first python3 on PATH.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Interpreter with matplotlib and numpy")

add_subdirectory(core)
add_subdirectory(util)
add_subdirectory(resultstore)
add_subdirectory(problems)
add_subdirectory(optimizers)
add_subdirectory(analysis)
add_subdirectory(suites)
add_subdirectory(cli)
option(GAINTUNE_BUILD_PYTHON "Build the Python package (pybind11)" ON)
if(GAINTUNE_BUILD_PYTHON AND NOT GAINTUNE_SANITIZE)  # an ASan module would need libasan preloaded into python
  add_subdirectory(python)
endif()

if(GAINTUNE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GAINTUNE_BUILD_BENCH AND NOT GAINTUNE_SANITIZE)
  add_subdirectory(bench)
endif()

# cmake --install: the CLI, the libraries, the public headers, the CMake package, the plugins,
# the plot scripts and the Python package, relocatable into any prefix (docs/extending.md).
include(cmake/install.cmake)
