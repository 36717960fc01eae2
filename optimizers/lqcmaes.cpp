#include "optimizers/lqcmaes.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"
#include "core/registry.hpp"

namespace gaintune {

const OptionTable<LqCmaesOptions>& LqCmaesOptions::table(const std::string&) {
  using O = LqCmaesOptions;
  static const auto t =
      cmaes_option_table<O>("optimizer lqcmaes")
          .real("tau", &O::tau, -1.0, 1.0, "Kendall tau between model and true values that ends a generation's true evaluations")
          .real("min_evals_percent", &O::min_evals_percent, 0.0, 100.0, "true evaluations per generation at least 1 + this % of the population")
          .real("max_weight", &O::max_weight, 1.0, 1e6, "regression weight of the best point (the worst used: 1)")
          .real("truncation", &O::truncation, 0.01, 1.0, "the model is fitted to this best fraction of its data")
          .real("max_relative_size", &O::max_relative_size, 1.0, 1000.0,
                "data kept: this many times the full quadratic model's coefficients (at least the population)")
          .real("min_relative_size", &O::min_relative_size, 0.1, 100.0, "a model type once the data exceed this many times its coefficients")
          .boolean("inject", &O::inject, "inject the model's minimiser into the next population");
  return t;
}

// --- the model ---------------------------------------------------------------------------

std::size_t LqModel::df(int type) const {
  return type == 0 ? n_ + 1 : type == 1 ? 2 * n_ + 1 : n_ * (n_ + 3) / 2 + 1;
}

std::size_t LqModel::coefficients() { return df(type_); }

void LqModel::reset() {
  x_.clear();
  f_.clear();
  type_ = 0;
  fitted_ = false;
}

Eigen::VectorXd LqModel::features(const Eigen::VectorXd& x) const {
  Eigen::VectorXd z(static_cast<long>(df(type_)));
  const long n = static_cast<long>(n_);
  z[0] = 1.0;
  z.segment(1, n) = x;
  if (type_ >= 1) z.segment(1 + n, n) = x.cwiseProduct(x);
  if (type_ == 2) {
    long k = 1 + 2 * n;
    for (long i = 0; i < n; ++i)
      for (long j = i + 1; j < n; ++j) z[k++] = x[i] * x[j];
  }
  return z;
}

void LqModel::add(const Eigen::VectorXd& x, double f) {
  if (x_.empty()) n_ = static_cast<std::size_t>(x.size());
  x_.insert(x_.begin(), x);
  f_.insert(f_.begin(), f);
  // The richest model type the data allow (never back until a reset).
  const double used = static_cast<double>(f_.size()) * opt_.truncation;
  while (type_ < 2 && used >= static_cast<double>(df(type_ + 1)) * opt_.min_relative_size) ++type_;
  // Keep the newest max(max_relative_size x df_full, the population) data, and at least
  // what the full model needs.
  const double full = static_cast<double>(df(2));
  const auto keep = static_cast<std::size_t>(std::max({full * opt_.max_relative_size, static_cast<double>(max_absolute_),
                                                       full * opt_.min_relative_size / opt_.truncation}));
  while (f_.size() > keep) {
    x_.pop_back();
    f_.pop_back();
  }
  fitted_ = false;
}

void LqModel::sort_newest(std::size_t count) {
  count = std::min(count, f_.size());
  if (count <= 1) return;
  std::vector<std::size_t> idx(count);
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return f_[a] < f_[b]; });
  std::vector<Eigen::VectorXd> xs;
  std::vector<double> fs;
  for (std::size_t i : idx) xs.push_back(x_[i]), fs.push_back(f_[i]);
  for (std::size_t i = 0; i < count; ++i) x_[i] = std::move(xs[i]), f_[i] = fs[i];
  fitted_ = false;
}

void LqModel::fit() {
  // The best max(df + 2, truncation (size + 1)) data, weighted linearly from max_weight (the
  // best) down to 1, by least squares of minimum norm (the pseudo-inverse's solution).
  const std::size_t d = df(type_);
  const std::size_t m = std::min(f_.size(), std::max(d + 2, static_cast<std::size_t>(opt_.truncation * static_cast<double>(f_.size() + 1))));
  std::vector<std::size_t> idx(f_.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return f_[a] < f_[b]; });
  Eigen::MatrixXd A(static_cast<long>(m), static_cast<long>(d));
  Eigen::VectorXd b(static_cast<long>(m));
  for (std::size_t r = 0; r < m; ++r) {
    const double w = m == 1 ? opt_.max_weight : opt_.max_weight + (1.0 - opt_.max_weight) * static_cast<double>(r) / static_cast<double>(m - 1);
    A.row(static_cast<long>(r)) = w * features(x_[idx[r]]).transpose();
    b[static_cast<long>(r)] = w * f_[idx[r]];
  }
  beta_ = A.completeOrthogonalDecomposition().solve(b);
  fitted_ = true;
}

double LqModel::eval(const Eigen::VectorXd& x) {
  if (f_.empty()) return 0.0;
  if (!fitted_) fit();
  return beta_.dot(features(x));
}

double LqModel::kendall(std::size_t count) {
  count = std::min(count, f_.size());
  if (count < 3) return 0.0;
  std::vector<double> model(count);
  for (std::size_t i = 0; i < count; ++i) model[i] = eval(x_[i]);
  // tau-b: (concordant - discordant) / sqrt((pairs - ties in truth) (pairs - ties in model)).
  double s = 0.0, ties_f = 0.0, ties_m = 0.0;
  for (std::size_t i = 0; i < count; ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const double a = f_[i] - f_[j], b = model[i] - model[j];
      if (a == 0.0) ties_f += 1.0;
      if (b == 0.0) ties_m += 1.0;
      s += static_cast<double>((a > 0) - (a < 0)) * static_cast<double>((b > 0) - (b < 0));
    }
  const double pairs = static_cast<double>(count * (count - 1) / 2);
  const double denominator = std::sqrt((pairs - ties_f) * (pairs - ties_m));
  return denominator > 0.0 ? s / denominator : 0.0;
}

std::vector<double> LqModel::minimiser() {
  if (type_ == 0 || f_.empty()) return {};
  if (!fitted_) fit();
  const long n = static_cast<long>(n_);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (long i = 0; i < n; ++i) H(i, i) = beta_[1 + n + i];
  if (type_ == 2) {
    long k = 1 + 2 * n;
    for (long i = 0; i < n; ++i)
      for (long j = i + 1; j < n; ++j) H(i, j) = H(j, i) = beta_[k++] / 2.0;
  }
  const Eigen::VectorXd x = H.completeOrthogonalDecomposition().solve(-0.5 * beta_.segment(1, n));
  if (!x.allFinite()) return {};
  return {x.data(), x.data() + n};
}

// --- the algorithm -----------------------------------------------------------------------

LqCmaes::LqCmaes(LqCmaesOptions options, std::string name) : opt_(std::move(options)), name_(std::move(name)) {
  LqCmaesOptions::table(name_).validate(opt_);
  if (opt_.min_relative_size / opt_.truncation > opt_.max_relative_size)
    throw InputError("optimizer " + name_ + ": min_relative_size / truncation (" + format_exact(opt_.min_relative_size / opt_.truncation) +
                     ") exceeds max_relative_size (" + format_exact(opt_.max_relative_size) +
                     "): the data kept could not fit the full model (allowed: min_relative_size <= truncation x max_relative_size)");
  Cmaes check(static_cast<const CmaesOptions&>(opt_), name_);  // CMA-ES's own checks (ipop with bipop, ...)
}

double LqCmaes::memory_estimate(const Problem& problem, std::size_t budget) const {
  // CMA-ES's, plus the model's data and its least-squares matrix: about 2 df x df numbers for
  // df = n (n + 3) / 2 + 1 coefficients (the full model), and its decomposition.
  const double n = static_cast<double>(problem.dimension()), df = n * (n + 3.0) / 2.0 + 1.0;
  return Cmaes(static_cast<const CmaesOptions&>(opt_), name_).memory_estimate(problem, budget) +
         8.0 * (3.0 * opt_.max_relative_size * df * df + opt_.max_relative_size * df * (n + 1.0));
}

void LqCmaes::run(EvaluationContext& ctx, Rng& rng) {
  Cmaes cma(static_cast<const CmaesOptions&>(opt_), name_);
  cma.set_objectives(1);
  cma.set_start_point(ctx.start());
  // CMA-ES counts a generation as lambda evaluations; the budget is the context's true ones.
  cma.initialize(ctx.bounds(), std::size_t{1} << 30, rng);
  const Bounds& bounds = ctx.bounds();
  const long n = static_cast<long>(bounds.size());
  // The model works in the box scaled to unit width around its centre (well conditioned).
  Eigen::VectorXd centre(n), scale(n);
  for (long i = 0; i < n; ++i) {
    centre[i] = 0.5 * (bounds.lower[static_cast<std::size_t>(i)] + bounds.upper[static_cast<std::size_t>(i)]);
    const double w = bounds.upper[static_cast<std::size_t>(i)] - bounds.lower[static_cast<std::size_t>(i)];
    scale[i] = w > 0.0 ? w : 1.0;
  }
  LqModel model(opt_);
  std::size_t generations = 0;
  while (!ctx.should_stop() && !cma.converged()) {
    const Eigen::MatrixXd X = cma.ask();
    const long lambda = X.cols();
    Eigen::MatrixXd U(n, lambda);
    for (long k = 0; k < lambda; ++k) U.col(k) = (X.col(k) - centre).cwiseQuotient(scale);
    // A larger population (an IPOP or a large BIPOP restart) starts a new model.
    if (static_cast<std::size_t>(lambda) > model.max_absolute_size()) {
      if (model.max_absolute_size() > 0) model.reset();
      model.set_max_absolute_size(static_cast<std::size_t>(lambda));
    }
    std::vector<double> f(static_cast<std::size_t>(lambda), 0.0);
    std::vector<unsigned char> evaluated(static_cast<std::size_t>(lambda), 0);
    std::size_t done = 0;
    auto number = static_cast<std::size_t>(
        1.0 + std::max(static_cast<double>(lambda) * opt_.min_evals_percent / 100.0, 3.0 / opt_.truncation - static_cast<double>(model.size())));
    bool out_of_budget = false;
    while (done < static_cast<std::size_t>(lambda)) {
      // The unevaluated candidates in the model's order, until `number` are evaluated.
      std::vector<long> order(static_cast<std::size_t>(lambda));
      std::iota(order.begin(), order.end(), 0L);
      if (model.size() > 1) {
        std::vector<double> m(static_cast<std::size_t>(lambda));
        for (long k = 0; k < lambda; ++k) m[static_cast<std::size_t>(k)] = model.eval(U.col(k));
        std::stable_sort(order.begin(), order.end(), [&](long a, long b) { return m[static_cast<std::size_t>(a)] < m[static_cast<std::size_t>(b)]; });
      }
      std::vector<long> batch;
      for (long k : order)
        if (!evaluated[static_cast<std::size_t>(k)] && done + batch.size() < std::min<std::size_t>(number, static_cast<std::size_t>(lambda)))
          batch.push_back(k);
      Eigen::MatrixXd B(n, static_cast<long>(batch.size()));
      for (std::size_t j = 0; j < batch.size(); ++j) B.col(static_cast<long>(j)) = X.col(batch[j]);
      std::vector<double> fb(batch.size()), vb(batch.size());
      const std::size_t got = ctx.evaluate_batch(B, fb, vb);
      for (std::size_t j = 0; j < got; ++j) {
        const auto k = static_cast<std::size_t>(batch[j]);
        f[k] = fb[j];
        evaluated[k] = 1;
        model.add(U.col(batch[j]), fb[j]);
      }
      done += got;
      if (got < batch.size()) {
        out_of_budget = true;
        break;
      }
      model.sort_newest(done);
      const auto for_tau = static_cast<std::size_t>(
          std::max(15.0, std::min(1.2 * static_cast<double>(done), 0.75 * static_cast<double>(lambda))));
      if (model.kendall(for_tau) >= opt_.tau) break;
      number += (number + 1) / 2;
    }
    if (out_of_budget) break;
    std::vector<double> values = f;
    if (done < static_cast<std::size_t>(lambda)) {
      // The model's values for all, shifted so that the smallest is the best true value.
      double best_true = std::numeric_limits<double>::infinity(), best_model = best_true;
      for (long k = 0; k < lambda; ++k) {
        values[static_cast<std::size_t>(k)] = model.eval(U.col(k));
        best_model = std::min(best_model, values[static_cast<std::size_t>(k)]);
        if (evaluated[static_cast<std::size_t>(k)]) best_true = std::min(best_true, f[static_cast<std::size_t>(k)]);
      }
      for (auto& v : values) v = v - best_model + best_true;
    }
    const std::vector<double> violations(static_cast<std::size_t>(lambda), 0.0);
    cma.tell(X, values, violations);
    ++generations;
    if (opt_.inject) {
      const std::vector<double> u = model.minimiser();
      if (!u.empty()) {
        Eigen::VectorXd x(n);
        for (long i = 0; i < n; ++i)
          x[i] = std::clamp(centre[i] + scale[i] * u[static_cast<std::size_t>(i)], bounds.lower[static_cast<std::size_t>(i)],
                            bounds.upper[static_cast<std::size_t>(i)]);
        cma.inject(x);
      }
    }
  }
  if (cma.converged()) ctx.mark_converged(cma.convergence_detail());
  ctx.note("lqcmaes_generations", std::to_string(generations));
  ctx.note("lqcmaes_model_coefficients", std::to_string(model.size() ? model.coefficients() : 0));
}

namespace {
const OptimizerRegistrar registrar{make_entry<LqCmaes, LqCmaesOptions>(
    "lqcmaes", "lq-CMA-ES: CMA-ES with a linear-quadratic global surrogate (Hansen 2019); IPOP and BIPOP restarts as cmaes")};
}

}  // namespace gaintune
