#include "optimizers/nlopt_adapter.hpp"

#include <nlopt.hpp>

#include "core/registry.hpp"

namespace gaintune {
namespace {

struct Objective {
  EvaluationContext* ctx;
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  auto* ctx = static_cast<Objective*>(data)->ctx;
  if (grad) std::fill(grad, grad + n, 0.0);  // derivative-free algorithms only; never asked
  if (ctx->should_stop()) throw nlopt::forced_stop();
  return ctx->evaluate(std::span<const double>(x, n));
}

bool is_derivative_free(const std::string& name) {
  return name.starts_with("GN_") || name.starts_with("LN_") || name == "G_MLSL" || name == "G_MLSL_LDS";
}

bool needs_local(const std::string& name) { return name.find("MLSL") != std::string::npos;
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
  if (nlopt_algorithm_from_string(algorithm_.c_str()) < 0 || !is_derivative_free(algorithm_))
    throw InputError("optimizer nlopt: unknown or gradient-based algorithm '" + algorithm_ + "'");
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
  Objective data{&ctx};
  opt.set_min_objective(objective, &data);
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
  const std::uint64_t seed = rng.next();
  nlopt::srand(static_cast<unsigned long>(seed));  // in this thread, right before the run
  double f = 0.0;
  std::string code;
  try {
    code = nlopt_result_to_string(static_cast<nlopt_result>(opt.optimize(x, f)));
  } catch (const nlopt::forced_stop&) {
    code = "FORCED_STOP";
  } catch (const nlopt::roundoff_limited&) {
    code = "ROUNDOFF_LIMITED";
  } catch (const std::runtime_error& e) {
    code = std::string("FAILURE: ") + e.what();
  }
  ctx.note("nlopt_result", code);
  ctx.note("nlopt_seed", std::to_string(seed % (1ull << 63)));
  if (code != "MAXEVAL_REACHED" && code != "FORCED_STOP" && code != "STOPVAL_REACHED") ctx.mark_converged();
}

namespace {

// One registry entry per derivative-free NLopt algorithm of the installed library.
struct NloptRegistrar {
  NloptRegistrar() {
    for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
      const std::string algo = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a));
      // Augmented-Lagrangian wrappers need constraints; they are not box-constrained optimizers.
      if (!is_derivative_free(algo) || algo.find("AUGLAG") != std::string::npos) continue;
      OptimizerEntry e;
      e.name = "nlopt:" + algo;
      e.summary = std::string("NLopt: ") + nlopt_algorithm_name(static_cast<nlopt_algorithm>(a));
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

}  // namespace
}  // namespace gaintune
