#pragma once
// NLopt's derivative-free algorithms by name ("nlopt:GN_CRS2_LM", "nlopt:LN_BOBYQA", ...).
// NLopt drives its own loop; every evaluation goes through our context (budget and trace are
// ours). Global algorithms ignore tolerances, so the budget is set with maxeval; nlopt::srand is
// called with the run's seed immediately before each run, in the thread that runs it (Debian's
// NLopt keeps its generator per thread).
#include <string>

#include "core/optimizer.hpp"
#include "core/options.hpp"

namespace gaintune {

struct NloptOptions {
  std::string local = "LN_BOBYQA";  // local optimizer of G_MLSL / G_MLSL_LDS / AUGLAG
  int population = 0;               // 0 = NLopt's default (CRS2, ISRES, ESCH, MLSL)
  double xtol_rel = 0.0;            // local algorithms: relative x tolerance (0 = off)
  double ftol_rel = 0.0;            // local algorithms: relative f tolerance (0 = off)
  double local_xtol_rel = 1e-6;     // tolerance of MLSL's local searches
  std::string x0 = "centre";        // local algorithms' start: centre | random
  static const OptionTable<NloptOptions>& table(const std::string& name);
};

class NloptOptimizer final : public Optimizer {
 public:
  /// algorithm: an NLopt name without the NLOPT_ prefix, e.g. "LN_BOBYQA".
  NloptOptimizer(std::string algorithm, NloptOptions options);
  std::string name() const override { return "nlopt:" + algorithm_; }
  std::map<std::string, std::string> options() const override { return NloptOptions::table(name()).to_strings(opt_); }
  void run(EvaluationContext& ctx, Rng& rng) override;
  std::size_t min_budget(std::size_t dimension) const override;
  void check_problem(const Problem& problem) const override;
  /// LN_COBYLA, GN_ISRES, AUGLAG (local: an LN_ algorithm), GN_ORIG_DIRECT(_L) receive the
  /// problem's constraints natively (add_inequality_mconstraint, tolerance = the problem's).
  bool supports_constraints() const override;
  /// The local algorithms (LN_*, LD_*) start at a warm start; the global ones sample the box.
  bool supports_start() const override { return algorithm_.starts_with("LN_") || algorithm_.starts_with("LD_"); }
  double memory_estimate(const Problem& problem, std::size_t budget) const override;

 private:
  std::string algorithm_;
  NloptOptions opt_;
};

}  // namespace gaintune
