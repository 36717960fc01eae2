#include "problems/pvtol/simulator.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <ostream>

#include "core/parse.hpp"
#include "problems/pvtol/closed_loop.hpp"

namespace gaintune::pvtol {
namespace {

using detail::Model;
using detail::StageOut;
using detail::State;

/// Accumulates the §12 metrics sample by sample (plain sums, §15).
class MetricsAccumulator {
 public:
  MetricsAccumulator(const Scenario& sc, double settle_band)
      : half_(sc.second_half_start()), band_(settle_band) {}

  double add(std::size_t k, double t, const State& X, const Signals& r, const StageOut& u, int mode) {
    const double ep = std::hypot(X[kX] - r.xd, X[kY] - r.yd);
    itae_ += t * ep;
    effort_ += u.u1 * u.u1 + u.u2 * u.u2;
    effort_dev_ += (u.u1 - 1.0) * (u.u1 - 1.0) + u.u2 * u.u2;
    if (k > 0) {  // pair (k-1, k) belongs to the second half when its first sample does
      const double d1 = std::abs(u.u1 - prev_u1_), d2 = std::abs(u.u2 - prev_u2_);
      tv1_ += d1, tv2_ += d2;
      if (k - 1 >= half_) tv1h_ += d1, tv2h_ += d2;
    }
    prev_u1_ = u.u1, prev_u2_ = u.u2;
    if (k >= half_) {
      sum_e2_ += ep * ep;
      max_e_ = std::max(max_e_, ep);
      max_u2_ = std::max(max_u2_, std::abs(u.u2));
      ++n_half_;
    }
    if (ep > band_) last_out_ = t;
    if (mode == 2) ++n_mode2_;
    ++n_;
    return ep;
  }

  Metrics finish(const Scenario& sc, const CostWeights& w, bool failed, double t_fail) const {
    const double dt = sc.dt(), tf = sc.horizon();
    constexpr double inf = std::numeric_limits<double>::infinity();
    Metrics m;
    m.failed = failed;
    m.t_fail = failed ? t_fail : 0.0;
    m.samples = n_;
    m.rms_error = n_half_ ? std::sqrt(sum_e2_ / static_cast<double>(n_half_)) : inf;
    m.max_error = n_half_ ? max_e_ : inf;
    m.max_u2_half = n_half_ ? max_u2_ : inf;
    m.settling_time = failed ? inf : last_out_;
    m.itae = itae_ * dt;
    m.effort = effort_ * dt;
    m.effort_dev = effort_dev_ * dt;
    m.tv_u1 = tv1_, m.tv_u2 = tv2_, m.tv_u1_half = tv1h_, m.tv_u2_half = tv2h_;
    m.mode2_fraction = n_ ? static_cast<double>(n_mode2_) / static_cast<double>(n_) : 0.0;
    // A zero weight drops its term even if the term overflowed (0 * inf would be NaN).
    // (Evaluated as (w v) / d, the order the golden file pins.)
    auto term = [](double weight, double value, double d) { return weight == 0.0 ? 0.0 : weight * value / d; };
    m.cost = failed ? failure_cost(t_fail, tf)
                    : compress_cost(term(w.w_e, m.itae, tf * tf) + term(w.w_u, m.effort_dev, tf) +
                                    term(w.w_tv, m.tv_u1 + m.tv_u2, tf));
    return m;
  }

 private:
  std::size_t half_;
  double band_;
  double itae_ = 0, effort_ = 0, effort_dev_ = 0, tv1_ = 0, tv2_ = 0, tv1h_ = 0, tv2h_ = 0;
  double sum_e2_ = 0, max_e_ = 0, max_u2_ = 0, last_out_ = 0, prev_u1_ = 0, prev_u2_ = 0;
  std::size_t n_ = 0, n_half_ = 0, n_mode2_ = 0;
};

struct NoLog {
  void operator()(std::size_t, double, const State&, const Signals&, const StageOut&, int, double) {}
};

struct SeriesLog {
  std::vector<Sample>& series;
  std::size_t every, last;
  void operator()(std::size_t k, double t, const State& X, const Signals& r, const StageOut& u, int mode, double ep) {
    if (k % every != 0 && k != last) return;
    Sample s;
    s.t = t;
    for (int i = 0; i < kStateSize; ++i) s.state[i] = X[i];
    s.ref = r;
    s.u1 = u.u1, s.u2 = u.u2, s.s1 = u.s1, s.s2 = u.s2, s.th_d = u.th_d, s.ep = ep;
    s.mode = mode;
    series.push_back(s);
  }
};

struct ResidualLog {
  std::span<double> r;
  double c_e, c_u;  // sqrt(w_e dt) / TF, sqrt(w_u dt / TF)
  std::size_t filled = 0;
  void operator()(std::size_t k, double t, const State&, const Signals&, const StageOut& u, int, double ep) {
    r[3 * k] = c_e * std::sqrt(t) * ep;
    r[3 * k + 1] = c_u * (u.u1 - 1.0);
    r[3 * k + 2] = c_u * u.u2;
    filled = 3 * (k + 1);
  }
};

bool diverged(const State& X, double envelope) {
  if (!X.allFinite()) return true;
  return std::abs(X[kX]) + std::abs(X[kY]) > envelope || std::abs(X[kTH]) > std::numbers::pi;
}

template <ControllerKind K>
State initial(const Scenario& sc, const Model& m) {
  const Signals& r = sc.at(0);
  State X = State::Zero();
  // §5: start 0.5 off the reference in x and y, at rest, level.
  X[kX] = r.xd - 0.5;
  X[kY] = r.yd - 0.5;
  const double xb = X[kX] - m.tau * std::sin(X[kTH]);
  const double yb = X[kY] + m.tau * (std::cos(X[kTH]) - 1.0);
  X[kZ1X] = xb;
  X[kZ1Y] = yb;
  if constexpr (K == ControllerKind::ismc) {
    // I(0) such that s(0) = 0: no reaching phase (§10).
    X[kI1] = -((X[kZ2X] - r.xd1) + m.g.a1 * (xb - r.xd)) / m.ca1_sq;
    X[kI2] = -((X[kZ2Y] - r.yd1) + m.g.a2 * (yb - r.yd)) / m.ca2_sq;
  }
  // The filter starts at the angle this controller commands at t = 0 in mode 1 (§15).
  State dX;
  StageOut out;
  detail::rhs<K>(m, r, X, 1, dX, &out);
  X[kTHC] = out.th_d;
  return X;
}

template <ControllerKind K, class Log>
[[gnu::flatten]] Metrics run(const Scenario& sc, const LoopSetup& setup, Log& log) {
  const Model m = detail::make_model(setup);
  const double h = sc.dt();
  const std::size_t n = sc.steps();
  const double envelope = sc.spec().sim.envelope;
  MetricsAccumulator acc(sc, setup.weights.settle_band);
  State X = initial<K>(sc, m), Xn;
  StageOut out;
  int mode = 1;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = sc.time(k);
    detail::rk4_step<K>(m, sc.at(k), sc.mid(k), sc.end(k), h, mode, X, Xn, &out);
    log(k, t, X, sc.at(k), out, mode, acc.add(k, t, X, sc.at(k), out, mode));
    if (diverged(Xn, envelope)) return acc.finish(sc, setup.weights, true, sc.time(k + 1));
    X = Xn;
    if constexpr (K == ControllerKind::hob) {  // mode logic after every accepted step (§9, §15)
      const double e = detail::switching_error(m, X, sc.at(k + 1));
      if (mode == 1 && e <= m.e0) mode = 2;
      else if (mode == 2 && e > m.e_exit_e0) mode = 1;
    }
  }
  // The control at t_N is evaluated once more, for logging only (§15).
  State dX;
  detail::rhs<K>(m, sc.at(n), X, mode, dX, &out);
  log(n, sc.time(n), X, sc.at(n), out, mode, acc.add(n, sc.time(n), X, sc.at(n), out, mode));
  return acc.finish(sc, setup.weights, false, 0.0);
}

template <class Log>
Metrics dispatch(const Scenario& sc, const LoopSetup& setup, Log& log) {
  const double penalty = structural_penalty(setup.gains);
  if (penalty > 0.0) {  // not simulated: worse than any diverged run (§15)
    Metrics m;
    m.infeasible = true;
    m.penalty = penalty;
    m.cost = kInfeasibleBase + penalty;
    constexpr double inf = std::numeric_limits<double>::infinity();
    m.rms_error = m.max_error = m.settling_time = m.max_u2_half = inf;
    return m;
  }
  switch (setup.controller) {
    case ControllerKind::hob: return run<ControllerKind::hob>(sc, setup, log);
    case ControllerKind::smc: return run<ControllerKind::smc>(sc, setup, log);
    case ControllerKind::ismc: return run<ControllerKind::ismc>(sc, setup, log);
  }
  return {};
}

}  // namespace

double structural_penalty(const Gains& g) {
  double p = 0.0;
  // Symmetric part of W must be positive definite (§12). Halves first and hypot: no overflow
  // for any finite gains.
  const double b = 0.5 * g.w12 + 0.5 * g.w21;
  const double mean = 0.5 * g.w11 + 0.5 * g.w22, half_diff = 0.5 * g.w11 - 0.5 * g.w22;
  const double lam_min = mean - std::hypot(half_diff, b);
  if (!(lam_min > 0.0)) p += kStructuralUnit * (1.0 - lam_min);
  for (double v : {g.a1, g.a2, g.b2, g.b3, g.eps})
    if (!(v > 0.0)) p += kStructuralUnit;
  for (double v : {g.k01, g.k02})
    if (!(v >= 0.0)) p += kStructuralUnit;
  return std::isnan(p) ? kMaxPenalty : std::min(p, kMaxPenalty);
}

double failure_cost(double t_fail, double horizon) {
  return kFailureBase + kFailureSpan * (horizon - t_fail) / horizon;
}

double compress_cost(double j) {
  if (!(j <= std::numeric_limits<double>::max())) return kSoftCost + std::log(std::numeric_limits<double>::max());
  return j <= kSoftCost ? j : kSoftCost + std::log1p(j - kSoftCost);
}

std::vector<double> initial_state(const Scenario& sc, const LoopSetup& setup) {
  const Model m = detail::make_model(setup);
  State X;
  switch (setup.controller) {
    case ControllerKind::hob: X = initial<ControllerKind::hob>(sc, m); break;
    case ControllerKind::smc: X = initial<ControllerKind::smc>(sc, m); break;
    case ControllerKind::ismc: X = initial<ControllerKind::ismc>(sc, m); break;
  }
  return {X.data(), X.data() + kStateSize};
}

Metrics simulate(const Scenario& sc, const LoopSetup& setup) {
  NoLog log;
  return dispatch(sc, setup, log);
}

std::size_t residual_count(const Scenario& sc) { return 3 * (sc.steps() + 1); }

Metrics simulate_residuals(const Scenario& sc, const LoopSetup& setup, std::span<double> r) {
  const double dt = sc.dt(), tf = sc.horizon();
  ResidualLog log{r, std::sqrt(setup.weights.w_e * dt) / tf, std::sqrt(setup.weights.w_u * dt / tf)};
  const Metrics m = dispatch(sc, setup, log);
  if (m.failed || m.infeasible) {
    const double fill = std::sqrt(m.cost / static_cast<double>(r.size() - log.filled));
    for (std::size_t i = log.filled; i < r.size(); ++i) r[i] = fill;
  }
  return m;
}

Metrics simulate(const Scenario& sc, const LoopSetup& setup, std::vector<Sample>& series, std::size_t every) {
  series.clear();
  if (every == 0) every = 1;
  series.reserve(sc.steps() / every + 2);
  SeriesLog log{series, every, sc.steps()};
  return dispatch(sc, setup, log);
}

void write_series_csv(std::ostream& out, const std::vector<Sample>& series) {
  out << "t,x,vx,y,vy,th,om,z1x,z2x,z3x,z1y,z2y,z3y,thc,thc1,thc2,I1,I2,"
         "xd,xd1,xd2,yd,yd1,yd2,psi1,psi2,u1,u2,s1,s2,th_d,ep,mode\n";
  for (const auto& s : series) {
    out << format_exact(s.t);
    for (double v : s.state) out << ',' << format_exact(v);
    for (double v : {s.ref.xd, s.ref.xd1, s.ref.xd2, s.ref.yd, s.ref.yd1, s.ref.yd2, s.ref.psi1, s.ref.psi2})
      out << ',' << format_exact(v);
    for (double v : {s.u1, s.u2, s.s1, s.s2, s.th_d, s.ep}) out << ',' << format_exact(v);
    out << ',' << s.mode << '\n';
  }
}

OpenLoopState plant_derivative(const OpenLoopState& s, double u1, double u2, double tau, double psi1, double psi2) {
  const double sn = std::sin(s.th), cs = std::cos(s.th);
  return {s.vx, -u1 * sn + tau * u2 * cs + psi1, s.vy, u1 * cs + tau * u2 * sn - 1.0 + psi2, s.om, u2};
}

OpenLoopState open_loop_check(double tau, double horizon, double dt) {
  using V = Eigen::Matrix<double, 6, 1>;
  auto f = [tau](double t, const V& x) {
    const double u1 = 1.0 + 0.2 * std::sin(1.3 * t);
    const double u2 = 0.5 * std::sin(2.1 * t) + 0.2 * std::cos(0.7 * t);
    const auto d = plant_derivative({x[0], x[1], x[2], x[3], x[4], x[5]}, u1, u2, tau, 0.0, 0.0);
    return V(d.x, d.vx, d.y, d.vy, d.th, d.om);
  };
  V x = V::Zero();
  const auto n = static_cast<std::size_t>(std::llround(horizon / dt));
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    x = rk4_step(x, dt, [&](int stage, const V& xs) { return f(stage == 0 ? t : (stage == 3 ? t + dt : t + dt / 2), xs); });
  }
  return {x[0], x[1], x[2], x[3], x[4], x[5]};
}

}  // namespace gaintune::pvtol
