#include "optimizers/pso.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.hpp"
#include "core/registry.hpp"

namespace gaintune {

const OptionTable<SwarmOptions>& SwarmOptions::table(const std::string& name) {
  using O = SwarmOptions;
  static const OptionTable<O> pso = OptionTable<O>("optimizer pso")
                                        .integer("population", &O::population, 2, 1000000, "particles (evaluations per generation)")
                                        .real("omega", &O::omega, 1e-6, 1.0, "constriction factor chi")
                                        .real("eta1", &O::eta1, 0.0, 10.0, "cognitive coefficient c1 (toward the personal best)")
                                        .real("eta2", &O::eta2, 0.0, 10.0, "social coefficient c2 (toward the neighbourhood best)")
                                        .real("max_vel", &O::max_vel, 1e-6, 1.0, "velocity limit, times the box range per dimension")
                                        .choice("topology", &O::topology, {"ring", "global"}, "ring (lbest) or the whole swarm (gbest)")
                                        .integer("neighbours", &O::neighbours, 2, 1000000, "ring: neighbours / 2 on each side");
  static const OptionTable<O> spso = OptionTable<O>("optimizer spso2011")
                                         .integer("population", &O::population, 2, 1000000, "particles (evaluations per generation)")
                                         .real("omega", &O::omega, 1e-6, 1.0, "inertia weight w")
                                         .real("eta1", &O::eta1, 1e-6, 10.0, "acceleration c (toward p and l)")
                                         .integer("neighbours", &O::neighbours, 1, 1000000, "informants K each particle draws at random");
  return name == "spso2011" ? spso : pso;
}

SwarmOptions SwarmOptions::spso2011_defaults() {
  SwarmOptions o;
  o.population = 40;
  o.omega = 1.0 / (2.0 * std::numbers::ln2);
  o.eta1 = 0.5 + std::numbers::ln2;
  o.topology = "random";
  o.neighbours = 3;
  return o;
}

ParticleSwarm::ParticleSwarm(SwarmOptions options, std::string name)
    : opt_(std::move(options)), name_(std::move(name)), spso_(name_ == "spso2011") {
  SwarmOptions::table(name_).validate(opt_);
  if (spso_) opt_.topology = "random";
  if (spso_ && opt_.neighbours > opt_.population)
    throw InputError("optimizer spso2011: option 'neighbours': " + std::to_string(opt_.neighbours) +
                     " informants for a swarm of " + std::to_string(opt_.population) +
                     " (allowed: 1 .. population; K draws per particle and generation)");
}

void ParticleSwarm::initialize(const Bounds& bounds, std::size_t, Rng& rng) {
  bounds_ = bounds;
  rng_ = &rng;
  const auto d = static_cast<long>(bounds.size()), n = static_cast<long>(opt_.population);
  lb_ = Eigen::Map<const Eigen::VectorXd>(bounds.lower.data(), d);
  ub_ = Eigen::Map<const Eigen::VectorXd>(bounds.upper.data(), d);
  vmax_ = opt_.max_vel * (ub_ - lb_);
  X_.resize(d, n), V_.resize(d, n);
  for (long i = 0; i < n; ++i) {
    for (long k = 0; k < d; ++k) X_(k, i) = rng.uniform(lb_[k], ub_[k]);
    // pso: v uniform in [-vmax, vmax]; spso2011: v = U(l - x, u - x), so x + v is in the box.
    for (long k = 0; k < d; ++k)
      V_(k, i) = spso_ ? rng.uniform(lb_[k] - X_(k, i), ub_[k] - X_(k, i)) : rng.uniform(-vmax_[k], vmax_[k]);
  }
  if (!start_point().empty()) X_.col(0) = Eigen::Map<const Eigen::VectorXd>(start_point().data(), d);  // a warm start: particle 0
  P_ = X_;
  Pf_ = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  Pv_ = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  have_best_ = false;
  informants_.clear();
  radius_ = std::min<long>(opt_.neighbours / 2, (n - 1) / 2);
  if (spso_) {
    informants_.assign(static_cast<std::size_t>(n), {});
    draw_random_topology();
  }
}

std::vector<std::size_t> ParticleSwarm::informants(std::size_t i) const {
  if (spso_) return informants_[i];
  const long n = X_.cols();
  std::vector<std::size_t> out;
  if (opt_.topology == "global") {
    for (long j = 0; j < n; ++j) out.push_back(static_cast<std::size_t>(j));
  } else {
    for (long r = -radius_; r <= radius_; ++r) out.push_back(static_cast<std::size_t>(((static_cast<long>(i) + r) % n + n) % n));
  }
  return out;
}

std::vector<long> ParticleSwarm::neighbourhood_bests() const {
  const long n = X_.cols();
  std::vector<long> best(static_cast<std::size_t>(n));
  // A scan from the particle itself ends on the first (in list order) of the list's minimal
  // elements, or on the particle when it is one of them (`better` is a strict weak order).
  auto pick = [&](long i, long first_minimal) { return better(first_minimal, i) ? first_minimal : i; };
  if (spso_) {
    for (long i = 0; i < n; ++i) {
      long b = i;
      for (std::size_t j : informants_[static_cast<std::size_t>(i)])
        if (better(static_cast<long>(j), b)) b = static_cast<long>(j);
      best[static_cast<std::size_t>(i)] = b;
    }
  } else if (opt_.topology == "global") {
    long g = 0;
    for (long j = 1; j < n; ++j)
      if (better(j, g)) g = j;
    for (long i = 0; i < n; ++i) best[static_cast<std::size_t>(i)] = pick(i, g);
  } else {
    // Particle i's list is positions i - r .. i + r of the swarm read round the ring; a deque
    // of positions with non-decreasing values (equal ones kept in order) has the window's
    // first minimal element in front.
    auto index = [n](long p) { return ((p % n) + n) % n; };
    std::vector<long> dq(static_cast<std::size_t>(2 * radius_ + 2 + n));
    std::size_t head = 0, tail = 0;
    for (long p = -radius_; p < n + radius_; ++p) {
      while (tail > head && better(index(p), index(dq[tail - 1]))) --tail;
      dq[tail++] = p;
      const long i = p - radius_;  // the particle whose window ends at p
      if (i < 0) continue;
      while (dq[head] < i - radius_) ++head;
      best[static_cast<std::size_t>(i)] = pick(i, index(dq[head]));
    }
  }
  return best;
}

void ParticleSwarm::draw_random_topology() {
  // SPSO 2011: every particle informs itself and K particles drawn at random (with repetition).
  const auto n = static_cast<std::size_t>(opt_.population);
  for (auto& inf : informants_) inf.clear();
  for (std::size_t j = 0; j < n; ++j) {
    informants_[j].push_back(j);
    for (int k = 0; k < opt_.neighbours; ++k) {
      auto& inf = informants_[rng_->below(n)];
      // Only j is added in this pass, so a j already in the list is its last entry: the same
      // test as a search of the whole list, in O(1) instead of O(list) (K ~ population was cubic).
      if (inf.empty() || inf.back() != j) inf.push_back(j);
    }
  }
}

Eigen::MatrixXd ParticleSwarm::ask() { return X_; }

bool ParticleSwarm::better(long a, long b) const { return feasibility_better(Pf_[a], Pv_[a], Pf_[b], Pv_[b]); }

void ParticleSwarm::tell(const Eigen::MatrixXd& X, std::span<const double> f, std::span<const double> v) {
  const long n = X_.cols();
  for (long i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (feasibility_better(f[k], v[k], Pf_[i], Pv_[i])) {
      P_.col(i) = X.col(i);
      Pf_[i] = f[k], Pv_[i] = v[k];
    }
  }
  if (spso_) {  // new random informants after a generation that did not improve the swarm's best
    long g = 0;
    for (long i = 1; i < n; ++i)
      if (better(i, g)) g = i;
    const bool improved = !have_best_ || feasibility_better(Pf_[g], Pv_[g], best_f_, best_v_);
    best_f_ = Pf_[g], best_v_ = Pv_[g], have_best_ = true;
    if (!improved) draw_random_topology();
  }
  const std::vector<long> bests = neighbourhood_bests();
  for (long i = 0; i < n; ++i) spso_ ? move_spso2011(i, bests[static_cast<std::size_t>(i)]) : move_constriction(i, bests[static_cast<std::size_t>(i)]);
}

void ParticleSwarm::move_constriction(long i, long best) {
  // v = chi (v + c1 r1 (p - x) + c2 r2 (l - x)), r1, r2 uniform per dimension; |v| <= vmax;
  // a coordinate that leaves the box stops on its bound with zero velocity.
  for (long k = 0; k < X_.rows(); ++k) {
    const double r1 = rng_->uniform(), r2 = rng_->uniform();
    const double x = X_(k, i);
    double vel = opt_.omega * (V_(k, i) + opt_.eta1 * r1 * (P_(k, i) - x) + opt_.eta2 * r2 * (P_(k, best) - x));
    vel = std::clamp(vel, -vmax_[k], vmax_[k]);
    double xn = x + vel;
    if (xn < lb_[k]) xn = lb_[k], vel = 0.0;
    if (xn > ub_[k]) xn = ub_[k], vel = 0.0;
    X_(k, i) = xn, V_(k, i) = vel;
  }
}

void ParticleSwarm::move_spso2011(long i, long best) {
  // G = x + c (p + l - 2x) / 3, or x + c (p - x) / 2 when the particle is its own best
  // informant; x' uniform in the ball around G of radius |G - x|; v = w v + x' - x.
  const long d = X_.rows();
  const Eigen::VectorXd x = X_.col(i);
  const double c = opt_.eta1;
  const Eigen::VectorXd G = best == i ? Eigen::VectorXd(x + c * (P_.col(i) - x) / 2.0)
                                      : Eigen::VectorXd(x + c * (P_.col(i) + P_.col(best) - 2.0 * x) / 3.0);
  const double radius = (G - x).norm();
  Eigen::VectorXd dir(d);
  for (long k = 0; k < d; ++k) dir[k] = rng_->normal();
  const double norm = dir.norm();
  const double r = radius * std::pow(rng_->uniform(), 1.0 / static_cast<double>(d));
  const Eigen::VectorXd xp = norm > 0.0 ? Eigen::VectorXd(G + (r / norm) * dir) : G;
  for (long k = 0; k < d; ++k) {
    double vel = opt_.omega * V_(k, i) + xp[k] - x[k];
    double xn = x[k] + vel;
    // Confinement of SPSO 2011: stop on the bound, reverse half the velocity.
    if (xn < lb_[k]) xn = lb_[k], vel = -0.5 * vel;
    if (xn > ub_[k]) xn = ub_[k], vel = -0.5 * vel;
    X_(k, i) = xn, V_(k, i) = vel;
  }
}

namespace {
const OptimizerRegistrar pso_registrar{make_entry<ParticleSwarm, SwarmOptions>(
    "pso", "constriction-factor particle swarm (Clerc & Kennedy 2002; pagmo2's defaults: ring of 4)",
    SwarmOptions::pso_defaults())};
const OptimizerRegistrar spso_registrar{make_entry<ParticleSwarm, SwarmOptions>(
    "spso2011", "Standard PSO 2011 (Clerc): hypersphere update, adaptive random informants", SwarmOptions::spso2011_defaults())};
}  // namespace

}  // namespace gaintune
