#pragma once
// Local least-squares refinement with Ceres on the problem's residual vector (numeric central
// differences, box bounds, Levenberg-Marquardt), and the composite "A+ceres" that runs A on a
// share of the budget and refines A's best point with the rest. Every residual evaluation is a
// full evaluation charged to the budget (for PVTOL: a simulation); a Jacobian costs 2n (its
// centre is the trial point just evaluated), and an iteration callback stops Ceres before the
// next iteration could exceed the budget.
// The reported value is always the true cost of an evaluated point, never the surrogate.
#include <memory>
#include <string>

#include "core/optimizer.hpp"
#include "core/options.hpp"

namespace gaintune {

struct CeresOptions {
  int max_iterations = 100;
  double relative_step = 1e-4;   // numeric-diff step, relative, in the normalised box [0, 1]^n
  double function_tolerance = 1e-10;
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-10;
  std::string x0 = "centre";     // start when run alone and nothing was evaluated: centre | random
  static const OptionTable<CeresOptions>& table(const std::string& name);
};

class CeresRefiner final : public Optimizer {
 public:
  explicit CeresRefiner(CeresOptions options = {}, std::string name = "ceres");
  std::string name() const override { return name_; }
  std::map<std::string, std::string> options() const override { return CeresOptions::table(name_).to_strings(opt_); }
  /// Refines from the context's best point (or from x0 if nothing was evaluated yet).
  void run(EvaluationContext& ctx, Rng& rng) override;
  /// Refines from `x0`; ends with one true evaluation of the refined point.
  void refine(EvaluationContext& ctx, std::vector<double> x0);
  std::size_t min_budget(std::size_t dimension) const override;
  void check_problem(const Problem& problem) const override;
  double memory_estimate(const Problem& problem, std::size_t budget) const override;

 private:
  CeresOptions opt_;
  std::string name_;
};

struct CompositeOptions {
  double share = 0.8;  // fraction of the budget for the first algorithm
  static const OptionTable<CompositeOptions>& table(const std::string& name);
};

class CeresComposite final : public Optimizer {
 public:
  CeresComposite(std::unique_ptr<Optimizer> base, CompositeOptions composite, CeresOptions refine);
  std::string name() const override { return base_->name() + "+ceres"; }
  bool supports_start() const override { return base_->supports_start(); }  // the first stage starts there
  std::map<std::string, std::string> options() const override;
  void run(EvaluationContext& ctx, Rng& rng) override;
  std::size_t min_budget(std::size_t dimension) const override;
  void check_problem(const Problem& problem) const override;
  double memory_estimate(const Problem& problem, std::size_t budget) const override;
  /// Evaluations of A's stage for a budget.
  std::size_t first_stage(std::size_t budget, std::size_t dimension) const;

 private:
  std::unique_ptr<Optimizer> base_;
  CompositeOptions composite_;
  CeresRefiner refiner_;
};

}  // namespace gaintune
