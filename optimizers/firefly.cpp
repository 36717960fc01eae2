// Section numbers §n: the optimizers' design note, docs/design/optimizers.md.
#include "optimizers/firefly.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/registry.hpp"

namespace gaintune {
namespace {

void add_fa_fields(OptionTable<FireflyOptions>& t) {
  using O = FireflyOptions;
  t.integer("population", &O::population, 1, 100000, "fireflies n (n evaluations per generation)")
      .real("beta0", &O::beta0, 0.0, 100.0, "attractiveness at distance 0")
      .real("beta_min", &O::beta_min, 0.0, 100.0, "attractiveness floor: (beta0-beta_min) exp(-gamma r^m) + beta_min")
      .real("gamma", &O::gamma, 0.0, 1e6, "light absorption (on range-normalised r unless distance=raw)")
      .real("exponent", &O::exponent, 0.5, 4.0, "m in exp(-gamma r^m); 2 = Yang's codes, 1 = the paper's eq. (2)")
      .real("alpha", &O::alpha, 0.0, 10.0, "random step alpha0, times the box range per dimension")
      .choice("alpha_schedule", &O::alpha_schedule, {"none", "geometric", "yang"}, "damping of alpha per generation")
      .real("alpha_end", &O::alpha_end, 1e-12, 0.9, "yang: alpha_g = alpha0 ((alpha_end/0.9)^(1/G))^g")
      .real("alpha_theta", &O::alpha_theta, 0.0, 1.0, "geometric: alpha_g = alpha0 theta^g")
      .choice("distance", &O::distance, {"normalised", "raw"}, "coordinates of r")
      .choice("order", &O::order, {"index", "brightest_first", "brightest_last"}, "visit order of brighter fireflies")
      .choice("brightest", &O::brightest, {"random_walk", "stay"}, "move of a firefly with no brighter one");
}

}  // namespace

const OptionTable<FireflyOptions>& FireflyOptions::table(const std::string& name) {
  static const OptionTable<FireflyOptions> fa = [] {
    OptionTable<FireflyOptions> t("optimizer fa");
    add_fa_fields(t);
    return t;
  }();
  static const OptionTable<FireflyOptions> fofa = [] {
    OptionTable<FireflyOptions> t("optimizer fofa");
    add_fa_fields(t);
    using O = FireflyOptions;
    t.real("omega", &O::omega, 1e-6, 1.0, "fractional order Omega of eq. (5); 1 = FA for positions and anchored")
        .choice("memory", &O::memory, {"positions", "displacements", "anchored"},
                "positions = the paper's eq. (5) (pulls toward the origin); displacements = translation-invariant "
                "momentum; anchored = weights re-summed to 1")
        .choice("origin", &O::origin, {"raw", "lower", "centre", "upper"}, "coordinate origin of memory=positions");
    return t;
  }();
  return name.starts_with("fofa") ? fofa : fa;
}

FireflyOptions FireflyOptions::fofa_defaults() {
  FireflyOptions o;
  o.population = 50, o.gamma = 0.9, o.beta0 = 1.8, o.alpha = 0.25;  // Table 2
  o.omega = 0.7, o.memory = "positions", o.origin = "raw";
  return o;
}

std::array<double, 4> gl_coefficients(double w) {
  // Eq. (5): the Grünwald-Letnikov series truncated at 4 past points (docs/design/optimizers.md §2.2).
  return {w, w * (1.0 - w) / 2.0, w * (1.0 - w) * (2.0 - w) / 6.0, w * (1.0 - w) * (2.0 - w) * (3.0 - w) / 24.0};
}

Firefly::Firefly(FireflyOptions options, std::string name, std::vector<std::size_t> storage)
    : opt_(std::move(options)), name_(std::move(name)), storage_(std::move(storage)) {
  FireflyOptions::table(name_).validate(opt_);
  if (!name_.starts_with("fofa")) opt_.omega = 1.0, opt_.memory = "none";
  if (opt_.beta_min > opt_.beta0) throw InputError("optimizer " + name_ + ": beta_min must be <= beta0");
  if (!storage_.empty()) {
    std::vector<std::size_t> sorted = storage_;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 0; i < sorted.size(); ++i)
      if (sorted[i] != i) throw std::invalid_argument("firefly: storage must be a permutation of 0..n-1");
    if (storage_.size() != static_cast<std::size_t>(opt_.population))
      throw std::invalid_argument("firefly: storage permutation size differs from population");
  }
  c_ = gl_coefficients(opt_.omega);
}

void Firefly::initialize(const Bounds& bounds, std::size_t budget_evals, Rng& rng) {
  bounds_ = bounds;
  rng_ = &rng;
  n_ = static_cast<std::size_t>(opt_.population);
  const auto d = static_cast<long>(bounds.size());
  lb_ = Eigen::Map<const Eigen::VectorXd>(bounds.lower.data(), d);
  ub_ = Eigen::Map<const Eigen::VectorXd>(bounds.upper.data(), d);
  range_ = ub_ - lb_;
  origin_ = opt_.origin == "lower"    ? lb_
            : opt_.origin == "upper"  ? ub_
            : opt_.origin == "centre" ? Eigen::VectorXd(0.5 * (lb_ + ub_))
                                      : Eigen::VectorXd::Zero(d);
  // D13: G generations in total, the initial population counting as generation 1.
  total_generations_ = std::max<std::size_t>(1, budget_evals / n_);
  generation_ = 0;
  initialised_ = false;
}

double Firefly::alpha_at(std::size_t g) const {
  const double gd = static_cast<double>(g);
  if (opt_.alpha_schedule == "geometric") return opt_.alpha * std::pow(opt_.alpha_theta, gd);
  if (opt_.alpha_schedule == "yang") {
    const double q = std::pow(opt_.alpha_end / 0.9, 1.0 / static_cast<double>(total_generations_));
    return opt_.alpha * std::pow(q, gd);
  }
  return opt_.alpha;
}

void Firefly::visit_order(std::vector<std::size_t>& order) const {
  order.resize(n_);
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (opt_.order == "brightest_first")
    std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return brighter(slot(a), slot(b)); });
  else if (opt_.order == "brightest_last")
    std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return brighter(slot(b), slot(a)); });
}

Eigen::MatrixXd Firefly::ask() {
  const auto d = static_cast<long>(bounds_.size());
  Eigen::MatrixXd out(d, static_cast<long>(n_));
  if (!initialised_) {  // D15: initial population first, i = 0..n-1, k = 0..D-1
    for (std::size_t i = 0; i < n_; ++i)
      for (long k = 0; k < d; ++k) out(k, static_cast<long>(i)) = rng_->uniform(lb_[k], ub_[k]);
    if (!start_point().empty()) out.col(0) = Eigen::Map<const Eigen::VectorXd>(start_point().data(), d);  // a warm start: firefly 0
    return out;
  }
  const double alpha = alpha_at(generation_ + 1);
  const bool normalised = opt_.distance == "normalised";
  std::vector<std::size_t> order;
  visit_order(order);
  Eigen::VectorXd y(d), m(d), next(d);
  for (std::size_t i = 0; i < n_; ++i) {
    const std::size_t si = slot(i);
    const auto xi = X_.col(static_cast<long>(si));
    y = xi;
    bool moved = false;
    // Moves toward every brighter firefly of the start-of-generation snapshot (D5), each
    // starting where the previous one ended; r from the current point y (§1.4).
    for (std::size_t j : order) {
      const std::size_t sj = slot(j);
      if (!brighter(sj, si)) continue;
      const auto xj = X_.col(static_cast<long>(sj));
      double r2 = 0.0;
      for (long k = 0; k < d; ++k) {
        const double diff = normalised ? (range_[k] > 0.0 ? (y[k] - xj[k]) / range_[k] : 0.0) : y[k] - xj[k];
        r2 += diff * diff;
      }
      const double rm = opt_.exponent == 2.0 ? r2 : (opt_.exponent == 1.0 ? std::sqrt(r2) : std::pow(r2, opt_.exponent / 2.0));
      const double beta = (opt_.beta0 - opt_.beta_min) * std::exp(-opt_.gamma * rm) + opt_.beta_min;
      for (long k = 0; k < d; ++k) y[k] += beta * (xj[k] - y[k]) + alpha * (rng_->uniform() - 0.5) * range_[k];
      moved = true;
    }
    if (!moved && opt_.brightest == "random_walk")  // D7
      for (long k = 0; k < d; ++k) y[k] += alpha * (rng_->uniform() - 0.5) * range_[k];
    m = y - xi;  // the net FA displacement of this generation (D8)
    // The update. Each form is eq. (5) rearranged as (x(t) + m) + memory term, so that with
    // Omega = 1 (c = 1, 0, 0, 0) the memory term of positions and anchored is exactly 0 and FOFA
    // reproduces FA bit for bit. Displacements at Omega = 1 is v(t+1) = v(t) + m: undamped
    // momentum, not FA.
    if (opt_.memory == "none") {
      next = xi + m;
    } else if (opt_.memory == "positions") {
      // o + sum_k c_k (x(t+1-k) - o) + m, the paper's form in the frame of origin o (D14).
      const auto& H0 = H_[0].col(static_cast<long>(si));
      next = (xi + m) + ((c_[0] - 1.0) * (H0 - origin_) + c_[1] * (H_[1].col(static_cast<long>(si)) - origin_) +
                         c_[2] * (H_[2].col(static_cast<long>(si)) - origin_) +
                         c_[3] * (H_[3].col(static_cast<long>(si)) - origin_));
    } else if (opt_.memory == "anchored") {
      // (c1 + 1 - S) x(t) + c2 x(t-1) + c3 x(t-2) + c4 x(t-3) + m: weights sum to 1 (D9).
      const auto& H0 = H_[0].col(static_cast<long>(si));
      next = (xi + m) + (c_[1] * (H_[1].col(static_cast<long>(si)) - H0) + c_[2] * (H_[2].col(static_cast<long>(si)) - H0) +
                         c_[3] * (H_[3].col(static_cast<long>(si)) - H0));
    } else {  // displacements: v(t+1) = sum_k c_k v(t+1-k) + m, x(t+1) = x(t) + v(t+1)
      next = xi + (c_[0] * V_[0].col(static_cast<long>(si)) + c_[1] * V_[1].col(static_cast<long>(si)) +
                   c_[2] * V_[2].col(static_cast<long>(si)) + c_[3] * V_[3].col(static_cast<long>(si)) + m);
    }
    for (long k = 0; k < d; ++k) next[k] = std::clamp(next[k], lb_[k], ub_[k]);  // D6: clip after the full update
    out.col(static_cast<long>(i)) = next;
  }
  return out;
}

void Firefly::tell(const Eigen::MatrixXd& X, std::span<const double> f, std::span<const double> v) {
  const auto d = static_cast<long>(bounds_.size());
  Eigen::MatrixXd stored(d, static_cast<long>(n_));
  Eigen::VectorXd values(static_cast<long>(n_)), violations(static_cast<long>(n_));
  for (std::size_t i = 0; i < n_; ++i) {
    stored.col(static_cast<long>(slot(i))) = X.col(static_cast<long>(i));
    values[static_cast<long>(slot(i))] = std::isnan(f[i]) ? std::numeric_limits<double>::infinity() : f[i];
    violations[static_cast<long>(slot(i))] = v[i];
  }
  if (!initialised_) {
    // D10: positions history padded with x(0); displacements start at rest.
    for (auto& h : H_) h = stored;
    for (auto& v : V_) v = Eigen::MatrixXd::Zero(d, static_cast<long>(n_));
    initialised_ = true;
  } else {
    for (int k = 3; k > 0; --k) H_[k] = H_[k - 1], V_[k] = V_[k - 1];
    H_[0] = stored;
    V_[0] = stored - X_;  // the actual displacement, after clipping (§2.5 b)
    ++generation_;
  }
  X_ = std::move(stored);
  F_ = std::move(values);
  V_viol_ = std::move(violations);
}

namespace {
const OptimizerRegistrar fa_registrar{make_entry<Firefly, FireflyOptions>(
    "fa", "firefly algorithm (Yang), n evaluations per generation, snapshot targets", FireflyOptions::fa_defaults())};
const OptimizerRegistrar fofa_registrar{make_entry<Firefly, FireflyOptions>(
    "fofa", "fractional-order firefly algorithm (the paper's eq. 5; Table 2 defaults)", FireflyOptions::fofa_defaults())};
}  // namespace

}  // namespace gaintune
