#include "suites/study.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <set>

#include "analysis/json.hpp"
#include "util/files.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/parse.hpp"
#include "core/registry.hpp"
#include "resultstore/run_dir.hpp"
#include "resultstore/run_files.hpp"
#include "suites/point_report_io.hpp"
#include "suites/suite_reader.hpp"

namespace gaintune::suites {
namespace {

using analysis::json_number;
using nlohmann::json;

/// The canonical spec with `set` replacing (or adding) parameters: InputError as the registry's.
std::string with_parameters(const std::string& spec, const std::vector<KeyValue>& set) {
  const std::string canonical = ProblemRegistry::global().canonical(spec);
  const auto parts = split_problem_spec(canonical);
  std::vector<KeyValue> kvs;
  if (parts.has_params)
    for (const auto& item : split(parts.params, ',')) {
      const auto eq = item.find('=');
      kvs.push_back({item.substr(0, eq), eq == std::string::npos ? std::string() : item.substr(eq + 1)});
    }
  for (const auto& s : set) {
    const auto it = std::find_if(kvs.begin(), kvs.end(), [&](const KeyValue& kv) { return kv.key == s.key; });
    if (it != kvs.end()) it->value = s.value;
    else kvs.push_back(s);
  }
  std::string out = parts.family;
  for (std::size_t i = 0; i < kvs.size(); ++i) out += (i ? "," : ":") + kvs[i].key + "=" + kvs[i].value;
  return ProblemRegistry::global().canonical(out);
}

bool is_parameter(const std::string& spec, const std::string& key) {
  const auto* entry = ProblemRegistry::global().find(split_problem_spec(spec).family);
  return entry && std::any_of(entry->params.begin(), entry->params.end(), [&](const OptionSpec& o) { return o.name == key; });
}

const SuiteOptimizer* find_optimizer(const Suite& suite, const std::string& label) {
  for (const auto& o : suite.optimizers)
    if (o.label == label) return &o;
  return nullptr;
}

}  // namespace

namespace suite_detail {
namespace {

/// A simulate study's series (and channels) exist in the point report of problem `p` under the
/// study's first literal values (its series_layout: nothing is simulated).
void check_series(const Reader& r, const toml::table& t, const std::string& at, const SuiteStudy& s, const SuiteProblem& p) {
  std::vector<KeyValue> first;
  for (const auto& key : s.vary)
    if (!key.variable && !key.values.front().from_run()) first.push_back({key.key, key.values.front().text});
  const auto problem = ProblemRegistry::global().make(with_parameters(p.spec, first));
  const PointReporter* reporter = problem->reporter();
  if (!reporter) r.fail(t.get("series"), at + "series", "problem " + quote_text(p.label) + " has no point report (no series)");
  const auto layout = reporter->series_layout();  // known without simulating
  const auto found = std::find_if(layout.begin(), layout.end(), [&](const SeriesLayout& l) { return l.name == s.series; });
  if (found == layout.end()) {
    std::vector<std::string> names;
    for (const auto& l : layout) names.push_back(l.name);
    r.fail(t.get("series"), at + "series", quote_text(s.series) + " is not a series of problem " + quote_text(p.label) +
                                                " (allowed: " + (names.empty() ? std::string("none") : join(names)) + ")");
  }
  for (std::size_t k = 0; k < s.channels.size(); ++k) {
    const std::string& c = s.channels[k];
    const auto& have = found->channels;
    if (std::find(s.channels.begin(), s.channels.begin() + static_cast<long>(k), c) != s.channels.begin() + static_cast<long>(k))
      r.fail(t.get("channels"), at + "channels", "the channel " + quote_text(c) + " is listed twice");
    if (std::find(have.begin(), have.end(), c) == have.end())
      r.fail(t.get("channels"), at + "channels", quote_text(c) + " is not a channel of series " + quote_text(s.series) + " (allowed: " +
                                                     join(have) + ")");
  }
}

/// A study's vary table: each key with its values (literals, or {metric, of} read from runs),
/// checked as a problem parameter or (simulate) a decision variable of every problem.
std::vector<StudyKey> read_vary(const toml::node* v, const Reader& r, const std::string& at, const Suite& suite,
                                const std::vector<const SuiteProblem*>& problems, bool tune, bool build) {
  std::vector<StudyKey> vary;
  const auto* vt = v->as_table();
  if (!vt || vt->empty()) r.fail(v, at + "vary", "expected a table of key = [values]");
  for (const auto& [k, values] : *vt) {
    const std::string full = at + "vary." + std::string(k.str());
    StudyKey key;
    key.key = std::string(k.str());
    const auto* arr = values.as_array();
    if (!arr || arr->empty()) r.fail(&values, full, "expected a non-empty list of values");
    for (std::size_t j = 0; j < arr->size(); ++j) {
      const toml::node& e = *arr->get(j);
      StudyValue value;
      if (const auto* from = e.as_table()) {
        r.only_keys(*from, full + ".", {"metric", "of"});
        value.metric = r.string(*from, "metric", full + ".metric", true);
        value.of = r.string(*from, "of", full + ".of", true);
        const SuiteOptimizer* of = find_optimizer(suite, value.of);
        if (!of) r.fail(from->get("of"), full + ".of", "unknown optimizer label " + quote_text(value.of));
        for (const auto* p : problems) {
          if (!of->runs_on(p->label))
            r.fail(from->get("of"), full + ".of", "optimizer " + quote_text(value.of) + " has no run on problem " + quote_text(p->label));
          if (!build) continue;
          // The metric is read from the run's best point report: the problem must have it.
          const auto built = ProblemRegistry::global().make(p->spec);
          const std::vector<std::string> names = built->reporter() ? built->reporter()->metric_names() : std::vector<std::string>{};
          if (std::find(names.begin(), names.end(), value.metric) == names.end())
            r.fail(from->get("metric"), full + ".metric",
                   "problem " + quote_text(p->label) + " has no metric " + quote_text(value.metric) +
                       (names.empty() ? std::string(" (it has no point report)") : " (allowed: " + join(names) + ")"));
        }
      } else {
        value.text = r.scalar(e, full);
        // A value is spliced into a spec as key=value: a separator inside it would add keys.
        if (value.text.find_first_of(",=") != std::string::npos)
          r.fail(&e, full, quote_text(value.text) + " holds ',' or '=' (a value of one parameter; vary each key on its own)");
      }
      for (const auto& other : key.values)
        if (other.describe() == value.describe()) r.fail(&e, full, "the value " + quote_text(value.describe()) + " is listed twice");
      key.values.push_back(std::move(value));
    }
    // A problem parameter, or (simulate) a decision variable of every problem of the study.
    for (const auto* p : problems) {
      if (is_parameter(p->spec, key.key)) {
        if (key.variable) r.fail(&values, full, "a decision variable of one problem and a parameter of " + quote_text(p->label));
        if (build)
          for (const auto& value : key.values)
            if (!value.from_run()) try {
                ProblemRegistry::global().make(with_parameters(p->spec, {{key.key, value.text}}));
              } catch (const InputError& e) {
                r.fail(&values, full, "on problem " + quote_text(p->label) + ": " + e.what());
              }
        continue;
      }
      if (tune) r.fail(&values, full, "not a parameter of problem " + quote_text(p->label) + " (a tune study varies problem parameters)");
      key.variable = true;
      if (!build) continue;
      const auto names = ProblemRegistry::global().make(p->spec)->variable_names();
      if (std::find(names.begin(), names.end(), key.key) == names.end())
        r.fail(&values, full, "neither a parameter nor a decision variable of problem " + quote_text(p->label) +
                                  " (variables: " + join(names) + ")");
      for (const auto& value : key.values)
        if (!value.from_run()) try {
            parse_double(value.text, full);
          } catch (const InputError&) {
            r.fail(&values, full, quote_text(value.text) + " is not a number (a decision variable's value)");
          }
    }
    vary.push_back(std::move(key));
  }
  return vary;
}

}  // namespace

void load_studies(const toml::table& root, const Reader& r, Suite& suite, bool build) {
  const toml::node* node = root.get("studies");
  if (!node) return;
  if (!node->is_array_of_tables()) r.fail(node, "studies", "expected one or more [[studies]] tables");
  std::set<std::string> labels;
  std::uint64_t cells = 0;
  for (std::size_t i = 0; i < node->as_array()->size(); ++i) {
    const auto& t = *node->as_array()->get(i)->as_table();
    const std::string at = "studies[" + std::to_string(i) + "].";
    r.only_keys(t, at, {"label", "kind", "problems", "optimizers", "references", "budget", "seeds", "vary", "series", "every",
                        "channels"});
    SuiteStudy s;
    s.label = r.string(t, "label", at + "label", true);
    check_label(r, t.get("label"), at + "label", s.label);
    if (!labels.insert(s.label).second) r.fail(t.get("label"), at + "label", "duplicate label " + quote_text(s.label));
    s.kind = r.string(t, "kind", at + "kind", true);
    if (s.kind != "simulate" && s.kind != "tune")
      r.fail(t.get("kind"), at + "kind", quote_text(s.kind) + " not allowed (allowed: simulate, tune)");
    s.problems = r.strings(t, "problems", at + "problems", "problem labels");
    for (const auto& p : s.problems)
      if (std::none_of(suite.problems.begin(), suite.problems.end(), [&](const SuiteProblem& q) { return q.label == p; }))
        r.fail(t.get("problems"), at + "problems", "unknown problem label " + quote_text(p));
    const toml::node* opts = t.get("optimizers");
    if (opts && opts->is_array() && opts->as_array()->empty()) {  // no runs: the reference points only
      if (s.kind != "simulate") r.fail(opts, at + "optimizers", "an empty list only for kind = \"simulate\" (its reference points only)");
      s.no_runs = true;
    } else {
      s.optimizers = r.strings(t, "optimizers", at + "optimizers", "optimizer labels");
    }
    for (const auto& o : s.optimizers)
      if (!find_optimizer(suite, o)) r.fail(t.get("optimizers"), at + "optimizers", "unknown optimizer label " + quote_text(o));
    const bool tune = s.kind == "tune";
    for (const char* only : {"budget", "seeds"})
      if (!tune && t.get(only)) r.fail(t.get(only), at + only, "only for kind = \"tune\"");
    for (const char* only : {"references", "series", "every", "channels"})
      if (tune && t.get(only)) r.fail(t.get(only), at + only, "only for kind = \"simulate\"");
    if (const auto* ref = t.get("references")) {
      if (!ref->is_boolean()) r.fail(ref, at + "references", "expected true or false");
      s.references = ref->as_boolean()->get();
    }
    if (s.no_runs && !s.references)
      r.fail(opts, at + "optimizers", "an empty list simulates no run: set references = true (the reference points only)");
    if (t.get("series")) {
      s.series = r.string(t, "series", at + "series", true);
      if (s.series.empty()) r.fail(t.get("series"), at + "series", "expected the name of a series of the point report");
    }
    for (const char* with : {"every", "channels"})
      if (t.get(with) && s.series.empty()) r.fail(t.get(with), at + with, "only with a series (series = \"NAME\")");
    if (t.get("every")) s.every = r.positive(t.get("every"), at + "every", 1000000000);
    s.channels = r.strings(t, "channels", at + "channels", "channel names");
    if (tune) {
      s.budget = t.get("budget") ? r.positive(t.get("budget"), at + "budget", 1000000000000) : suite.budgets.front();
      s.seeds = t.get("seeds") ? r.seeds(t.get("seeds"), at + "seeds") : suite.seeds;
    }
    std::vector<const SuiteProblem*> problems;
    for (const auto& p : suite.problems)
      if (s.on_problem(p.label)) problems.push_back(&p);
    if (const auto* v = t.get("vary")) s.vary = read_vary(v, r, at, suite, problems, tune, build);
    if (build && !s.series.empty())
      for (const auto* p : problems) check_series(r, t, at, s, *p);
    std::uint64_t per_combination = 1;
    if (tune) {
      std::uint64_t optimizers = 0;
      for (const auto& o : suite.optimizers) {
        if (!s.uses_optimizer(o.label)) continue;
        ++optimizers;
        if (!build) continue;
        const auto opt = OptimizerRegistry::global().make(o.name, o.options);
        for (const auto* p : problems) {
          // The problem as given and with each literal value of each key (objectives= varied
          // onto a single-objective optimizer is refused here, not after the runs).
          std::vector<std::pair<std::string, std::vector<KeyValue>>> variants = {{"budget", {}}};
          for (const auto& key : s.vary)
            for (const auto& value : key.values)
              if (!value.from_run()) variants.push_back({"vary." + key.key, {{key.key, value.text}}});
          for (const auto& [where, set] : variants) try {
              check_run(*ProblemRegistry::global().make(with_parameters(p->spec, set)), *opt,
                        Budget{s.budget, std::nullopt, std::nullopt}, kDefaultMaxMemoryBytes);
            } catch (const InputError& e) {
              const std::string with = set.empty() ? "" : " with " + set.front().key + "=" + set.front().value;
              r.fail(set.empty() ? static_cast<const toml::node*>(&t) : t.get("vary"), at + where,
                     "optimizer " + quote_text(o.label) + " on problem " + quote_text(p->label) + with + ": " + e.what());
            }
        }
      }
      per_combination = optimizers * s.seeds.size();
    }
    cells += problems.size() * s.combinations() * per_combination;
    if (cells > kMaxSuiteRuns)
      r.fail(&t, at + "vary", "the studies have more than " + std::to_string(kMaxSuiteRuns) + " cells (split the suite)");
    suite.studies.push_back(std::move(s));
  }
}

}  // namespace suite_detail

std::vector<StudyCell> expand_studies(const Suite& suite) {
  std::vector<StudyCell> cells;
  for (const auto& s : suite.studies)
    for (const auto& p : suite.problems) {
      if (!s.on_problem(p.label)) continue;
      for (std::size_t c = 0; c < s.combinations(); ++c) {
        StudyCell cell{0, &s, &p, c, std::vector<std::size_t>(s.vary.size()), nullptr, 0, {}};
        for (std::size_t k = s.vary.size(), rest = c; k-- > 0;) {  // the last key varies fastest
          cell.choice[k] = rest % s.vary[k].values.size();
          rest /= s.vary[k].values.size();
        }
        const auto base = std::filesystem::path("studies") / s.label / p.label / ("c" + std::to_string(c));
        if (s.kind == "simulate") {
          cell.index = cells.size();
          cell.dir = base;
          cells.push_back(cell);
          continue;
        }
        for (const auto& o : suite.optimizers) {
          if (!s.uses_optimizer(o.label)) continue;
          for (const auto seed : s.seeds) {
            cell.index = cells.size();
            cell.optimizer = &o;
            cell.seed = seed;
            cell.dir = base / o.label / ("s" + std::to_string(seed));
            cells.push_back(cell);
          }
        }
      }
    }
  return cells;
}

StudyInputs::StudyInputs(const std::filesystem::path& out_dir, const Suite& suite) : suite_(suite), runs_(expand(suite)) {
  std::vector<results::StoredRun> stored;
  const auto states = check_declared_runs(out_dir, suite, runs_, &stored);
  for (std::size_t i = 0; i < runs_.size(); ++i) {
    if (states[i] != DeclaredRun::complete)
      throw InputError("studies: run folder " + quote_path((out_dir / runs_[i].dir).string()) +
                       " is not complete (the studies start after every run)");
    results_.push_back(std::move(stored[i].decoded));
  }
}

StudyInputs::StudyInputs(const SuiteOutput& output) : suite_(output.suite), runs_(output.declared) {
  for (std::size_t i = 0; i < runs_.size(); ++i)  // `complete` lists the complete ones in order
    if (i >= output.complete.size() || output.complete[i]->index != runs_[i].index)
      throw InputError("studies: run folder " + quote_path((output.dir / runs_[i].dir).string()) +
                       " is not complete (the studies start after every run)");
  for (const auto& s : output.stored) results_.push_back(s.decoded);
}

ResolvedCell StudyInputs::resolve(const StudyCell& cell) const {
  const SuiteStudy& s = *cell.study;
  ResolvedCell rc;
  std::vector<KeyValue> params;
  json vary = json::object();
  for (std::size_t k = 0; k < s.vary.size(); ++k) {
    const StudyKey& key = s.vary[k];
    const StudyValue& value = key.values[cell.choice[k]];
    std::string text = value.text;
    if (value.from_run()) {
      // The metric at the best point of the first run of `of` on this problem.
      const auto it = std::find_if(runs_.begin(), runs_.end(), [&](const SuiteRun& r) {
        return r.problem == cell.problem && r.optimizer->label == value.of;
      });
      const std::size_t i = static_cast<std::size_t>(it - runs_.begin());
      const json* best = results_.at(i).closed_loop_best();
      const json metrics = best ? best->value("metrics", json::object()) : json::object();
      if (!metrics.contains(value.metric)) {
        std::vector<std::string> names;
        for (const auto& [m, v] : metrics.items()) names.push_back(m);
        throw InputError("study " + quote_text(s.label) + ": vary." + key.key + ": the run " + quote_path(it->dir.string()) +
                         " has no metric " + quote_text(value.metric) + " (allowed: " + (names.empty() ? "none" : join(names)) + ")");
      }
      const json& m = metrics.at(value.metric);
      if (m.is_number()) {
        text = format_exact(m.get<double>());
      } else {
        text = "null";
        rc.applicable = false;
        rc.reason = "vary." + key.key + ": metric " + value.metric + " of " + value.of + " is not finite";
      }
    }
    vary[key.key] = text;
    if (key.variable) rc.variables.push_back({key.key, text});
    else params.push_back({key.key, text});
  }
  rc.spec = cell.problem->spec;
  if (rc.applicable) try {
      rc.spec = with_parameters(cell.problem->spec, params);
    } catch (const InputError& e) {
      rc.applicable = false;
      rc.reason = e.what();
    }
  rc.identity = {{"study", s.label}, {"kind", s.kind}, {"problem", cell.problem->label}, {"cell", cell.combination},
                 {"vary", vary}, {"spec", rc.spec}};
  if (s.kind == "tune") {
    rc.identity["optimizer"] = cell.optimizer->label;
    rc.identity["budget"] = s.budget;
    rc.identity["seed"] = cell.seed;
    return rc;
  }
  json sources = json::array();
  for (std::size_t i = 0; i < runs_.size(); ++i) {
    const SuiteRun& r = runs_[i];
    if (r.problem != cell.problem || !s.uses_optimizer(r.optimizer->label)) continue;
    ResolvedCell::Source src{"run", r.optimizer->label, r.budget, r.seed, results_[i].run.best_x};
    if (src.x.empty()) continue;  // a run without a point (none evaluated)
    sources.push_back({r.optimizer->label, r.budget, r.seed});
    rc.sources.push_back(std::move(src));
  }
  rc.identity["runs"] = sources;
  rc.identity["references"] = s.references;
  if (!s.series.empty()) {  // (absent without: the cells of studies without series are as before)
    rc.identity["series"] = s.series;
    rc.identity["every"] = s.every;
    rc.identity["channels"] = s.channels;
  }
  return rc;
}

DeclaredRun check_declared_cell(const std::filesystem::path& out_dir, const StudyCell& cell, const ResolvedCell& resolved,
                                results::StoredRun* stored) {
  const auto at = out_dir / cell.dir;
  if (!real_folder_chain(out_dir, cell.dir, "study cell folder") || !is_complete_run(at)) return DeclaredRun::absent;
  const bool tune = cell.study->kind == "tune";
  const std::string file = tune ? "result.json" : results::kCellFile;
  const std::string where = "study cell folder " + quote_path(at.string());
  results::StoredRun files = tune ? results::read_run(at, "study cell") : results::read_cell(at, "study cell");
  const json* block = tune ? files.decoded.study()
                           : (files.result.is_object() && files.result.contains("study") ? &files.result.at("study") : nullptr);
  const json found = block ? *block : json(nullptr);
  if (found != resolved.identity)
    throw InputError(where + ": " + file + " holds " + (found.is_null() ? std::string("no study cell") : "another cell") +
                     " than the one the suite declares there (a copied or moved folder, or the study changed? remove it)");
  if (stored) *stored = std::move(files);
  return DeclaredRun::complete;
}

std::unique_ptr<Problem> make_or_refusal(const std::string& spec, nlohmann::json& doc) {
  try {
    return ProblemRegistry::global().make(spec);
  } catch (const InputError& e) {  // a value taken from a run that the problem refuses
    doc["status"] = "not_applicable";
    doc["reason"] = e.what();
    return nullptr;
  }
}

void execute_simulate_cell(const ResolvedCell& cell, RunDirectory& unit, int threads) {
  const auto start = std::chrono::steady_clock::now();
  unit.check_targets({results::kCellFile, "manifest.json"});
  json doc = {{"format", kStudyCellFormat}, {"study", cell.identity}};
  json points = json::array();
  if (!cell.applicable) {
    doc["status"] = "not_applicable";
    doc["reason"] = cell.reason;
  } else if (std::unique_ptr<Problem> problem = make_or_refusal(cell.spec, doc); problem) {
    const auto names = problem->variable_names();
    std::vector<std::pair<std::size_t, double>> set;
    for (const auto& [name, text] : cell.variables)
      set.push_back({static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin()),
                     parse_double(text, "vary." + name)});
    std::vector<json> labels;
    std::vector<std::vector<double>> xs;
    for (const auto& s : cell.sources) {
      labels.push_back({{"source", "run"}, {"optimizer", s.name}, {"budget", s.budget}, {"seed", s.seed}});
      xs.push_back(s.x);
    }
    if (cell.identity.value("references", false))
      for (const auto& ref : problem->reference_points()) {
        labels.push_back({{"source", "reference"}, {"reference", ref.name}});
        xs.push_back(ref.x);
      }
    for (auto& x : xs) {
      if (x.size() != names.size())
        throw InputError("study " + quote_text(cell.identity.at("study").get<std::string>()) + ": a point of " +
                         std::to_string(x.size()) + " values for a problem of " + std::to_string(names.size()) + " variables");
      for (const auto& [k, v] : set) x[k] = v;
    }
    const std::string series = cell.identity.value("series", "");
    const auto every = static_cast<std::size_t>(cell.identity.value("every", std::uint64_t{1}));
    const auto channels = cell.identity.value("channels", std::vector<std::string>{});
    std::vector<json> rows(xs.size());
    // The series are bounded as they come (docs/experiments.md, "Limits"): a cell whose series
    // would exceed what a cell file may hold is refused before its points are all in memory.
    std::atomic<std::size_t> series_values{0};
    constexpr std::size_t kMaxSeriesValues = results::kMaxRunFileBytes / 8;  // a value takes at least 8 bytes of JSON
    parallel_for_by_index(static_cast<long>(xs.size()), threads, [&](long i) {
      const auto k = static_cast<std::size_t>(i);
      json row = labels[k];
      if (const PointReporter* rep = problem->reporter()) {
        const PointReport pr = rep->report(xs[k], every, !series.empty());
        const json report = results::point_record_json(point_record(*problem, xs[k], pr));
        for (const auto& [key, v] : report.items()) row[key] = v;
        if (!series.empty()) {  // checked at load; a point whose report lacks it (infeasible) has none
          const TimeSeries* ts = pr.find_series(series);
          if (ts) {
            const std::size_t n = ts->rows() * (channels.empty() ? ts->channels().size() : channels.size());
            const std::size_t total = series_values.fetch_add(n) + n;
            if (total > kMaxSeriesValues)
              throw InputError("study " + quote_text(cell.identity.at("study").get<std::string>()) + ": its series hold more than " +
                               std::to_string(total) + " values (" + std::to_string(ts->rows()) + " samples a point at every=" +
                               std::to_string(every) + "), over the " + std::to_string(kMaxSeriesValues) +
                               " a cell file may hold: raise every= or choose fewer channels");
          }
          row["series"] = ts ? series_json(*ts, channels) : json(nullptr);
        }
      } else {
        json vars = json::object();
        for (std::size_t d = 0; d < names.size(); ++d) vars[names[d]] = json_number(xs[k][d]);
        row["variables"] = vars;
        ConstraintBuffer c(problem->constraint_count());
        const double f = problem->constraint_count() ? problem->evaluate_constrained(xs[k], c.span()) : problem->evaluate(xs[k]);
        row["status"] = "ok";
        row["f"] = json_number(f);
        if (problem->constraint_count()) row["violation"] = json_number(problem->violation(c.span()));
      }
      rows[k] = std::move(row);
    });
    for (auto& r : rows) points.push_back(std::move(r));
    doc["status"] = "ok";
  }
  doc["points"] = points;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const json manifest = {{"format", "gaintune-manifest/1"}, {"command", "run"}, {"study", cell.identity.at("study")},
                         {"threads", threads}, {"seconds", seconds}};
  results::write_cell(unit, doc, manifest);
}

}  // namespace gaintune::suites
