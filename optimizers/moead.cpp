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

void Moead::initialize(const Bounds& bounds, std::size_t, Rng& rng) {
  bounds_ = bounds;
  rng_ = &rng;
  const auto d = static_cast<long>(bounds.size());
  const std::size_t m = objectives();
  weights_ = simplex_lattice(m, static_cast<std::size_t>(opt_.population));
  const std::size_t n = weights_.size();
  neighbours_ = neighbourhoods(weights_, static_cast<std::size_t>(opt_.neighbours));
  pm_ = opt_.pm > 0.0 ? opt_.pm : 1.0 / static_cast<double>(d);
  chunk_ = opt_.batch > 0 ? std::min<std::size_t>(static_cast<std::size_t>(opt_.batch), n) : n;
  P_.resize(d, static_cast<long>(n));
  Q_.resize(d, static_cast<long>(chunk_));
  for (long i = 0; i < static_cast<long>(n); ++i)
    for (long k = 0; k < d; ++k) P_(k, i) = rng.uniform(bounds.lower[k], bounds.upper[k]);
  all_.resize(n);
  std::iota(all_.begin(), all_.end(), std::size_t{0});
  order_ = all_;
  local_.assign(chunk_, 0);
  ideal_.assign(m, std::numeric_limits<double>::infinity());
  next_ = n;  // the first ask after the initial population starts a generation
  initial_ = true;
}

void Moead::update_ideal(const Eigen::Ref<const Eigen::VectorXd>& f) {
  for (std::size_t k = 0; k < ideal_.size(); ++k)
    if (std::isfinite(f[static_cast<long>(k)])) ideal_[k] = std::min(ideal_[k], f[static_cast<long>(k)]);
}

// Child c of the chunk for subproblem i: DE/rand/1 on x_i (two different parents from its pool,
// crossover rate cr), the repair into the box, polynomial mutation.
void Moead::breed(std::size_t i, long c) {
  Rng& rng = *rng_;
  const auto d = static_cast<long>(bounds_.size());
  local_[static_cast<std::size_t>(c)] = rng.uniform() < opt_.delta;
  const std::vector<std::size_t>& pool = local_[static_cast<std::size_t>(c)] ? neighbours_[i] : all_;
  const std::size_t r1 = pool[rng.below(pool.size())];
  std::size_t r2 = r1;
  while (r2 == r1) r2 = pool[rng.below(pool.size())];  // pools hold >= 2
  const auto xi_col = static_cast<long>(i);
  const long jrand = static_cast<long>(rng.below(static_cast<std::size_t>(d)));
  for (long k = 0; k < d; ++k) {
    const double lo = bounds_.lower[k], hi = bounds_.upper[k];
    const double y = de_variable(P_(k, xi_col), P_(k, static_cast<long>(r1)), P_(k, static_cast<long>(r2)), lo, hi, opt_.f, opt_.cr,
                                 k == jrand, rng);
    Q_(k, c) = mutate_variable(y, lo, hi, opt_.eta_m, pm_, rng);
  }
}

// Child c (of subproblem i) against its pool, visited in a random order, until nr were replaced;
// by the feasibility rules, then Zhang & Li's Tchebycheff (on the ideal point, zero weights as 1e-6).
void Moead::replace(std::size_t i, long c, const Eigen::MatrixXd& FQ, std::span<const double> vq) {
  update_ideal(FQ.col(c));
  const Tchebycheff tch{ideal_, {}, 0.0, 1e-6};
  std::vector<std::size_t> pool = local_[static_cast<std::size_t>(c)] ? neighbours_[i] : all_;
  rng_->shuffle(pool);
  int replaced = 0;
  const double vc = vq[static_cast<std::size_t>(c)];
  for (const std::size_t j : pool) {
    if (replaced >= opt_.replacements) break;
    const auto jc = static_cast<long>(j);
    const double vj = vp_[j];
    // The feasibility rules on the subproblem's Tchebycheff value, ties replacing (Zhang & Li).
    if (!feasibility_better(tch(FQ.col(c), weights_[j]), vc, tch(FP_.col(jc), weights_[j]), vj, true)) continue;
    P_.col(jc) = Q_.col(c);
    FP_.col(jc) = FQ.col(c);
    vp_[j] = vc;
    ++replaced;
  }
}

Eigen::MatrixXd Moead::ask() {
  if (initial_) return P_;
  const std::size_t n = weights_.size();
  if (next_ >= n) {  // a generation: every subproblem once, in a random order, `chunk` children per batch
    rng_->shuffle(order_);
    next_ = 0;
  }
  asked_ = std::min(chunk_, n - next_);
  for (std::size_t c = 0; c < asked_; ++c) breed(order_[next_ + c], static_cast<long>(c));
  return Q_.leftCols(static_cast<long>(asked_));
}

void Moead::tell_objectives(const Eigen::MatrixXd&, const Eigen::MatrixXd& F, std::span<const double> v) {
  if (initial_) {
    initial_ = false;
    FP_ = F;
    vp_.assign(v.begin(), v.end());
    for (long i = 0; i < F.cols(); ++i) update_ideal(FP_.col(i));
    return;
  }
  for (std::size_t c = 0; c < asked_; ++c) replace(order_[next_ + c], static_cast<long>(c), F, v);
  next_ += asked_;
}

void Moead::tell(const Eigen::MatrixXd&, std::span<const double>, std::span<const double>) {
  throw std::logic_error("optimizer " + name_ + ": builds fronts (tell_objectives), not one objective");
}

namespace {
const OptimizerRegistrar registrar{make_entry<Moead, MoeadOptions>(
    "moead", "MOEA/D-DE (Zhang & Li 2007, Li & Zhang 2009): Tchebycheff subproblems, neighbourhood mating, feasibility rules")};
}

}  // namespace gaintune
