#include "problems/lti/model.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/parse.hpp"
#include "problems/linear_loop/loop.hpp"

namespace gaintune::lti {

Polynomial parse_polynomial(const std::string& text, const std::string& what) {
  if (text.empty()) throw InputError(what + ": empty (coefficients, highest power first, joined by '+': 1+4+6+4+1)");
  // Joined by '+'; a '-' inside an item starts the next (negative) coefficient: "1+1-2" is
  // s^2 + s - 2, as "1+1+-2" is.
  std::vector<std::string> items;
  for (const std::string& part : split_list(text)) {
    std::size_t start = 0;
    for (std::size_t i = 1; i < part.size(); ++i)
      if (part[i] == '-' && part[i - 1] != 'e' && part[i - 1] != 'E' && part[i - 1] != '-' && part[i - 1] != '+') {
        items.push_back(part.substr(start, i - start));
        start = i;
      }
    items.push_back(part.substr(start));
  }
  Polynomial p;
  for (const std::string& item : items) {
    const double v = parse_double(item, what);
    if (!std::isfinite(v)) throw InputError(what + ": " + quote_text(item) + " is not a finite number");
    p.push_back(v);
  }
  check_leading(p, what);
  return p;
}

void check_leading(const Polynomial& p, const std::string& what) {
  if (p.empty() || p.front() == 0.0)
    throw InputError(what + ": the leading coefficient is 0 (give the coefficients from the highest power with a non-zero one first)");
}

Polynomial multiply(const Polynomial& a, const Polynomial& b) {
  Polynomial out(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) out[i + j] += a[i] * b[j];
  return out;
}

Polynomial add(const Polynomial& a, const Polynomial& b) {
  const std::size_t n = std::max(a.size(), b.size());
  Polynomial out(n, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) out[n - a.size() + i] += a[i];
  for (std::size_t i = 0; i < b.size(); ++i) out[n - b.size() + i] += b[i];
  std::size_t lead = 0;  // a cancelled leading term is not a root at infinity
  while (lead + 1 < out.size() && out[lead] == 0.0) ++lead;
  return Polynomial(out.begin() + static_cast<long>(lead), out.end());
}

cplx evaluate(const Polynomial& p, cplx s) {
  cplx v = 0.0;
  for (double c : p) v = v * s + c;
  return v;
}

std::vector<cplx> roots(const Polynomial& p) {
  std::size_t zeros = 0;  // trailing zero coefficients: exact roots at 0
  while (zeros + 1 < p.size() && p[p.size() - 1 - zeros] == 0.0) ++zeros;
  std::vector<cplx> out(zeros, cplx(0.0, 0.0));
  const std::size_t n = p.size() - 1 - zeros;  // degree of the rest
  if (n == 0) return out;
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(static_cast<long>(n), static_cast<long>(n));
  for (std::size_t j = 0; j < n; ++j) companion(0, static_cast<long>(j)) = -p[j + 1] / p[0];
  for (std::size_t i = 1; i < n; ++i) companion(static_cast<long>(i), static_cast<long>(i - 1)) = 1.0;
  const Eigen::EigenSolver<Eigen::MatrixXd> es(companion, false);
  for (long i = 0; i < es.eigenvalues().size(); ++i) out.push_back(es.eigenvalues()[i]);
  return out;
}

std::string to_text(const Polynomial& p) {
  std::string out;
  const std::size_t n = p.size() - 1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double c = p[i];
    if (c == 0.0) continue;
    const std::size_t power = n - i;
    const double mag = std::abs(c);
    out += out.empty() ? (c < 0 ? "-" : "") : (c < 0 ? " - " : " + ");
    if (mag != 1.0 || power == 0) out += format_exact(mag) + (power ? " " : "");
    if (power == 1) out += "s";
    if (power > 1) out += "s^" + std::to_string(power);
  }
  return out.empty() ? "0" : out;
}

cplx TransferFunction::response(double w) const {
  const cplx s(0.0, w);
  return evaluate(num, s) / evaluate(den, s) * std::polar(1.0, -w * delay);
}

int TransferFunction::integrators() const {
  auto trailing = [](const Polynomial& p) {
    int z = 0;
    while (static_cast<std::size_t>(z) + 1 < p.size() && p[p.size() - 1 - static_cast<std::size_t>(z)] == 0.0) ++z;
    return z;
  };
  return trailing(den) - trailing(num);
}

double TransferFunction::static_gain() const {
  // The lowest non-zero coefficients of num and den (s^m P(s) at 0, or 0 for zeros at 0).
  const int m = integrators();
  auto lowest = [](const Polynomial& p) {
    for (std::size_t i = p.size(); i-- > 0;)
      if (p[i] != 0.0) return p[i];
    return 0.0;
  };
  return m < 0 ? 0.0 : lowest(num) / lowest(den);
}

int TransferFunction::unstable_poles() const {
  int n = 0;
  for (const cplx& p : poles()) n += p.real() > 0.0;
  return n;
}

std::string TransferFunction::description() const {
  std::string s = "(" + to_text(num) + ") / (" + to_text(den) + ")";
  if (delay > 0.0) s += " e^(-" + format_exact(delay) + " s)";
  return s;
}

TransferFunction make_transfer_function(const std::string& num, const std::string& den, double delay, const std::string& what) {
  return make_transfer_function(parse_polynomial(num, what + ": num"), parse_polynomial(den, what + ": den"), delay, what);
}

TransferFunction make_transfer_function(Polynomial num, Polynomial den, double delay, const std::string& what) {
  check_leading(num, what + ": num");
  check_leading(den, what + ": den");
  TransferFunction tf;
  tf.num = std::move(num);
  tf.den = std::move(den);
  if (tf.num.size() > tf.den.size())
    throw InputError(what + ": num has degree " + std::to_string(tf.num.size() - 1) + ", den " + std::to_string(tf.den.size() - 1) +
                     ": the plant is improper (deg num > deg den); it must be proper");
  if (tf.den.size() == 1) throw InputError(what + ": den: a static gain (deg den = 0) has no dynamics to control");
  if (!(delay >= 0.0) || !std::isfinite(delay)) throw InputError(what + ": delay: " + format_exact(delay) + " must be a finite number >= 0");
  if (tf.num.size() == tf.den.size() && delay > 0.0)
    throw InputError(what + ": delay: a biproper plant (deg num = deg den, direct feedthrough) with a delay is not supported "
                     "(its Nyquist curve turns without end at high frequency); give delay = 0 or a strictly proper plant");
  tf.delay = delay;
  check_scaling(tf, what);
  return tf;
}

void check_roots_scaling(const std::vector<cplx>& roots, const std::string& what, const char* kind) {
  for (const cplx& r : roots) {
    const double m = std::abs(r);
    if (!std::isfinite(m))
      throw InputError(what + ": the plant is badly scaled: its " + kind + " overflow (coefficients near 1e308?); rescale its units or time");
    if (m != 0.0 && (m < kMinRootMagnitude || m > kMaxRootMagnitude))
      throw InputError(what + ": the plant is badly scaled: a " + kind + " of magnitude " + format_exact(m) +
                       " rad/s, outside [1e-8, 1e8] (nonzero poles and zeros; docs/lti.md, \"Limits\"); rescale its time unit");
  }
}

namespace {

/// The roots of p, refused unless their product is p's (|a_n / a_0| over the roots that are not
/// exact zeros, within 3 decades): a polynomial such as s^8 + 1e-100 has roots of 1e-12.5 that
/// the eigenvalue solver returns as 0, and would be analysed as an eightfold integrator.
std::vector<cplx> checked_roots(const Polynomial& p, const std::string& what, const char* kind) {
  const std::vector<cplx> r = roots(p);
  check_roots_scaling(r, what, kind);
  std::size_t last = p.size() - 1;
  while (last > 0 && p[last] == 0.0) --last;  // exact zeros at s = 0
  double log_product = 0.0;
  std::size_t nonzero = 0;
  for (const cplx& z : r)
    if (std::abs(z) != 0.0) log_product += std::log10(std::abs(z)), ++nonzero;
  if (last > 0 && (nonzero != last || std::abs(log_product - std::log10(std::abs(p[last] / p[0]))) > 3.0))
    throw InputError(what + ": the plant is badly scaled: its " + kind + "s cannot be computed accurately from " + to_text(p) +
                     " (coefficients spanning too many decades); rescale its time unit");
  return r;
}

}  // namespace

void check_scaling(const TransferFunction& tf, const std::string& what) {
  checked_roots(tf.den, what, "pole");
  checked_roots(tf.num, what, "zero");
  const double gain = std::abs(tf.num[0] / tf.den[0]);
  if (!std::isfinite(gain) || gain < 1e-40 || gain > 1e40)
    throw InputError(what + ": the plant is badly scaled: its leading coefficients' ratio num[0] / den[0] is " + format_exact(gain) +
                     ", outside [1e-40, 1e40]; rescale its units");
}

StateSpace realise(const TransferFunction& tf) {
  // den = a0 s^n + a1 s^(n-1) + ... + an; num padded to n coefficients b1 s^(n-1) + ... + bn.
  const std::size_t n = tf.den.size() - 1;
  const double a0 = tf.den[0];
  StateSpace ss;
  ss.A = Eigen::MatrixXd::Zero(static_cast<long>(n), static_cast<long>(n));
  ss.B = Eigen::VectorXd::Zero(static_cast<long>(n));
  ss.C = Eigen::RowVectorXd::Zero(static_cast<long>(n));
  for (std::size_t j = 0; j < n; ++j) ss.A(0, static_cast<long>(j)) = -tf.den[j + 1] / a0;
  for (std::size_t i = 1; i < n; ++i) ss.A(static_cast<long>(i), static_cast<long>(i - 1)) = 1.0;
  ss.B[0] = 1.0;
  // The strictly proper part num / a0 - D den / a0 (D = num[0] / den[0] when biproper).
  ss.D = tf.feedthrough();
  Polynomial rest(n, 0.0);
  const std::size_t pad = n + 1 - tf.num.size();
  for (std::size_t j = 0; j < tf.num.size(); ++j)
    if (pad + j >= 1) rest[pad + j - 1] += tf.num[j] / a0;
  for (std::size_t j = 1; j <= n; ++j) rest[j - 1] -= ss.D * tf.den[j] / a0;
  for (std::size_t j = 0; j < n; ++j) ss.C[static_cast<long>(j)] = rest[j];
  return ss;
}

double time_scale(const std::vector<cplx>& poles, double delay) {
  double slowest = 0.0;
  for (const cplx& p : poles)
    if (std::abs(p) > 0.0) slowest = std::max(slowest, 1.0 / std::abs(p));
  return (slowest > 0.0 ? slowest : 1.0) + delay;
}

closed_loop::TimeGrid loop_grid(double dt, double horizon, double theta, double delay, const std::string& what) {
  const bool auto_horizon = horizon == 0.0;
  if (auto_horizon) horizon = 20.0 * theta;
  if (dt == 0.0) {
    dt = horizon / 2000.0;
    if (delay > 0.0) dt = delay / std::ceil(delay / dt);
  }
  constexpr std::size_t kMaxSteps = 2000000;
  if (auto_horizon) {
    if (!(horizon / dt <= static_cast<double>(kMaxSteps)))
      throw InputError(what + ": dt: " + format_exact(dt) + " gives more than " + std::to_string(kMaxSteps) +
                       " steps over the automatic horizon " + format_exact(horizon) + " s (a larger dt, or horizon=)");
    horizon = std::max(std::round(horizon / dt), 1.0) * dt;
  }
  return closed_loop::TimeGrid(dt, horizon, 1e4, 1e7, kMaxSteps, what + ": dt", what + ": horizon");
}

Ultimate ultimate_point(const std::function<cplx(double)>& response, double w_lo, double w_hi) {
  const int n = 4000;
  double w_prev = w_lo;
  cplx p_prev = response(w_lo);
  for (int i = 1; i <= n; ++i) {
    const double w = w_lo * std::pow(w_hi / w_lo, static_cast<double>(i) / n);
    const cplx p = response(w);
    if ((p_prev.imag() < 0.0) != (p.imag() < 0.0) && p.real() + p_prev.real() < 0.0) {
      const double wu = linear_loop::bisect_log([&](double v) { return response(v).imag(); }, w_prev, w);
      return {true, 1.0 / std::abs(response(wu)), 2.0 * std::numbers::pi / wu};
    }
    w_prev = w, p_prev = p;
  }
  return {};
}

std::pair<Polynomial, Polynomial> pade(double delay, int order) {
  if (delay == 0.0 || order == 0) return {{1.0}, {1.0}};
  // Q(x) = sum_k c_k x^k, c_k = (2n - k)! n! / ((2n)! k! (n - k)!); e^(-sL) ~ Q(-sL) / Q(sL).
  const int n = order;
  std::vector<double> c(static_cast<std::size_t>(n + 1));
  c[0] = 1.0;
  for (int k = 1; k <= n; ++k) c[static_cast<std::size_t>(k)] = c[static_cast<std::size_t>(k - 1)] * (n - k + 1) / (static_cast<double>(k) * (2 * n - k + 1));
  Polynomial num(static_cast<std::size_t>(n + 1)), den(static_cast<std::size_t>(n + 1));
  for (int k = 0; k <= n; ++k) {  // highest power first: index n - k holds s^k
    const double ck = c[static_cast<std::size_t>(k)] * std::pow(delay, k);
    den[static_cast<std::size_t>(n - k)] = ck;
    num[static_cast<std::size_t>(n - k)] = (k % 2 ? -ck : ck);
  }
  return {num, den};
}

}  // namespace gaintune::lti
