#include "optimizers/cmaes.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"
#include "core/registry.hpp"

namespace gaintune {

const OptionTable<CmaesOptions>& CmaesOptions::table(const std::string&) {
  static const auto t = cmaes_option_table<CmaesOptions>("optimizer cmaes");
  return t;
}

Cmaes::Cmaes(CmaesOptions options, std::string name) : opt_(options), name_(std::move(name)) {
  CmaesOptions::table(name_).validate(opt_);
  if (opt_.ipop && opt_.restarts == "bipop")
    throw InputError("optimizer " + name_ + ": ipop=true and restarts=bipop: give one restart strategy (ipop=true is restarts=ipop)");
  if (opt_.ipop) opt_.restarts = "ipop";
  opt_.ipop = opt_.restarts == "ipop";
}

Eigen::VectorXd Cmaes::to_raw(const Eigen::VectorXd& u) const {
  return opt_.normalize ? Eigen::VectorXd(lb_ + u.cwiseProduct(range_)) : u;
}

void Cmaes::initialize(const Bounds& bounds, std::size_t budget_evals, Rng& rng) {
  rng_ = &rng;
  budget_ = static_cast<long>(std::min<std::size_t>(budget_evals, 1u << 30));
  n_ = static_cast<int>(bounds.size());
  lb_ = Eigen::Map<const Eigen::VectorXd>(bounds.lower.data(), n_);
  ub_ = Eigen::Map<const Eigen::VectorXd>(bounds.upper.data(), n_);
  range_ = ub_ - lb_;
  wlo_ = opt_.normalize ? Eigen::VectorXd::Zero(n_) : lb_;
  whi_ = opt_.normalize ? Eigen::VectorXd::Ones(n_) : ub_;
  restarts_ = 0;
  stopped_ = false;
  lambda_history_.clear();
  counteval_ = 0;
  lambda0_ = lambda_large_ = opt_.lambda > 0 ? opt_.lambda : 4 + static_cast<int>(std::floor(3.0 * std::log(static_cast<double>(n_))));
  large_runs_ = 0;
  evals_large_ = evals_small_ = run_start_ = 0;
  small_run_ = false;
  begin_run(lambda0_, opt_.sigma0);
  // A warm start (docs/optimizers.md): the first run's mean, and its first candidate (a zero
  // step, so the start is evaluated and ranked like any sample). Restarts draw their means.
  injected_.reset();
  if (!start_point().empty()) {
    m_ = to_working(Eigen::Map<const Eigen::VectorXd>(start_point().data(), n_));
    injected_ = m_;
  }
}

Eigen::VectorXd Cmaes::to_working(const Eigen::VectorXd& x) const {
  if (!opt_.normalize) return x;
  Eigen::VectorXd u(n_);
  for (int i = 0; i < n_; ++i) u[i] = range_[i] > 0.0 ? (x[i] - lb_[i]) / range_[i] : 0.0;
  return u;
}

void Cmaes::inject(const Eigen::VectorXd& x) { injected_ = to_working(x); }

void Cmaes::begin_run(int lambda, double sigma) {
  const double n = n_;
  run_start_ = counteval_;
  sigma_start_ = sigma;
  lambda_ = std::max(2, lambda);
  lambda_history_.push_back(lambda_);
  mu_ = lambda_ / 2;
  // Hansen's tutorial, Table 1: w'_i = ln((lambda + 1) / 2) - ln i for i = 1..lambda.
  Eigen::VectorXd wp(lambda_);
  for (int i = 0; i < lambda_; ++i) wp[i] = std::log((lambda_ + 1.0) / 2.0) - std::log(i + 1.0);
  const double pos_sum = wp.head(mu_).sum();
  mueff_ = pos_sum * pos_sum / wp.head(mu_).squaredNorm();
  cs_ = (mueff_ + 2.0) / (n + mueff_ + 5.0);
  ds_ = 1.0 + 2.0 * std::max(0.0, std::sqrt((mueff_ - 1.0) / (n + 1.0)) - 1.0) + cs_;
  cc_ = (4.0 + mueff_ / n) / (n + 4.0 + 2.0 * mueff_ / n);
  c1_ = 2.0 / ((n + 1.3) * (n + 1.3) + mueff_);
  cmu_ = std::min(1.0 - c1_, 2.0 * (mueff_ - 2.0 + 1.0 / mueff_) / ((n + 2.0) * (n + 2.0) + mueff_));
  w_ = Eigen::VectorXd::Zero(lambda_);
  w_.head(mu_) = wp.head(mu_) / pos_sum;
  if (opt_.weights == "active" && lambda_ > mu_) {
    const auto neg = wp.tail(lambda_ - mu_);
    const double neg_sum = -neg.sum();  // sum of |w'_i| over the negative ones
    const double neg_mueff = neg_sum * neg_sum / neg.squaredNorm();
    const double alpha_mu = 1.0 + c1_ / cmu_;
    const double alpha_mueff = 1.0 + 2.0 * neg_mueff / (mueff_ + 2.0);
    const double alpha_posdef = (1.0 - c1_ - cmu_) / (n * cmu_);
    if (neg_sum > 0.0) w_.tail(lambda_ - mu_) = std::min({alpha_mu, alpha_mueff, alpha_posdef}) * neg / neg_sum;
  }
  chin_ = std::sqrt(n) * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));
  // Initial mean: uniform in the central x0_inner fraction of the (working) box.
  m_.resize(n_);
  for (int i = 0; i < n_; ++i) {
    const double c = 0.5 * (wlo_[i] + whi_[i]), h = 0.5 * opt_.x0_inner * (whi_[i] - wlo_[i]);
    m_[i] = h > 0.0 ? rng_->uniform(c - h, c + h) : c;
  }
  sigma_ = sigma;
  ps_ = Eigen::VectorXd::Zero(n_);
  pc_ = Eigen::VectorXd::Zero(n_);
  C_ = Eigen::MatrixXd::Identity(n_, n_);
  B_ = Eigen::MatrixXd::Identity(n_, n_);
  D_ = Eigen::VectorXd::Ones(n_);
  invsqrtC_ = Eigen::MatrixXd::Identity(n_, n_);
  eigeneval_ = counteval_;
  generation_ = 0;
  best_history_.clear();
  median_history_.clear();
}

Eigen::MatrixXd Cmaes::ask() {
  // A generation larger than the budget left is cut to what can be evaluated: the same first
  // columns (drawn column by column), without allocating a population the run never evaluates.
  const int cols = static_cast<int>(std::min<long>(lambda_, std::max<long>(1, budget_ - counteval_)));
  Eigen::MatrixXd Z(n_, cols);
  for (int k = 0; k < cols; ++k)
    for (int i = 0; i < n_; ++i) Z(i, k) = rng_->normal();
  arx_ = (B_ * D_.asDiagonal() * Z * sigma_).colwise() + m_;
  // An injected point (a warm start, a surrogate's minimiser) replaces column 0; its step is
  // shortened to the expected length of a sample's when its Mahalanobis length is larger, so
  // one far point cannot drag the distribution (Hansen 2011, "Injecting external solutions").
  bool exact_start = false;
  if (injected_) {
    Eigen::VectorXd y = (*injected_ - m_) / sigma_;
    const double len = (invsqrtC_ * y).norm();
    if (len > chin_) y *= chin_ / len;
    exact_start = len == 0.0 && !start_point().empty() && generation_ == 0 && restarts_ == 0;
    arx_.col(0) = m_ + sigma_ * y;
  }
  dist2_.resize(cols);
  Eigen::MatrixXd out(n_, cols);
  for (int k = 0; k < cols; ++k) {
    Eigen::VectorXd u = arx_.col(k).cwiseMax(wlo_).cwiseMin(whi_);
    dist2_[k] = (arx_.col(k) - u).squaredNorm();
    Eigen::VectorXd x = to_raw(u);
    for (int i = 0; i < n_; ++i) x[i] = std::clamp(x[i], lb_[i], ub_[i]);  // rounding of lb + u range
    if (exact_start && k == 0) x = Eigen::Map<const Eigen::VectorXd>(start_point().data(), n_);  // the warm start bit for bit
    out.col(k) = x;
  }
  injected_.reset();
  return out;
}

void Cmaes::update_eigen() {
  eigeneval_ = counteval_;
  C_ = C_.triangularView<Eigen::Upper>().toDenseMatrix() +
       C_.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().transpose();  // enforce symmetry
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(C_);
  B_ = es.eigenvectors();
  D_ = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  Eigen::VectorXd inv = D_.unaryExpr([](double v) { return v > 0.0 ? 1.0 / v : 0.0; });
  invsqrtC_ = B_ * inv.asDiagonal() * B_.transpose();
}

void Cmaes::tell(const Eigen::MatrixXd&, std::span<const double> f, std::span<const double> violation) {
  if (static_cast<int>(f.size()) < lambda_) return;  // a generation cut by the budget: the run ends
  const double n = n_;
  // The box penalty of a clipped sample goes onto its value if it is feasible, onto its
  // violation otherwise (so that infeasible samples outside the box do not rank first).
  std::vector<double> fit(lambda_), viol(lambda_);
  for (int k = 0; k < lambda_; ++k) {
    const double v = std::isnan(f[k]) ? std::numeric_limits<double>::infinity() : f[k];
    const bool feasible = violation[k] == 0.0;
    fit[k] = dist2_[k] > 0.0 && feasible ? v + opt_.bound_penalty * dist2_[k] * (1.0 + std::abs(v)) : v;
    viol[k] = dist2_[k] > 0.0 && !feasible ? violation[k] + opt_.bound_penalty * dist2_[k] * (1.0 + violation[k])
                                           : violation[k];
  }
  std::vector<int> idx(lambda_);
  std::iota(idx.begin(), idx.end(), 0);
  // Ranked by the feasibility rules (the box penalty is part of the fitness, constraints are not).
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return feasibility_better(fit[a], viol[a], fit[b], viol[b]); });
  counteval_ += lambda_;
  ++generation_;

  const Eigen::VectorXd xold = m_;
  Eigen::MatrixXd y(n_, lambda_);  // sorted steps (x_i:lambda - m) / sigma
  for (int i = 0; i < lambda_; ++i) y.col(i) = (arx_.col(idx[i]) - xold) / sigma_;
  const Eigen::VectorXd yw = y.leftCols(mu_) * w_.head(mu_);  // c_m = 1: the mean uses the positive weights
  m_ = xold + sigma_ * yw;
  ps_ = (1.0 - cs_) * ps_ + std::sqrt(cs_ * (2.0 - cs_) * mueff_) * (invsqrtC_ * yw);
  const double psn = ps_.norm();
  // h_sigma's bias correction counts the generations of this (re)start, not of the whole run.
  const bool hsig =
      psn / std::sqrt(1.0 - std::pow(1.0 - cs_, 2.0 * static_cast<double>(generation_))) / chin_ < 1.4 + 2.0 / (n + 1.0);
  pc_ = (1.0 - cc_) * pc_ + (hsig ? std::sqrt(cc_ * (2.0 - cc_) * mueff_) : 0.0) * yw;
  // Rank-mu part with the tutorial's w°: negative weights are rescaled by n / |C^-1/2 y|^2.
  Eigen::VectorXd wc = w_;
  for (int i = mu_; i < lambda_; ++i)
    if (wc[i] < 0.0) {
      const double z2 = (invsqrtC_ * y.col(i)).squaredNorm();
      wc[i] *= z2 > 0.0 ? n / z2 : 0.0;
    }
  const double delta_h = hsig ? 0.0 : cc_ * (2.0 - cc_);
  C_ = (1.0 + c1_ * delta_h - c1_ - cmu_ * w_.sum()) * C_ + c1_ * pc_ * pc_.transpose() +
       cmu_ * y * wc.asDiagonal() * y.transpose();
  sigma_ *= std::exp((cs_ / ds_) * (psn / chin_ - 1.0));
  // Flat fitness: escape a plateau (e.g. a region of equal penalties) by enlarging sigma.
  const int q = idx[static_cast<std::size_t>(std::ceil(0.7 * (lambda_ - 1)))];
  if (fit[idx[0]] == fit[q] && viol[idx[0]] == viol[q])
    sigma_ *= std::exp(0.2 + cs_ / ds_);
  if (counteval_ - eigeneval_ > lambda_ / (c1_ + cmu_) / n / 10.0) update_eigen();

  std::vector<double> sorted(lambda_);
  for (int i = 0; i < lambda_; ++i) sorted[i] = fit[idx[i]];
  if (viol[idx[0]] > 0.0) {
    // Constrained and no feasible sample yet: the f-based criteria (equal values, tol_fun,
    // stagnation) start counting when feasibility is reached.
    best_history_.clear();
    median_history_.clear();
  } else {
    best_history_.push_back(sorted.front());
    median_history_.push_back(sorted[static_cast<std::size_t>(lambda_ / 2)]);
  }
  const std::string reason = termination(sorted);
  if (reason.empty()) return;
  last_stop_ = reason;
  restart();
}

void Cmaes::restart() {
  if (opt_.restarts == "none" || restarts_ >= opt_.max_restarts) {
    stopped_ = true;
    return;
  }
  ++restarts_;
  if (opt_.restarts == "ipop") {
    begin_run(static_cast<int>(std::lround(lambda_ * opt_.ipop_factor)), opt_.sigma0);
    return;
  }
  // BIPOP: the evaluations of the run that ended go to its regime (the first run is the large
  // regime's, at the default population); the first restart is large (so that a small
  // population lies in [lambda0, lambda_large / 2]), then the regime that has used fewer.
  (small_run_ ? evals_small_ : evals_large_) += counteval_ - run_start_;
  small_run_ = large_runs_ > 0 && evals_small_ < evals_large_;
  if (!small_run_) {
    lambda_large_ = static_cast<int>(std::lround(lambda0_ * std::pow(2.0, ++large_runs_)));
    begin_run(lambda_large_, opt_.sigma0);
    return;
  }
  const double u = rng_->uniform(), u2 = rng_->uniform();
  const int lambda = static_cast<int>(std::floor(lambda0_ * std::pow(0.5 * lambda_large_ / lambda0_, u * u)));
  begin_run(lambda, opt_.sigma0 * std::pow(10.0, -2.0 * u2));
}

namespace {

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t k = v.size() / 2;
  return v.size() % 2 ? v[k] : 0.5 * (v[k - 1] + v[k]);
}

}  // namespace

std::string Cmaes::termination(const std::vector<double>& sorted_fit) const {
  // Hansen's tutorial, Annex B.3 (and the IPOP paper), in this order of precedence.
  const double n = n_;
  if (!C_.allFinite() || !std::isfinite(sigma_) || !m_.allFinite()) return "numerical";
  const double dmin = D_.minCoeff(), dmax = D_.maxCoeff();
  if (dmin <= 0.0 || (dmax / dmin) * (dmax / dmin) > opt_.max_condition) return "condition";
  // NoEffectCoord: 0.2 standard deviations in a coordinate do not change the mean.
  for (int i = 0; i < n_; ++i)
    if (m_[i] == m_[i] + 0.2 * sigma_ * std::sqrt(C_(i, i))) return "no_effect_coord";
  // NoEffectAxis: 0.1 standard deviations along principal axis (generation mod n) do not change it.
  const int axis = static_cast<int>(generation_ % n_);
  if (m_ == m_ + 0.1 * sigma_ * D_[axis] * B_.col(axis)) return "no_effect_axis";
  if (sigma_ * dmax > opt_.tol_x_up * sigma_start_) return "tol_x_up";
  const std::size_t window = 10 + static_cast<std::size_t>(std::ceil(30.0 * n / lambda_));
  if (best_history_.size() >= window) {
    const auto first = best_history_.end() - static_cast<long>(window);
    const double hmax = *std::max_element(first, best_history_.end()), hmin = *std::min_element(first, best_history_.end());
    if (hmax == hmin) return "equal_fun_values";
    if (hmax - hmin < opt_.tol_fun && sorted_fit.back() - sorted_fit.front() < opt_.tol_fun) return "tol_fun";
  }
  const double step = sigma_ * std::max(pc_.cwiseAbs().maxCoeff(), C_.diagonal().cwiseSqrt().maxCoeff());
  if (step < opt_.tol_x * sigma_start_) return "tol_x";
  // Stagnation: over the last 20 % of the generations (at least 120 + 30 n / lambda, at most
  // 20000), the median of the newest 30 % of the best and of the median values is no better
  // than the median of the oldest 30 %.
  const auto min_len = static_cast<std::size_t>(120.0 + 30.0 * n / lambda_);
  const std::size_t g = best_history_.size();
  if (g >= min_len) {
    const std::size_t len = std::min<std::size_t>(20000, std::max(min_len, g / 5));
    const std::size_t k = std::max<std::size_t>(1, static_cast<std::size_t>(0.3 * static_cast<double>(len)));
    auto stagnant = [&](const std::vector<double>& h) {
      const std::vector<double> old(h.end() - static_cast<long>(len), h.end() - static_cast<long>(len - k));
      const std::vector<double> recent(h.end() - static_cast<long>(k), h.end());
      return median_of(recent) >= median_of(old);
    };
    if (stagnant(best_history_) && stagnant(median_history_)) return "stagnation";
  }
  return "";
}

double Cmaes::memory_estimate(const Problem& problem, std::size_t budget) const {
  // C, B, invsqrt(C), the eigensolver's workspace and the update's temporaries: about 8 n x n
  // matrices; the samples, their clipped copies and the sorted steps: about 4 n x lambda.
  const double n = static_cast<double>(problem.dimension());
  double lambda = opt_.lambda > 0 ? opt_.lambda : 4.0 + std::floor(3.0 * std::log(n));
  if (opt_.restarts == "ipop") lambda *= std::pow(opt_.ipop_factor, opt_.max_restarts);
  if (opt_.restarts == "bipop") lambda *= std::pow(2.0, opt_.max_restarts);
  lambda = std::min(lambda, static_cast<double>(budget));  // ask() never samples more than the budget
  return 8.0 * (8.0 * n * n + 4.0 * n * lambda);
}

void Cmaes::run(EvaluationContext& ctx, Rng& rng) {
  AskTellOptimizer::run(ctx, rng);
  std::string hist;
  for (int l : lambda_history_) hist += (hist.empty() ? "" : ",") + std::to_string(l);
  ctx.note("cmaes_lambda_history", hist);
  ctx.note("cmaes_restarts", std::to_string(restarts_));
  if (!last_stop_.empty()) ctx.note("cmaes_last_stop", last_stop_);
}

namespace {
const OptimizerRegistrar registrar{make_entry<Cmaes, CmaesOptions>(
    "cmaes", "CMA-ES (Hansen's tutorial defaults), normalised box, optional IPOP or BIPOP restarts")};
}

}  // namespace gaintune
