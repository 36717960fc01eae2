#include "problems/linear_loop/plant.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/error.hpp"
#include "core/parse.hpp"

namespace gaintune::linear_loop {

std::string to_string(Family f) {
  switch (f) {
    case Family::fotd: return "fotd";
    case Family::sotd: return "sotd";
    case Family::lag: return "lag";
    case Family::fourpole: return "fourpole";
    case Family::rhpzero: return "rhpzero";
  }
  return "?";
}

const std::vector<std::string>& family_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (Family f : {Family::fotd, Family::sotd, Family::lag, Family::fourpole, Family::rhpzero}) out.push_back(to_string(f));
    return out;
  }();
  return names;
}

Family family_of(const std::string& name) {
  const auto& names = family_names();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::invalid_argument("plant family '" + name + "'");
  return static_cast<Family>(it - names.begin());
}

Plant::Plant(const PlantSpec& s) : spec_(s) {
  auto need = [](bool ok, const std::string& msg) {
    if (!ok) throw InputError("problem pid: " + msg);
  };
  switch (s.family) {
    case Family::fotd:
    case Family::sotd:
      need(s.T > 0.0 && s.T <= 1e4, "T: " + format_exact(s.T) + " outside (0, 10000] (T <= 0 is an unstable or static plant, not supported)");
      need(s.L > 0.0 && s.L <= 1e3, "L: " + format_exact(s.L) + " outside (0, 1000] (a delay-free first/second-order plant has no finite optimum; use plant=lag)");
      lags_.assign(s.family == Family::fotd ? 1 : 2, s.T);
      delay_ = s.L;
      break;
    case Family::lag:
      need(s.n >= 1 && s.n <= 8, "n: " + std::to_string(s.n) + " outside [1, 8]");
      lags_.assign(static_cast<std::size_t>(s.n), 1.0);
      break;
    case Family::fourpole:
      need(s.alpha > 0.0 && s.alpha <= 1.0, "alpha: " + format_exact(s.alpha) + " outside (0, 1] for plant=fourpole");
      lags_ = {1.0, s.alpha, s.alpha * s.alpha, s.alpha * s.alpha * s.alpha};
      break;
    case Family::rhpzero:
      need(s.alpha > 0.0 && s.alpha <= 10.0, "alpha: " + format_exact(s.alpha) + " outside (0, 10] for plant=rhpzero");
      lags_.assign(3, 1.0);
      zero_ = -s.alpha;
      break;
  }
  std::sort(lags_.begin(), lags_.end(), std::greater<>());
  lag_sum_ = std::accumulate(lags_.begin(), lags_.end(), 0.0);
}

std::complex<double> Plant::response(double w) const {
  std::complex<double> p(1.0, zero_ * w);
  for (double tau : lags_) p /= std::complex<double>(1.0, tau * w);
  if (delay_ > 0.0) p *= std::polar(1.0, -w * delay_);
  return p;
}

std::string Plant::description() const {
  std::string num = zero_ == 0.0 ? "1" : "(1 - " + format_exact(-zero_) + " s)";
  if (delay_ > 0.0) num = "e^(-" + format_exact(delay_) + " s)";
  std::string den;
  for (double tau : lags_) den += "(1 + " + format_exact(tau) + " s)";
  return num + " / " + den;
}

void Plant::state_space(Eigen::MatrixXd& A, Eigen::VectorXd& B, Eigen::RowVectorXd& C, double& D) const {
  // The cascade in the order of the time constants (the product does not depend on it).
  const auto n = static_cast<long>(lags_.size());
  A = Eigen::MatrixXd::Zero(n, n);
  B = Eigen::VectorXd::Zero(n);
  C = Eigen::RowVectorXd::Zero(n);
  for (long i = 0; i < n; ++i) {
    const double inv = 1.0 / lags_[static_cast<std::size_t>(i)];
    A(i, i) = -inv;
    if (i > 0) A(i, i - 1) = inv;
  }
  B[0] = 1.0 / lags_[0];
  // y = x_n + z x_n', x_n' = (x_(n-1) - x_n) / tau_n (x_0 = u for n = 1).
  const double invn = 1.0 / lags_.back();
  C[n - 1] = 1.0 - zero_ * invn;
  D = 0.0;
  if (n > 1) C[n - 2] = zero_ * invn;
  else D = zero_ * invn;
}

DiscretePlant discretise(const Plant& plant, double h, std::size_t delay_steps) {
  Eigen::MatrixXd A;
  Eigen::VectorXd B;
  Eigen::RowVectorXd C;
  double D = 0.0;
  plant.state_space(A, B, C, D);
  return discretise(A, B, C, D, h, delay_steps);
}

DiscretePlant discretise(const Eigen::MatrixXd& A, const Eigen::VectorXd& B, const Eigen::RowVectorXd& C, double D, double h,
                         std::size_t delay_steps) {
  DiscretePlant d;
  d.C = C, d.D = D;
  const auto n = A.rows();
  // exp([[A, B], [0, 0]] h) = [[Phi, Gamma], [0, 1]]: the exact ZOH pair (Van Loan).
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);
  M.topLeftCorner(n, n) = A * h;
  M.topRightCorner(n, 1) = B * h;
  const Eigen::MatrixXd E = M.exp();
  d.Phi = E.topLeftCorner(n, n);
  d.Gamma = E.topRightCorner(n, 1);
  d.delay_steps = delay_steps;
  return d;
}

Fotd Plant::fotd_tangent() const {
  if (spec_.family == Family::fotd) return {1.0, delay_, lags_[0]};
  // The unit step response on a fine grid (exact at the samples, ZOH of a constant input).
  const double h = residence_time() / 4000.0;
  const DiscretePlant d = discretise(*this, h, 0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(d.Phi.rows());
  double best_slope = -1.0, t_best = 0.0, y_best = 0.0, t63 = -1.0, y_prev = 0.0;
  for (std::size_t k = 1; k < 200000 && t63 < 0.0; ++k) {
    x = d.Phi * x + d.Gamma;  // delay-free response, shifted by the delay below
    const double y = d.C.dot(x) + d.D;
    const double slope = (y - y_prev) / h;
    const double t = (static_cast<double>(k) - 0.5) * h + delay_;  // the delay shifts the response
    if (slope > best_slope) best_slope = slope, t_best = t, y_best = 0.5 * (y + y_prev);
    if (y >= 0.63 * gain()) t63 = static_cast<double>(k) * h + delay_;
    y_prev = y;
  }
  const double L = t_best - y_best / best_slope;
  return {gain(), L, t63 - L};
}

Plant::HalfRule Plant::half_rule(int order) const {
  // Skogestad (2003): the largest neglected time constant is split half to the delay and half
  // to the smallest retained one; the smaller ones and an inverse-response time (RHP zero)
  // go to the delay.
  HalfRule r{gain(), delay_ + (zero_ < 0.0 ? -zero_ : 0.0), lags_[0], 0.0};
  const std::size_t keep = static_cast<std::size_t>(order);
  if (lags_.size() > keep) {
    const double split = lags_[keep] / 2.0;
    (keep == 1 ? r.tau1 : r.tau2) += split;
    r.theta += split;
    for (std::size_t i = keep + 1; i < lags_.size(); ++i) r.theta += lags_[i];
  }
  if (keep >= 2 && lags_.size() >= 2) r.tau2 += lags_[1];
  return r;
}

}  // namespace gaintune::linear_loop
