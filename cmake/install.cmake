# What `cmake --install BUILD --prefix PREFIX` puts under PREFIX (docs/extending.md):
#   bin/gaintune                                  the CLI
#   lib/libgaintune_{core,problems,optimizers}.so the libraries (.so.VERSION, soname .so.MAJOR.MINOR; exported targets gaintune::core,
#                                                 gaintune::problems — the closed-loop layer and
#                                                 the built-in problems —, gaintune::optimizers)
#   lib/gaintune/plugins/de.so                    the example optimizer plugin
#   lib/cmake/gaintune/                           gaintuneConfig.cmake, gaintuneConfigVersion.cmake
#   include/gaintune/                             the public core/*.hpp, problems/closed_loop/*.hpp, gaintune_version.hpp
#   share/gaintune/analysis/                      the plot scripts reports run (not the paper_* scripts of the
#                                                 repository's paper reproduction: scripts/)
#   lib/python3/dist-packages/gaintune/           the Python package (with GAINTUNE_BUILD_PYTHON)
# Every binary finds its libraries relative to itself ($ORIGIN), so the tree can be moved.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(GAINTUNE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/gaintune)
set_target_properties(gaintune PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set_target_properties(gaintune_core gaintune_problems gaintune_optimizers PROPERTIES INSTALL_RPATH "$ORIGIN")
# VERSION and SOVERSION: libgaintune_core.so.0.1.0, its soname .so.0.1 (while the major is 0 the
# minor version is the ABI: docs/extending.md, "The installed package").
set_target_properties(gaintune_core gaintune_problems gaintune_optimizers PROPERTIES VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
set_target_properties(gaintune_plugin_de PROPERTIES INSTALL_RPATH "$ORIGIN/../..")

install(TARGETS gaintune_core gaintune_problems gaintune_optimizers EXPORT gaintuneTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS gaintune RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS gaintune_plugin_de LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/gaintune/plugins)
# The public core headers: what a problem or optimizer plugin includes and what those include
# (the rest of core/ — the plugin boundary, pooled evaluation, interrupts, build records, goals,
# TOML options — is the framework's own). tests/install_package.sh checks that each compiles
# alone from the prefix.
set(GAINTUNE_PUBLIC_CORE_HEADERS budget error evaluation fastmath optimizer options pareto parse plugin point_report
    problem registry rk4 rng)
foreach(h ${GAINTUNE_PUBLIC_CORE_HEADERS})
  install(FILES ${PROJECT_SOURCE_DIR}/core/${h}.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gaintune/core)
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/problems/closed_loop/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gaintune/problems/closed_loop
        FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/generated/gaintune_version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gaintune)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/analysis/ DESTINATION ${CMAKE_INSTALL_DATADIR}/gaintune/analysis
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE PATTERN "paper_*" EXCLUDE)

install(EXPORT gaintuneTargets NAMESPACE gaintune:: DESTINATION ${GAINTUNE_INSTALL_CMAKEDIR})
file(READ ${PROJECT_SOURCE_DIR}/core/plugin.hpp GAINTUNE_PLUGIN_HEADER)
string(REGEX MATCH "#define GAINTUNE_PLUGIN_ABI_VERSION ([0-9]+)u" _ ${GAINTUNE_PLUGIN_HEADER})
set(GAINTUNE_PLUGIN_ABI ${CMAKE_MATCH_1})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/gaintuneConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/gaintuneConfig.cmake INSTALL_DESTINATION ${GAINTUNE_INSTALL_CMAKEDIR}
                              PATH_VARS CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gaintuneConfigVersion.cmake VERSION ${PROJECT_VERSION}
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gaintuneConfig.cmake ${PROJECT_BINARY_DIR}/gaintuneConfigVersion.cmake
        DESTINATION ${GAINTUNE_INSTALL_CMAKEDIR})
