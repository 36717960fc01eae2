# util: files and hashing — atomic writes of regular files only, checked reads (no symlinks, no
# devices), staging folders installed as a unit, SHA-256 (OpenSSL) and FNV-1a. Depends on core's
# error vocabulary only (core/error.hpp); resultstore, analysis and the suite library use it.
add_library(gaintune_util STATIC
  files.cpp
  json_file.cpp
)
target_link_libraries(gaintune_util PUBLIC gaintune_core nlohmann_json::nlohmann_json PRIVATE OpenSSL::Crypto)
