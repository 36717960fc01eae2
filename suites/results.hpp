#pragma once
// A suite's results as flat rows (docs/experiments.md, "Results as rows"): one row per declared,
// complete run, or per simulated point / tuned cell of a study — every file read through the
// suite module's declarations, so a script never walks run directories itself. Values keep
// their exact JSON form.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "suites/suite.hpp"

namespace gaintune::suites {

/// The rows of the suite's complete runs. Columns: suite, problem, optimizer (labels),
/// algorithm, problem_spec, optimizer_spec, problem.KEY, optimizer.KEY, budget, seed, best_f,
/// best_violation (constrained), evaluations, stop, seconds (the manifest's), x.VARIABLE, and for
/// problems with a point report status, metric.NAME and parameter.NAME at the best point.
std::vector<nlohmann::ordered_json> run_rows(const SuiteOutput& output);

/// The best-so-far traces of the suite's complete runs, long form: one row per trace point with
/// suite, problem, optimizer (labels), budget, seed, evals, best_f, and violation (constrained).
std::vector<nlohmann::ordered_json> trace_rows(const SuiteOutput& output);

/// The rows of study `label` (InputError if the suite has no such study, or a cell is not
/// complete or not its declared cell). Every row starts with suite, study, kind, problem, cell
/// (the combination's index), vary.KEY (the values, those taken from runs resolved), then
/// - simulate: problem_spec, source ("run" or "reference"), optimizer, budget, seed (a run's
///   point) or reference (its name), status, x.VARIABLE, metric.NAME, parameter.NAME (or f and
///   violation for a problem without a point report);
/// - tune: the columns of a run row.
/// A cell whose spec the problem refused has one row with status "not_applicable" and reason.
std::vector<nlohmann::ordered_json> study_rows(const std::filesystem::path& dir, const SuiteOutput& output,
                                               const std::string& label);

}  // namespace gaintune::suites
