#pragma once
// Points of a problem chosen by the user (`gaintune simulate`, docs/multiobjective.md's decision
// view): a reference point with variable assignments, a JSON file of points, a front run's
// archive point that meets requirements with the least of one objective.
#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

#include "core/problem.hpp"

namespace gaintune::suites {

/// The archive point of the front run in `front_dir` that meets every requirement of `pick` (on
/// objective names) with the least value of `least` (default: the first objective); the first
/// to arrive wins ties. InputError if the run is not a front or no feasible point meets `pick`.
struct FrontPick {
  std::vector<double> x;
  std::string spec;         // the run's problem
  std::string description;  // "front point: evaluation N of DIR, f0 = ..., ..."
};
FrontPick pick_from_front(const std::string& front_dir, const std::string& pick, const std::string& least);

/// A problem without a point report (a benchmark function): its objectives, f - f* and
/// constraints at x as text (or one JSON object), after `chosen` when not empty.
void print_point_value(const Problem& problem, const std::vector<double>& x, const std::string& chosen, bool json, std::ostream& out);

/// The best point of the complete run in `run_path` (its folder or its result.json) and the
/// run's problem, its plugins and input files checked as for rerun.
FrontPick best_of_run(const std::string& run_path);

/// The named reference point (the problem's first when `reference` is empty; the box centre if
/// it has none); InputError naming the reference points for an unknown name.
std::vector<double> reference_point(const Problem& problem, const std::string& reference);
/// `x` with the assignments "name=value" applied; InputError naming the variables.
std::vector<double> assign_point(const Problem& problem, std::vector<double> x, const std::vector<std::string>& assignments);
/// The points of a JSON file: an array of objects {variable: value}, the rest from `base`.
/// InputError naming the file, the entry and the variables.
std::vector<std::vector<double>> points_from_file(const Problem& problem, const std::string& file, const std::vector<double>& base);
/// Every point's report as one JSON line, in order (evaluated in parallel on `threads` threads,
/// each line depending on its point only; with `series`, that series too), streamed to `out`.
void report_points(const Problem& problem, const PointReporter& reporter, const std::vector<std::vector<double>>& points,
                   std::size_t every, const std::string& series, int threads, std::ostream& out);

}  // namespace gaintune::suites
