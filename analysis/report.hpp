#pragma once
// The numbers of a suite report (`gaintune report`), computed from the result files alone:
// per problem and budget, each optimizer's convergence band, final values, ERT to targets, the
// runtime ECDF, pairwise tests with Holm correction and effect sizes, the win-rate matrix; over
// problems, Friedman mean ranks and Nemenyi's critical difference. Everything the report shows
// is in the JSON this produces (report.json); plots and HTML only display it.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/optimizer.hpp"

#include "analysis/convergence.hpp"

namespace gaintune::analysis {

/// A run's identity in COCO's suites (bbob, bbob-biobj; docs/bbob.md): the suite, function,
/// dimension and instance, and for bbob-biobj the two bbob functions it pairs.
struct CocoProblem {
  std::string suite;
  int function = 0;
  std::size_t dimension = 0;
  int instance = 0;
  int first = 0, second = 0;
};

/// One complete run, as read from its directory.
struct RunRecord {
  std::string problem_label, optimizer_label;
  std::uint64_t budget = 0, seed = 0;
  std::string problem_spec, optimizer_spec;
  std::vector<std::string> variables;
  std::vector<double> best_x;
  double best_f = 0.0;          // +inf when the run found no feasible point (constrained problems)
  double best_violation = 0.0;  // total violation of the run's best point
  bool constrained = false;     // the problem has constraints (requirements count as such)
  std::optional<double> fopt;  // known optimum (benchmarks): quality is f - f*
  RunTrace trace;
  // Fronts (docs/multiobjective.md): the objective names and the feasible archive's objectives;
  // best_f is -hypervolume.
  std::vector<std::string> objectives;
  std::vector<double> reference_objectives;  // the hypervolume's reference point
  std::vector<std::vector<double>> front;
  std::vector<std::vector<double>> front_x;  // the points of `front`
  std::optional<double> igd_plus, epsilon;  // against the true front, where it is known
  nlohmann::json extra;  // the problem's part of result.json ("closed_loop")
  std::optional<CocoProblem> coco;  // set by the caller for runs on COCO's functions
  /// The run's quality as COCO's logger measures it after every evaluation (bbob-biobj runs that
  /// recorded their evaluations: the indicator with COCO's rounding and its distance to the
  /// region of interest); the COCO comparison uses it where it is set.
  std::optional<RunTrace> coco_trace;
  std::filesystem::path dir;
};

/// The record of a suite run from its result as the results module decoded it (the RunResult)
/// and its identity. Which runs a report reads, and that each is the one its suite declares, is
/// the caller's to decide (suites/suite.hpp, check_declared_run).
/// What identifies a suite run besides its RunResult (the suite library maps the results
/// module's decoded blocks onto it).
struct RunIdentity {
  std::string problem_label, optimizer_label;
  std::uint64_t budget = 0, seed = 0;
  std::optional<double> f_minus_fopt;      // benchmarks with a known optimum
  const nlohmann::json* closed_loop = nullptr;  // the problem's point reports, or nullptr
};
RunRecord run_record(const RunResult& result, const RunIdentity& identity, const std::filesystem::path& dir);

/// The run's best-so-far trace on its quality: f - f* when the optimum is known, f otherwise.
RunTrace quality_trace(const RunRecord& r);

struct ReportConfig {
  std::string suite_name;
  std::vector<std::string> optimizer_order;  // the suite's order of optimizer labels (others follow by name)
  std::vector<double> target_values;  // absolute targets on the quality, if the suite gives them
  std::size_t target_count = 20;      // otherwise log-spaced targets (see docs/experiments.md)
  bool paired = true;                 // same seeds for every optimizer: Wilcoxon signed-rank
  std::uint64_t seed = 1;             // bootstrap streams
  /// The decision view of front problems, by problem label: (pick, least) as the suite gives
  /// them (core/goals.hpp, parse_decision).
  std::map<std::string, std::pair<std::string, std::string>> decisions;
  double alpha = 0.05;
  /// The baseline of a problem without a known optimum, by its canonical spec: the name and the
  /// value of its first reference point (PVTOL: Table 1, f = J there), or nullopt. The target
  /// rule starts there; `gaintune report` evaluates the point (analysis itself builds no problem).
  std::function<std::optional<std::pair<std::string, double>>(const std::string& spec)> baseline;
};

/// One comparison of two samples of costs (smaller is better), as the report's pairwise table:
/// Wilcoxon signed-rank on the differences when `paired` (equal sizes; two +inf tie; all-zero
/// differences give p = 1), Mann–Whitney U otherwise; "p_a_better" = 1 − A12(a, b) = P(a < b)
/// (ties one half) and its magnitude. Keys: test, statistic, p, exact, p_a_better, magnitude,
/// n_a, n_b, median_a, median_b. std::invalid_argument for an empty sample or paired sizes
/// that differ.
nlohmann::json compare_samples(const std::vector<double>& a, const std::vector<double>& b, bool paired);

/// A suite with more problems on COCO's functions than this gives them no section or figures
/// of their own ("figures": false in report.json): the COCO comparison summarises them.
inline constexpr std::size_t kMaxCocoSections = 30;

/// The report's numbers (format "gaintune-report/1").
nlohmann::json compute_report(const std::vector<RunRecord>& runs, const ReportConfig& config);

/// IOHprofiler (v1 .info + .dat) export of the traces: one folder per optimizer, one function
/// per (problem, budget), one run block per seed in seed order, each `.info` entry
/// "seed:evaluations|best_f" with the run's evaluations (docs/experiments.md). Labels become
/// path components only after every character outside [A-Za-z0-9._+-] is replaced by '-'.
/// Files are written atomically; `out` must not be a symlink.
void write_ioh(const std::vector<RunRecord>& runs, const std::filesystem::path& out);

}  // namespace gaintune::analysis
