#pragma once
// Studies: the suite's stage after its runs (docs/experiments.md, "Studies"). A study's cells
// are units like runs (resultstore/run_dir.hpp: written atomically, a COMPLETE marker last), claimed
// by whichever thread or MPI rank is free, skipped by --resume when complete, and identical for
// any thread or rank count: a cell's content depends only on its declaration and the suite's
// runs. The cells live under OUT/studies/LABEL/PROBLEM/cK (simulate: cell.json with one row per
// simulated point) and OUT/studies/LABEL/PROBLEM/cK/OPTIMIZER/sSEED (tune: a run's files).
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/problem.hpp"
#include "resultstore/run_dir.hpp"
#include "suites/suite.hpp"

namespace gaintune::suites {

inline constexpr const char* kStudyCellFormat = "gaintune-study-cell/1";

/// One cell of a study, before the runs it depends on are read.
struct StudyCell {
  std::size_t index;  // in expansion order (studies, problems, combinations, optimizers, seeds)
  const SuiteStudy* study;
  const SuiteProblem* problem;
  std::size_t combination;          // 0 .. combinations() - 1
  std::vector<std::size_t> choice;  // the value index of each varied key
  const SuiteOptimizer* optimizer = nullptr;  // tune
  std::uint64_t seed = 0;                     // tune
  std::filesystem::path dir;                  // relative to the output directory
};
std::vector<StudyCell> expand_studies(const Suite& suite);

/// A cell resolved against the suite's runs: the spec it simulates or tunes, the points it
/// simulates, and the identity block its files record (checked by the readers).
struct ResolvedCell {
  bool applicable = true;  // false: a value taken from a run is not finite or not a value
  std::string reason;      // why not (one line)
  std::string spec;        // canonical (or, if not applicable, as attempted)
  std::vector<std::pair<std::string, std::string>> variables;  // decision variables it sets (name, value)
  struct Source {
    std::string kind;  // "run" or "reference"
    std::string name;  // the run's optimizer label, or the reference point's name
    std::uint64_t budget = 0, seed = 0;
    std::vector<double> x;
  };
  std::vector<Source> sources;  // simulate
  nlohmann::json identity;      // {"study", "kind", "problem", "cell", "vary", "spec", ...}
};

/// The suite's complete runs as the studies read them. InputError naming the first declared
/// run that is not complete (the studies start after every run is done) or not its declared run.
class StudyInputs {
 public:
  StudyInputs(const std::filesystem::path& out_dir, const Suite& suite);
  /// The same from a suite output already read (read_suite_output: its runs checked and parsed).
  explicit StudyInputs(const SuiteOutput& output);
  ResolvedCell resolve(const StudyCell& cell) const;

 private:
  const Suite& suite_;
  std::vector<SuiteRun> runs_;
  std::vector<results::StoredResult> results_;  // result.json of runs_[i], decoded
};

/// The state of a declared cell, trusting nothing it did not declare (as check_declared_run):
/// real directories, and a complete cell's recorded identity must equal `cell`'s.
/// With `stored`, a complete cell's files as read (results = cell.json or result.json).
DeclaredRun check_declared_cell(const std::filesystem::path& out_dir, const StudyCell& cell, const ResolvedCell& resolved,
                                results::StoredRun* stored = nullptr);

/// The problem of `spec`, or nullptr with doc["status"] = "not_applicable" and doc["reason"]
/// when the problem refuses the spec (a value taken from a run outside a parameter's range).
std::unique_ptr<Problem> make_or_refusal(const std::string& spec, nlohmann::json& doc);

/// Computes a cell and commits its files into `unit` (simulate cells only; tune cells are runs
/// of the runner). `threads` evaluate its points in parallel; the result does not depend on it.
void execute_simulate_cell(const ResolvedCell& cell, RunDirectory& unit, int threads);

}  // namespace gaintune::suites
