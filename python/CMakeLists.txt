# python: the `gaintune` Python package (docs/python.md) — the native module `_gaintune`, built
# with Debian's pybind11 against /usr/bin/python3, and the pure-Python layer beside it. The build
# tree's python/ is importable as it is: PYTHONPATH=build/release/python.
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE ${Python3_EXECUTABLE})
find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 2.10 CONFIG REQUIRED)

# NO_EXTRAS: no LTO (its serial-compilation notes would be the build's only warnings); hidden symbols as usual.
pybind11_add_module(_gaintune MODULE NO_EXTRAS module.cpp problem.cpp)
set_target_properties(_gaintune PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(_gaintune PRIVATE gaintune_suites)
set_target_properties(_gaintune PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/gaintune)

# The pure-Python files are copied next to the module at every build (configure_file would miss
# edits made after configuring).
set(GAINTUNE_PY_SOURCES gaintune/__init__.py)
foreach(f ${GAINTUNE_PY_SOURCES})
  add_custom_command(TARGET _gaintune POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${CMAKE_CURRENT_BINARY_DIR}/${f})
endforeach()

# Installed as PREFIX/lib/python3/dist-packages/gaintune (Debian's layout; PYTHONPATH names
# that directory for another prefix), finding the libraries in PREFIX/lib.
include(GNUInstallDirs)
set_target_properties(_gaintune PROPERTIES INSTALL_RPATH "$ORIGIN/../../..")
install(TARGETS _gaintune LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/gaintune)
install(FILES ${GAINTUNE_PY_SOURCES} DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/gaintune)
