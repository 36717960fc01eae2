# analysis: statistics and report formatting; depends on core only.
add_library(gaintune_analysis
  table.cpp
  summary.cpp
  statistics.cpp
  convergence.cpp
  report.cpp
  attainment.cpp
  document.cpp
)
target_link_libraries(gaintune_analysis PUBLIC gaintune_core gaintune_util nlohmann_json::nlohmann_json PRIVATE Boost::headers)
