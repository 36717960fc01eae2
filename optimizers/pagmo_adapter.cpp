#include "optimizers/pagmo_adapter.hpp"

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/bee_colony.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/de1220.hpp>
#include <pagmo/algorithms/gaco.hpp>
#include <pagmo/algorithms/gwo.hpp>
#include <pagmo/algorithms/ihs.hpp>
#include <pagmo/algorithms/moead.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/sea.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <algorithm>
#include <map>
#include <mutex>
#include <stdexcept>

#include "core/error.hpp"
#include "core/registry.hpp"

namespace gaintune {

namespace {

const std::vector<std::string> kMultiObjective = {"nsga2", "moead"};
/// pagmo's algorithms that take inequality constraints: they see one, the context's total violation.
const std::vector<std::string> kConstrained = {"gaco", "ihs"};

std::string bare(const std::string& name) { return name.substr(name.find(':') + 1); }
bool is_multiobjective(const std::string& name) {
  return std::find(kMultiObjective.begin(), kMultiObjective.end(), bare(name)) != kMultiObjective.end();
}
bool is_constrained(const std::string& name) {
  return std::find(kConstrained.begin(), kConstrained.end(), bare(name)) != kConstrained.end();
}
/// Evaluations pagmo spends per generation: one for sea and ihs (a steady state), two
/// populations for bee_colony, a population otherwise.
std::size_t evaluations_per_generation(const std::string& b, std::size_t pop) {
  if (b == "sea" || b == "ihs") return 1;
  return b == "bee_colony" ? 2 * pop : pop;
}

/// pagmo's user problem: every fitness call is an evaluation of the run's context.
/// On a constrained problem (pagmo's gaco and ihs only) the fitness of a point is (f, v), v the
/// context's total violation as pagmo's one inequality constraint v <= 0.
struct ContextProblem {
  EvaluationContext* ctx = nullptr;
  std::size_t nobj = 1;
  std::size_t nic = 0;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return batch_fitness(x); }
  pagmo::vector_double batch_fitness(const pagmo::vector_double& dvs) const {
    const auto d = static_cast<long>(ctx->dimension());
    const long n = static_cast<long>(dvs.size()) / d;
    const Eigen::Map<const Eigen::MatrixXd> X(dvs.data(), d, n);
    std::vector<double> v(static_cast<std::size_t>(n));
    if (nobj > 1) {
      Eigen::MatrixXd F;
      if (ctx->evaluate_objectives_batch(X, F, v) < static_cast<std::size_t>(n)) throw BudgetExhausted();
      return {F.data(), F.data() + F.size()};  // column-major: point i's objectives are contiguous
    }
    std::vector<double> f(static_cast<std::size_t>(n));
    if (ctx->evaluate_batch(X, f, v) < static_cast<std::size_t>(n)) throw BudgetExhausted();
    if (nic == 0) return f;
    pagmo::vector_double fc(2 * f.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
      fc[2 * i] = f[i];
      fc[2 * i + 1] = v[i];
    }
    return fc;
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {ctx->bounds().lower, ctx->bounds().upper}; }
  pagmo::vector_double::size_type get_nobj() const { return nobj; }
  pagmo::vector_double::size_type get_nic() const { return nic; }
  std::string get_name() const { return "gaintune evaluation context"; }
};

/// pagmo's exceptions carry "function:", "where:" and "what:" lines; the message is the last.
std::string pagmo_message(const std::exception& e) {
  std::string w = e.what();
  const auto at = w.rfind("what:");
  if (at != std::string::npos) w = w.substr(at + 5);
  while (!w.empty() && (w.front() == ' ' || w.front() == '\n')) w.erase(w.begin());
  while (!w.empty() && (w.back() == ' ' || w.back() == '\n')) w.pop_back();
  const auto nl = w.find('\n');
  return nl == std::string::npos ? w : w.substr(0, nl);
}

}  // namespace

const OptionTable<PagmoOptions>& PagmoOptions::table(const std::string& name) {
  static std::map<std::string, OptionTable<PagmoOptions>> tables;
  static std::mutex lock;
  const std::scoped_lock guard(lock);
  if (auto it = tables.find(name); it != tables.end()) return it->second;
  auto t = OptionTable<PagmoOptions>("optimizer " + name)
               .integer("population", &PagmoOptions::population, 5, 1000000, "population (evaluations per generation)");
  const std::string b = bare(name);
  if (b == "nsga2")
    t.real("cr", &PagmoOptions::cr, 0.0, 1.0, "crossover probability")
        .real("eta_c", &PagmoOptions::eta_c, 1.0, 100.0, "SBX distribution index")
        .real("m", &PagmoOptions::m, 0.0, 1.0, "mutation probability per variable")
        .real("eta_m", &PagmoOptions::eta_m, 1.0, 100.0, "polynomial mutation distribution index");
  if (b == "moead")
    t.choice("weights", &PagmoOptions::weights, {"grid", "low_discrepancy", "random"}, "weight vectors")
        .choice("decomposition", &PagmoOptions::decomposition, {"tchebycheff", "weighted", "bi"}, "scalarisation")
        .integer("neighbours", &PagmoOptions::neighbours, 2, 1000000, "neighbourhood size")
        .real("CR", &PagmoOptions::CR, 0.0, 1.0, "DE crossover rate")
        .real("F", &PagmoOptions::F, 0.0, 2.0, "DE weight")
        .real("eta_m", &PagmoOptions::eta_m, 1.0, 100.0, "polynomial mutation distribution index")
        .real("realb", &PagmoOptions::realb, 0.0, 1.0, "chance of mating within the neighbourhood")
        .integer("limit", &PagmoOptions::limit, 1, 1000000, "most solutions an offspring replaces")
        .boolean("preserve_diversity", &PagmoOptions::preserve_diversity, "limit the replacements (MOEA/D-DE)");
  return tables.emplace(name, std::move(t)).first->second;
}

PagmoOptions PagmoOptions::defaults(const std::string& name) {
  PagmoOptions p;
  if (bare(name) == "moead") p.eta_m = 20.0;
  if (!is_multiobjective(name)) p.population = 50;
  return p;
}

PagmoAlgorithm::PagmoAlgorithm(PagmoOptions options, std::string name)
    : opt_(std::move(options)), name_(std::move(name)), multiobjective_(is_multiobjective(name_)), constrained_(is_constrained(name_)) {
  PagmoOptions::table(name_).validate(opt_);
  if (bare(name_) == "nsga2" && opt_.population % 4 != 0)
    throw InputError("optimizer " + name_ + ": population must be a multiple of 4 (given " + std::to_string(opt_.population) + ")");
}

pagmo::algorithm PagmoAlgorithm::algorithm(unsigned gen, const std::function<unsigned()>& seed) const {
  const std::string b = bare(name_);
  if (b == "nsga2") {
    pagmo::nsga2 a(gen, opt_.cr, opt_.eta_c, opt_.m, opt_.eta_m, seed());
    a.set_bfe(pagmo::bfe{pagmo::member_bfe{}});
    return pagmo::algorithm{a};
  }
  if (b == "moead") {
    const std::string w = opt_.weights == "low_discrepancy" ? "low discrepancy" : opt_.weights;
    return pagmo::algorithm{pagmo::moead(gen, w, opt_.decomposition, static_cast<pagmo::population::size_type>(opt_.neighbours), opt_.CR,
                                         opt_.F, opt_.eta_m, opt_.realb, static_cast<unsigned>(opt_.limit), opt_.preserve_diversity, seed())};
  }
  if (b == "de") return pagmo::algorithm{pagmo::de(gen, 0.8, 0.9, 2u, 0.0, 0.0, seed())};  // no tolerance stop: the budget ends it
  if (b == "sade") return pagmo::algorithm{pagmo::sade(gen, 2u, 1u, 0.0, 0.0, false, seed())};
  if (b == "pso") return pagmo::algorithm{pagmo::pso(gen, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, false, seed())};
  if (b == "cmaes")  // force_bounds: pagmo's CMA-ES would sample outside the box
    return pagmo::algorithm{pagmo::cmaes(gen, -1, -1, -1, -1, 0.5, 0.0, 0.0, false, true, seed())};
  if (b == "xnes") return pagmo::algorithm{pagmo::xnes(gen, -1, -1, -1, -1, 0.0, 0.0, false, true, seed())};
  if (b == "gwo") return pagmo::algorithm{pagmo::gwo(gen, seed())};
  if (b == "de1220")  // pagmo's 18 variants, adaptive (variant_adptv 1); no tolerance stop
    return pagmo::algorithm{pagmo::de1220(gen, pagmo::de1220_statics<void>::allowed_variants, 1u, 0.0, 0.0, false, seed())};
  if (b == "sea") return pagmo::algorithm{pagmo::sea(gen, seed())};
  if (b == "sga") return pagmo::algorithm{pagmo::sga(gen, 0.9, 1.0, 0.02, 1.0, 2u, "exponential", "polynomial", "tournament", seed())};
  if (b == "gaco") {  // pagmo's kernel of 63 solutions at most the population; no improvement or evaluation stop
    const unsigned ker = std::min(63u, static_cast<unsigned>(opt_.population));
    return pagmo::algorithm{pagmo::gaco(gen, ker, 1.0, 0.0, 0.01, 1u, 7u, 4000000000u, 4000000000u, 0.0, false, seed())};
  }
  if (b == "ihs") return pagmo::algorithm{pagmo::ihs(gen, 0.85, 0.35, 0.99, 1e-5, 1.0, seed())};
  return pagmo::algorithm{pagmo::bee_colony(gen, 20u, seed())};
}

namespace {
/// A stand-in of the problem's shape (bounds, objectives) for pagmo's own checks: fitness 0.
struct ShapeProblem {
  Bounds box;
  std::size_t nobj = 1;
  std::size_t nic = 0;
  pagmo::vector_double fitness(const pagmo::vector_double&) const { return pagmo::vector_double(nobj + nic, 0.0); }
  pagmo::vector_double batch_fitness(const pagmo::vector_double& dvs) const {
    return pagmo::vector_double(dvs.size() / box.size() * (nobj + nic), 0.0);
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {box.lower, box.upper}; }
  pagmo::vector_double::size_type get_nobj() const { return nobj; }
  pagmo::vector_double::size_type get_nic() const { return nic; }
};
}  // namespace

void PagmoAlgorithm::check_problem(const Problem& problem) const {
  // pagmo checks its settings against the population when it evolves (moead's grid of weights,
  // its neighbourhood, the smallest population of each algorithm): a one-generation evolve on
  // a population of the problem's shape runs those checks before any run folder is made.
  try {
    unsigned next = 1;
    const pagmo::algorithm algo = algorithm(1, [&] { return next++; });  // pagmo checks nothing for 0 generations
    const std::size_t nic = supports_constraints() && problem.constraint_count() > 0 ? 1 : 0;
    pagmo::population pop(pagmo::problem{ShapeProblem{problem.bounds(), problem.objective_count(), nic}},
                          static_cast<pagmo::population::size_type>(opt_.population), 1u);
    algo.evolve(pop);
  } catch (const std::invalid_argument& e) {
    throw InputError("optimizer " + name_ + ": " + pagmo_message(e));
  }
}

void PagmoAlgorithm::run(EvaluationContext& ctx, Rng& rng) {
  const std::string b = bare(name_);
  const auto pop = static_cast<std::size_t>(opt_.population);
  const std::size_t per_generation = evaluations_per_generation(b, pop);
  const std::size_t left = ctx.remaining();
  if (left < pop) return;
  const auto gen = static_cast<unsigned>(std::min<std::size_t>((left - pop) / per_generation, 4000000000u));
  const auto seed = [&] { return static_cast<unsigned>(rng.next() >> 32); };
  const pagmo::bfe batch{pagmo::member_bfe{}};
  try {
    const pagmo::algorithm algo = algorithm(gen, seed);
    pagmo::problem prob{ContextProblem{&ctx, ctx.objective_count(), ctx.constrained() ? 1u : 0u}};
    // A warm start (docs/optimizers.md) is one individual of the first population.
    const bool warm = !ctx.start().empty();
    pagmo::population population(prob, batch, warm ? pop - 1 : pop, seed());
    if (warm) population.push_back(ctx.start());
    algo.evolve(population);
  } catch (const BudgetExhausted&) {
    throw;
  } catch (const std::invalid_argument& e) {  // pagmo refuses the settings (e.g. moead's grid size)
    throw InputError("optimizer " + name_ + ": " + pagmo_message(e));
  }
  if (!ctx.should_stop()) ctx.note("unused_evaluations", std::to_string(ctx.remaining()));
}

namespace {
struct PagmoRegistrars {
  PagmoRegistrars() {
    auto add = [](const std::string& bare_name, const std::string& summary) {
      const std::string name = "pagmo:" + bare_name;
      OptimizerEntry e;
      e.name = name;
      e.summary = summary;
      const PagmoOptions defaults = PagmoOptions::defaults(name);
      e.options = PagmoOptions::table(name).schema(defaults);
      e.make = [name, defaults](const std::vector<KeyValue>& kvs) -> std::unique_ptr<Optimizer> {
        PagmoOptions o = defaults;
        PagmoOptions::table(name).set_all(o, kvs);
        return std::make_unique<PagmoAlgorithm>(o, name);
      };
      OptimizerRegistry::global().add(std::move(e));
    };
    add("nsga2", "pagmo2's NSGA-II (the anchor; batches through the context)");
    add("moead", "pagmo2's MOEA/D-DE (Tchebycheff by default)");
    add("de", "pagmo2's differential evolution (rand/1/exp)");
    add("sade", "pagmo2's self-adaptive DE (jDE)");
    add("pso", "pagmo2's particle swarm (constriction, ring)");
    add("cmaes", "pagmo2's CMA-ES (bounds forced)");
    add("xnes", "pagmo2's exponential natural evolution strategies (bounds forced)");
    add("gwo", "pagmo2's grey wolf optimizer");
    add("bee_colony", "pagmo2's artificial bee colony");
    add("de1220", "pagmo2's self-adaptive DE over its 18 variants (pDE)");
    add("sea", "pagmo2's (N+1)-EA, one evaluation per generation");
    add("sga", "pagmo2's simple genetic algorithm (exponential crossover, polynomial mutation, tournament)");
    add("gaco", "pagmo2's extended ant colony (Schlueter) [constraints: the total violation]");
    add("ihs", "pagmo2's improved harmony search, one evaluation per generation [constraints: the total violation]");
  }
};
const PagmoRegistrars registrars;
}  // namespace

}  // namespace gaintune
