#include "analysis/report.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "analysis/attainment.hpp"
#include "analysis/coco_compare.hpp"
#include "analysis/json.hpp"
#include "analysis/statistics.hpp"
#include "analysis/summary.hpp"
#include "util/files.hpp"
#include "core/error.hpp"
#include "core/goals.hpp"
#include "core/parse.hpp"

namespace gaintune::analysis {
namespace {

using nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();


json num_array(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(json_number(x));
  return a;
}

/// The quality of a value: f - f* when the optimum is known, f otherwise.
double quality(const RunRecord& r, double f) { return r.fopt ? f - *r.fopt : f; }

/// Deterministic bootstrap streams per (problem, optimizer, target).
std::uint64_t stream(std::uint64_t seed, std::size_t a, std::size_t b, std::size_t c) {
  return seed * 0x9E3779B97F4A7C15ull + 1000003ull * a + 1009ull * b + c;
}

/// The best, median and worst attainment surfaces of the runs' two-objective fronts
/// (k = 1, ceil(n / 2), n), each a list of [f1, f2] corners.
/// The runs' two-objective fronts as points of the attainment functions.
std::vector<std::vector<Point2>> two_objective_fronts(const std::vector<const RunRecord*>& rs) {
  std::vector<std::vector<Point2>> fronts;
  for (const auto* r : rs) {
    std::vector<Point2> f;
    for (const auto& v : r->front) f.push_back({v[0], v[1]});
    fronts.push_back(std::move(f));
  }
  return fronts;
}

json attainment_json(const std::vector<std::vector<Point2>>& fronts) {
  json out;
  const std::size_t n = fronts.size();
  for (const auto& [name, k] : std::vector<std::pair<std::string, std::size_t>>{{"best", 1}, {"median", (n + 1) / 2}, {"worst", n}}) {
    json pts = json::array();
    for (const auto& p : attainment_surface(fronts, k)) pts.push_back({json_number(p[0]), json_number(p[1])});
    out[name] = std::move(pts);
  }
  out["k"] = {{"best", 1}, {"median", (n + 1) / 2}, {"worst", n}};
  return out;
}

/// Median, quartiles and a seeded bootstrap interval of the median of the fronts' indicators
/// across the runs: hypervolume (-best_f), IGD+ and epsilon (null where the true front is
/// unknown), front size.
json front_json(const std::vector<const RunRecord*>& rs, std::uint64_t seed) {
  std::vector<double> hv, igd, eps, size;
  for (const auto* r : rs) {
    hv.push_back(std::isfinite(r->best_f) ? -r->best_f : 0.0);  // no feasible point: nothing dominated
    if (r->igd_plus) igd.push_back(*r->igd_plus);
    if (r->epsilon) eps.push_back(*r->epsilon);
    size.push_back(static_cast<double>(r->front.size()));
  }
  std::uint64_t k = 0;
  auto stats = [&](const std::vector<double>& v) -> json {
    ++k;
    if (v.empty()) return nullptr;
    const Summary s = summarize(v);
    const Interval ci = bootstrap_median_interval(v, seed + k);
    return {{"median", json_number(s.median)}, {"q1", json_number(s.q1)}, {"q3", json_number(s.q3)},
            {"ci95_low", json_number(ci.low)}, {"ci95_high", json_number(ci.high)}};
  };
  return {{"hypervolume", stats(hv)}, {"igd_plus", stats(igd)}, {"epsilon", stats(eps)}, {"front_size", stats(size)}};
}

}  // namespace

RunTrace quality_trace(const RunRecord& r) {
  RunTrace t = r.trace;
  for (auto& p : t.trace) p.best_f = quality(r, p.best_f);
  return t;
}

RunRecord run_record(const RunResult& res, const RunIdentity& id, const std::filesystem::path& d) {
  RunRecord r;
  r.problem_label = id.problem_label;
  r.optimizer_label = id.optimizer_label;
  r.budget = id.budget;
  r.seed = id.seed;
  r.problem_spec = res.problem;
  r.optimizer_spec = res.optimizer_spec;
  r.variables = res.variable_names;
  r.best_x = res.best_x;
  r.best_f = res.best_f;
  if (id.f_minus_fopt) r.fopt = r.best_f - *id.f_minus_fopt;
  // Constrained problems: a run (or trace entry) whose best point is infeasible has no
  // feasible value yet; the statistics see +inf, worse than every feasible value.
  r.constrained = res.constrained;
  r.best_violation = res.best_violation;
  // A front whose archive holds no feasible point yet records its violation the same way.
  if (r.best_violation > 0.0) r.best_f = kInf;
  for (const auto& t : res.trace) r.trace.trace.push_back({t.evals, t.violation > 0.0 ? kInf : t.best_f});
  r.trace.evaluations = res.evaluations;
  if (!res.objective_names.empty()) {
    r.objectives = res.objective_names;
    r.reference_objectives = res.reference_objectives;
    for (const auto& e : res.archive)
      if (e.violation == 0.0) {
        r.front.push_back(e.f);
        r.front_x.push_back(e.x);
      }
    r.igd_plus = res.igd_plus;
    r.epsilon = res.epsilon;
  }
  if (id.closed_loop) r.extra["closed_loop"] = *id.closed_loop;
  r.dir = d;
  return r;
}

json compare_samples(const std::vector<double>& a, const std::vector<double>& b, bool paired) {
  if (a.empty() || b.empty()) throw std::invalid_argument("compare_samples: empty sample");
  if (paired && a.size() != b.size()) throw std::invalid_argument("compare_samples: paired samples of different sizes");
  TestResult t{0.0, 1.0, false};
  std::string test = "mann-whitney";
  if (paired) {
    test = "wilcoxon";
    std::vector<double> d(a.size());
    // Two runs without a feasible point (+inf each) tie: their difference is 0, not NaN.
    for (std::size_t k = 0; k < a.size(); ++k) d[k] = a[k] == b[k] ? 0.0 : a[k] - b[k];
    if (std::any_of(d.begin(), d.end(), [](double v) { return v != 0.0; })) t = wilcoxon_signed_rank(d);
  } else {
    t = mann_whitney_u(a, b);
  }
  // Costs: A12 of a against b is P(a > b); "a better" is the complement.
  const double a_better = 1.0 - vargha_delaney_a12(a, b);
  return {{"test", test},
          {"statistic", json_number(t.statistic)},
          {"p", json_number(t.pvalue)},
          {"exact", t.exact},
          {"p_a_better", json_number(a_better)},
          {"magnitude", a12_magnitude(a_better)},
          {"n_a", a.size()},
          {"n_b", b.size()},
          {"median_a", json_number(median(a))},
          {"median_b", json_number(median(b))}};
}

namespace {
/// One optimizer's part of the decision view: over the union of its runs' fronts (in seed
/// order, each in arrival order), the point that meets the picks with the least of `least`, and
/// how many runs hold such a point.
json decision_json(const Decision& d, const std::vector<const RunRecord*>& rs) {
  std::vector<std::vector<double>> all;
  std::vector<std::pair<const RunRecord*, std::size_t>> from;
  std::size_t meeting = 0;
  for (const RunRecord* r : rs) {
    if (std::any_of(r->front.begin(), r->front.end(), [&](const std::vector<double>& f) { return meets(d, f); })) ++meeting;
    for (std::size_t i = 0; i < r->front.size(); ++i) all.push_back(r->front[i]), from.push_back({r, i});
  }
  json o{{"runs_meeting", meeting}, {"runs", rs.size()}, {"point", nullptr}};
  if (const long at = decide(d, all); at >= 0) {
    const auto& [r, i] = from[static_cast<std::size_t>(at)];
    o["point"] = {{"seed", r->seed}, {"dir", r->dir.filename().string()}, {"f", num_array(r->front[i])},
                  {"x", num_array(r->front_x[i])}, {"variables", r->variables}};
  }
  return o;
}
}  // namespace

namespace {

using Fronts2 = std::map<std::string, std::vector<std::vector<Point2>>>;  // two-objective fronts by optimizer

/// The targets on the quality of a problem's runs (given, COCO's precisions with a known
/// optimum, else log-spaced or linear from the baseline to the best value found); writes
/// target_baseline, targets and target_rule into `p`.
std::vector<double> problem_targets(const RunRecord& first, const std::map<std::string, std::vector<const RunRecord*>>& opts,
                                    const ReportConfig& cfg, json& p) {
  // Targets on the quality.
  std::vector<double> targets = cfg.target_values;
  std::string rule = "values";
  if (targets.empty()) {
    if (first.fopt) {
      targets = log_targets(1e2, 1e-8, cfg.target_count);
      rule = "log-spaced precisions 1e2 .. 1e-8 (COCO)";
    } else {
      // Finite values only: an infeasible run's quality is +inf (constrained problems).
      std::vector<double> starts, finals;
      for (const auto& [o, rs] : opts)
        for (const auto* r : rs) {
          const double start = r->trace.trace.empty() ? kInf : quality(*r, r->trace.trace.front().best_f), last = quality(*r, r->best_f);
          if (std::isfinite(start)) starts.push_back(start);
          if (std::isfinite(last)) finals.push_back(last);
        }
      const double best = finals.empty() ? kInf : *std::min_element(finals.begin(), finals.end());
      // The value at the problem's baseline point when it has one (PVTOL: Table 1; a feasible
      // one), else the median of the runs' finite first values, else (no run started feasible)
      // the worst feasible final value.
      const auto base = cfg.baseline ? cfg.baseline(first.problem_spec) : std::nullopt;
      const double hi = base                                 ? base->second
                        : !starts.empty()                    ? median(starts)
                        : !finals.empty()                    ? *std::max_element(finals.begin(), finals.end())
                                                             : best;
      const std::string from = base              ? "the value at the reference point '" + base->first + "' (" + format_exact(base->second) + ")"
                               : !starts.empty() ? std::string("the median first value")
                                                 : std::string("the worst feasible final value");
      p["target_baseline"] = base ? json{{"point", base->first}, {"value", json_number(base->second)}} : json(nullptr);
      if (hi > best && best > 0.0) {
        targets = log_targets(hi, best, cfg.target_count);
        rule = "log-spaced from " + from + " to the best value found";
      } else {
        for (std::size_t i = 0; i < cfg.target_count; ++i)
          targets.push_back(hi + (best - hi) * static_cast<double>(i) / static_cast<double>(cfg.target_count - 1));
        rule = "linear from " + from + " to the best value found";
      }
    }
  }
  p["targets"] = num_array(targets);
  p["target_rule"] = rule;
  return targets;
}

/// One optimizer's entry of a problem: its final values (appended to `fin`, seeds to `sd`), the
/// convergence band, ERT and ECDF, the best run, and for fronts the indicators, the median front
/// and the decision point.
json optimizer_json(const std::string& name, const std::vector<const RunRecord*>& rs, const std::vector<std::size_t>& grid,
                    const std::vector<double>& targets, const RunRecord& first, const std::optional<Decision>& decision,
                    const ReportConfig& cfg, std::size_t gi, std::size_t oi, std::vector<double>& fin, std::vector<std::uint64_t>& sd,
                    Fronts2& fronts2) {
  std::vector<RunTrace> traces;
  for (const auto* r : rs) {
    traces.push_back(quality_trace(*r));
    fin.push_back(quality(*r, r->best_f));
    sd.push_back(r->seed);
  }
  json o;
  o["label"] = name;
  o["optimizer"] = rs.front()->optimizer_spec;
  o["runs"] = rs.size();
  o["seeds"] = sd;
  o["finals"] = num_array(fin);
  const Summary s = summarize(fin);
  const Interval ci = bootstrap_median_interval(fin, stream(cfg.seed, gi, oi, 0));
  o["final"] = {{"median", json_number(s.median)}, {"q1", json_number(s.q1)}, {"q3", json_number(s.q3)}, {"iqr", json_number(s.q3 - s.q1)},
                {"mean", json_number(s.mean)}, {"sd", json_number(s.stddev)}, {"best", json_number(s.min)}, {"worst", json_number(s.max)},
                {"ci95_low", json_number(ci.low)}, {"ci95_high", json_number(ci.high)}};
  const CurveBand band = convergence_band(traces, grid);
  o["curve"] = {{"median", num_array(band.median)}, {"q1", num_array(band.q1)}, {"q3", num_array(band.q3)},
                {"mean", num_array(band.mean)}, {"sd", num_array(band.sd)}};
  json ert = json::array();
  for (std::size_t ti = 0; ti < targets.size(); ++ti) {
    const Ert e = expected_runtime(traces, targets[ti], stream(cfg.seed, gi, oi, ti + 1), 500);
    ert.push_back({{"target", json_number(targets[ti])}, {"ert", json_number(e.ert)}, {"successes", e.successes}, {"runs", e.runs},
                   {"low", json_number(e.low)}, {"high", json_number(e.high)}});
  }
  o["ert"] = ert;
  o["ecdf"] = num_array(runtime_ecdf(traces, targets, grid));
  o["feasible_runs"] = std::count_if(rs.begin(), rs.end(), [](const RunRecord* r) { return r->best_violation == 0.0; });
  // The best run: its point (closed loops: its metrics next to the reference points').
  const auto* best = *std::min_element(rs.begin(), rs.end(), [](const RunRecord* a, const RunRecord* b) {
    return a->best_f < b->best_f || (a->best_f == b->best_f && a->seed < b->seed);
  });
  o["best_run"] = {{"seed", best->seed}, {"best_f", json_number(best->best_f)}, {"variables", best->variables},
                   {"best_x", num_array(best->best_x)}, {"dir", best->dir.filename().string()}};
  if (best->extra.contains("closed_loop")) o["best_run"]["closed_loop"] = best->extra.at("closed_loop");
  if (first.objectives.size() == 2) {
    fronts2[name] = two_objective_fronts(rs);
    o["attainment"] = attainment_json(fronts2[name]);
  }
  if (!first.objectives.empty()) {
    o["front"] = front_json(rs, stream(cfg.seed, gi, oi, 1u << 20));
    // The run of median hypervolume (ties: the lower seed): its front for the figures
    // (parallel coordinates for three or more objectives).
    std::vector<const RunRecord*> by_hv(rs.begin(), rs.end());
    std::sort(by_hv.begin(), by_hv.end(), [](const RunRecord* a, const RunRecord* b) {
      return a->best_f < b->best_f || (a->best_f == b->best_f && a->seed < b->seed);
    });
    const RunRecord* med = by_hv[(by_hv.size() - 1) / 2];
    json pts = json::array();
    for (const auto& f : med->front) pts.push_back(num_array(f));
    o["median_front"] = {{"seed", med->seed}, {"hypervolume", json_number(std::isfinite(med->best_f) ? -med->best_f : 0.0)}, {"points", pts}};
    if (decision) o["decision"] = decision_json(*decision, rs);
  }
  return o;
}

/// Two-objective fronts: the differences of every pair's empirical attainment functions on a
/// 41 x 41 grid over the box of all their points, cut at the hypervolume's reference point (the
/// region the runs are compared in; docs/multiobjective.md).
json attainment_differences_json(Fronts2& fronts2, const std::vector<std::string>& names, const RunRecord& first) {
  Point2 lo{HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL};
  for (const auto& [name, fr] : fronts2)
    for (const auto& f : fr)
      for (const auto& q : f)
        for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], q[k]), hi[k] = std::max(hi[k], q[k]);
  if (first.reference_objectives.size() == 2)
    for (int k = 0; k < 2; ++k) hi[k] = std::min(hi[k], first.reference_objectives[static_cast<std::size_t>(k)]);
  json diffs = json::array();
  if (lo[0] < hi[0] && lo[1] < hi[1])
    for (std::size_t i = 0; i < names.size(); ++i)
      for (std::size_t j = i + 1; j < names.size(); ++j) {
        const auto d = attainment_difference(fronts2[names[i]], fronts2[names[j]], lo, hi, 41);
        json rows = json::array();
        for (const auto& row : d.diff) rows.push_back(num_array(row));
        diffs.push_back({{"a", names[i]}, {"b", names[j]}, {"x", num_array(d.x)}, {"y", num_array(d.y)}, {"diff", rows},
                         {"a_better", json_number(d.a_better)}, {"b_better", json_number(d.b_better)}});
      }
  return diffs;
}

/// Pairwise comparisons of the final values, Holm-corrected within the problem.
json pairwise_json(std::map<std::string, std::vector<double>>& finals, std::map<std::string, std::vector<std::uint64_t>>& seeds,
                   const std::vector<std::string>& names, const ReportConfig& cfg) {
  json pairs = json::array();
  std::vector<double> raw;
  for (std::size_t i = 0; i < names.size(); ++i)
    for (std::size_t j = i + 1; j < names.size(); ++j) {
      const auto& a = finals[names[i]];
      const auto& b = finals[names[j]];
      json pr = compare_samples(a, b, cfg.paired && seeds[names[i]] == seeds[names[j]]);
      pr["a"] = names[i];
      pr["b"] = names[j];
      raw.push_back(pr["p"].is_number() ? pr["p"].get<double>() : 1.0);
      pairs.push_back(pr);
    }
  const auto adj = holm_adjust(raw);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    pairs[k]["p_holm"] = json_number(adj[k]);
    pairs[k]["significant"] = adj[k] < cfg.alpha;
  }
  return pairs;
}

/// Win rates: the fraction of common seeds where the row's final value beats the column's (ties
/// count one half), as Nevergrad's "fight" matrices.
json win_rate_json(std::map<std::string, std::vector<double>>& finals, std::map<std::string, std::vector<std::uint64_t>>& seeds,
                   const std::vector<std::string>& names) {
  json win = json::array();
  for (const auto& a : names) {
    json row = json::array();
    for (const auto& b : names) {
      double w = 0.0;
      std::size_t n = 0;
      for (std::size_t k = 0; k < seeds[a].size(); ++k) {
        const auto it = std::find(seeds[b].begin(), seeds[b].end(), seeds[a][k]);
        if (it == seeds[b].end()) continue;
        const double fb = finals[b][static_cast<std::size_t>(it - seeds[b].begin())];
        w += finals[a][k] < fb ? 1.0 : finals[a][k] == fb ? 0.5 : 0.0;
        ++n;
      }
      row.push_back(n && a != b ? json_number(w / static_cast<double>(n)) : json(nullptr));
    }
    win.push_back(row);
  }
  return {{"optimizers", names}, {"matrix", win}};
}

/// Over problems: Friedman on the median final values, mean ranks, Nemenyi's CD; one problem
/// with paired seeds: over the seeds as blocks.
json ranking_json(std::vector<std::vector<double>> rank_table, std::vector<std::string> rank_blocks,
                  const std::vector<std::vector<double>>& seed_table, const std::vector<std::uint64_t>& seed_blocks,
                  const std::vector<std::string>& optimizer_order, std::size_t groups, const ReportConfig& cfg) {
  json ranking{{"optimizers", optimizer_order}, {"blocks", rank_blocks}, {"block_kind", "problems"}};
  if (rank_table.size() < 2 && !seed_table.empty()) {
    // One problem with paired seeds: Friedman over the seeds as blocks (each seed a repeated
    // measurement of every optimizer), Demšar's test for k algorithms on N data sets.
    rank_table = seed_table;
    rank_blocks.clear();
    for (const auto sd : seed_blocks) rank_blocks.push_back("seed " + std::to_string(sd));
    ranking["blocks"] = rank_blocks;
    ranking["block_kind"] = "seeds";
  }
  const bool informative = std::any_of(rank_table.begin(), rank_table.end(), [](const std::vector<double>& row) {
    return std::any_of(row.begin(), row.end(), [&](double v) { return v != row.front(); });
  });
  if (rank_table.size() >= 2 && optimizer_order.size() >= 2 && informative) {
    const auto f = friedman(rank_table);
    ranking["mean_ranks"] = num_array(f.mean_ranks);
    ranking["friedman"] = {{"chi2", json_number(f.chi2)}, {"p", json_number(f.pvalue)}, {"iman_davenport_f", json_number(f.iman_davenport_f)},
                           {"p_f", json_number(f.f_pvalue)}, {"df1", f.df1}, {"df2", f.df2}};
    ranking["cd"] = json_number(nemenyi_cd(cfg.alpha, static_cast<int>(optimizer_order.size()), rank_table.size()));
  } else if (rank_table.size() == 1) {
    ranking["mean_ranks"] = num_array(rank_average(rank_table.front()));
  }
  if (!ranking.contains("friedman"))
    ranking["friedman_absent"] = optimizer_order.size() < 2 ? "only one optimizer"
                                 : rank_table.size() >= 2 && !informative
                                     ? "every block ties all optimizers (no ranking information)"
                                 : groups == 1
                                     ? "one problem whose optimizers do not share the same seeds (unpaired), so there are no blocks"
                                     : "fewer than two (problem, budget) blocks on which every optimizer ran";
  return ranking;
}

}  // namespace

json compute_report(const std::vector<RunRecord>& runs, const ReportConfig& cfg) {
  // Groups: (problem, budget) -> optimizer -> runs, in first-seen order.
  std::vector<std::pair<std::string, std::uint64_t>> groups;
  std::vector<std::string> optimizer_order;
  for (const auto& o : cfg.optimizer_order)
    if (std::any_of(runs.begin(), runs.end(), [&](const RunRecord& r) { return r.optimizer_label == o; }))
      optimizer_order.push_back(o);
  std::map<std::pair<std::string, std::uint64_t>, std::map<std::string, std::vector<const RunRecord*>>> by;
  for (const auto& r : runs) {
    const auto key = std::make_pair(r.problem_label, r.budget);
    if (!by.count(key)) groups.push_back(key);
    if (std::find(optimizer_order.begin(), optimizer_order.end(), r.optimizer_label) == optimizer_order.end())
      optimizer_order.push_back(r.optimizer_label);
    by[key][r.optimizer_label].push_back(&r);
  }
  json report;
  report["format"] = "gaintune-report/1";
  report["suite"] = cfg.suite_name;
  report["runs"] = runs.size();
  report["alpha"] = cfg.alpha;
  report["problems"] = json::array();
  std::vector<std::vector<double>> rank_table;  // blocks x optimizers (median final quality)
  std::vector<std::string> rank_blocks;
  std::vector<std::vector<double>> seed_table;  // one problem: seeds x optimizers (final quality)
  std::vector<std::uint64_t> seed_blocks;
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const auto& [label, budget] = groups[gi];
    auto& opts = by[groups[gi]];
    std::vector<std::string> names;
    for (const auto& o : optimizer_order)
      if (opts.count(o)) names.push_back(o);
    const RunRecord& first = *opts[names.front()].front();
    json p;
    p["label"] = label;
    p["budget"] = budget;
    p["spec"] = first.problem_spec;
    p["dimension"] = first.variables.size();
    p["known_optimum"] = first.fopt.has_value();
    p["quality"] = first.fopt ? "f - f*" : (first.objectives.empty() ? "f" : "-hypervolume");
    if (!first.objectives.empty()) p["objectives"] = first.objectives;
    if (!first.reference_objectives.empty()) p["reference_objectives"] = num_array(first.reference_objectives);
    const std::vector<double> targets = problem_targets(first, opts, cfg, p);
    p["constrained"] = first.constrained;
    const auto grid = log_grid(budget, 10);
    p["grid"] = grid;
    p["optimizers"] = json::array();
    // The decision view of a front problem (the suite's pick / least): checked here against the
    // runs' objective names (InputError naming the problem).
    std::optional<Decision> decision;
    if (const auto it = cfg.decisions.find(label); it != cfg.decisions.end() && !first.objectives.empty()) {
      decision = parse_decision(it->second.first, it->second.second, first.objectives, "report: problem " + quote_text(label),
                                "pick", "least");
      p["decision"] = {{"pick", it->second.first}, {"least", decision->least_name}};
    }
    std::map<std::string, std::vector<double>> finals;
    std::map<std::string, std::vector<std::uint64_t>> seeds;
    Fronts2 fronts2;
    for (std::size_t oi = 0; oi < names.size(); ++oi) {
      const auto& rs = opts[names[oi]];
      p["optimizers"].push_back(optimizer_json(names[oi], rs, grid, targets, first, decision, cfg, gi, oi, finals[names[oi]],
                                               seeds[names[oi]], fronts2));
    }
    if (fronts2.size() == names.size() && names.size() >= 2)
      p["attainment_differences"] = attainment_differences_json(fronts2, names, first);
    p["pairwise"] = pairwise_json(finals, seeds, names, cfg);
    p["win_rate"] = win_rate_json(finals, seeds, names);
    if (groups.size() == 1) {  // a single problem: the seeds may serve as the blocks
      bool same_seeds = cfg.paired && names.size() >= 2;
      for (const auto& n : names) same_seeds = same_seeds && seeds[n] == seeds[names.front()];
      if (same_seeds && seeds[names.front()].size() >= 2) {
        for (std::size_t k = 0; k < seeds[names.front()].size(); ++k) {
          std::vector<double> row;
          for (const auto& n : names) row.push_back(finals[n][k]);
          seed_table.push_back(row);
        }
        seed_blocks = seeds[names.front()];
      }
    }
    if (names.size() == optimizer_order.size()) {
      std::vector<double> medians;
      for (const auto& o : optimizer_order) medians.push_back(median(finals[o]));
      rank_table.push_back(medians);
      rank_blocks.push_back(label + " (budget " + std::to_string(budget) + ")");
    }
    report["problems"].push_back(p);
  }
  report["ranking"] = ranking_json(rank_table, rank_blocks, seed_table, seed_blocks, optimizer_order, groups.size(), cfg);
  if (json coco = coco_comparison(runs, optimizer_order); !coco.is_null()) {
    report["coco"] = std::move(coco);
    std::vector<std::size_t> coco_problems;
    for (std::size_t gi = 0; gi < groups.size(); ++gi)
      if (by[groups[gi]].begin()->second.front()->coco) coco_problems.push_back(gi);
    if (coco_problems.size() > kMaxCocoSections)
      for (std::size_t gi : coco_problems) report["problems"][gi]["figures"] = false;
  }
  return report;
}

namespace {
/// A label as one path component: characters outside [A-Za-z0-9._+-] become '-', "." and ".."
/// become "-", and the length stays within a file name's (a label read from a file is data,
/// never a path).
std::string path_component(const std::string& label) {
  std::string out;
  for (const char c : label)
    out += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_' || c == '+' ? c : '-';
  if (out.empty() || out == "." || out == "..") out = "-";
  if (out.size() > 120) out = out.substr(0, 120);
  return out;
}
}  // namespace

void write_ioh(const std::vector<RunRecord>& runs, const std::filesystem::path& out) {
  ensure_directory(out, "--ioh");
  std::vector<std::pair<std::string, std::uint64_t>> functions;
  std::set<std::uint64_t> budgets;
  for (const auto& r : runs) {
    const auto key = std::make_pair(r.problem_label, r.budget);
    if (std::find(functions.begin(), functions.end(), key) == functions.end()) functions.push_back(key);
    budgets.insert(r.budget);
  }
  std::map<std::string, std::vector<const RunRecord*>> by_opt;
  for (const auto& r : runs) by_opt[r.optimizer_label].push_back(&r);
  auto fmt = [](double v) { return format_exact(v); };
  for (const auto& [opt, rs] : by_opt) {
    const auto folder = out / path_component(opt);
    ensure_directory(folder, "--ioh");
    for (std::size_t fi = 0; fi < functions.size(); ++fi) {
      const auto& [label, budget] = functions[fi];
      std::vector<const RunRecord*> mine;
      for (const auto* r : rs)
        if (r->problem_label == label && r->budget == budget) mine.push_back(r);
      if (mine.empty()) continue;
      // Instances (the seeds) in seed order, not in the order of the run folders' names.
      std::stable_sort(mine.begin(), mine.end(), [](const RunRecord* a, const RunRecord* b) { return a->seed < b->seed; });
      const std::string fname = path_component(budgets.size() > 1 ? label + "_b" + std::to_string(budget) : label);
      const std::string fid = std::to_string(fi + 1);
      const std::string dim = std::to_string(mine.front()->variables.size());
      const std::string dat_rel = "data_f" + fid + "_" + fname + "/IOHprofiler_f" + fid + "_DIM" + dim + ".dat";
      std::ostringstream dat, info;
      auto quoted = [](std::string v) {  // a '"' or line break would end the .info field early
        for (auto& c : v)
          if (c == '"' || c == '\n' || c == '\r') c = '\'';
        return "\"" + v + "\"";
      };
      info << "suite = \"gaintune\", funcId = " << fid << ", funcName = " << quoted(fname) << ", DIM = " << dim
           << ", maximization = \"F\", algId = " << quoted(opt) << ", algInfo = " << quoted(mine.front()->optimizer_spec) << "\n%\n"
           << dat_rel;
      for (const auto* r : mine) {
        dat << "\"function evaluation\" \"current f(x)\" \"best-so-far f(x)\" \"current af(x)+b\" \"best af(x)+b\"\n";
        for (const auto& t : r->trace.trace) {
          const std::string y = fmt(t.best_f), q = fmt(quality(*r, t.best_f));
          dat << t.evals << ' ' << y << ' ' << y << ' ' << q << ' ' << q << '\n';
        }
        const double last = r->trace.trace.empty() ? kInf : r->trace.trace.back().best_f;
        if (r->trace.trace.empty() || r->trace.trace.back().evals != r->trace.evaluations)  // ends with its last evaluation
          dat << r->trace.evaluations << ' ' << fmt(last) << ' ' << fmt(last) << ' ' << fmt(quality(*r, last)) << ' '
              << fmt(quality(*r, last)) << '\n';
        // IOHprofiler's run length: the evaluations the run made (its maxRT), not those until its best.
        info << ", " << r->seed << ":" << r->trace.evaluations << "|" << fmt(r->best_f);
      }
      info << "\n";
      ensure_directory((folder / dat_rel).parent_path(), "--ioh");
      write_file_atomic(folder / dat_rel, dat.str(), "--ioh");
      write_file_atomic(folder / ("IOHprofiler_f" + fid + "_" + fname + ".info"), info.str(), "--ioh");
    }
  }
}

}  // namespace gaintune::analysis
