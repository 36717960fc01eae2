#pragma once
// The report document of a suite (report.md and report.html through analysis::Document) from
// report.json's numbers (compute_report) and the figures drawn for it.
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "analysis/document.hpp"
#include "core/point_report.hpp"

namespace gaintune::analysis {

/// Figures by name and file (a problem's own figure list, drawn by analysis/plot_series.py).
using Figures = std::vector<std::pair<std::string, std::filesystem::path>>;

/// Points simulated again for the document: their labels, reports and figures.
struct PointsView {
  std::vector<std::string> labels;
  std::vector<PointReport> reports;
  Figures figures;
};

/// What a problem's section shows beyond report.json: the best point against the first
/// reference point (closed loops), and the decision view's points (fronts with picks).
struct ProblemViews {
  Figures closed_loop;
  PointsView decision;
};

struct ReportSummary {
  std::string suite_name;
  std::size_t complete = 0, declared = 0;  // runs
};

/// The document: the suite's heading, one section per problem (figures in `stage`, the tables
/// of final values, ERT, fronts, tests, win rates, closed-loop points), the decision views and
/// the ranking. views[i] belongs to report["problems"][i].
Document report_document(const nlohmann::json& report, const ReportSummary& summary, const std::filesystem::path& stage,
                         const std::vector<ProblemViews>& views);

}  // namespace gaintune::analysis
