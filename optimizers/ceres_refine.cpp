#include "optimizers/ceres_refine.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <glog/logging.h>

#include "core/build_info.hpp"
#include "core/registry.hpp"

namespace gaintune {
namespace {

bool all_finite(const std::vector<double>& r) {
  return std::all_of(r.begin(), r.end(), [](double v) { return std::isfinite(v); });
}

/// The residual block r(u), x = lb + u (ub - lb), u in [0, 1]^n, differentiated by central
/// differences with step h = relative_step in the normalised box (one-sided at a bound).
/// Ceres 2.1 evaluates the Jacobian of an accepted point twice and the residual at a point it
/// has just evaluated again; with numeric differentiation each of those would be n or 2n extra
/// simulations, so the last residual and the last Jacobian are cached by the exact point.
/// Every real evaluation goes through the context (counted against the budget).
class CachedCentralDiff final : public ceres::CostFunction {
 public:
  CachedCentralDiff(EvaluationContext& ctx, std::size_t residuals, double step, std::size_t reserve)
      : ctx_(ctx), b_(ctx.bounds()), n_(b_.size()), m_(residuals), step_(step), reserve_(reserve) {
    mutable_parameter_block_sizes()->push_back(static_cast<int>(n_));
    set_num_residuals(static_cast<int>(m_));
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const std::vector<double> u(parameters[0], parameters[0] + n_);
    if (u != r_point_) {
      if (!eval(u, r_cache_)) return false;
      r_point_ = u;
    }
    std::copy(r_cache_.begin(), r_cache_.end(), residuals);
    if (!jacobians || !jacobians[0]) return true;
    if (u != j_point_) {
      // The 2n points of the central differences, evaluated as one parallel batch.
      if (ctx_.remaining() < 2 * n_ + reserve_ || ctx_.time_is_up()) return false;
      std::vector<std::vector<double>> xs;
      std::vector<double> lo(n_), hi(n_);
      for (std::size_t j = 0; j < n_; ++j) {
        hi[j] = std::min(1.0, u[j] + step_), lo[j] = std::max(0.0, u[j] - step_);
        for (const double v : {hi[j], lo[j]}) {
          std::vector<double> up = u;
          up[j] = v;
          xs.push_back(to_x(b_, up));
        }
      }
      std::vector<std::vector<double>> rs(xs.size(), std::vector<double>(m_));
      ctx_.evaluate_residuals_batch(xs, rs);
      j_cache_.assign(m_ * n_, 0.0);
      for (std::size_t j = 0; j < n_; ++j) {
        const auto& rp = rs[2 * j];
        const auto& rm = rs[2 * j + 1];
        if (!all_finite(rp) || !all_finite(rm)) return false;
        const double width = hi[j] - lo[j];
        for (std::size_t i = 0; i < m_; ++i) j_cache_[i * n_ + j] = width > 0.0 ? (rp[i] - rm[i]) / width : 0.0;
      }
      j_point_ = u;
    }
    std::copy(j_cache_.begin(), j_cache_.end(), jacobians[0]);
    return true;
  }

  static std::vector<double> to_x(const Bounds& b, const std::vector<double>& u) {
    std::vector<double> x(u.size());
    for (std::size_t i = 0; i < u.size(); ++i)
      x[i] = std::clamp(b.lower[i] + u[i] * (b.upper[i] - b.lower[i]), b.lower[i], b.upper[i]);
    return x;
  }

 private:
  bool eval(const std::vector<double>& u, std::vector<double>& r) const {
    // Ceres treats the step as failed (an exception must not cross Ceres's solver).
    if (ctx_.remaining() <= reserve_ || ctx_.time_is_up()) return false;
    r.resize(m_);
    ctx_.evaluate_residuals(to_x(b_, u), r);
    return all_finite(r);
  }

  EvaluationContext& ctx_;
  const Bounds& b_;
  std::size_t n_, m_;
  double step_;
  std::size_t reserve_;
  mutable std::vector<double> r_point_, r_cache_, j_point_, j_cache_;
};

/// Stops Ceres before the next iteration could need more evaluations than are left.
class BudgetCallback final : public ceres::IterationCallback {
 public:
  BudgetCallback(const EvaluationContext& ctx, std::size_t per_iteration) : ctx_(ctx), per_iteration_(per_iteration) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return ctx_.remaining() < per_iteration_ || ctx_.should_stop() ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                                                                   : ceres::SOLVER_CONTINUE;
  }

 private:
  const EvaluationContext& ctx_;
  std::size_t per_iteration_;
};

}  // namespace

const OptionTable<CeresOptions>& CeresOptions::table(const std::string&) {
  using O = CeresOptions;
  static const auto t = OptionTable<O>("optimizer ceres")
                            .integer("max_iterations", &O::max_iterations, 1, 1000000, "Levenberg-Marquardt iterations at most")
                            .real("relative_step", &O::relative_step, 1e-12, 0.1, "numeric-diff relative step (normalised box)")
                            .real("function_tolerance", &O::function_tolerance, 0.0, 1.0, "Ceres function_tolerance")
                            .real("gradient_tolerance", &O::gradient_tolerance, 0.0, 1.0, "Ceres gradient_tolerance")
                            .real("parameter_tolerance", &O::parameter_tolerance, 0.0, 1.0, "Ceres parameter_tolerance")
                            .choice("x0", &O::x0, {"centre", "random"}, "start when nothing was evaluated yet");
  return t;
}

const OptionTable<CompositeOptions>& CompositeOptions::table(const std::string&) {
  static const auto t = OptionTable<CompositeOptions>("optimizer +ceres")
                            .real("share", &CompositeOptions::share, 0.0, 1.0, "budget share of the first algorithm");
  return t;
}

CeresRefiner::CeresRefiner(CeresOptions options, std::string name) : opt_(std::move(options)), name_(std::move(name)) {
  CeresOptions::table(name_).validate(opt_);
}

void CeresRefiner::run(EvaluationContext& ctx, Rng& rng) {
  std::vector<double> x0 = ctx.best_x();
  if (x0.empty()) {
    const auto& b = ctx.bounds();
    for (std::size_t i = 0; i < b.size(); ++i)
      x0.push_back(opt_.x0 == "random" ? rng.uniform(b.lower[i], b.upper[i]) : 0.5 * (b.lower[i] + b.upper[i]));
  }
  refine(ctx, x0);
}

void CeresRefiner::check_problem(const Problem& problem) const {
  if (problem.residual_count() == 0)
    throw InputError("optimizer ceres: problem " + quote_text(problem.name()) +
                     " offers no residual vector (least-squares refinement needs one)");
}

// One iteration: the residual at x0 (1), a Jacobian by central differences (2n), a trial point
// (1) and the final true evaluation of the refined point (1).
std::size_t CeresRefiner::min_budget(std::size_t dimension) const { return 2 * dimension + 3; }

double CeresRefiner::memory_estimate(const Problem& problem, std::size_t) const {
  // The residual vector and the m x n Jacobian, cached by us and copied by Ceres into its
  // dense QR workspace: about 4 (m n + m) doubles.
  const double m = static_cast<double>(problem.residual_count()), n = static_cast<double>(problem.dimension());
  return 8.0 * 4.0 * (m * n + m);
}

void CeresRefiner::refine(EvaluationContext& ctx, std::vector<double> x0) {
  const Problem& problem = ctx.problem();
  check_problem(problem);
  const std::size_t m = problem.residual_count();
  const auto& b = ctx.bounds();
  const std::size_t n = b.size();
  const std::size_t reserve = 1;                          // the final true evaluation
  const std::size_t per_iteration = 2 * n + 1 + reserve;  // a trial point plus a Jacobian (2n)
  if (ctx.remaining() < per_iteration + 1) {
    // Too little left for a Jacobian (A of A+ceres used most of it): the start point's true
    // cost, unless it is already known (then it is the context's best).
    ctx.note("ceres_termination", "skipped: budget too small for one Jacobian");
    if (!ctx.has_best() && ctx.remaining() > 0) ctx.evaluate(x0);
    return;
  }
  std::vector<double> u(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = b.upper[i] - b.lower[i];
    u[i] = r > 0.0 ? std::clamp((x0[i] - b.lower[i]) / r, 0.0, 1.0) : 0.0;
  }
  // Ceres logs through glog; its messages (e.g. a failed step at the end of the budget) are ours
  // to report, not stderr's.
  static const bool quiet = [] {
    FLAGS_minloglevel = google::GLOG_FATAL;
    return true;
  }();
  (void)quiet;
  auto* cost = new CachedCentralDiff(ctx, m, opt_.relative_step, reserve);
  ceres::Problem lsq;
  lsq.AddResidualBlock(cost, nullptr, u.data());
  for (std::size_t i = 0; i < n; ++i) {
    lsq.SetParameterLowerBound(u.data(), static_cast<int>(i), 0.0);
    lsq.SetParameterUpperBound(u.data(), static_cast<int>(i), 1.0);
  }
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = opt_.max_iterations;
  options.function_tolerance = opt_.function_tolerance;
  options.gradient_tolerance = opt_.gradient_tolerance;
  options.parameter_tolerance = opt_.parameter_tolerance;
  options.num_threads = 1;  // our parallelism is the batch evaluator; residuals run serially
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  BudgetCallback callback(ctx, per_iteration);
  options.callbacks.push_back(&callback);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &lsq, &summary);
  ctx.note("ceres_termination", ceres::TerminationTypeToString(summary.termination_type));
  ctx.note("ceres_iterations", std::to_string(summary.iterations.size()));
  if (ctx.remaining() > 0 && !ctx.time_is_up()) ctx.evaluate(CachedCentralDiff::to_x(b, u));  // the true cost of the refined point
}

CeresComposite::CeresComposite(std::unique_ptr<Optimizer> base, CompositeOptions composite, CeresOptions refine)
    : base_(std::move(base)), composite_(composite), refiner_(std::move(refine), "ceres") {
  CompositeOptions::table("").validate(composite_);
}

std::map<std::string, std::string> CeresComposite::options() const {
  auto out = base_->options();
  for (const auto& [k, v] : refiner_.options()) out["ceres." + k] = v;
  out["share"] = format_exact(composite_.share);
  return out;
}

std::size_t CeresComposite::first_stage(std::size_t budget, std::size_t dimension) const {
  // A gets its share, but never less than it needs to evaluate anything (when share > 0).
  const auto share = static_cast<std::size_t>(std::floor(composite_.share * static_cast<double>(budget)));
  const std::size_t floor = composite_.share > 0.0 ? base_->min_budget(dimension) : 0;
  return std::min(budget, std::max(share, floor));
}

std::size_t CeresComposite::min_budget(std::size_t dimension) const {
  return composite_.share > 0.0 ? base_->min_budget(dimension) : refiner_.min_budget(dimension);
}

void CeresComposite::check_problem(const Problem& problem) const {
  base_->check_problem(problem);
  refiner_.check_problem(problem);  // before A runs, not after
}

double CeresComposite::memory_estimate(const Problem& problem, std::size_t budget) const {
  return std::max(base_->memory_estimate(problem, budget), refiner_.memory_estimate(problem, budget));
}

void CeresComposite::run(EvaluationContext& ctx, Rng& rng) {
  ctx.set_limit(first_stage(ctx.budget().max_evals, ctx.dimension()));
  try {
    base_->run(ctx, rng);
  } catch (const BudgetExhausted&) {
  }
  ctx.clear_limit();
  const std::string base_stop = ctx.stop_detail();
  ctx.reset_converged();
  if (!base_stop.empty()) ctx.note("base_stop", base_stop);
  if (ctx.should_stop()) return;
  if (ctx.has_best()) refiner_.refine(ctx, ctx.best_x());
  else refiner_.run(ctx, rng);
}

namespace {

const ComponentRegistrar ceres_component{"ceres", CERES_VERSION_STRING};
const OptimizerRegistrar ceres_registrar{
    make_entry<CeresRefiner, CeresOptions>("ceres", "Ceres Levenberg-Marquardt on the residual vector (local)")};

const CompositeRegistrar composite_registrar{CompositeEntry{
    "+ceres", "ceres.", "A+ceres: A on a share of the budget, then Ceres refinement of its best point",
    [] {
      auto opts = CompositeOptions::table("").schema();
      for (auto s : CeresOptions::table("").schema()) {
        s.name = "ceres." + s.name;
        opts.push_back(s);
      }
      return opts;
    }(),
    [](std::unique_ptr<Optimizer> base, const std::vector<KeyValue>& kvs) -> std::unique_ptr<Optimizer> {
      CompositeOptions c;
      CeresOptions r;
      for (const auto& kv : kvs) {
        if (CompositeOptions::table("").has(kv.key)) CompositeOptions::table("").set(c, kv.key, kv.value);
        else CeresOptions::table("").set(r, kv.key, kv.value);
      }
      return std::make_unique<CeresComposite>(std::move(base), c, r);
    }}};

}  // namespace
}  // namespace gaintune
