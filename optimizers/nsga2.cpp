#include "optimizers/nsga2.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

#include "core/error.hpp"
#include "core/pareto.hpp"
#include "core/registry.hpp"
#include "optimizers/variation.hpp"

namespace gaintune {

const OptionTable<Nsga2Options>& Nsga2Options::table(const std::string&) {
  static const auto t = OptionTable<Nsga2Options>("optimizer nsga2")
                            .integer("population", &Nsga2Options::population, 8, 1000000, "population (a multiple of 4)")
                            .real("cr", &Nsga2Options::cr, 0.0, 1.0, "crossover probability per pair of parents")
                            .real("eta_c", &Nsga2Options::eta_c, 0.0, 1000.0, "SBX distribution index")
                            .real("pm", &Nsga2Options::pm, 0.0, 1.0, "mutation probability per variable (0 = 1/n)")
                            .real("eta_m", &Nsga2Options::eta_m, 0.0, 1000.0, "polynomial mutation distribution index");
  return t;
}

Nsga2::Nsga2(Nsga2Options options, std::string name) : opt_(options), name_(std::move(name)) {
  Nsga2Options::table(name_).validate(opt_);
  if (opt_.population % 4 != 0)
    throw InputError("optimizer " + name_ + ": population must be a multiple of 4 (given " + std::to_string(opt_.population) + ")");
}

namespace {

using Standing = Nsga2::Standing;

/// The `keep` survivors of the columns of F (with violations v): whole fronts first, then the
/// most crowding-distant members of the first front that does not fit (ties by index).
std::vector<std::size_t> survivors(const Eigen::MatrixXd& F, std::span<const double> v, std::size_t keep, Standing& out) {
  const auto fronts = nondominated_fronts(F, v);
  std::vector<std::size_t> chosen;
  out.rank.clear();
  out.crowding.clear();
  for (std::size_t r = 0; r < fronts.size() && chosen.size() < keep; ++r) {
    const auto& front = fronts[r];
    const std::vector<double> d = crowding_distance(F, front);
    std::vector<std::size_t> order(front.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    if (chosen.size() + front.size() > keep)
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return d[a] > d[b]; });
    for (std::size_t j = 0; j < order.size() && chosen.size() < keep; ++j) {
      chosen.push_back(front[order[j]]);
      out.rank.push_back(r);
      out.crowding.push_back(d[order[j]]);
    }
  }
  return chosen;
}

/// Deb's crowded comparison: the lower rank, else the larger crowding distance, else a.
std::size_t tournament(const Standing& s, std::size_t a, std::size_t b) {
  if (s.rank[a] != s.rank[b]) return s.rank[a] < s.rank[b] ? a : b;
  return s.crowding[b] > s.crowding[a] ? b : a;
}

std::vector<std::size_t> permutation(std::size_t n, Rng& rng) {
  std::vector<std::size_t> p(n);
  std::iota(p.begin(), p.end(), std::size_t{0});
  rng.shuffle(p);
  return p;
}

}  // namespace

void Nsga2::initialize(const Bounds& bounds, std::size_t, Rng& rng) {
  bounds_ = bounds;
  rng_ = &rng;
  const auto d = static_cast<long>(bounds.size());
  const auto n = static_cast<long>(opt_.population);
  pm_ = opt_.pm > 0.0 ? opt_.pm : 1.0 / static_cast<double>(d);
  P_.resize(d, n);
  Q_.resize(d, n);
  vp_.assign(static_cast<std::size_t>(n), 0.0);
  for (long i = 0; i < n; ++i)
    for (long k = 0; k < d; ++k) P_(k, i) = rng.uniform(bounds.lower[k], bounds.upper[k]);
  initial_ = true;
}

void Nsga2::crossover(long p1, long p2, long c1, long c2) {
  Rng& rng = *rng_;
  const auto d = static_cast<long>(bounds_.size());
  Q_.col(c1) = P_.col(p1);
  Q_.col(c2) = P_.col(p2);
  if (rng.uniform() < opt_.cr)
    for (long k = 0; k < d; ++k)
      std::tie(Q_(k, c1), Q_(k, c2)) = sbx_variable(P_(k, p1), P_(k, p2), bounds_.lower[k], bounds_.upper[k], opt_.eta_c, rng);
  for (const long c : {c1, c2})
    for (long k = 0; k < d; ++k) Q_(k, c) = mutate_variable(Q_(k, c), bounds_.lower[k], bounds_.upper[k], opt_.eta_m, pm_, rng);
}

Eigen::MatrixXd Nsga2::ask() {
  if (initial_) return P_;
  // Two shuffles, four tournaments per pair of children each: every member competes twice.
  const auto n = static_cast<long>(opt_.population);
  for (int pass = 0; pass < 2; ++pass) {
    const auto s = permutation(static_cast<std::size_t>(n), *rng_);
    for (long i = 0; i < n; i += 4) {
      const auto at = [&](long j) { return s[static_cast<std::size_t>(i + j)]; };
      const auto p1 = static_cast<long>(tournament(standing_, at(0), at(1)));
      const auto p2 = static_cast<long>(tournament(standing_, at(2), at(3)));
      crossover(p1, p2, pass * (n / 2) + i / 2, pass * (n / 2) + i / 2 + 1);
    }
  }
  return Q_;
}

void Nsga2::survive(const Eigen::MatrixXd& X, const Eigen::MatrixXd& F, std::span<const double> v) {
  // The survivors, in the order survivors() lists them (rank and crowding by index).
  const auto n = static_cast<long>(opt_.population);
  const auto keep = survivors(F, v, static_cast<std::size_t>(n), standing_);
  Eigen::MatrixXd NP(X.rows(), n), NF(F.rows(), n);
  for (long j = 0; j < n; ++j) {
    const auto src = static_cast<long>(keep[static_cast<std::size_t>(j)]);
    NP.col(j) = X.col(src);
    NF.col(j) = F.col(src);
    vp_[static_cast<std::size_t>(j)] = v[static_cast<std::size_t>(src)];
  }
  P_ = std::move(NP);
  FP_ = std::move(NF);
}

void Nsga2::tell_objectives(const Eigen::MatrixXd& X, const Eigen::MatrixXd& F, std::span<const double> v) {
  if (initial_) {
    initial_ = false;
    survive(X, F, v);
    return;
  }
  const auto n = static_cast<long>(opt_.population);
  Eigen::MatrixXd R(X.rows(), 2 * n), FR(F.rows(), 2 * n);
  R << P_, X;
  FR << FP_, F;
  std::vector<double> vr(vp_.begin(), vp_.end());
  vr.insert(vr.end(), v.begin(), v.end());
  survive(R, FR, vr);
}

void Nsga2::tell(const Eigen::MatrixXd&, std::span<const double>, std::span<const double>) {
  throw std::logic_error("optimizer " + name_ + ": builds fronts (tell_objectives), not one objective");
}

namespace {
const OptimizerRegistrar registrar{make_entry<Nsga2, Nsga2Options>(
    "nsga2", "NSGA-II (Deb et al. 2002): fronts of 2+ objectives, SBX + polynomial mutation, constrained domination")};
}

}  // namespace gaintune
