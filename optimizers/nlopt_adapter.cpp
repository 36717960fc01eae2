#include "optimizers/nlopt_adapter.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <exception>

#include "core/build_info.hpp"
#include "core/registry.hpp"

namespace gaintune {
namespace {

/// NLopt's C++ wrapper turns an exception thrown by the objective into its own ("nlopt invalid
/// argument" for an InputError, "nlopt failure" for the rest) and loses the message. So the
/// objective never throws: it keeps the exception, forces NLopt to stop, and run() rethrows it.
struct Objective {
  EvaluationContext* ctx;
  nlopt::opt* opt;
  std::exception_ptr error;
  bool budget_exhausted = false;
  bool non_finite = false;  // the algorithm proposed a NaN coordinate (numerical breakdown)
  std::vector<double> x;    // the point evaluated: NLopt's, projected onto the box
  // Constraints: NLopt asks for f and then for c at the same point; the constraint values of
  // the last evaluation are kept so that the point is simulated once and counted once.
  std::vector<double> raw_x;  // NLopt's last point, unprojected
  std::vector<double> c;      // its constraint values
};

/// Evaluates NLopt's point x through the context (projected onto the box), keeping c.
double evaluate_point(Objective* d, unsigned n, const double* x) {
  if (d->ctx->should_stop()) throw BudgetExhausted();
  const auto& b = d->ctx->bounds();
  d->x.assign(x, x + n);
  for (unsigned i = 0; i < n; ++i) d->x[i] = std::clamp(d->x[i], b.lower[i], b.upper[i]);
  d->c.assign(d->ctx->problem().constraint_count(), 0.0);
  double v = 0.0;
  const double f = d->ctx->evaluate(d->x, d->c, v);
  d->raw_x.assign(x, x + n);
  return f;
}

/// Runs `body` for NLopt's point x unless x holds a NaN (COBYLA breaks down this way once its
/// simplex has collapsed, e.g. at an exact optimum: the run ends there, like NLopt's own
/// ROUNDOFF_LIMITED). NLopt's C++ wrapper would swallow an exception's message, so none
/// escapes: the budget's end and any error force NLopt to stop and are kept for run().
/// Returns false when NLopt must stop.
template <class Body>
bool guarded(Objective* d, unsigned n, const double* x, Body&& body) {
  try {
    if (std::any_of(x, x + n, [](double v) { return std::isnan(v); })) {
      d->non_finite = true;
    } else {
      body();
      return true;
    }
  } catch (const BudgetExhausted&) {
    d->budget_exhausted = true;
  } catch (...) {
    d->error = std::current_exception();
  }
  d->opt->force_stop();
  return false;
}

/// NLopt's vector-valued inequality constraint c(x) <= 0 (mconstraint).
void constraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* d = static_cast<Objective*>(data);
  if (grad) std::fill(grad, grad + static_cast<std::size_t>(m) * n, 0.0);
  const bool ok = guarded(d, n, x, [&] {
    if (d->raw_x.size() != n || !std::equal(x, x + n, d->raw_x.begin())) evaluate_point(d, n, x);  // not the last point
    std::copy(d->c.begin(), d->c.end(), result);
  });
  if (!ok) std::fill(result, result + m, HUGE_VAL);
}

double objective(unsigned n, const double* x, double* grad, void* data) {
  auto* d = static_cast<Objective*>(data);
  if (grad) std::fill(grad, grad + n, 0.0);  // derivative-free algorithms only; never asked
  // COBYLA treats the bounds as constraints and can step slightly outside them: the context
  // never evaluates outside the box, so the projection onto it is evaluated (evaluate_point).
  double f = HUGE_VAL;
  guarded(d, n, x, [&] { f = evaluate_point(d, n, x); });
  return f;
}

bool needs_local(const std::string& name) { return name.find("MLSL") != std::string::npos || name == "AUGLAG"; }

/// The derivative-free NLopt algorithms that take nonlinear inequality constraints.
bool takes_constraints(const std::string& name) {
  return name == "LN_COBYLA" || name == "GN_ISRES" || name == "AUGLAG" || name == "GN_ORIG_DIRECT" ||
         name == "GN_ORIG_DIRECT_L";
}

/// A throwaway quadratic for probing which algorithms this NLopt build runs.
double probe_objective(unsigned n, const double* x, double*, void*) {
  double s = 0.0;
  for (unsigned i = 0; i < n; ++i) s += (x[i] - 0.3) * (x[i] - 0.3);
  return s;
}

/// True if `algorithm` runs in this NLopt build. Debian's NLopt lists GN_AGS but is built
/// without it: every call returns NLOPT_INVALID_ARGS. Probed once, on 2 variables.
bool runs_here(nlopt_algorithm algorithm) {
  nlopt_opt o = nlopt_create(algorithm, 2);
  if (!o) return false;
  const double lb[2] = {-1.0, -1.0}, ub[2] = {1.0, 1.0};
  nlopt_set_lower_bounds(o, lb);
  nlopt_set_upper_bounds(o, ub);
  nlopt_set_min_objective(o, probe_objective, nullptr);
  nlopt_set_maxeval(o, 40);
  nlopt_opt local = nullptr;
  if (needs_local(nlopt_algorithm_to_string(algorithm))) {
    local = nlopt_create(NLOPT_LN_BOBYQA, 2);
    nlopt_set_xtol_rel(local, 1e-3);
    nlopt_set_local_optimizer(o, local);
  }
  double x[2] = {0.0, 0.0}, f = 0.0;
  const nlopt_result r = nlopt_optimize(o, x, &f);
  if (local) nlopt_destroy(local);
  nlopt_destroy(o);
  return r != NLOPT_INVALID_ARGS && r != NLOPT_FAILURE;
}

bool is_derivative_free(const std::string& name) {
  return name.starts_with("GN_") || name.starts_with("LN_") || name == "G_MLSL" || name == "G_MLSL_LDS";
}


}  // namespace

const OptionTable<NloptOptions>& NloptOptions::table(const std::string&) {
  using O = NloptOptions;
  static const auto t = OptionTable<O>("optimizer nlopt")
                            .text("local", &O::local, "local optimizer of G_MLSL(_LDS), an LN_ name")
                            .integer("population", &O::population, 0, 1000000, "population (0 = NLopt's default)")
                            .real("xtol_rel", &O::xtol_rel, 0.0, 1.0, "relative x tolerance (0 = off)")
                            .real("ftol_rel", &O::ftol_rel, 0.0, 1.0, "relative f tolerance (0 = off)")
                            .real("local_xtol_rel", &O::local_xtol_rel, 0.0, 1.0, "tolerance of MLSL's local searches")
                            .choice("x0", &O::x0, {"centre", "random"}, "start point of local algorithms");
  return t;
}

NloptOptimizer::NloptOptimizer(std::string algorithm, NloptOptions options)
    : algorithm_(std::move(algorithm)), opt_(std::move(options)) {
  NloptOptions::table(name()).validate(opt_);
  if (nlopt_algorithm_from_string(algorithm_.c_str()) < 0 || !(is_derivative_free(algorithm_) || algorithm_ == "AUGLAG"))
    throw InputError("optimizer nlopt: unknown or gradient-based algorithm " + quote_text(algorithm_));
  if (needs_local(algorithm_) &&
      (nlopt_algorithm_from_string(opt_.local.c_str()) < 0 || !opt_.local.starts_with("LN_")))
    throw InputError("optimizer " + name() + ": option 'local': '" + opt_.local + "' is not an NLopt LN_ algorithm");
}

void NloptOptimizer::run(EvaluationContext& ctx, Rng& rng) {
  const auto n = static_cast<unsigned>(ctx.dimension());
  nlopt::opt opt(algorithm_.c_str(), n);
  const auto& b = ctx.bounds();
  opt.set_lower_bounds(b.lower);
  opt.set_upper_bounds(b.upper);
  Objective data{&ctx, &opt, nullptr, false, false, {}, {}, {}};
  opt.set_min_objective(objective, &data);
  if (const std::size_t m = ctx.problem().constraint_count(); m > 0)
    opt.add_inequality_mconstraint(constraints, &data, std::vector<double>(m, ctx.problem().constraint_tolerance()));
  opt.set_maxeval(static_cast<int>(std::min<std::size_t>(ctx.remaining(), 2000000000)));
  if (ctx.budget().target) opt.set_stopval(*ctx.budget().target);
  if (opt_.xtol_rel > 0) opt.set_xtol_rel(opt_.xtol_rel);
  if (opt_.ftol_rel > 0) opt.set_ftol_rel(opt_.ftol_rel);
  if (opt_.population > 0) opt.set_population(static_cast<unsigned>(opt_.population));
  if (needs_local(algorithm_)) {
    nlopt::opt local(opt_.local.c_str(), n);
    local.set_xtol_rel(opt_.local_xtol_rel);
    opt.set_local_optimizer(local);
  }
  std::vector<double> x(n);
  for (unsigned i = 0; i < n; ++i)
    x[i] = opt_.x0 == "random" ? rng.uniform(b.lower[i], b.upper[i]) : 0.5 * (b.lower[i] + b.upper[i]);
  if (!ctx.start().empty()) x = ctx.start();  // a warm start (docs/optimizers.md): the local method's x0
  const std::uint64_t seed = rng.next();
  nlopt::srand(static_cast<unsigned long>(seed));  // in this thread, right before the run
  double f = 0.0;
  nlopt_result result = NLOPT_FAILURE;
  std::string message;
  try {
    result = static_cast<nlopt_result>(opt.optimize(x, f));
  } catch (const nlopt::forced_stop&) {
    result = NLOPT_FORCED_STOP;
  } catch (const nlopt::roundoff_limited&) {
    result = NLOPT_ROUNDOFF_LIMITED;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {  // NLopt's own failure (invalid arguments, generic failure)
    result = static_cast<nlopt_result>(opt.last_optimize_result());
    message = e.what();
  }
  if (data.error) std::rethrow_exception(data.error);  // the objective's exception, message intact
  const std::string code = nlopt_result_to_string(result);
  ctx.note("nlopt_result", code);
  ctx.note("nlopt_seed", std::to_string(seed % (1ull << 63)));
  if (data.non_finite) {
    ctx.mark_converged("nlopt ROUNDOFF_LIMITED (" + algorithm_ + " proposed a non-finite point)");
    return;
  }
  if (data.budget_exhausted || result == NLOPT_MAXEVAL_REACHED || result == NLOPT_STOPVAL_REACHED ||
      result == NLOPT_MAXTIME_REACHED)
    return;  // the context's own stop reason (budget, target, time) says why
  if (result < 0 && result != NLOPT_FORCED_STOP && result != NLOPT_ROUNDOFF_LIMITED)
    ctx.mark_failed("nlopt " + code + (message.empty() ? "" : ": " + message));
  else
    ctx.mark_converged("nlopt " + code);
}

std::size_t NloptOptimizer::min_budget(std::size_t) const { return 1; }

bool NloptOptimizer::supports_constraints() const { return takes_constraints(algorithm_); }

void NloptOptimizer::check_problem(const Problem& problem) const {
  // NEWUOA's quadratic model needs two variables (NLopt: "dimension 1 must be >= 2").
  if (algorithm_.starts_with("LN_NEWUOA") && problem.dimension() < 2)
    throw InputError("optimizer " + name() + ": needs a problem of dimension >= 2 (this one has 1)");
}

double NloptOptimizer::memory_estimate(const Problem& problem, std::size_t budget) const {
  // A rough upper estimate from the algorithms' workspaces: the quadratic-model methods
  // (BOBYQA, NEWUOA, COBYLA with its bound constraints) keep O(n^2) matrices, about 8 n^2
  // doubles; DIRECT and MLSL keep every evaluated point (rectangles: about 2n + 16 doubles
  // each); the population methods a population of up to 20 (n + 1) points.
  const double n = static_cast<double>(problem.dimension()), b = static_cast<double>(budget);
  const bool population = algorithm_.find("CRS") != std::string::npos || algorithm_.find("ISRES") != std::string::npos ||
                          algorithm_.find("ESCH") != std::string::npos || algorithm_.find("MLSL") != std::string::npos;
  const double pop = !population ? 0.0 : opt_.population > 0 ? opt_.population : 20.0 * (n + 1.0);
  return 8.0 * (8.0 * n * n + b * (2.0 * n + 16.0) + 4.0 * pop * n);
}

namespace {

// One registry entry per derivative-free NLopt algorithm of the installed library.
struct NloptRegistrar {
  NloptRegistrar() {
    for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
      const std::string algo = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a));
      // Augmented-Lagrangian wrappers need constraints; they are not box-constrained optimizers.
      // Of the augmented-Lagrangian wrappers only the generic AUGLAG (with a local LN_ solver).
      if (!(is_derivative_free(algo) || algo == "AUGLAG") || algo.find("AUGLAG_EQ") != std::string::npos ||
          algo == "LN_AUGLAG")
        continue;
      if (!runs_here(static_cast<nlopt_algorithm>(a))) continue;  // listed only if it runs
      OptimizerEntry e;
      e.name = "nlopt:" + algo;
      e.summary = std::string("NLopt: ") + nlopt_algorithm_name(static_cast<nlopt_algorithm>(a)) +
                  (takes_constraints(algo) ? " [constraints]" : "");
      e.options = NloptOptions::table(e.name).schema();
      e.make = [algo](const std::vector<KeyValue>& kvs) -> std::unique_ptr<Optimizer> {
        NloptOptions o;
        NloptOptions::table("nlopt:" + algo).set_all(o, kvs);
        return std::make_unique<NloptOptimizer>(algo, o);
      };
      OptimizerRegistry::global().add(std::move(e));
    }
  }
};
const NloptRegistrar registrar;
const ComponentRegistrar nlopt_component{"nlopt", [] {
  int major = 0, minor = 0, bugfix = 0;
  ::nlopt_version(&major, &minor, &bugfix);
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(bugfix);
}()};

}  // namespace
}  // namespace gaintune
