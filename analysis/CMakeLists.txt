# analysis: statistics, the report's numbers and its rendering (report_document); depends on core and util.
add_library(gaintune_analysis
  table.cpp
  summary.cpp
  statistics.cpp
  convergence.cpp
  report.cpp
  attainment.cpp
  document.cpp
  report_document.cpp
  coco.cpp
  coco_biobj.cpp
  coco_compare.cpp
)
target_link_libraries(gaintune_analysis PUBLIC gaintune_core gaintune_util nlohmann_json::nlohmann_json PRIVATE Boost::headers)
