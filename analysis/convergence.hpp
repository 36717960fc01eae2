#pragma once
// Convergence across seeds (COCO conventions, docs/design/benchmarking.md §1.5): best-so-far
// curves on a common evaluation grid, runtimes to targets, the expected running time (ERT/aRT)
// with a bootstrap interval, and the runtime ECDF over (run, target) pairs.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/evaluation.hpp"

namespace gaintune::analysis {

/// One run as its result file holds it: the best-so-far trace (an entry at every improvement,
/// evaluations counted from 1) and the evaluations it used.
struct RunTrace {
  std::vector<TracePoint> trace;
  std::size_t evaluations = 0;
};

/// Best f after `evals` evaluations (+inf before the first).
double best_at(const RunTrace& run, std::size_t evals);
/// The first evaluation count at which best f <= target; nullopt if never.
std::optional<std::size_t> runtime_to(const RunTrace& run, double target);

/// 1 ... max_evals, about `per_decade` log-spaced integers per decade, strictly increasing, the
/// last one max_evals.
std::vector<std::size_t> log_grid(std::size_t max_evals, std::size_t per_decade = 10);
/// `count` targets log-spaced from hi down to lo (hi > lo > 0), hi first.
std::vector<double> log_targets(double hi, double lo, std::size_t count);

/// Quantiles (type 7) and mean ± sd of best f across runs at each grid point. Before a run's
/// first evaluation its value is +inf: quantiles then may be inf, and mean and sd are inf until
/// every run has a value.
struct CurveBand {
  std::vector<std::size_t> evals;
  std::vector<double> median, q1, q3, mean, sd;
};
CurveBand convergence_band(const std::vector<RunTrace>& runs, const std::vector<std::size_t>& grid);

/// ERT (aRT) to a target: the evaluations of all runs up to the target (a failed run counts all
/// its evaluations) divided by the number of successes; +inf without success. The interval is
/// the 10th-90th percentile of `resamples` runtimes of simulated restarts (COCO's bootstrap:
/// runs drawn with replacement until a success; seeded); +inf without success; with no
/// resamples, low = high = ert.
struct Ert {
  double ert = 0.0;
  std::size_t successes = 0, runs = 0;
  double low = 0.0, high = 0.0;
};
Ert expected_runtime(const std::vector<RunTrace>& runs, double target, std::uint64_t seed, std::size_t resamples = 1000);

/// Runtime ECDF: for each budget, the fraction of (run, target) pairs whose target was reached
/// within that many evaluations (unsolved pairs never count).
std::vector<double> runtime_ecdf(const std::vector<RunTrace>& runs, const std::vector<double>& targets,
                                 const std::vector<std::size_t>& budgets);

}  // namespace gaintune::analysis
