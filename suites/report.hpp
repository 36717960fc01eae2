#pragma once
// A suite's report from its result files alone (it can run on another machine): report.json
// (every number), report.md and a self-contained report.html (images embedded), figures drawn
// by analysis/plot_report.py and, for problems with a point report (closed loops), the best
// point next to the reference point by analysis/plot_series.py.
#include <iosfwd>
#include <string>

namespace gaintune::suites {

/// `gaintune report DIR [--out REPORT_DIR] [--ioh IOH_DIR] [--quiet]`; returns the exit status
/// (InputError for bad input).
int run_report(const std::string& dir_text, const std::string& out_text, const std::string& ioh, bool quiet,
               std::ostream& out);

}  // namespace gaintune::suites
