// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
#include "problems/pvtol/simulator.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <ostream>

#include "core/parse.hpp"
#include "problems/closed_loop/metrics.hpp"
#include "problems/closed_loop/series.hpp"
#include "problems/pvtol/closed_loop.hpp"

namespace gaintune::pvtol {
namespace {

using detail::MetricsAccumulator;
using detail::Model;
using detail::StageOut;
using detail::State;

struct NoLog {
  void operator()(std::size_t, double, const State&, const Signals&, const StageOut&, int, double) {}
};

/// The channels of the logged time series (the columns of `simulate --out`).
constexpr std::array<const char*, 33> kChannels{
    "t",   "x",   "vx",  "y",   "vy",  "th",  "om",  "z1x",  "z2x",  "z3x", "z1y",
    "z2y", "z3y", "thc", "thc1", "thc2", "I1", "I2", "xd",  "xd1",  "xd2",  "yd",
    "yd1", "yd2", "psi1", "psi2", "u1", "u2", "s1",  "s2",  "th_d", "ep",  "mode"};

struct SeriesLog {
  closed_loop::SeriesRecorder rec;
  void operator()(std::size_t k, double t, const State& X, const Signals& r, const StageOut& u, int mode, double ep) {
    if (!rec.wants(k)) return;
    std::array<double, kChannels.size()> row;
    row[0] = t;
    for (int i = 0; i < kStateSize; ++i) row[1 + i] = X[i];
    const double rest[] = {r.xd, r.xd1, r.xd2, r.yd, r.yd1, r.yd2, r.psi1, r.psi2,
                           u.u1, u.u2, u.s1, u.s2, u.th_d, ep, static_cast<double>(mode)};
    std::copy(std::begin(rest), std::end(rest), row.begin() + 1 + kStateSize);
    rec.series.add_row(row);
  }
};

struct ResidualLog {
  std::span<double> r;
  detail::ResidualScale scale;
  std::size_t filled = 0;
  void operator()(std::size_t k, double t, const State&, const Signals&, const StageOut& u, int, double ep) {
    scale.write(r, k, t, ep, u.u1, u.u2);
    filled = 3 * (k + 1);
  }
};

template <ControllerKind K, class Log>
[[gnu::flatten]] Metrics run(const Scenario& sc, const LoopSetup& setup, Log& log, double cap) {
  const Model m = detail::make_model(setup);
  const double h = sc.dt();
  const std::size_t n = sc.steps();
  const double envelope = sc.spec().sim.envelope;
  MetricsAccumulator acc(sc, setup.weights.settle_band);
  State X = detail::initial<K>(sc, m), Xn;
  StageOut out;
  bool mode2 = false;
  double sn, cs;  // of X[kTH]: used by the first stage of the step and by the switching test
  closed_loop::vecmath::sincos(X[kTH], sn, cs);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = sc.time(k);
    const Signals& r = sc.at(k);
    detail::rk4_step<K>(m, r, sc.mid(k), sc.end(k), h, mode2, sn, cs, 1u, X, Xn, &out);
    log(k, t, X, r, out, mode2 ? 2 : 1, acc.add(k, t, X[kX], X[kY], r, out.u1, out.u2, mode2));
    if (detail::diverged(Xn, envelope)) return acc.finish(sc, setup.weights, true, sc.time(k + 1));
    if ((k & 63) == 63 && acc.exceeds(cap, setup.weights, h, sc.horizon())) return acc.capped(setup.weights, h, sc.horizon());
    X = Xn;
    closed_loop::vecmath::sincos(X[kTH], sn, cs);
    if constexpr (K == ControllerKind::hob)  // mode logic after every accepted step (§9, §15)
      mode2 = detail::next_mode(m, mode2, detail::switching_error(m, X, sc.at(k + 1), sn, cs));
  }
  const double ep = detail::final_sample<K>(m, sc, X, mode2, acc, out);
  log(n, sc.time(n), X, sc.at(n), out, mode2 ? 2 : 1, ep);
  return acc.finish(sc, setup.weights, false, 0.0);
}

template <class Log>
Metrics dispatch(const Scenario& sc, const LoopSetup& setup, Log& log, double cap = std::numeric_limits<double>::infinity()) {
  sc.prepare();
  if (auto infeasible = detail::structurally_infeasible(setup.gains)) return *infeasible;
  return detail::with_controller(setup.controller, [&]<ControllerKind K>() { return run<K>(sc, setup, log, cap); });
}

}  // namespace

Metrics detail::infeasible_metrics(double penalty) {
  Metrics m;
  m.infeasible = true;
  m.penalty = penalty;
  m.cost = closed_loop::infeasible_cost(penalty);
  constexpr double inf = std::numeric_limits<double>::infinity();
  m.rms_error = m.max_error = m.settling_time = m.max_u2_half = inf;
  return m;
}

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

std::vector<double> initial_state(const Scenario& sc, const LoopSetup& setup) {
  sc.prepare();
  const Model m = detail::make_model(setup);
  const State X = detail::with_controller(setup.controller, [&]<ControllerKind K>() { return detail::initial<K>(sc, m); });
  return {X.begin(), X.end()};
}

Metrics simulate(const Scenario& sc, const LoopSetup& setup) {
  NoLog log;
  return dispatch(sc, setup, log);
}

Metrics simulate(const Scenario& sc, const LoopSetup& setup, double cap) {
  NoLog log;
  return dispatch(sc, setup, log, cap);
}

std::size_t residual_count(const Scenario& sc) { return 3 * (sc.steps() + 1); }

Metrics simulate_residuals(const Scenario& sc, const LoopSetup& setup, std::span<double> r) {
  ResidualLog log{r, detail::ResidualScale::of(sc, setup.weights)};
  const Metrics m = dispatch(sc, setup, log);
  if (m.failed || m.infeasible) closed_loop::fill_penalty_residuals(r, log.filled, m.cost);
  return m;
}

std::vector<std::string> series_channels() { return {kChannels.begin(), kChannels.end()}; }

Metrics simulate(const Scenario& sc, const LoopSetup& setup, TimeSeries& series, std::size_t every) {
  SeriesLog log{closed_loop::SeriesRecorder(series_channels(), every, sc.steps())};
  const Metrics m = dispatch(sc, setup, log);
  series = std::move(log.rec.series);
  return m;
}

OpenLoopState plant_derivative(const OpenLoopState& s, double u1, double u2, double tau, double psi1, double psi2) {
  const double sn = std::sin(s.th), cs = std::cos(s.th);
  const detail::PlantAcceleration<double> a = detail::plant_acceleration(u1, u2, sn, cs, tau, psi1, psi2);
  return {s.vx, a.x, s.vy, a.y, s.om, u2};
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
