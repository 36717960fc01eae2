find_package(Catch2 2 REQUIRED)
include(Catch)

# Catch2's main, compiled once.
add_library(gaintune_catch_main OBJECT catch_main.cpp)
# GCC 12 reports a false -Wmaybe-uninitialized inside libstdc++'s <regex>, which Catch2's main
# instantiates (a known GCC 12 false positive); not our code, so silenced for this one file only.
set_source_files_properties(catch_main.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
target_link_libraries(gaintune_catch_main PUBLIC Catch2::Catch2)

# gaintune_add_test(NAME SOURCES... LIBS ...): one executable, one ctest entry per Catch2 test
# case. Test cases tagged [slow] get the label "slow", all others "fast"; the sanitizer preset
# runs the "fast" ones.
function(gaintune_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE gaintune_catch_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE GAINTUNE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  # "-w NoTests": a ctest entry whose spec matches no test case fails (a test name containing ';'
  # would be split by CMake into two entries that match nothing and "pass" silently).
  catch_discover_tests(${name} TEST_SPEC "~[slow]" TEST_PREFIX "${name}: " EXTRA_ARGS -w NoTests PROPERTIES LABELS "fast")
  # The slow spec only where a source has a [slow] test: an empty discovery makes CMake warn
  # "contains no tests!" at every build.
  set(has_slow FALSE)
  foreach(src ${T_SOURCES})
    file(READ ${CMAKE_CURRENT_SOURCE_DIR}/${src} text)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${src})
    string(FIND "${text}" "[slow]" at)
    if(NOT at EQUAL -1)
      set(has_slow TRUE)
    endif()
  endforeach()
  if(has_slow)
    catch_discover_tests(${name} TEST_SPEC "[slow]" TEST_PREFIX "${name}: " EXTRA_ARGS -w NoTests PROPERTIES LABELS "slow")
  endif()
endfunction()

gaintune_add_test(test_core SOURCES test_core.cpp LIBS gaintune_core gaintune_util gaintune_analysis Eigen3::Eigen)
gaintune_add_test(test_pvtol_model SOURCES test_pvtol_model.cpp LIBS gaintune_problems)
gaintune_add_test(test_pvtol_closed_loop SOURCES test_pvtol_closed_loop.cpp
  LIBS gaintune_problems OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
gaintune_add_test(test_pvtol_batch SOURCES test_pvtol_batch.cpp LIBS gaintune_problems)
# Lanes<4> and Lanes<8> in plain (SSE2) code: GCC notes their ABI on AVX targets; not used there.
set_source_files_properties(test_pvtol_batch.cpp PROPERTIES COMPILE_OPTIONS -Wno-psabi)
if(NOT GAINTUNE_SANITIZE)  # ASan owns operator new; counting allocations needs our own
  gaintune_add_test(test_alloc SOURCES test_alloc.cpp alloc_counter.cpp LIBS gaintune_problems)
endif()
gaintune_add_test(test_cli SOURCES test_cli.cpp LIBS gaintune_cli)
gaintune_add_test(test_reliability SOURCES test_reliability.cpp LIBS gaintune_cli)
target_compile_definitions(test_reliability PRIVATE GAINTUNE_TEST_PLUGIN="$<TARGET_FILE:gaintune_plugin_de>")
add_dependencies(test_reliability gaintune_plugin_de)
gaintune_add_test(test_specs SOURCES test_specs.cpp LIBS gaintune_cli)
target_compile_definitions(test_specs PRIVATE GAINTUNE_FMU_DIR="${CMAKE_BINARY_DIR}/fmus")
add_dependencies(test_specs test_fmus)
gaintune_add_test(test_statistics SOURCES test_statistics.cpp LIBS gaintune_analysis nlohmann_json::nlohmann_json)
gaintune_add_test(test_benchmarks SOURCES test_benchmarks.cpp
  LIBS gaintune_problems gaintune_optimizers nlohmann_json::nlohmann_json)
set(GAINTUNE_ALL_LIBS gaintune_problems gaintune_optimizers gaintune_analysis)
gaintune_add_test(test_framework SOURCES test_framework.cpp LIBS ${GAINTUNE_ALL_LIBS})
gaintune_add_test(test_optimizers SOURCES test_optimizers.cpp LIBS ${GAINTUNE_ALL_LIBS})
gaintune_add_test(test_constraints SOURCES test_constraints.cpp LIBS ${GAINTUNE_ALL_LIBS})
gaintune_add_test(test_pid SOURCES test_pid.cpp LIBS ${GAINTUNE_ALL_LIBS})
gaintune_add_test(test_lti SOURCES test_lti.cpp LIBS ${GAINTUNE_ALL_LIBS})
gaintune_add_test(test_fmu SOURCES test_fmu.cpp LIBS ${GAINTUNE_ALL_LIBS})
target_compile_definitions(test_fmu PRIVATE GAINTUNE_FMU_DIR="${CMAKE_BINARY_DIR}/fmus")
add_dependencies(test_fmu test_fmus)
gaintune_add_test(test_capping SOURCES test_capping.cpp LIBS ${GAINTUNE_ALL_LIBS})
gaintune_add_test(test_multiobjective SOURCES test_multiobjective.cpp LIBS gaintune_suites)
target_compile_definitions(test_capping PRIVATE GAINTUNE_TEST_PLUGIN="$<TARGET_FILE:gaintune_plugin_de>")
add_dependencies(test_capping gaintune_plugin_de)

# Plugins: the example plugin runs through the real binary; three broken ones are refused.
foreach(bad MISSING_SYMBOL VERSION DUPLICATE PROBLEM_DUPLICATE)
  string(TOLOWER ${bad} lower)
  add_library(bad_plugin_${lower} MODULE plugins/bad_plugins.cpp)
  target_compile_definitions(bad_plugin_${lower} PRIVATE BAD_${bad})
  target_link_libraries(bad_plugin_${lower} PRIVATE gaintune_core)
  set_target_properties(bad_plugin_${lower} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bad_plugins")
endforeach()
# The plugin boundary: a plugin that misbehaves on request, and four with bad problem names.
add_library(misbehaving_plugin MODULE plugins/misbehaving_plugin.cpp)
target_link_libraries(misbehaving_plugin PRIVATE gaintune_core)
set_target_properties(misbehaving_plugin PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bad_plugins")
foreach(bad NAME_COMMA NAME_PYTHON NAME_DOTS TWICE)
  string(TOLOWER ${bad} lower)
  add_library(bad_${lower} MODULE plugins/misbehaving_plugin.cpp)
  target_compile_definitions(bad_${lower} PRIVATE BAD_${bad})
  target_link_libraries(bad_${lower} PRIVATE gaintune_core)
  set_target_properties(bad_${lower} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bad_plugins")
endforeach()
add_test(NAME "plugin: a misbehaving plugin (null, throw of anything, NaN, inf, bad names) ends in one line, exit 2, nothing left"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plugin_boundary.sh $<TARGET_FILE:gaintune> $<TARGET_FILE:misbehaving_plugin>
          ${CMAKE_BINARY_DIR}/bad_plugins ${CMAKE_BINARY_DIR}/test_out/plugin_boundary)
set_tests_properties("plugin: a misbehaving plugin (null, throw of anything, NaN, inf, bad names) ends in one line, exit 2, nothing left"
  PROPERTIES LABELS "fast")
add_test(NAME "fmu: an FMU that crashes, calls exit() or hangs: one line, non-zero status, no unpacked copy left; Ctrl-C removes the run"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fmu_misbehave.sh $<TARGET_FILE:gaintune> ${CMAKE_BINARY_DIR}/fmus ${CMAKE_BINARY_DIR}/test_out/fmu_misbehave)
set_tests_properties("fmu: an FMU that crashes, calls exit() or hangs: one line, non-zero status, no unpacked copy left; Ctrl-C removes the run"
  PROPERTIES LABELS "fast")
set(expect ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.sh)
add_test(NAME "plugin: example loads with --plugin and runs"
  COMMAND sh -c "rm -rf \"$1\" && exec \"$0\" 0 'tune de: 600/600' \"$2\" --plugin \"$3\" tune --problem sphere:dim=4 --optimizer de --budget 600 --out \"$1\""
          ${expect} ${CMAKE_BINARY_DIR}/test_out/plugin_de $<TARGET_FILE:gaintune> $<TARGET_FILE:gaintune_plugin_de>)
add_test(NAME "plugin: --plugin-dir and GAINTUNE_PLUGIN_PATH list it"
  COMMAND sh -c "$<TARGET_FILE:gaintune> --plugin-dir ${CMAKE_BINARY_DIR}/plugins optimizers | grep -q '^de — ' && GAINTUNE_PLUGIN_PATH=${CMAKE_BINARY_DIR}/plugins $<TARGET_FILE:gaintune> optimizers | grep -q 'plugin .*de.so'")
add_test(NAME "cli: a bad GAINTUNE_SIMD is refused before anything runs"
  COMMAND ${expect} 2 "^gaintune: error: GAINTUNE_SIMD: unknown SIMD path 'avx3' \\(allowed: auto, scalar, sse2"
          env GAINTUNE_SIMD=avx3 $<TARGET_FILE:gaintune> tune --problem sphere --optimizer random --budget 10
          --out ${CMAKE_BINARY_DIR}/test_out/bad_simd)
add_test(NAME "plugin: missing entry point is refused"
  COMMAND ${expect} 2 "^gaintune: error: plugin '.*bad_plugin_missing_symbol.so': no symbol 'gaintune_plugin_entry'"
          $<TARGET_FILE:gaintune> --plugin $<TARGET_FILE:bad_plugin_missing_symbol> optimizers)
add_test(NAME "plugin: wrong ABI version is refused"
  COMMAND ${expect} 2 "^gaintune: error: plugin '.*bad_plugin_version.so': plugin ABI version 99, this gaintune supports 11"
          $<TARGET_FILE:gaintune> --plugin $<TARGET_FILE:bad_plugin_version> optimizers)
add_test(NAME "plugin: duplicate name is refused"
  COMMAND ${expect} 2 "^gaintune: error: plugin '.*bad_plugin_duplicate.so': optimizer 'fa' is already registered \\(by builtin\\)"
          $<TARGET_FILE:gaintune> --plugin $<TARGET_FILE:bad_plugin_duplicate> optimizers)
add_test(NAME "plugin: a problem name already taken is refused"
  COMMAND ${expect} 2 "^gaintune: error: plugin '.*bad_plugin_problem_duplicate.so': problem 'pvtol' is already registered \\(by builtin\\)"
          $<TARGET_FILE:gaintune> --plugin $<TARGET_FILE:bad_plugin_problem_duplicate> problems)
add_test(NAME "plugin: a suite naming a missing or refused plugin is refused at load, nothing written"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/suite_plugins.sh $<TARGET_FILE:gaintune> $<TARGET_FILE:bad_plugin_problem_duplicate>
          ${CMAKE_BINARY_DIR}/test_out/suite_plugins)
add_test(NAME "plugin: a file that is not a library is refused"
  COMMAND ${expect} 2 "^gaintune: error: plugin '.*cli_expect.sh': not a shared object for this machine \\(no ELF header\\)" $<TARGET_FILE:gaintune> --plugin ${expect} optimizers)
add_test(NAME "plugin: a bare name loads the file in the working directory, never one on the library path"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plugin_path.sh $<TARGET_FILE:gaintune> $<TARGET_FILE:gaintune_plugin_de>
          $<TARGET_FILE:bad_plugin_version> ${CMAKE_BINARY_DIR}/test_out/plugin_path)
# A run's files are one unit: SIGKILL between the renames (strace), concurrent runs (flock).
add_test(NAME "run files: a kill between renames leaves no complete unit; concurrent runs refused"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_unit.sh $<TARGET_FILE:gaintune> ${CMAKE_BINARY_DIR}/test_out/run_unit)
# The suite runner: thread- and order-independent results, SIGKILL + --resume, refused reruns.
add_test(NAME "suite runner: 1 vs 2 threads and pooled vs alone identical; killed and resumed identical; changed suite refused"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/suite_resume.sh $<TARGET_FILE:gaintune> ${CMAKE_CURRENT_SOURCE_DIR}/data/suite_small.toml
          ${CMAKE_BINARY_DIR}/test_out/suite_resume)
# The report as a person sees it: headless Chromium renders report.html (scripts/setup installs it).
add_test(NAME "report: report.html in headless Chromium: every image decoded, figures, tables and p-values match"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_browser.sh $<TARGET_FILE:gaintune> ${CMAKE_CURRENT_SOURCE_DIR}/data/suite_small.toml
          ${CMAKE_BINARY_DIR}/test_out/report_browser)
# A killed report stops its plot script and installs nothing (staged outputs).
add_test(NAME "report: a killed report stops its plot script and installs no file"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_kill.sh $<TARGET_FILE:gaintune> ${CMAKE_CURRENT_SOURCE_DIR}/data/suite_small.toml
          ${CMAKE_BINARY_DIR}/test_out/report_kill)
set_tests_properties("report: a killed report stops its plot script and installs no file" PROPERTIES LABELS "fast")
# MPI: 2 and 3 local ranks (as root: --allow-run-as-root --oversubscribe); a missing mpirun fails.
add_test(NAME "suite runner under MPI: 2 and 3 ranks identical to one process; resume across ranks"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_suite.sh $<TARGET_FILE:gaintune> ${CMAKE_CURRENT_SOURCE_DIR}/data/suite_small.toml
          ${CMAKE_BINARY_DIR}/test_out/mpi_suite)
# Studies: thread-, rank- and kill-independent cells, tampered cells refused, an added study.
add_test(NAME "suite studies: 1 vs 2 threads and 1 vs 3 MPI ranks identical; killed and resumed identical; tampered cells refused"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/suite_study.sh $<TARGET_FILE:gaintune> ${CMAKE_CURRENT_SOURCE_DIR}/data/suite_study.toml
          ${CMAKE_BINARY_DIR}/test_out/suite_study)
set_tests_properties("suite studies: 1 vs 2 threads and 1 vs 3 MPI ranks identical; killed and resumed identical; tampered cells refused"
  PROPERTIES LABELS "fast")
if(GAINTUNE_SANITIZE)
  # OpenMPI keeps its MCA components' allocations until exit (by design) and unloads those
  # components, so LeakSanitizer reports leaks it cannot even attribute (<unknown module>). Leak
  # detection is off for this one test; ASan's memory errors and UBSan still check it.
  set_tests_properties("suite runner under MPI: 2 and 3 ranks identical to one process; resume across ranks"
    "suite studies: 1 vs 2 threads and 1 vs 3 MPI ranks identical; killed and resumed identical; tampered cells refused"
    PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
set_tests_properties("suite runner: 1 vs 2 threads and pooled vs alone identical; killed and resumed identical; changed suite refused"
  "suite runner under MPI: 2 and 3 ranks identical to one process; resume across ranks"
  "report: report.html in headless Chromium: every image decoded, figures, tables and p-values match"
  PROPERTIES LABELS "fast")
set_tests_properties("plugin: a bare name loads the file in the working directory, never one on the library path"
  "run files: a kill between renames leaves no complete unit; concurrent runs refused" PROPERTIES LABELS "fast")
set_tests_properties("plugin: example loads with --plugin and runs" "plugin: --plugin-dir and GAINTUNE_PLUGIN_PATH list it"
  "plugin: missing entry point is refused" "plugin: wrong ABI version is refused" "plugin: duplicate name is refused"
  "plugin: a file that is not a library is refused" PROPERTIES LABELS "fast")

# The plot script turns simulate output into the figures (matplotlib from Debian's python3).
add_test(NAME "plots: plot_pvtol.py draws the figures from simulate output"
  COMMAND sh -c "set -e; d=${CMAKE_BINARY_DIR}/test_out/plots; rm -rf $d; \
    $<TARGET_FILE:gaintune> simulate --problem pvtol:controller=hob,horizon=2 --out $d/hob.csv > /dev/null; \
    $<TARGET_FILE:gaintune> simulate --problem pvtol:controller=smc,horizon=2 --out $d/smc.csv > /dev/null; \
    ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/analysis/plot_pvtol.py --out $d hob=$d/hob.csv smc=$d/smc.csv > /dev/null; \
    for f in hob_xy hob_errors hob_inputs hob_sliding hob_disturbance smc_xy compare_xy compare_error compare_u2; do \
      test -s $d/$f.png || { echo missing $f.png; exit 1; }; done; \
    rc=0; ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/analysis/plot_pvtol.py --out $d bad=$d/nope.csv 2> /dev/null || rc=$?;     test $rc -eq 2")
set_tests_properties("plots: plot_pvtol.py draws the figures from simulate output" PROPERTIES LABELS "fast")

# docs/paper-reproduction.md's generator on miniature versions of its suites (about 2 minutes).
add_test(NAME "paper reproduction: the document from miniature suites has every section and claim and regenerates identically"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paper_reproduction.sh $<TARGET_FILE:gaintune> $<TARGET_FILE:gaintune_plugin_de>
          ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test_out/paper_reproduction)

# docs/parameters.md is generated from the problems' own parameter descriptions; it must not drift.
add_test(NAME "docs: parameters.md equals the problems' own descriptions"
  COMMAND env GAINTUNE=$<TARGET_FILE:gaintune> bash ${PROJECT_SOURCE_DIR}/scripts/param-docs --check)
set_tests_properties("docs: parameters.md equals the problems' own descriptions" PROPERTIES LABELS "fast")
# analysis/data/coco_reference.inc is made from COCO's refalgs archives in tests/data/coco.
add_test(NAME "data: the report's best 2009 and best 2016 table equals COCO's refalgs archives"
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/coco-reference --check)
set_tests_properties("data: the report's best 2009 and best 2016 table equals COCO's refalgs archives" PROPERTIES LABELS "fast")
add_test(NAME "cli: --version prints the project's version (project() in CMakeLists.txt)" COMMAND $<TARGET_FILE:gaintune> --version)
set_tests_properties("cli: --version prints the project's version (project() in CMakeLists.txt)" PROPERTIES LABELS "fast"
  PASS_REGULAR_EXPRESSION "^gaintune ${PROJECT_VERSION}\n$")
add_test(NAME "structure: a narrow problem interface, short functions, thin CLI files"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_structure.py ${PROJECT_SOURCE_DIR})
set_tests_properties("structure: a narrow problem interface, short functions, thin CLI files" PROPERTIES LABELS "fast")

# The test FMUs (docs/fmu.md): built and zipped with the build, into ${CMAKE_BINARY_DIR}/fmus.
add_subdirectory(fmu)

# The Python package (python/; docs/python.md): pytest, one ctest entry per file, with the build's
# package on PYTHONPATH and the CLI of the same build for the byte-identity tests.
if(TARGET _gaintune)
  file(GLOB GAINTUNE_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(t ${GAINTUNE_PY_TESTS})
    get_filename_component(n ${t} NAME_WE)
    add_test(NAME "python: ${n}" COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
             WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    set_tests_properties("python: ${n}" PROPERTIES LABELS "python" ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GAINTUNE=$<TARGET_FILE:gaintune>;GAINTUNE_DE_PLUGIN=$<TARGET_FILE:gaintune_plugin_de>;GAINTUNE_FMUS=${CMAKE_BINARY_DIR}/fmus")
  endforeach()
endif()
if(TARGET _gaintune)
  # The example notebook, executed (python3-nbconvert + python3-ipykernel), so it never rots.
  add_test(NAME "python: examples/tuning.ipynb executes"
           COMMAND ${Python3_EXECUTABLE} -m nbconvert --to notebook --execute --ExecutePreprocessor.timeout=600
                   --output-dir ${CMAKE_BINARY_DIR}/test_out/notebook ${PROJECT_SOURCE_DIR}/examples/tuning.ipynb)
  # The installed package (cmake/install.cmake) end to end: a moved prefix, the version, the
  # public headers, examples/quadrotor built and tested out of tree against it, Python from it.
  add_test(NAME "install: a moved prefix builds and runs examples/quadrotor (find_package), Python imports from it"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_package.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR}/test_out/install)
  set_tests_properties("install: a moved prefix builds and runs examples/quadrotor (find_package), Python imports from it"
                       PROPERTIES LABELS "slow" TIMEOUT 900)
  set_tests_properties("python: examples/tuning.ipynb executes" PROPERTIES LABELS "python" ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYDEVD_DISABLE_FILE_VALIDATION=1")
endif()
