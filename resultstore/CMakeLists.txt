# resultstore: the results module — the run-directory format (a unit of files with a COMPLETE
# marker, result.json, trace.csv, manifest.json), its one writer and its one reader; depends on
# core only.
add_library(gaintune_results STATIC
  run_dir.cpp
  run_files.cpp
)
target_link_libraries(gaintune_results PUBLIC gaintune_core gaintune_util nlohmann_json::nlohmann_json)
