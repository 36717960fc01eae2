#pragma once
// A+sweep: any single-objective algorithm A as a front builder (docs/multiobjective.md). The
// budget is split over `points` scalarised subproblems, each minimised by a fresh A (its own
// stream from the run's generator) on a view of the problem whose evaluations go through the
// run's context — counted, archived, in parallel batches — so the front is the archive of
// every point A evaluated in any subproblem.
//   chebyshev (any number of objectives): minimise max_i w_i (f_i - z_i) / (r_i - z_i)
//     + 1e-4 sum_i (f_i - z_i) / (r_i - z_i) (augmented, so weakly dominated points lose), for
//     weights w from the simplex lattice; r is the problem's reference point, z the utopia
//     min(0, the least f_i in the archive when the subproblem starts);
//   epsilon (two objectives, the engineer's "least of the second subject to the first <= eps"):
//     first minimise f_1, then minimise f_2 subject to f_1 <= eps_k (normalised
//     f_1 / eps_k - 1 <= 0), eps_k evenly spaced from the least f_1 found to r_1.
// A must handle constraints for epsilon, and for problems with constraints of their own (whose
// total violation becomes one constraint of every subproblem).
#include <memory>
#include <string>

#include "core/optimizer.hpp"
#include "core/options.hpp"

namespace gaintune {

struct SweepOptions {
  int points = 10;
  std::string method = "chebyshev";
  static const OptionTable<SweepOptions>& table(const std::string& name);
};

class SweepDriver final : public Optimizer {
 public:
  SweepDriver(std::unique_ptr<Optimizer> base, SweepOptions options);
  std::string name() const override { return base_->name() + "+sweep"; }
  std::map<std::string, std::string> options() const override;
  void run(EvaluationContext& ctx, Rng& rng) override;
  bool supports_multiobjective() const override { return true; }
  bool supports_constraints() const override { return base_->supports_constraints(); }
  std::size_t min_budget(std::size_t dimension) const override {
    return static_cast<std::size_t>(opt_.points) * base_->min_budget(dimension);
  }
  void check_problem(const Problem& problem) const override;
  double memory_estimate(const Problem& problem, std::size_t budget) const override { return base_->memory_estimate(problem, budget); }

 private:
  std::unique_ptr<Optimizer> base_;
  SweepOptions opt_;
};

}  // namespace gaintune
