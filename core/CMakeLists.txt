# core: interfaces and utilities; depends on nothing of ours.
add_library(gaintune_core
  parse.cpp
  atomic_file.cpp
)
target_include_directories(gaintune_core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(gaintune_core PUBLIC cxx_std_20)
