#pragma once
// Experiment suites: problems x optimizers x budgets x seeds, read from a TOML file
// (docs/experiments.md has every key). Validation happens before any run starts and names the
// file, the line and the key of the first error.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/parse.hpp"
#include "resultstore/run_files.hpp"

namespace gaintune::suites {

struct SuiteProblem {
  std::string label;  // unique; a directory name
  std::string spec;   // as written; the runs record the canonical form
  std::string pick, least;  // the report's decision view on a front (empty: none)
  /// This problem's own budget (`budget = N` in its table: COCO's 10^3 D per dimension), else
  /// the suite's budgets.
  std::vector<std::uint64_t> budgets;
  const std::vector<std::uint64_t>& budgets_or(const std::vector<std::uint64_t>& suite) const { return budgets.empty() ? suite : budgets; }
};

struct SuiteOptimizer {
  std::string label;  // unique; a directory name
  std::string name;   // registry name, e.g. "fofa+ceres", "nlopt:LN_BOBYQA"
  std::vector<KeyValue> options;
  std::string plugin;  // optional shared library that registers `name`
  std::vector<std::string> problems;  // labels of the problems it runs on (empty: every problem)
  bool runs_on(const std::string& problem) const {
    return problems.empty() || std::find(problems.begin(), problems.end(), problem) != problems.end();
  }
};

/// Targets of a rule when the suite does not say how many, and the allowed range of `count`.
inline constexpr std::size_t kDefaultTargetCount = 20;
inline constexpr std::size_t kMaxTargetCount = 1000;
/// Runs of one suite at most (problems x optimizers x budgets x seeds), checked at validation.
inline constexpr std::uint64_t kMaxSuiteRuns = 1000000;
/// Characters of a problem or optimizer label at most (labels are directory names).
inline constexpr std::size_t kMaxLabelLength = 200;

/// Targets for ERT and ECDFs: absolute values, or a rule evaluated per problem at report time.
struct SuiteTargets {
  std::vector<double> values;  // absolute targets, if given
  std::string rule;            // "log": log-spaced between the baseline (or worst first) value and the best found
  std::size_t count = kDefaultTargetCount;  // targets of a rule
};

/// The label a problem or optimizer gets without a `label` key: its name with every character
/// a label may not hold (see load_suite) replaced by '-' ("nlopt:GN_CRS2_LM" -> "nlopt-GN_CRS2_LM").
std::string default_label(std::string name);

/// One value of a varied key of a study: a literal (`text`), or the metric `metric` at the best
/// point of optimizer `of`'s run on the cell's problem (its first budget and seed), resolved when
/// the study runs — pid's "the optimum at the rule's own Ms" is ms_max = the rule's Ms.
struct StudyValue {
  std::string text;
  std::string metric, of;
  bool from_run() const { return !metric.empty(); }
  std::string describe() const { return from_run() ? "metric " + metric + " of " + of : text; }
};

/// A key a study varies: a problem parameter (a spec key), or — in a simulate study — a
/// decision variable, set in every simulated point (C6's eps at fixed gains).
struct StudyKey {
  std::string key;
  bool variable = false;
  std::vector<StudyValue> values;
};

/// A study: a stage after the suite's runs (docs/experiments.md, "Studies").
///  - kind "simulate": the best point of each of the problem's runs (those of `optimizers`, or
///    all) and, with `references`, the problem's reference points, simulated under every
///    combination of the varied keys; one cell per problem and combination. With `series`,
///    each point's row also holds that series of its report (every `every`-th sample, the
///    `channels` listed or all): the Monte-Carlo scenario table, a run's time series.
///  - kind "tune": the problem re-tuned under every combination by each of `optimizers` (the
///    suite's optimizers, by label) for `budget` evaluations and each of `seeds`; one cell
///    (a run) per problem, combination, optimizer and seed.
struct SuiteStudy {
  std::string label;  // unique; a directory name
  std::string kind;   // "simulate" or "tune"
  std::vector<std::string> problems;    // labels (empty: every problem)
  std::vector<std::string> optimizers;  // labels (empty: every optimizer)
  bool no_runs = false;                 // simulate: `optimizers = []`, the reference points only
  bool references = false;              // simulate: also the problem's reference points
  std::string series;                   // simulate: a series of the point report kept per point
  std::uint64_t every = 1;              // with series: every N-th sample (and the last)
  std::vector<std::string> channels;    // with series: the channels kept (empty: all)
  std::uint64_t budget = 0;             // tune
  std::vector<std::uint64_t> seeds;     // tune
  std::vector<StudyKey> vary;           // in key order; the last varies fastest
  bool on_problem(const std::string& p) const {
    return problems.empty() || std::find(problems.begin(), problems.end(), p) != problems.end();
  }
  bool uses_optimizer(const std::string& o) const {
    return !no_runs && (optimizers.empty() || std::find(optimizers.begin(), optimizers.end(), o) != optimizers.end());
  }
  /// The number of combinations of the varied keys (1 without keys).
  std::size_t combinations() const {
    std::size_t n = 1;
    for (const auto& k : vary) n *= k.values.size();
    return n;
  }
};

struct Suite {
  std::string path;  // the file it was read from
  std::string text;  // its bytes (hashed and copied into the output)
  std::string name;
  std::string output;  // default output directory
  std::vector<SuiteProblem> problems;
  std::vector<SuiteOptimizer> optimizers;
  std::vector<std::uint64_t> budgets;
  std::vector<std::uint64_t> seeds;
  bool paired = true;  // every optimizer sees the same seeds: paired tests are allowed
  bool record_evaluations = false;  // every run writes evaluations.csv (report --coco: docs/bbob.md)
  SuiteTargets targets;
  std::vector<SuiteStudy> studies;  // after the runs, in file order
  std::vector<std::string> plugins_not_found;  // without `build`: the suite's plugins not found here
};

/// Everything that declares the suite's runs (problems with their canonical specs, optimizers,
/// budgets, seeds, pairing, targets) as one text: two suites with equal signatures declare the
/// same runs, whatever their studies. `--resume` accepts a suite whose studies changed.
std::string runs_signature(const Suite& suite);

/// Reads and validates a suite (InputError "FILE:LINE: key 'K': ..." on the first problem).
/// With `build`, plugins named by the suite are loaded, and every problem and optimizer is
/// built once, so an unknown name or option fails here, not in the middle of a suite; without
/// it only the declarations are read and checked (what `report` needs: it may run on a machine
/// without the suite's plugins).
/// `files_from`: the folder a spec's relative input files (plant files, FMUs) are taken from;
/// "" = the suite file's own (a suite's stored copy passes the original's: its manifest's
/// suite_file).
Suite load_suite(const std::string& path, bool build = true, const std::string& files_from = "");
/// Beside a suite's stored copy: the suite file's absolute path, written when the runner claims
/// the output (a killed suite has no manifest yet), so the copy's relative paths keep their meaning.
inline constexpr const char* kSuiteOriginFile = "suite.origin";
/// The folder of the suite file a suite's output directory was run from (its manifest's
/// suite_file, else suite.origin), "" when not recorded.
std::string stored_suite_origin(const std::filesystem::path& dir);

/// One run of a suite.
struct SuiteRun {
  std::size_t index;  // position in the expansion (problem, optimizer, budget, seed order)
  const SuiteProblem* problem;
  const SuiteOptimizer* optimizer;
  std::uint64_t budget;
  std::size_t budget_index;
  std::uint64_t seed;
  std::filesystem::path dir;  // relative to the output directory
};
std::vector<SuiteRun> expand(const Suite& suite);

/// True if every folder of `rel` under `out_dir` is a real directory and the last holds no
/// symbolic link among its files; false at the first folder that is missing. InputError naming
/// `what` and the folder (or file) for a symbolic link or a non-directory.
bool real_folder_chain(const std::filesystem::path& out_dir, const std::filesystem::path& rel, const std::string& what);

/// A declared run's folder: absent (missing or without a matching COMPLETE marker) or complete.
enum class DeclaredRun { absent, complete };
/// The state of `run`'s folder under `out_dir`, trusting nothing it did not declare: every
/// folder from `runs/` down must be a real directory (a symbolic link is refused), and a
/// complete run's result.json must be the declared run — its suite block (problem and optimizer
/// labels, budget, seed) and its problem, the canonical form of the declared spec
/// (`canonical_spec`). Anything else (a copied, swapped or moved folder) is an InputError naming
/// the folder.
/// With `stored`, a complete run's files as read (results::read_run: parsed once).
DeclaredRun check_declared_run(const std::filesystem::path& out_dir, const SuiteRun& run, const std::string& canonical_spec,
                               results::StoredRun* stored = nullptr);

/// The state of every declared run of `suite` under `out_dir`, in expansion order, each checked
/// with check_declared_run (InputError on the first folder that is not its declared run).
/// With `stored`, the files of each complete run (in the order of `runs`; empty for the others).
std::vector<DeclaredRun> check_declared_runs(const std::filesystem::path& out_dir, const Suite& suite,
                                             const std::vector<SuiteRun>& runs,
                                             std::vector<results::StoredRun>* stored = nullptr);

/// A suite's output directory as its readers see it: the suite (from DIR/suite.toml, without
/// plugins or building), every declared run, and those complete, each checked with
/// check_declared_run. InputError naming DIR if there is no suite.toml.
struct SuiteOutput {
  std::filesystem::path dir;
  Suite suite;
  std::vector<SuiteRun> declared;
  std::vector<const SuiteRun*> complete;  // into `declared`
  std::vector<results::StoredRun> stored;  // the files of complete[i], read once
};
SuiteOutput read_suite_output(const std::filesystem::path& dir, const std::string& what);

}  // namespace gaintune::suites
