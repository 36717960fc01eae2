#include "problems/linear_loop/loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "core/error.hpp"
#include "problems/closed_loop/time_grid.hpp"
#include "problems/linear_loop/loop_step.hpp"

namespace gaintune::linear_loop {

using cplx = std::complex<double>;

double Controller::filter_time() const {
  if (!(kd > 0.0)) return 0.0;
  if (!(kp > 0.0)) return std::numeric_limits<double>::infinity();
  return kd / (kp * N);
}

cplx Controller::response(double w) const {
  if (general()) {
    const cplx s(0.0, w);
    cplx n = 0.0, d = 0.0;
    for (double v : num) n = n * s + v;
    for (double v : den) d = d * s + v;
    return n / d;
  }
  cplx c(kp, -ki / w);  // kp + ki / (j w)
  const double tf = filter_time();
  if (kd > 0.0 && std::isfinite(tf)) c += cplx(0.0, kd * w) / cplx(1.0, w * tf);
  return c;
}

int Controller::integrators() const {
  if (!general()) return ki > 0.0 ? 1 : 0;
  int m = 0;
  while (static_cast<std::size_t>(m) + 1 < den.size() && den[den.size() - 1 - static_cast<std::size_t>(m)] == 0.0) ++m;
  return m;
}

double Controller::low_frequency_gain() const {
  if (!general()) return ki > 0.0 ? ki : kp;
  const std::size_t m = static_cast<std::size_t>(integrators());
  return num.back() / den[den.size() - 1 - m];
}

double Controller::high_frequency_gain() const {
  if (!general()) {
    const double tf = filter_time();
    return std::abs(kp + (kd > 0.0 && std::isfinite(tf) && tf > 0.0 ? kd / tf : 0.0));
  }
  return num.size() == den.size() ? std::abs(num[0] / den[0]) : 0.0;
}

double Controller::high_frequency_value() const {
  if (!general()) {
    const double tf = filter_time();
    return kp + (kd > 0.0 && std::isfinite(tf) && tf > 0.0 ? kd / tf : 0.0);
  }
  return num.size() == den.size() ? num[0] / den[0] : 0.0;
}

bool Controller::is_zero() const {
  if (!general()) return kp == 0.0 && ki == 0.0;
  return std::all_of(num.begin(), num.end(), [](double v) { return v == 0.0; });
}

void Controller::set_transfer_function(std::vector<double> n, std::vector<double> d, double h) {
  if (d.empty() || d[0] == 0.0 || n.size() > d.size() || d.size() > 3)
    throw std::logic_error("pid::Controller: a transfer function must be proper, of order <= 2, with den[0] != 0");
  num = std::move(n), den = std::move(d);
  // Controllable canonical form of num / den (monic), then the exact hold of e (Van Loan).
  const std::size_t q = den.size() - 1;
  std::vector<double> b(q + 1, 0.0);
  for (std::size_t i = 0; i < num.size(); ++i) b[q + 1 - num.size() + i] = num[i] / den[0];
  sampled = Sampled{};
  sampled.states = q;
  sampled.d = b[0];
  if (q == 0) return;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(static_cast<long>(q), static_cast<long>(q));
  Eigen::VectorXd B = Eigen::VectorXd::Zero(static_cast<long>(q));
  Eigen::RowVectorXd Cm(static_cast<long>(q));
  for (std::size_t j = 0; j < q; ++j) A(0, static_cast<long>(j)) = -den[j + 1] / den[0];
  if (q == 2) A(1, 0) = 1.0;
  B[0] = 1.0;
  for (std::size_t j = 0; j < q; ++j) Cm[static_cast<long>(j)] = b[j + 1] - b[0] * den[j + 1] / den[0];  // strictly proper part
  const DiscretePlant dz = discretise(A, B, Cm, b[0], h, 0);
  for (std::size_t i = 0; i < q; ++i) {
    for (std::size_t j = 0; j < q; ++j) sampled.phi[i * 2 + j] = dz.Phi(static_cast<long>(i), static_cast<long>(j));
    sampled.gamma[i] = dz.Gamma[static_cast<long>(i)];
    sampled.c[i] = Cm[static_cast<long>(i)];
  }
}

FrequencyAnalysis::FrequencyAnalysis(const Plant& plant, double w_lo, double w_hi, std::size_t points)
    : FrequencyAnalysis([&plant](double w) { return plant.response(w); }, w_lo, w_hi, points, 0, plant.gain(), 0) {}

FrequencyAnalysis::FrequencyAnalysis(std::function<cplx(double)> plant, double w_lo, double w_hi, std::size_t points, int integrators,
                                     double static_gain, int unstable_poles, double feedthrough)
    : plant_(std::move(plant)), integrators_(integrators), unstable_(unstable_poles), static_gain_(static_gain), feedthrough_(feedthrough) {
  w_.resize(points);
  p_.resize(points);
  const double r = std::log(w_hi / w_lo) / static_cast<double>(points - 1);
  for (std::size_t i = 0; i < points; ++i) {
    w_[i] = w_lo * std::exp(r * static_cast<double>(i));
    p_[i] = plant_(w_[i]);
  }
}

namespace {

constexpr double kTurn = std::numbers::pi / 8;  // largest turn of the curve between two points
constexpr int kMaxDepth = 12;

double turn(cplx a, cplx b) { return std::abs(std::arg(b / a)); }

/// The largest value of a curve sampled in increasing w, with its neighbours, refined by
/// Brent's method on log w between them.
struct Peak {
  double max = -1.0, w = 0.0, w_before = 0.0, w_after = 0.0;
  bool want_after = false;
  void add(double wk, double v, bool first, double w_prev) {
    if (want_after) w_after = wk, want_after = false;
    if (v > max) max = v, w = wk, w_before = first ? wk : w_prev, want_after = true;
  }
  template <class F>
  void refine(F&& value) {
    if (want_after) w_after = w;  // the peak is the last point
    if (!(w_after > w_before)) return;
    const auto [v, at] = max_on_log(value, w_before, w_after);
    if (v > max) max = v, w = at;
  }
};

}  // namespace

template <class Emit>
void FrequencyAnalysis::walk(const Controller& c, Emit&& emit) const {
  // Points in increasing w; emit(w, L) for each, the first included. Between two grid points
  // the interval is bisected (geometric midpoint) while the curve turns too fast.
  auto loop_at = [&](double w) { return plant_(w) * c.response(w); };
  auto refine = [&](auto&& self, double wa, cplx la, double wb, cplx lb, int depth) -> void {
    const bool fast = turn(1.0 + la, 1.0 + lb) > kTurn ||
                      (std::max(std::abs(la), std::abs(lb)) > 0.1 && turn(la, lb) > kTurn);
    if (fast && depth < kMaxDepth) {
      const double wm = std::sqrt(wa * wb);
      const cplx lm = loop_at(wm);
      self(self, wa, la, wm, lm, depth + 1);
      self(self, wm, lm, wb, lb, depth + 1);
      return;
    }
    emit(wb, lb);
  };
  cplx prev = p_[0] * c.response(w_[0]);
  emit(w_[0], prev);
  for (std::size_t i = 1; i < w_.size(); ++i) {
    const cplx l = p_[i] * c.response(w_[i]);
    refine(refine, w_[i - 1], prev, w_[i], l, 0);
    prev = l;
  }
}

Robustness FrequencyAnalysis::analyse(const Controller& c, Margins* margins) const {
  Robustness r;
  double winding = 0.0, w_prev = 0.0;
  bool first = true;
  cplx f_first, f_prev, l_last;
  Peak s_peak, t_peak, cs_peak;
  auto loop_at = [&](double w) { return plant_(w) * c.response(w); };
  // The loop's integrators and its low-frequency gain (C(0) = kp without integral action).
  const int integrators = integrators_ + c.integrators();
  const double lf = c.low_frequency_gain();
  const double t0 = integrators > 0 ? 1.0 : static_gain_ * lf / (1.0 + static_gain_ * lf);
  double pm = std::numeric_limits<double>::infinity(), wc = 0.0, dm = pm, gm = pm, w_gm = 0.0, bandwidth = pm;
  walk(c, [&](double w, cplx l) {
    const cplx f = 1.0 + l;
    const bool is_first = first;
    if (first) {
      f_first = f;
      first = false;
    } else {
      winding += std::arg(f / f_prev);
      const cplx lp = f_prev - 1.0;
      if ((lp.imag() < 0.0) != (l.imag() < 0.0)) {  // the curve crosses the real axis here
        const double s = lp.imag() / (lp.imag() - l.imag());
        const double re = lp.real() + s * (l.real() - lp.real());
        if (re < r.crossing) r.crossing = re;
        if (margins && re < 0.0) {  // a phase crossover: the gain margin read there
          const double wx = bisect_log([&](double v) { return loop_at(v).imag(); }, w_prev, w);
          const double g = -1.0 / loop_at(wx).real();
          if (g > 0.0 && std::abs(std::log(g)) < std::abs(std::log(gm))) gm = g, w_gm = wx;
        }
      }
      if (margins && (std::abs(lp) < 1.0) != (std::abs(l) < 1.0)) {  // a gain crossover
        const double wx = bisect_log([&](double v) { return std::abs(loop_at(v)) - 1.0; }, w_prev, w);
        double phase = 180.0 + std::arg(loop_at(wx)) * 180.0 / std::numbers::pi;
        if (phase > 180.0) phase -= 360.0;
        if (phase < pm) pm = phase, wc = wx;
        dm = std::min(dm, std::max(0.0, phase) * std::numbers::pi / 180.0 / wx);
      }
      if (margins && !std::isfinite(bandwidth) && std::abs(lp / (1.0 + lp)) >= t0 / std::sqrt(2.0) &&
          std::abs(l / f) < t0 / std::sqrt(2.0))
        bandwidth = bisect_log([&](double v) { const cplx lv = loop_at(v); return std::abs(lv / (1.0 + lv)) - t0 / std::sqrt(2.0); },
                           w_prev, w);
    }
    s_peak.add(w, 1.0 / std::abs(f), is_first, w_prev);
    if (margins) {
      t_peak.add(w, std::abs(l / f), is_first, w_prev);
      cs_peak.add(w, std::abs(c.response(w) / f), is_first, w_prev);
    }
    f_prev = f;
    l_last = l;
    w_prev = w;
  });
  s_peak.refine([&](double w) { return 1.0 / std::abs(1.0 + loop_at(w)); });
  // At w -> inf L -> L(inf) = P(inf) C(inf) (0 for a strictly proper plant): the suprema of |S|,
  // |T| and |C S| include their limits there, 1 / |1 + L(inf)| for |S| (so Ms >= 1 when strictly
  // proper), often the supremum of |C S| (the grid's top is finite).
  const double l_inf = feedthrough_ != 0.0 ? feedthrough_ * c.high_frequency_value() : 0.0;
  if (1.0 / std::abs(1.0 + l_inf) > s_peak.max) s_peak.max = 1.0 / std::abs(1.0 + l_inf), s_peak.w = HUGE_VAL;
  r.ms = s_peak.max;
  r.w_peak = s_peak.w;
  if (margins) {
    t_peak.refine([&](double w) { const cplx l = loop_at(w); return std::abs(l / (1.0 + l)); });
    cs_peak.refine([&](double w) { return std::abs(c.response(w) / (1.0 + loop_at(w))); });
    // |C S| -> |C(inf)| / |1 + L(inf)|, C(inf) = kp + kd / Tf (kp for PI); |T| -> |L(inf) / (1 + L(inf))|.
    cs_peak.max = std::max(cs_peak.max, c.high_frequency_gain() / std::abs(1.0 + l_inf));
    if (std::abs(l_inf / (1.0 + l_inf)) > t_peak.max) t_peak.max = std::abs(l_inf / (1.0 + l_inf)), t_peak.w = HUGE_VAL;
    // And |T| at w = 0 (the grid's first point is near it), often the supremum of a loop without an integrator.
    if (std::abs(t0) > t_peak.max) t_peak.max = std::abs(t0), t_peak.w = 0.0;
    *margins = Margins{t_peak.max, t_peak.w, cs_peak.max, gm, w_gm, pm, wc, dm, bandwidth};
  }
  // Nyquist: near w = 0+ 1 + L follows the integrators, arg = arg(K0) - m pi/2 (K0 the gain of
  // s^m L at 0; without integrators 1 + L(0) itself); it ends at 1 (arg 0) for w -> inf. Each
  // closed-loop RHP pole takes pi off the unwrapped change between them, each open-loop one adds pi.
  const double k0 = static_gain_ * lf;
  const double start = integrators > 0 ? (k0 < 0.0 ? std::numbers::pi : 0.0) - integrators * std::numbers::pi / 2
                                       : std::arg(cplx(1.0 + k0, 0.0));
  const double delta = std::arg(f_first * std::polar(1.0, -start)) + winding + std::arg(1.0 / f_prev);
  const double z = (integrators * std::numbers::pi - 2.0 * delta) / (2.0 * std::numbers::pi);
  r.rhp_poles = unstable_ + static_cast<int>(std::lround(z));
  // The curve reached its end L(inf) (0 for a strictly proper plant) on the grid, and the loop is
  // well posed (1 + L(inf) > 0, the end the count assumes: arg(1 + L) -> 0).
  r.resolved = std::abs(l_last - l_inf) < 0.5 && 1.0 + l_inf > 0.0 && std::isfinite(delta);
  if (c.is_zero()) {  // no controller (kd alone acts through kp, docs/pid.md): the open loop
    r.rhp_poles = unstable_;
    r.resolved = integrators_ == 0;
  }
  return r;
}

std::vector<std::pair<double, cplx>> FrequencyAnalysis::curve(const Controller& c) const {
  std::vector<std::pair<double, cplx>> out;
  walk(c, [&](double w, cplx l) { out.emplace_back(w, l); });
  return out;
}

SampledLoop::SampledLoop(const Plant& plant, const closed_loop::TimeGrid& grid) : grid_(&grid) {
  const std::size_t delay = grid.whole_steps(plant.delay(), "problem pid: L (the delay) with dt");
  if (delay > kMaxDelaySteps)
    throw InputError("problem pid: the delay is " + std::to_string(delay) + " steps of dt, at most " +
                     std::to_string(kMaxDelaySteps) + " allowed (raise dt)");
  set_plant(discretise(plant, grid.dt(), delay), "problem pid");
}

SampledLoop::SampledLoop(const DiscretePlant& plant, const closed_loop::TimeGrid& grid, const std::string& what) : grid_(&grid) {
  set_plant(plant, what);
}

void SampledLoop::set_plant(const DiscretePlant& d, const std::string& what) {
  p_.delay = d.delay_steps;
  if (p_.delay > kMaxDelaySteps)
    throw InputError(what + ": the delay is " + std::to_string(p_.delay) + " steps of dt, at most " + std::to_string(kMaxDelaySteps) +
                     " allowed (raise dt)");
  p_.n = static_cast<std::size_t>(d.Phi.rows());
  if (p_.n > kMaxStates)
    throw InputError(what + ": a plant of order " + std::to_string(p_.n) + "; at most " + std::to_string(kMaxStates) + " states");
  for (std::size_t i = 0; i < p_.n; ++i) {
    for (std::size_t j = 0; j < p_.n; ++j) p_.phi[i * kMaxStates + j] = d.Phi(static_cast<long>(i), static_cast<long>(j));
    p_.gamma[i] = d.Gamma[static_cast<long>(i)];
    p_.c[i] = d.C[static_cast<long>(i)];
  }
  p_.d = d.D;  // with no delay and D != 0, each step solves the algebraic loop (loop_step.hpp)
}

SampledLoop::Result SampledLoop::run(const Controller& c, double r, double dist, closed_loop::SeriesRecorder* rec, double target, double band) const {
  std::array<Result, 1> out;
  dispatch<1>(c, {Input{r, dist, target, rec}}, out, band);
  return out[0];
}

std::pair<SampledLoop::Result, SampledLoop::Result> SampledLoop::setpoint_and_load(const Controller& c, closed_loop::SeriesRecorder* sp_rec,
                                                                                  closed_loop::SeriesRecorder* load_rec, double target,
                                                                                  double band) const {
  std::array<Result, 2> out;
  dispatch<2>(c, {Input{1.0, 0.0, target, sp_rec}, Input{0.0, 1.0, 1.0, load_rec}}, out, band);
  return {out[0], out[1]};
}

template <std::size_t M>
void SampledLoop::dispatch(const Controller& c, const std::array<Input, M>& in, std::array<Result, M>& out, double band) const {
  // The state count as a constant of the loop (unrolled products; the same operations in the
  // same order as a runtime count).
  switch (p_.n) {
    case 1: return run_states<1, M>(c, in, out, band);
    case 2: return run_states<2, M>(c, in, out, band);
    case 3: return run_states<3, M>(c, in, out, band);
    case 4: return run_states<4, M>(c, in, out, band);
    case 5: return run_states<5, M>(c, in, out, band);
    case 6: return run_states<6, M>(c, in, out, band);
    case 7: return run_states<7, M>(c, in, out, band);
    default: return run_states<8, M>(c, in, out, band);
  }
}

template <std::size_t N, std::size_t M>
void SampledLoop::run_states(const Controller& c, const std::array<Input, M>& in, std::array<Result, M>& out, double band) const {
  // M responses of the same loop in one time loop: each chain runs loop_step.hpp's functions,
  // as the lane kernel does (loop_batch.cpp); the chains are independent, so the processor
  // overlaps them.
  const closed_loop::TimeGrid& g = *grid_;
  const double h = g.dt();
  const std::size_t steps = g.steps(), delay = p_.delay;
  const bool through = delay == 0 && p_.d != 0.0;  // direct feedthrough: an algebraic loop per step
  const LoopShape shape = shape_of(c);
  LoopGains<double> gains;
  set_gains(gains, 0, c, h);
  struct Chain {
    explicit Chain(const LoopAccumulators<double>& a) : acc(a) {}
    LoopState<double> s;
    LoopAccumulators<double> acc;
    std::array<double, kMaxDelaySteps + 1> line;  // v(k - delay) .. v(k - 1): the delay line (its first `delay` entries)
    bool alive = true;
  };
  std::array<std::optional<Chain>, M> chains;  // (the delay lines are not cleared beyond their `delay` entries)
  for (std::size_t m = 0; m < M; ++m) {
    chains[m].emplace(fresh_accumulators(g.second_half_start(), in[m].r, in[m].target, band));
    std::fill_n(chains[m]->line.begin(), delay, 0.0);
    out[m] = Result{};
  }
  std::size_t head = 0, alive = M;
  for (std::size_t k = 0; k <= steps && alive > 0; ++k) {
    const double t = g.time(k);
    const closed_loop::SamplePosition<double> pos = closed_loop::sample_position(k, g.second_half_start());
    for (std::size_t m = 0; m < M; ++m) {
      Chain& ch = *chains[m];
      if (!ch.alive) continue;
      const double r = in[m].r, dist = in[m].dist;
      const double y = through ? feedthrough_output<double, N>(shape, gains, ch.s, p_.d, r, plant_output<double, N>(p_, ch.s, dist),
                                                                       k == 0, h)
                               : plant_output<double, N>(p_, ch.s, delay ? ch.line[head] : 0.0);
      if (!(std::abs(y) <= 1e6)) {  // divergence (or NaN): the finite penalty of the layer
        out[m].diverged = true;
        out[m].t_fail = t;
        ch.alive = false;
        --alive;
        continue;
      }
      const double e = r - y;
      const double u = control<double, N>(shape, gains, ch.s, r, y, e, k == 0, h);
      ch.acc.err.add(pos, t, std::abs(e));
      ch.acc.inp.add(pos, {u});
      ch.acc.step.add(t, y);
      if (in[m].rec && in[m].rec->wants(k)) {
        const double row[] = {t, r, dist, y, u, e};
        in[m].rec->series.add_row(row);
      }
      double v = u + dist;  // the load enters at the process input
      if (delay) std::swap(v, ch.line[head]);
      plant_advance<double, N>(p_, ch.s, v);
    }
    if (delay) head = head + 1 == delay ? 0 : head + 1;
  }
  for (std::size_t m = 0; m < M; ++m) {
    out[m].error = chains[m]->acc.err.finish(h, out[m].diverged);
    out[m].input = chains[m]->acc.inp.finish(h);
    out[m].step = chains[m]->acc.step.finish(h, out[m].diverged);
  }
}

}  // namespace gaintune::linear_loop
