#include "core/optimizer.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include "core/error.hpp"
#include "core/parse.hpp"

namespace gaintune {

void AskTellOptimizer::tell_objectives(const Eigen::MatrixXd&, const Eigen::MatrixXd&, std::span<const double>) {
  throw std::logic_error("optimizer " + name() + ": minimises one objective (no tell_objectives)");
}

void AskTellOptimizer::run(EvaluationContext& ctx, Rng& rng) {
  // The evaluations this run may use: the budget, or a stage's limit inside a composite.
  set_objectives(ctx.objective_count());
  set_start_point(ctx.start());
  initialize(ctx.bounds(), ctx.evaluations() + ctx.remaining(), rng);
  std::vector<double> f, v;
  Eigen::MatrixXd F;
  // The first batch is always asked: a run has at least one evaluation (a best point).
  for (bool first = true; !ctx.should_stop() && (first || !converged()); first = false) {
    const Eigen::MatrixXd X = ask();
    f.assign(static_cast<std::size_t>(X.cols()), 0.0);
    v.assign(static_cast<std::size_t>(X.cols()), 0.0);
    if (objectives_ > 1) {  // a front: the objectives of each column, then a vector tell
      if (ctx.evaluate_objectives_batch(X, F, v) < static_cast<std::size_t>(X.cols())) break;
      tell_objectives(X, F, v);
      continue;
    }
    const std::vector<double> c = ctx.capping() ? caps() : std::vector<double>{};
    const std::size_t done = c.empty() ? ctx.evaluate_batch(X, f, v) : ctx.evaluate_batch_capped(X, f, v, c);
    if (done < static_cast<std::size_t>(X.cols())) break;
    tell(X, f, v);
  }
  if (converged()) ctx.mark_converged(convergence_detail());
}

std::string Optimizer::spec() const {
  std::string out = name();
  bool first = true;
  for (const auto& [k, v] : options()) {
    if (k.find_first_of(",=:") != std::string::npos || v.find_first_of(",=") != std::string::npos)
      throw std::logic_error("optimizer " + name() + ": option " + k + " cannot be written into a spec string");
    out += (first ? ":" : ",") + k + "=" + v;
    first = false;
  }
  if (!start_.empty()) out += (first ? ":" : ",") + std::string("start=") + start_;
  return out;
}

std::vector<double> resolve_start(const Problem& problem, const std::string& text, const std::string& owner) {
  const std::string where = owner + ": option 'start'";
  std::vector<std::string> names;
  for (const auto& p : problem.reference_points()) {
    if (p.name == text) return p.x;
    names.push_back(p.name);
  }
  const std::string allowed = "allowed: " + (names.empty() ? std::string() : "a reference point of the problem (" + join(names) + ") or ") +
                              std::to_string(problem.dimension()) + " values joined by '+', inside the box";
  std::vector<double> x;
  for (const std::string& token : split_list(text)) {  // '+'-joined, exponents kept (1e+3)
    double v = std::numeric_limits<double>::quiet_NaN();
    try {
      v = parse_double(token, where);
    } catch (const InputError&) {
    }
    if (!std::isfinite(v))
      throw InputError(where + ": " + quote_text(text) + " is neither a reference point nor a list of numbers (" + allowed + ")");
    x.push_back(v);
  }
  if (x.size() != problem.dimension())
    throw InputError(where + ": " + std::to_string(x.size()) + " values, the problem has " + std::to_string(problem.dimension()) +
                     " variables (" + allowed + ")");
  const Bounds& b = problem.bounds();
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!(x[i] >= b.lower[i] && x[i] <= b.upper[i]))
      throw InputError(where + ": " + problem.variable_names()[i] + " = " + format_exact(x[i]) + " is outside the box [" +
                       format_exact(b.lower[i]) + ", " + format_exact(b.upper[i]) + "] (" + allowed + ")");
  return x;
}

std::string RunResult::brief() const {
  char buf[512];
  const std::string why = stop_detail.empty() ? to_string(stop) : to_string(stop) + ", " + stop_detail;
  char feas[64] = "";
  if (constrained) std::snprintf(feas, sizeof feas, best_violation == 0.0 ? " (feasible)" : " (infeasible, violation %.3g)", best_violation);
  if (objective_names.size() > 1) {
    char ind[64] = "";
    if (igd_plus) std::snprintf(ind, sizeof ind, ", IGD+ %.4g", *igd_plus);
    std::snprintf(buf, sizeof buf, "%s on %s: hypervolume %.10g (front of %zu points%s)%s after %zu of %zu evaluations (stop: %s)",
                  algorithm.c_str(), problem.c_str(), hypervolume, archive.size(), ind, feas, evaluations, max_evals, why.c_str());
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%s on %s: best f = %.10g%s after %zu of %zu evaluations (stop: %s)", algorithm.c_str(),
                problem.c_str(), best_f, feas, evaluations, max_evals, why.c_str());
  return buf;
}

void check_run(const Problem& problem, const Optimizer& optimizer, const Budget& budget, double max_memory_bytes) {
  if (!optimizer.start().empty()) {
    if (!optimizer.supports_start())
      throw InputError("optimizer " + optimizer.name() + ": option 'start': this algorithm takes no warm start (allowed with: cmaes, lqcmaes, pso, spso2011, "
                       "fa, fofa, random, nlopt:<local algorithm>, pagmo:<algorithm>, de; docs/optimizers.md)");
    resolve_start(problem, optimizer.start(), "optimizer " + optimizer.name());
  }
  budget.validate();
  problem.bounds().validate("problem " + problem.name());
  if (problem.constraint_count() > 0 && !optimizer.supports_constraints())
    throw InputError("optimizer " + optimizer.name() + ": does not handle constraints, and problem " + problem.name() +
                     " has " + std::to_string(problem.constraint_count()) +
                     (problem.objective_count() > 1 ? std::string(" (use nsga2; see 'gaintune optimizers')")
                                                    : std::string(" (use cmaes, pso, spso2011, fa, fofa, de, random, pagmo:gaco, pagmo:ihs "
                                                                  "or nlopt:LN_COBYLA, nlopt:GN_ISRES, nlopt:AUGLAG; see 'gaintune optimizers')")));
  if (problem.objective_count() > 1 && !optimizer.supports_multiobjective())
    throw InputError("optimizer " + optimizer.name() + ": minimises one objective, and problem " + problem.name() + " has " +
                     std::to_string(problem.objective_count()) + " (use nsga2, or see 'gaintune optimizers')");
  if (problem.objective_count() == 1 && optimizer.supports_multiobjective())
    throw InputError("optimizer " + optimizer.name() + ": builds fronts of two or more objectives, and problem " + problem.name() +
                     " has one (use a single-objective optimizer; see 'gaintune optimizers')");
  if (budget.target && problem.objective_count() > 1)
    throw InputError("--target: problem " + problem.name() + " has " + std::to_string(problem.objective_count()) +
                     " objectives; a front's best f is -hypervolume, so a target on it has no meaning (leave --target out; "
                     "stop a front run by its budget)");
  optimizer.check_problem(problem);
  const std::size_t n = problem.dimension();
  const std::size_t need = optimizer.min_budget(n);
  if (budget.max_evals < need)
    throw InputError("optimizer " + optimizer.name() + ": needs a budget of at least " + std::to_string(need) +
                     " evaluations on this " + std::to_string(n) + "-dimensional problem (given " +
                     std::to_string(budget.max_evals) + ")");
  // The context keeps the best point and at most one trace entry per evaluation.
  // A multi-objective run's archive holds at most every point evaluated (x, f and bookkeeping).
  const double archive = problem.objective_count() > 1
                             ? static_cast<double>(budget.max_evals) * (8.0 * static_cast<double>(n + problem.objective_count()) + 80.0)
                             : 0.0;
  const double bytes = optimizer.memory_estimate(problem, budget.max_evals) + 16.0 * static_cast<double>(budget.max_evals) +
                       8.0 * static_cast<double>(n) + problem.memory_bytes() + archive;
  if (bytes > max_memory_bytes) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "needs about %.0f MiB on this %zu-dimensional problem (estimate, of which the problem holds %.0f MiB), "
                  "over the limit of %.0f MiB",
                  bytes / 1048576.0, n, problem.memory_bytes() / 1048576.0, max_memory_bytes / 1048576.0);
    throw InputError("optimizer " + optimizer.name() + ": " + buf +
                     " (lower the dimension, population, budget or the problem's size, or raise --max-memory)");
  }
}

RunResult minimize(const Problem& problem, Optimizer& optimizer, const Budget& budget, const RunOptions& options) {
  check_run(problem, optimizer, budget, options.max_memory_bytes);
  EvaluationContext ctx(problem, budget, options.threads);
  if (!optimizer.start().empty()) ctx.set_start(resolve_start(problem, optimizer.start(), "optimizer " + optimizer.name()));
  if (options.progress) ctx.set_progress(options.progress);
  if (options.record_evaluations) ctx.record_evaluations(problem.dimension() < 7);  // COCO writes x below 7 variables
  Rng rng(derive_seed(options.seed, options.run, Stream::optimizer));
  try {
    optimizer.run(ctx, rng);
  } catch (const BudgetExhausted&) {
    // An algorithm asked for one evaluation too many: the budget held, the run is over.
  }
  ctx.report_progress(true);
  RunResult r;
  r.algorithm = optimizer.name();
  r.optimizer_spec = optimizer.spec();
  r.options = optimizer.options();
  r.problem = problem.spec();
  r.variable_names = problem.variable_names();
  r.seed = options.seed;
  r.run = options.run;
  r.best_x = ctx.best_x();
  r.best_f = ctx.best_f();
  r.constrained = ctx.constrained();
  r.best_violation = ctx.constrained() && ctx.has_best() ? ctx.best_violation() : 0.0;
  r.evaluations = ctx.evaluations();
  r.max_evals = budget.max_evals;
  r.target = budget.target;
  r.max_seconds = budget.max_seconds;
  r.stop = ctx.stop_reason();
  if (r.stop == StopReason::none) r.stop = StopReason::converged;  // the algorithm ended by itself
  r.stop_detail = ctx.stop_detail();
  r.notes = ctx.notes();
  if (!optimizer.start().empty()) {  // whether the search beat its warm start (docs/optimizers.md)
    r.notes["start"] = optimizer.start();
    if (ctx.start_value()) {
      r.notes["start_f"] = format_exact(*ctx.start_value());
      r.notes["beat_start"] = ctx.has_best() && feasibility_better(ctx.best_f(), ctx.best_violation(), *ctx.start_value(), 0.0) ? "true" : "false";
    }
  }
  r.trace = ctx.trace();
  if (problem.objective_count() > 1) {
    r.objective_names = problem.objective_names();
    r.reference_objectives = problem.reference_objectives();
    r.archive = ctx.archive().entries();
    r.hypervolume = ctx.hypervolume();
    if (const auto truth = problem.true_front(kTrueFrontPoints); !truth.empty()) {
      const auto front = ctx.archive().feasible_objectives();
      r.igd_plus = igd_plus(front, truth);
      r.epsilon = additive_epsilon(front, truth);
    }
  }
  r.seconds = ctx.elapsed_seconds();
  r.evaluation_f = ctx.evaluation_values();
  r.evaluation_x = ctx.evaluation_points();
  return r;
}

}  // namespace gaintune
