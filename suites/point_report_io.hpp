#pragma once
// A problem's point report (core/point_report.hpp) as JSON, as tables and as figures, for
// `simulate`, `tune` and `report` — the same for every problem that offers one.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/table.hpp"
#include "core/point_report.hpp"
#include "core/problem.hpp"
#include "resultstore/run_files.hpp"

namespace gaintune::suites {

/// The directory of the plot scripts ($GAINTUNE_ANALYSIS_DIR or the source tree's analysis/).
std::string analysis_dir();
/// Runs Debian's python3 with `args` (a plot script and its arguments), stdout discarded;
/// std::runtime_error naming the script and its exit status if it fails.
void run_python(const std::vector<std::string>& args);

/// The report of the point `x` as result.json stores it (results::point_record_json writes it).
results::PointRecord point_record(const Problem& problem, std::span<const double> x, const PointReport& rep);
/// A series as {"channels": [...], "rows": [[...], ...]} (non-finite values as null), with only
/// `channels` (in that order) when not empty; a name that is not a channel: std::out_of_range.
nlohmann::json series_json(const TimeSeries& s, const std::vector<std::string>& channels = {});
/// Metrics of several reports side by side: metric | label 1 | label 2 ... | meaning.
analysis::Table metrics_table(const std::vector<std::string>& labels, const std::vector<const PointReport*>& reports);
/// Decision variables of several points side by side, with the box.
analysis::Table variables_table(const Problem& problem, const std::vector<std::string>& labels,
                                const std::vector<std::vector<double>>& points);

/// For a problem with a reporter: the best point next to every reference point — tables on
/// `out` and result.json's closed_loop block.
results::ClosedLoopRecord closed_loop_record(const Problem& problem, std::span<const double> best, std::ostream& out);

/// Writes each labelled report's series as DIR/<label>.<series>.csv and draws the figures of the
/// first report (overlaying every label) with analysis/plot_series.py into DIR. Returns the
/// figure files (name, path). Nothing is drawn for a report without figures.
std::vector<std::pair<std::string, std::filesystem::path>> draw_figures(const std::filesystem::path& dir,
                                                                       const std::vector<std::string>& labels,
                                                                       const std::vector<const PointReport*>& reports,
                                                                       const std::string& what);

}  // namespace gaintune::suites
