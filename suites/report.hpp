#pragma once
// A suite's report from its result files alone (it can run on another machine): report.json
// (every number), report.md and a self-contained report.html (images embedded), figures drawn
// by analysis/plot_report.py and, for problems with a point report (closed loops), the best
// point next to the reference point by analysis/plot_series.py.
#include <filesystem>
#include <iosfwd>
#include <string>

#include "analysis/report.hpp"
#include "resultstore/run_files.hpp"

namespace gaintune::suites {

/// The report's record of a suite run from its decoded result.json (InputError naming
/// DIR/result.json if it is not a suite run's).
analysis::RunRecord suite_run_record(const results::StoredResult& result, const std::filesystem::path& dir);

/// `gaintune report DIR [--out REPORT_DIR] [--ioh IOH_DIR] [--quiet]`; returns the exit status
/// (InputError for bad input).
/// With `coco` non-empty, also COCO's data format of every optimizer over the suite's bbob
/// problems, one folder each under it (docs/bbob.md).
int run_report(const std::string& dir_text, const std::string& out_text, const std::string& ioh, bool quiet,
               std::ostream& out, const std::string& coco = "", bool coco_only = false);

}  // namespace gaintune::suites
