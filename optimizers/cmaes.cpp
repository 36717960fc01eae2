#include "optimizers/cmaes.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/registry.hpp"

namespace gaintune {

const OptionTable<CmaesOptions>& CmaesOptions::table(const std::string&) {
  using O = CmaesOptions;
  static const auto t = OptionTable<O>("optimizer cmaes")
                            .integer("lambda", &O::lambda, 0, 1000000, "population; 0 = 4 + floor(3 ln n)")
                            .real("sigma0", &O::sigma0, 1e-12, 1e12, "initial step size (working units)")
                            .boolean("normalize", &O::normalize, "work in the range-normalised box [0, 1]^n")
                            .real("x0_inner", &O::x0_inner, 0.0, 1.0, "initial mean uniform in this central fraction of the box")
                            .real("tol_x", &O::tol_x, 0.0, 1.0, "step-size tolerance")
                            .real("tol_fun", &O::tol_fun, 0.0, 1e12, "function-value tolerance")
                            .real("max_condition", &O::max_condition, 1.0, 1e300, "condition-number limit of C")
                            .boolean("ipop", &O::ipop, "IPOP: restart with a larger population on stagnation")
                            .integer("max_restarts", &O::max_restarts, 0, 1000, "IPOP restarts at most")
                            .real("ipop_factor", &O::ipop_factor, 1.0, 100.0, "population multiplier per restart")
                            .real("bound_penalty", &O::bound_penalty, 0.0, 1e12, "ranking penalty on the distance to the box");
  return t;
}

Cmaes::Cmaes(CmaesOptions options, std::string name) : opt_(options), name_(std::move(name)) {
  CmaesOptions::table(name_).validate(opt_);
}

Eigen::VectorXd Cmaes::to_raw(const Eigen::VectorXd& u) const {
  return opt_.normalize ? Eigen::VectorXd(lb_ + u.cwiseProduct(range_)) : u;
}

void Cmaes::initialize(const Bounds& bounds, std::size_t, Rng& rng) {
  rng_ = &rng;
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
  start(opt_.lambda > 0 ? opt_.lambda : 4 + static_cast<int>(std::floor(3.0 * std::log(static_cast<double>(n_)))));
}

void Cmaes::start(int lambda) {
  const double n = n_;
  lambda_ = std::max(2, lambda);
  lambda_history_.push_back(lambda_);
  mu_ = lambda_ / 2;
  // Hansen's Table 1: log-weights, mu_eff and the learning rates.
  w_.resize(mu_);
  for (int i = 0; i < mu_; ++i) w_[i] = std::log((lambda_ + 1.0) / 2.0) - std::log(i + 1.0);
  w_ /= w_.sum();
  mueff_ = 1.0 / w_.squaredNorm();
  cs_ = (mueff_ + 2.0) / (n + mueff_ + 5.0);
  ds_ = 1.0 + 2.0 * std::max(0.0, std::sqrt((mueff_ - 1.0) / (n + 1.0)) - 1.0) + cs_;
  cc_ = (4.0 + mueff_ / n) / (n + 4.0 + 2.0 * mueff_ / n);
  c1_ = 2.0 / ((n + 1.3) * (n + 1.3) + mueff_);
  cmu_ = std::min(1.0 - c1_, 2.0 * (mueff_ - 2.0 + 1.0 / mueff_) / ((n + 2.0) * (n + 2.0) + mueff_));
  chin_ = std::sqrt(n) * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));
  // Initial mean: uniform in the central x0_inner fraction of the (working) box.
  m_.resize(n_);
  for (int i = 0; i < n_; ++i) {
    const double c = 0.5 * (wlo_[i] + whi_[i]), h = 0.5 * opt_.x0_inner * (whi_[i] - wlo_[i]);
    m_[i] = h > 0.0 ? rng_->uniform(c - h, c + h) : c;
  }
  sigma_ = opt_.sigma0;
  ps_ = Eigen::VectorXd::Zero(n_);
  pc_ = Eigen::VectorXd::Zero(n_);
  C_ = Eigen::MatrixXd::Identity(n_, n_);
  B_ = Eigen::MatrixXd::Identity(n_, n_);
  D_ = Eigen::VectorXd::Ones(n_);
  invsqrtC_ = Eigen::MatrixXd::Identity(n_, n_);
  eigeneval_ = counteval_;
  best_history_.clear();
}

Eigen::MatrixXd Cmaes::ask() {
  Eigen::MatrixXd Z(n_, lambda_);
  for (int k = 0; k < lambda_; ++k)
    for (int i = 0; i < n_; ++i) Z(i, k) = rng_->normal();
  arx_ = (B_ * D_.asDiagonal() * Z * sigma_).colwise() + m_;
  dist2_.resize(lambda_);
  Eigen::MatrixXd out(n_, lambda_);
  for (int k = 0; k < lambda_; ++k) {
    Eigen::VectorXd u = arx_.col(k).cwiseMax(wlo_).cwiseMin(whi_);
    dist2_[k] = (arx_.col(k) - u).squaredNorm();
    Eigen::VectorXd x = to_raw(u);
    for (int i = 0; i < n_; ++i) x[i] = std::clamp(x[i], lb_[i], ub_[i]);  // rounding of lb + u range
    out.col(k) = x;
  }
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

void Cmaes::tell(const Eigen::MatrixXd&, std::span<const double> f) {
  const double n = n_;
  std::vector<double> fit(lambda_);
  for (int k = 0; k < lambda_; ++k) {
    const double v = std::isnan(f[k]) ? std::numeric_limits<double>::infinity() : f[k];
    fit[k] = dist2_[k] > 0.0 ? v + opt_.bound_penalty * dist2_[k] * (1.0 + std::abs(v)) : v;
  }
  std::vector<int> idx(lambda_);
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return fit[a] < fit[b]; });
  counteval_ += lambda_;

  const Eigen::VectorXd xold = m_;
  Eigen::MatrixXd sel(n_, mu_);
  for (int i = 0; i < mu_; ++i) sel.col(i) = arx_.col(idx[i]);
  m_ = sel * w_;
  const Eigen::VectorXd yw = (m_ - xold) / sigma_;
  ps_ = (1.0 - cs_) * ps_ + std::sqrt(cs_ * (2.0 - cs_) * mueff_) * (invsqrtC_ * yw);
  const double psn = ps_.norm();
  const bool hsig = psn / std::sqrt(1.0 - std::pow(1.0 - cs_, 2.0 * static_cast<double>(counteval_) / lambda_)) / chin_ <
                    1.4 + 2.0 / (n + 1.0);
  pc_ = (1.0 - cc_) * pc_ + (hsig ? std::sqrt(cc_ * (2.0 - cc_) * mueff_) : 0.0) * yw;
  const Eigen::MatrixXd artmp = (sel.colwise() - xold) / sigma_;
  C_ = (1.0 - c1_ - cmu_) * C_ + c1_ * (pc_ * pc_.transpose() + (hsig ? 0.0 : cc_ * (2.0 - cc_)) * C_) +
       cmu_ * artmp * w_.asDiagonal() * artmp.transpose();
  sigma_ *= std::exp((cs_ / ds_) * (psn / chin_ - 1.0));
  // Flat fitness: escape a plateau (e.g. a region of equal penalties) by enlarging sigma.
  if (fit[idx[0]] == fit[idx[static_cast<std::size_t>(std::ceil(0.7 * (lambda_ - 1)))]])
    sigma_ *= std::exp(0.2 + cs_ / ds_);
  if (counteval_ - eigeneval_ > lambda_ / (c1_ + cmu_) / n / 10.0) update_eigen();

  // Termination criteria (Hansen's tutorial, Annex B): TolX, TolFun, condition number.
  best_history_.push_back(fit[idx[0]]);
  const std::size_t window = 10 + static_cast<std::size_t>(std::ceil(30.0 * n / lambda_));
  std::string reason;
  const double step = sigma_ * std::max(pc_.cwiseAbs().maxCoeff(), C_.diagonal().cwiseSqrt().maxCoeff());
  if (step < opt_.tol_x) reason = "tol_x";
  if (best_history_.size() >= window) {
    const auto first = best_history_.end() - static_cast<long>(window);
    const double hmax = *std::max_element(first, best_history_.end()), hmin = *std::min_element(first, best_history_.end());
    if (hmax - hmin < opt_.tol_fun && fit[idx.back()] - fit[idx[0]] < opt_.tol_fun) reason = "tol_fun";
  }
  const double dmin = D_.minCoeff(), dmax = D_.maxCoeff();
  if (dmin <= 0.0 || (dmax / dmin) * (dmax / dmin) > opt_.max_condition) reason = "condition";
  if (!C_.allFinite() || !std::isfinite(sigma_)) reason = "numerical";
  if (reason.empty()) return;
  last_stop_ = reason;
  if (opt_.ipop && restarts_ < opt_.max_restarts) {
    ++restarts_;
    start(static_cast<int>(std::lround(lambda_ * opt_.ipop_factor)));
  } else {
    stopped_ = true;
  }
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
    "cmaes", "CMA-ES (Hansen's tutorial defaults), normalised box, optional IPOP restarts")};
}

}  // namespace gaintune
