#include "optimizers/moead.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.hpp"
#include "core/pareto.hpp"
#include "core/registry.hpp"
#include "optimizers/variation.hpp"

namespace gaintune {

const OptionTable<MoeadOptions>& MoeadOptions::table(const std::string&) {
  static const auto t = OptionTable<MoeadOptions>("optimizer moead")
                            .integer("population", &MoeadOptions::population, 4, 1000000, "subproblems (weight vectors)")
                            .integer("neighbours", &MoeadOptions::neighbours, 2, 1000000, "neighbourhood size T")
                            .real("cr", &MoeadOptions::cr, 0.0, 1.0, "DE crossover rate")
                            .real("f", &MoeadOptions::f, 0.0, 2.0, "DE scale factor")
                            .real("eta_m", &MoeadOptions::eta_m, 0.0, 1000.0, "polynomial mutation distribution index")
                            .real("pm", &MoeadOptions::pm, 0.0, 1.0, "mutation probability per variable (0 = 1/n)")
                            .real("delta", &MoeadOptions::delta, 0.0, 1.0, "probability of mating within the neighbourhood")
                            .integer("replacements", &MoeadOptions::replacements, 1, 1000000, "most subproblems one child replaces")
                            .integer("batch", &MoeadOptions::batch, 0, 1000000, "children per evaluated batch (0 = the population)");
  return t;
}

Moead::Moead(MoeadOptions options, std::string name) : opt_(options), name_(std::move(name)) {
  MoeadOptions::table(name_).validate(opt_);
}

namespace {

/// The T nearest weight vectors of each (Euclidean; itself first, ties by index).
std::vector<std::vector<std::size_t>> neighbourhoods(const std::vector<std::vector<double>>& w, std::size_t t) {
  const std::size_t n = w.size();
  std::vector<std::vector<std::size_t>> b(n);
  std::vector<double> d(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      double s = 0.0;
      for (std::size_t k = 0; k < w[i].size(); ++k) s += (w[i][k] - w[j][k]) * (w[i][k] - w[j][k]);
      d[j] = s;
    }
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t c) { return d[a] < d[c]; });
    order.resize(std::min(t, n));
    b[i] = std::move(order);
  }
  return b;
}

}  // namespace

void Moead::run(EvaluationContext& ctx, Rng& rng) {
  const Bounds& b = ctx.bounds();
  const auto d = static_cast<long>(b.size());
  const std::size_t m = ctx.problem().objective_count();
  const std::vector<std::vector<double>> weights = simplex_lattice(m, static_cast<std::size_t>(opt_.population));
  const std::size_t n = weights.size();
  const auto neighbours = neighbourhoods(weights, static_cast<std::size_t>(opt_.neighbours));
  const double pm = opt_.pm > 0.0 ? opt_.pm : 1.0 / static_cast<double>(d);
  const auto cols = static_cast<long>(n);

  const std::size_t chunk = opt_.batch > 0 ? std::min<std::size_t>(static_cast<std::size_t>(opt_.batch), n) : n;
  Eigen::MatrixXd P(d, cols), FP, Q(d, static_cast<long>(chunk)), FQ;
  std::vector<double> vp(n), vq(chunk);
  for (long i = 0; i < cols; ++i)
    for (long k = 0; k < d; ++k) P(k, i) = rng.uniform(b.lower[k], b.upper[k]);
  if (ctx.evaluate_objectives_batch(P, FP, vp) < n) return;
  // Zhang & Li's Tchebycheff: on the ideal point so far, unnormalised, zero weights as 1e-6.
  Tchebycheff tch{std::vector<double>(m, std::numeric_limits<double>::infinity()), {}, 0.0, 1e-6};
  std::vector<double>& z = tch.ideal;
  auto update_ideal = [&](const Eigen::Ref<const Eigen::VectorXd>& f) {
    for (std::size_t k = 0; k < m; ++k)
      if (std::isfinite(f[static_cast<long>(k)])) z[k] = std::min(z[k], f[static_cast<long>(k)]);
  };
  for (long i = 0; i < cols; ++i) update_ideal(FP.col(i));

  std::vector<std::size_t> all(n);
  std::iota(all.begin(), all.end(), std::size_t{0});
  std::vector<char> local(chunk);  // the chunk's subproblem mated (and replaces) within its neighbourhood
  std::vector<std::size_t> order = all;
  // Child c of the chunk for subproblem i: DE/rand/1 on x_i (two different parents from its
  // pool, crossover rate cr), the repair into the box, polynomial mutation.
  auto breed = [&](std::size_t i, long c) {
    local[static_cast<std::size_t>(c)] = rng.uniform() < opt_.delta;
    const std::vector<std::size_t>& pool = local[static_cast<std::size_t>(c)] ? neighbours[i] : all;
    const std::size_t r1 = pool[rng.below(pool.size())];
    std::size_t r2 = r1;
    while (r2 == r1) r2 = pool[rng.below(pool.size())];  // pools hold >= 2
    const auto xi_col = static_cast<long>(i);
    const long jrand = static_cast<long>(rng.below(static_cast<std::size_t>(d)));
    for (long k = 0; k < d; ++k) {
      const double lo = b.lower[k], hi = b.upper[k];
      const double y = de_variable(P(k, xi_col), P(k, static_cast<long>(r1)), P(k, static_cast<long>(r2)), lo, hi, opt_.f, opt_.cr,
                                   k == jrand, rng);
      Q(k, c) = mutate_variable(y, lo, hi, opt_.eta_m, pm, rng);
    }
  };
  // Child c (of subproblem i) against its pool, visited in a random order, until nr were replaced.
  auto replace = [&](std::size_t i, long c) {
    update_ideal(FQ.col(c));
    std::vector<std::size_t> pool = local[static_cast<std::size_t>(c)] ? neighbours[i] : all;
    rng.shuffle(pool);
    int replaced = 0;
    const double vc = vq[static_cast<std::size_t>(c)];
    for (const std::size_t j : pool) {
      if (replaced >= opt_.replacements) break;
      const auto jc = static_cast<long>(j);
      const double vj = vp[j];
      bool better;
      if ((vc > 0.0) != (vj > 0.0)) better = vc == 0.0;
      else if (vc > 0.0) better = vc < vj;
      else better = tch(FQ.col(c), weights[j]) <= tch(FP.col(jc), weights[j]);
      if (!better) continue;
      P.col(jc) = Q.col(c);
      FP.col(jc) = FQ.col(c);
      vp[j] = vc;
      ++replaced;
    }
  };
  while (!ctx.should_stop()) {
    // One generation: every subproblem once, in a random order, `chunk` children per batch.
    rng.shuffle(order);
    for (std::size_t first = 0; first < n && !ctx.should_stop(); first += chunk) {
      const std::size_t len = std::min(chunk, n - first);
      for (std::size_t c = 0; c < len; ++c) breed(order[first + c], static_cast<long>(c));
      const std::size_t done = ctx.evaluate_objectives_batch(Q.leftCols(static_cast<long>(len)), FQ, vq);
      for (std::size_t c = 0; c < done; ++c) replace(order[first + c], static_cast<long>(c));  // unevaluated: no part
      if (done < len) return;  // the budget ended in this batch
    }
  }
}

namespace {
const OptimizerRegistrar registrar{make_entry<Moead, MoeadOptions>(
    "moead", "MOEA/D-DE (Zhang & Li 2007, Li & Zhang 2009): Tchebycheff subproblems, neighbourhood mating, feasibility rules")};
}

}  // namespace gaintune
