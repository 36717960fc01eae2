#include "optimizers/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/pareto.hpp"
#include "core/parse.hpp"
#include "core/registry.hpp"
#include "optimizers/variation.hpp"

namespace gaintune {

const OptionTable<SweepOptions>& SweepOptions::table(const std::string&) {
  static const auto t = OptionTable<SweepOptions>("optimizer +sweep")
                            .integer("points", &SweepOptions::points, 2, 100000, "scalarised subproblems (weights or eps values)")
                            .choice("method", &SweepOptions::method, {"chebyshev", "epsilon"},
                                    "chebyshev (weighted, any number of objectives) or epsilon (two objectives)");
  return t;
}

SweepDriver::SweepDriver(std::unique_ptr<Optimizer> base, SweepOptions options) : base_(std::move(base)), opt_(std::move(options)) {
  SweepOptions::table("").validate(opt_);
  if (base_->supports_multiobjective())
    throw InputError("optimizer " + name() + ": " + base_->name() + " builds fronts itself (sweep a single-objective algorithm)");
  if (base_->name() == "reference")
    throw InputError("optimizer " + name() + ": reference evaluates one fixed design, the same for every subproblem, so a sweep of "
                     "it builds no front (sweep a search algorithm, e.g. cmaes+sweep; or simulate the design with 'gaintune simulate')");
}

std::map<std::string, std::string> SweepDriver::options() const {
  auto out = base_->options();
  for (const auto& [k, v] : SweepOptions::table("").to_strings(opt_)) out["sweep." + k] = v;
  return out;
}

void SweepDriver::check_problem(const Problem& problem) const {
  if (opt_.method == "epsilon" && problem.objective_count() != 2)
    throw InputError("optimizer " + name() + ": sweep.method=epsilon needs two objectives (the problem has " +
                     std::to_string(problem.objective_count()) + "; use sweep.method=chebyshev)");
  if ((opt_.method == "epsilon" || problem.constraint_count() > 0) && !base_->supports_constraints())
    throw InputError("optimizer " + name() + ": " + base_->name() + " does not handle constraints, which " +
                     (opt_.method == "epsilon" ? std::string("sweep.method=epsilon needs") : std::string("this problem has")) +
                     " (use cmaes, pso, fa, fofa, de, random, pagmo:gaco, nlopt:LN_COBYLA, ...)");
  // A's own checks on what its subproblems look like: the box, constraints, no residuals.
  class Probe final : public Problem {
   public:
    Probe(const Problem& p, std::size_t constraints) : p_(p) { declare(Capabilities{.constraints = constraints}); }
    std::string name() const override { return p_.name() + " (scalarised)"; }
    const Bounds& bounds() const override { return p_.bounds(); }
    void evaluate_point(std::span<const double>, const PointRequest& request) const override {
      if (!request.f.empty()) request.f[0] = 0.0;
    }

   private:
    const Problem& p_;
  };
  base_->check_problem(Probe(problem, (problem.constraint_count() > 0 ? 1 : 0) + (opt_.method == "epsilon" ? 1 : 0)));
}

namespace {

/// One scalarised subproblem: the run's problem seen through its context.
class Scalarised final : public Problem {
 public:
  Scalarised(EvaluationContext& ctx, std::vector<double> weights, std::vector<double> utopia, double eps)
      : ctx_(ctx), w_(std::move(weights)), eps_(eps),
        // The augmented Tchebycheff on objectives normalised from the utopia to the reference
        // point (rho = 1e-4 keeps weakly dominated points out).
        tch_{std::move(utopia), ctx.problem().reference_objectives(), 1e-4, 0.0} {
    declare(Capabilities{.variable_names = ctx_.problem().variable_names(),
                         .constraints = static_cast<std::size_t>((ctx_.constrained() ? 1 : 0) + (std::isnan(eps_) ? 0 : 1))});
  }
  std::string name() const override { return ctx_.problem().name() + " (scalarised)"; }
  const Bounds& bounds() const override { return ctx_.bounds(); }
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override {
    const Eigen::Map<const Eigen::MatrixXd> X(x.data(), static_cast<long>(x.size()), 1);
    double f = 0.0;
    unsigned char done = 0;
    ConstraintBuffer c(constraint_count());
    batch(X, std::span<double>(&f, 1), request.c.empty() ? c.span() : request.c, constraint_count(), std::span<unsigned char>(&done, 1));
    if (!done) throw BudgetExhausted();
    if (!request.f.empty()) request.f[0] = f;
  }
  /// One batch of the run's context (which evaluates in parallel); never called concurrently
  /// (the sub-run's context calls it from the run's thread).
  void evaluate_batch(const BatchRequest& request) const override {
    const std::size_t nc = constraint_count(), n = request.size();
    std::vector<double> c(request.c.empty() ? nc * n : 0), f(request.f.empty() ? n : 0);
    const std::span<double> cs = request.c.empty() ? std::span<double>(c) : request.c;
    batch(request.X, request.f.empty() ? std::span<double>(f) : request.f, cs, nc, request.done);
    if (!request.violation.empty())
      for (std::size_t i = 0; i < n; ++i) request.violation[i] = nc > 0 ? violation(cs.subspan(i * nc, nc)) : 0.0;
  }

 private:
  /// f and the constraints (nc per column, column-major) of the columns of X.
  void batch(const Eigen::Ref<const Eigen::MatrixXd>& X, std::span<double> f, std::span<double> c, std::size_t nc,
             std::span<unsigned char> done) const {
    Eigen::MatrixXd F;
    std::vector<double> v(static_cast<std::size_t>(X.cols()));
    const std::size_t evaluated = ctx_.evaluate_objectives_batch(X, F, v);
    for (long i = 0; i < X.cols(); ++i) {
      const auto k = static_cast<std::size_t>(i);
      done[k] = k < evaluated ? 1 : 0;
      std::size_t at = k * nc;
      if (ctx_.constrained()) c[at++] = v[k];  // the problem's own constraints, as their total violation
      if (std::isnan(eps_)) {
        f[k] = tch_(F.col(i), w_);
      } else {
        c[at] = eps_ > 0.0 ? F(0, i) / eps_ - 1.0 : F(0, i) - eps_;
        f[k] = F(1, i);
      }
      if (std::isnan(f[k])) f[k] = std::numeric_limits<double>::infinity();
    }
  }

  EvaluationContext& ctx_;
  std::vector<double> w_;
  double eps_;  // NaN: Chebyshev
  Tchebycheff tch_;
};

}  // namespace

void SweepDriver::run(EvaluationContext& ctx, Rng& rng) {
  const std::size_t m = ctx.objective_count();
  const std::vector<double> ref = ctx.problem().reference_objectives();
  const bool eps = opt_.method == "epsilon";
  const auto weights = eps ? std::vector<std::vector<double>>(static_cast<std::size_t>(opt_.points)) : simplex_lattice(m, static_cast<std::size_t>(opt_.points));
  const std::size_t k_total = weights.size();
  for (std::size_t k = 0; k < k_total && !ctx.should_stop(); ++k) {
    // The utopia: below every objective value seen so far (and 0), strictly below the reference.
    std::vector<double> z(m, 0.0);
    for (const auto& e : ctx.archive().entries())
      for (std::size_t i = 0; i < m; ++i) z[i] = std::min(z[i], e.f[i]);
    for (std::size_t i = 0; i < m; ++i) z[i] = std::min(z[i], ref[i] - 1.0);
    std::vector<double> w = weights[k];
    double e = std::numeric_limits<double>::quiet_NaN();
    if (eps) {
      w.assign(m, 0.0);
      if (k == 0) {
        w[0] = 1.0;  // the first subproblem minimises f_1 alone (Chebyshev with weight (1, 0))
      } else {
        double least = ref[0];
        for (const auto& a : ctx.archive().entries())
          if (a.violation == 0.0) least = std::min(least, a.f[0]);
        e = least + (ref[0] - least) * static_cast<double>(k - 1) / static_cast<double>(std::max<std::size_t>(k_total - 2, 1));
      }
    }
    const Scalarised sub(ctx, w, z, e);
    const std::size_t share = ctx.remaining() / (k_total - k);  // later subproblems inherit what earlier ones left
    if (share < base_->min_budget(ctx.dimension())) break;
    EvaluationContext sub_ctx(sub, Budget{share, std::nullopt, std::nullopt}, ctx.threads());
    Rng sub_rng(rng.next());
    try {
      base_->run(sub_ctx, sub_rng);
    } catch (const BudgetExhausted&) {
      // The subproblem's share is used up.
    }
  }
}

namespace {
const CompositeRegistrar sweep_registrar{CompositeEntry{
    "+sweep", "sweep.", "A+sweep: a front from single-objective A by a Chebyshev or epsilon-constraint sweep",
    [] {
      auto opts = SweepOptions::table("").schema();
      for (auto& s : opts) s.name = "sweep." + s.name;
      return opts;
    }(),
    [](std::unique_ptr<Optimizer> base, const std::vector<KeyValue>& kvs) -> std::unique_ptr<Optimizer> {
      SweepOptions o;
      for (const auto& kv : kvs) SweepOptions::table("").set(o, kv.key, kv.value);
      return std::make_unique<SweepDriver>(std::move(base), o);
    }}};
}  // namespace

}  // namespace gaintune
