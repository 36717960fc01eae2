// The report against COCO's reference algorithms (analysis/coco_compare.hpp; docs/bbob.md,
// "Against the field"). Targets, tables and groups follow cocopp's settings for the two suites
// (numbbo/coco-postprocess, src/cocopp/testbedsettings.py and pproc.py).
#include "analysis/coco_compare.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

#include "analysis/convergence.hpp"
#include "core/json_number.hpp"

namespace gaintune::analysis {
namespace {

using nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// One row of a reference algorithm's data: at `ert` evaluations it first reached 10^(k/5).
struct Row {
  int suite, function, dimension, k;
  long long ert;
  int successes, trials;
};
constexpr Row kRows[] = {
#include "analysis/data/coco_reference.inc"
};

int suite_index(const std::string& suite) {
  if (suite == "bbob") return 0;
  if (suite == "bbob-biobj") return 1;
  throw std::invalid_argument("coco: unknown suite '" + suite + "' (allowed: bbob, bbob-biobj)");
}

/// The rows of (suite, function, dimension): [first, last) into kRows.
std::pair<std::size_t, std::size_t> rows_of(int suite, int function, int dimension) {
  static const auto index = [] {
    std::map<std::tuple<int, int, int>, std::pair<std::size_t, std::size_t>> m;
    for (std::size_t i = 0; i < std::size(kRows); ++i) {
      auto [it, fresh] = m.try_emplace({kRows[i].suite, kRows[i].function, kRows[i].dimension}, i, i + 1);
      if (!fresh) it->second.second = i + 1;
    }
    return m;
  }();
  const auto it = index.find({suite, function, dimension});
  return it == index.end() ? std::make_pair(std::size_t{0}, std::size_t{0}) : it->second;
}

/// cocopp's targets: the tables' (pptable_targetsOfInterest, and for bbob its success target
/// 1e-8 last) and the ECDFs' (pprldmany_target_values), bbob: 10^[2..-8] five per decade;
/// bbob-biobj: 10^[0..-5] ten per decade, 0 and -10^[-5..-4].
std::vector<double> table_targets(int suite) {
  if (suite == 0) return {10, 1, 1e-1, 1e-2, 1e-3, 1e-5, 1e-7, 1e-8};
  return {1, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5};
}
std::vector<double> ecdf_targets(int suite) {
  std::vector<double> t;
  if (suite == 0) {
    for (int k = 10; k >= -40; --k) t.push_back(std::pow(10.0, k / 5.0));
  } else {
    for (int k = 0; k >= -50; --k) t.push_back(std::pow(10.0, k / 10.0));
    t.push_back(0.0);
    for (int k = -25; k <= -20; ++k) t.push_back(-std::pow(10.0, k / 5.0));
  }
  return t;
}

/// cocopp's function groups. bbob: separable, moderate, ill-conditioned, multimodal with
/// adequate and with weak global structure. bbob-biobj: the pair of its two functions' groups.
struct Group {
  std::string name, title;
};
int bbob_group(int f) { return f <= 5 ? 0 : f <= 9 ? 1 : f <= 14 ? 2 : f <= 19 ? 3 : 4; }
const char* const kGroupNames[] = {"separ", "lcond", "hcond", "multi", "mult2"};
const char* const kGroupTitles[] = {"separable", "moderate", "ill-conditioned", "multimodal", "weakly structured"};
std::pair<int, Group> group_of(const CocoProblem& p) {
  if (p.suite == "bbob") {
    const int g = bbob_group(p.function);
    return {g, {kGroupNames[g], std::string(kGroupTitles[g]) + " functions"}};
  }
  const int a = bbob_group(p.first), b = bbob_group(p.second);
  return {5 * a + b, {std::string(kGroupNames[a]) + "-" + kGroupNames[b], std::string(kGroupTitles[a]) + " with " + kGroupTitles[b]}};
}

/// The runs of one function (and dimension) by optimizer.
struct FunctionRuns {
  CocoProblem problem;
  std::set<int> instances;
  std::map<std::string, std::vector<RunTrace>> by_optimizer;
};

double ratio(double ert, double ref) { return std::isfinite(ert) && std::isfinite(ref) && ref > 0 ? ert / ref : kInf; }

json function_json(const FunctionRuns& fr, int suite, const std::vector<std::string>& names) {
  const auto targets = table_targets(suite);
  json f{{"function", fr.problem.function}, {"group", group_of(fr.problem).second.name},
         {"instances", std::vector<int>(fr.instances.begin(), fr.instances.end())}};
  if (suite == 1) f["pair"] = {fr.problem.first, fr.problem.second};
  json ref{{"available", false}};
  std::vector<double> ref_ert;
  for (double t : targets) {
    const ReferenceErt r = reference_ert(fr.problem.suite, fr.problem.function, fr.problem.dimension, t);
    ref["available"] = r.available;
    ref_ert.push_back(r.available ? r.ert : kInf);
    ref["ert"].push_back(json_number(r.ert));
    ref["successes"].push_back(r.successes);
    ref["trials"].push_back(r.trials);
  }
  f["reference"] = ref;
  f["optimizers"] = json::array();
  for (const auto& name : names) {
    const auto it = fr.by_optimizer.find(name);
    if (it == fr.by_optimizer.end()) continue;
    json o{{"label", name}, {"runs", it->second.size()}};
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const Ert e = expected_runtime(it->second, targets[i], 0, 0);
      o["ert"].push_back(json_number(e.ert));
      o["successes"].push_back(e.successes);
      o["ratio"].push_back(json_number(ratio(e.ert, ref_ert[i])));
    }
    f["optimizers"].push_back(o);
  }
  return f;
}

/// The ECDF budgets of a dimension, in evaluations / D: 10^(j/10) up to the largest run or
/// finite reference ERT.
std::vector<double> ecdf_budgets(double largest) {
  std::vector<double> b;
  const int top = static_cast<int>(std::ceil(10.0 * std::log10(std::max(1.0, largest)) - 1e-9));
  for (int j = 0; j <= top; ++j) b.push_back(std::pow(10.0, j / 10.0));
  return b;
}

/// A group's ratios and ECDFs over its functions (each function weighs the same).
json group_json(const Group& g, const std::vector<const FunctionRuns*>& fs, const std::vector<json*>& fjson, int suite,
                const std::vector<std::string>& names, const std::vector<double>& budgets, std::size_t dim) {
  const auto targets = table_targets(suite);
  json out{{"name", g.name}, {"title", g.title}, {"functions", json::array()}, {"ratios", json::array()}};
  for (const auto* f : fs) out["functions"].push_back(f->problem.function);
  std::vector<std::size_t> evals;
  for (double b : budgets) evals.push_back(static_cast<std::size_t>(std::floor(b * static_cast<double>(dim) + 1e-9)));
  const auto etargets = ecdf_targets(suite);
  json ecdf{{"optimizers", json::array()}};
  for (const auto& name : names) {
    json r{{"label", name}, {"geomean", json::array()}, {"solved", json::array()}, {"compared", json::array()}};
    std::size_t with_runs = 0;
    for (std::size_t i = 0; i < targets.size(); ++i) {
      double log_sum = 0.0;
      std::size_t compared = 0, solved = 0;
      for (const json* fj : fjson)
        for (const auto& o : fj->at("optimizers"))
          if (o.at("label") == name) {
            if (!o.at("ert")[i].is_null()) ++solved;
            if (!o.at("ratio")[i].is_null()) {
              log_sum += std::log(o.at("ratio")[i].get<double>());
              ++compared;
            }
          }
      r["geomean"].push_back(json_number(compared ? std::exp(log_sum / static_cast<double>(compared)) : kInf));
      r["solved"].push_back(solved);
      r["compared"].push_back(compared);
    }
    std::vector<double> values(evals.size(), 0.0);
    for (const auto* f : fs) {
      const auto it = f->by_optimizer.find(name);
      if (it == f->by_optimizer.end()) continue;
      ++with_runs;
      const auto e = runtime_ecdf(it->second, etargets, evals);
      for (std::size_t j = 0; j < e.size(); ++j) values[j] += e[j];
    }
    if (!with_runs) continue;
    for (auto& v : values) v /= static_cast<double>(with_runs);
    r["functions_run"] = with_runs;
    out["ratios"].push_back(r);
    ecdf["optimizers"].push_back({{"label", name}, {"values", values}});
  }
  std::vector<double> ref(evals.size(), 0.0);
  std::size_t available = 0;
  for (const auto* f : fs) {
    if (!reference_ert(f->problem.suite, f->problem.function, dim, etargets.front()).available) continue;
    ++available;
    std::vector<double> erts;
    for (double t : etargets) erts.push_back(reference_ert(f->problem.suite, f->problem.function, dim, t).ert);
    for (std::size_t j = 0; j < evals.size(); ++j)
      ref[j] += static_cast<double>(std::count_if(erts.begin(), erts.end(), [&](double e) { return e <= static_cast<double>(evals[j]); })) /
                static_cast<double>(erts.size());
  }
  for (auto& v : ref) v /= static_cast<double>(std::max<std::size_t>(available, 1));
  ecdf["reference"] = available ? json(ref) : json(nullptr);
  ecdf["reference_functions"] = available;
  out["ecdf"] = std::move(ecdf);
  return out;
}

json dimension_json(std::size_t dim, const std::map<int, FunctionRuns>& functions, int suite, const std::vector<std::string>& names) {
  json d{{"dimension", dim}, {"functions", json::array()}, {"groups", json::array()}};
  double largest = 1.0;
  for (const auto& [f, fr] : functions) {
    d["functions"].push_back(function_json(fr, suite, names));
    for (const auto& [o, rs] : fr.by_optimizer)
      for (const auto& r : rs) largest = std::max(largest, static_cast<double>(r.evaluations) / static_cast<double>(dim));
    const auto [first, last] = rows_of(suite, fr.problem.function, static_cast<int>(dim));
    if (first != last) largest = std::max(largest, static_cast<double>(kRows[last - 1].ert) / static_cast<double>(dim));
  }
  const auto budgets = ecdf_budgets(largest);
  d["ecdf_budgets"] = budgets;
  std::map<int, std::pair<Group, std::vector<std::size_t>>> groups;
  std::size_t i = 0;
  for (const auto& [f, fr] : functions) {
    auto [key, g] = group_of(fr.problem);
    groups.try_emplace(key, g, std::vector<std::size_t>{}).first->second.second.push_back(i++);
  }
  std::vector<const FunctionRuns*> all_f;
  std::vector<json*> all_j;
  for (std::size_t k = 0; k < d["functions"].size(); ++k) all_j.push_back(&d["functions"][k]);
  for (const auto& [f, fr] : functions) all_f.push_back(&fr);
  json gs = json::array();
  for (const auto& [key, entry] : groups) {
    std::vector<const FunctionRuns*> fs;
    std::vector<json*> js;
    for (std::size_t k : entry.second) {
      fs.push_back(all_f[k]);
      js.push_back(all_j[k]);
    }
    gs.push_back(group_json(entry.first, fs, js, suite, names, budgets, dim));
  }
  if (groups.size() > 1) gs.push_back(group_json({"all", "all functions"}, all_f, all_j, suite, names, budgets, dim));
  d["groups"] = std::move(gs);
  return d;
}

}  // namespace

ReferenceErt reference_ert(const std::string& suite, int function, std::size_t dimension, double target) {
  const auto [first, last] = rows_of(suite_index(suite), function, static_cast<int>(dimension));
  ReferenceErt out;
  if (first == last) return out;
  out.available = true;
  out.ert = kInf;
  out.trials = kRows[first].trials;
  if (!(target > 0.0)) return out;
  // The rows reach ever smaller targets at ever more evaluations: the first at or below target.
  const int k = static_cast<int>(std::floor(5.0 * std::log10(target) + 1e-9));
  for (std::size_t i = first; i < last; ++i)
    if (kRows[i].k <= k) {
      out.ert = static_cast<double>(kRows[i].ert);
      out.successes = kRows[i].successes;
      out.trials = kRows[i].trials;
      return out;
    }
  return out;
}

std::string reference_name(const std::string& suite) { return suite_index(suite) == 0 ? "best 2009" : "best 2016"; }

json coco_comparison(const std::vector<RunRecord>& runs, const std::vector<std::string>& optimizer_order) {
  // suite -> dimension -> function -> runs
  std::map<int, std::map<std::size_t, std::map<int, FunctionRuns>>> by;
  std::vector<std::string> names = optimizer_order;
  std::size_t without_optimum = 0;
  for (const auto& r : runs) {
    if (!r.coco) continue;
    if (!r.fopt) {
      ++without_optimum;
      continue;
    }
    auto& fr = by[suite_index(r.coco->suite)][r.coco->dimension][r.coco->function];
    fr.problem = *r.coco;
    fr.instances.insert(r.coco->instance);
    fr.by_optimizer[r.optimizer_label].push_back(r.coco_trace ? *r.coco_trace : quality_trace(r));
    if (std::find(names.begin(), names.end(), r.optimizer_label) == names.end()) names.push_back(r.optimizer_label);
  }
  if (by.empty()) return nullptr;
  json out{{"suites", json::array()}, {"runs_without_optimum", without_optimum}};
  for (const auto& [suite, dims] : by) {
    const std::string sname = suite == 0 ? "bbob" : "bbob-biobj";
    json s{{"suite", sname}, {"reference", reference_name(sname)}, {"table_targets", table_targets(suite)},
           {"ecdf_targets", ecdf_targets(suite).size()}, {"dimensions", json::array()}};
    for (const auto& [dim, functions] : dims) s["dimensions"].push_back(dimension_json(dim, functions, suite, names));
    out["suites"].push_back(std::move(s));
  }
  return out;
}

}  // namespace gaintune::analysis
