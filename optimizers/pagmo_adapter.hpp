#pragma once
// pagmo2's algorithms behind the optimizer interface, as `pagmo:NAME` (docs/multiobjective.md,
// docs/optimizers.md): the anchor's own implementations beside ours in the same suites. pagmo
// evolves a population whose fitness calls go through the evaluation context (counted,
// budgeted, archived; generational batches in parallel through pagmo's member_bfe where the
// algorithm supports a batch evaluator). Seeds come from the run's generator, so a run is
// reproducible and independent of the thread count. pagmo runs whole generations: the
// generations that fit in the budget are run (gen = (budget - population) / evaluations per
// generation) and the rest of the budget is left unused.
//   multi-objective: nsga2, moead;   single-objective: de, de1220, sade, pso, cmaes, xnes, gwo,
//   bee_colony, sea, sga, gaco, ihs. Constraints: gaco and ihs only, which see one inequality,
//   the context's total violation v <= 0 (pagmo compares feasible points by f, infeasible ones by
//   v: the feasibility rules); the others refuse a constrained problem.
#include <functional>
#include <string>

#include <pagmo/algorithm.hpp>

#include "core/optimizer.hpp"
#include "core/options.hpp"

namespace gaintune {

struct PagmoOptions {
  int population = 100;
  // nsga2 (pagmo's defaults)
  double cr = 0.95, eta_c = 10.0, m = 0.01, eta_m = 50.0;
  // moead (pagmo's defaults; "low_discrepancy" is pagmo's "low discrepancy")
  std::string weights = "grid", decomposition = "tchebycheff";
  int neighbours = 20;
  double CR = 1.0, F = 0.5, realb = 0.9;
  int limit = 2;
  bool preserve_diversity = true;
  static const OptionTable<PagmoOptions>& table(const std::string& name);
  static PagmoOptions defaults(const std::string& name);
};

class PagmoAlgorithm final : public Optimizer {
 public:
  PagmoAlgorithm(PagmoOptions options, std::string name);
  std::string name() const override { return name_; }
  std::map<std::string, std::string> options() const override { return PagmoOptions::table(name_).to_strings(opt_); }
  void run(EvaluationContext& ctx, Rng& rng) override;
  /// pagmo's own checks of the settings against a population of the problem's shape.
  void check_problem(const Problem& problem) const override;
  bool supports_multiobjective() const override { return multiobjective_; }
  bool supports_start() const override { return true; }
  bool supports_constraints() const override { return constrained_; }
  std::size_t min_budget(std::size_t) const override { return 2 * static_cast<std::size_t>(opt_.population); }
  double memory_estimate(const Problem& problem, std::size_t) const override {
    return 8.0 * 4.0 * static_cast<double>(opt_.population) * static_cast<double>(problem.dimension() + problem.objective_count());
  }

 private:
  /// The pagmo algorithm for `gen` generations, its seeds drawn from `seed`.
  pagmo::algorithm algorithm(unsigned gen, const std::function<unsigned()>& seed) const;
  PagmoOptions opt_;
  std::string name_;
  bool multiobjective_;
  bool constrained_;
};

}  // namespace gaintune
