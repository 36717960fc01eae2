#include "core/optimizer.hpp"

#include <cstdio>
#include <vector>

namespace gaintune {

void AskTellOptimizer::run(EvaluationContext& ctx, Rng& rng) {
  // The evaluations this run may use: the budget, or a stage's limit inside a composite.
  initialize(ctx.bounds(), ctx.evaluations() + ctx.remaining(), rng);
  std::vector<double> f;
  while (!ctx.should_stop() && !converged()) {
    const Eigen::MatrixXd X = ask();
    f.assign(static_cast<std::size_t>(X.cols()), 0.0);
    const std::size_t done = ctx.evaluate_batch(X, f);
    if (done < static_cast<std::size_t>(X.cols())) break;
    tell(X, f);
  }
  if (converged()) ctx.mark_converged();
}

std::string RunResult::brief() const {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s on %s: best f = %.10g after %zu of %zu evaluations (stop: %s)", algorithm.c_str(),
                problem.c_str(), best_f, evaluations, max_evals, to_string(stop).c_str());
  return buf;
}

RunResult minimize(const Problem& problem, Optimizer& optimizer, const Budget& budget, const RunOptions& options) {
  EvaluationContext ctx(problem, budget, options.threads);
  if (options.progress) ctx.set_progress(options.progress);
  Rng rng(derive_seed(options.seed, options.run, Stream::optimizer));
  try {
    optimizer.run(ctx, rng);
  } catch (const BudgetExhausted&) {
    // An algorithm asked for one evaluation too many: the budget held, the run is over.
  }
  ctx.report_progress(true);
  RunResult r;
  r.algorithm = optimizer.name();
  r.options = optimizer.options();
  r.problem = problem.name();
  r.variable_names = problem.variable_names();
  r.seed = options.seed;
  r.run = options.run;
  r.best_x = ctx.best_x();
  r.best_f = ctx.best_f();
  r.evaluations = ctx.evaluations();
  r.max_evals = budget.max_evals;
  r.stop = ctx.stop_reason();
  if (r.stop == StopReason::none) r.stop = StopReason::converged;  // the algorithm ended by itself
  r.notes = ctx.notes();
  r.trace = ctx.trace();
  r.seconds = ctx.elapsed_seconds();
  return r;
}

}  // namespace gaintune
