// The one time loop of the PVTOL closed loop: the lane kernel of the closed-loop layer's
// lockstep runner (problems/closed_loop/lockstep.hpp) around the templated loop of
// closed_loop.hpp. Each lane is one candidate with its own gains, state, mode, time index and
// metrics; the lanes step together, a lane whose run ended (diverged, capped or at the horizon)
// is refilled with the next waiting candidate. At width 1 (number type double) the kernel is the
// scalar path: simulate(), its capped, residual and logged forms and the scalar batches all run
// it, so there is one loop, one residual writer, one capping test and one penalty check. A
// lane's result is bit for bit the 1-lane run's: the same templated code, lane-wise IEEE
// arithmetic, SLEEF's vector functions (the scalar bits: vecmath.hpp), the same final sample.
// This file is compiled with -Wno-psabi: GCC notes that the lane helpers' vector arguments
// would be passed differently on AVX targets, but they are all inlined (flatten) into one
// function per target and never called across targets.
// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
#include <algorithm>
#include <array>
#include <limits>
#include <stdexcept>

#include "problems/closed_loop/lockstep.hpp"
#include "problems/closed_loop/series.hpp"
#include "problems/pvtol/closed_loop.hpp"

namespace gaintune::pvtol {
namespace {

using closed_loop::lane;
using closed_loop::LaneBits;
using closed_loop::LaneNumber;
using closed_loop::set_lane;
using detail::MetricsAccumulator;
using detail::Model;
using detail::State;
using detail::StageOut;

/// The channels of the logged time series (the columns of `simulate --out`).
constexpr std::array<const char*, 33> kChannels{
    "t",   "x",   "vx",  "y",   "vy",  "th",  "om",  "z1x",  "z2x",  "z3x", "z1y",
    "z2y", "z3y", "thc", "thc1", "thc2", "I1", "I2", "xd",  "xd1",  "xd2",  "yd",
    "yd1", "yd2", "psi1", "psi2", "u1", "u2", "s1",  "s2",  "th_d", "ep",  "mode"};

/// Sample k of a logged run (one loop), when the recorder wants it.
void log_sample(closed_loop::SeriesRecorder& rec, std::size_t k, double t, const State& X, const Signals& r,
                const StageOut& u, bool mode2, double ep) {
  if (!rec.wants(k)) return;
  std::array<double, kChannels.size()> row;
  row[0] = t;
  for (int i = 0; i < kStateSize; ++i) row[1 + i] = X[i];
  const double rest[] = {r.xd, r.xd1, r.xd2, r.yd, r.yd1, r.yd2, r.psi1, r.psi2,
                         u.u1, u.u2, u.s1, u.s2, u.th_d, ep, mode2 ? 2.0 : 1.0};
  std::copy(std::begin(rest), std::end(rest), row.begin() + 1 + kStateSize);
  rec.series.add_row(row);
}

struct Batch {
  const Scenario& sc;
  const LoopSetup& setup;
  std::span<const Gains> gains;
  std::span<Metrics> out;
  std::span<unsigned char> done;
  std::span<const double> caps;  // empty: no capping
  // Residual runs (simulate_residuals_batch): candidate i's residual vector, and the
  // coefficients of simulate_residuals; empty: none.
  std::span<const std::span<double>> residuals;
  detail::ResidualScale scale = {};
  // A logged run (one candidate, width 1): its time series; null: none.
  closed_loop::SeriesRecorder* series = nullptr;
};

template <class T>
void set_lane_signals(SignalsOf<T>& r, int lane, const Signals& s) {
  set_lane(r.xd, lane, s.xd), set_lane(r.xd1, lane, s.xd1), set_lane(r.xd2, lane, s.xd2);
  set_lane(r.yd, lane, s.yd), set_lane(r.yd1, lane, s.yd1), set_lane(r.yd2, lane, s.yd2);
  set_lane(r.psi1, lane, s.psi1), set_lane(r.psi2, lane, s.psi2);
}

template <class T>
SignalsOf<T> broadcast(const Signals& s) {
  return {s.xd, s.xd1, s.xd2, s.yd, s.yd1, s.yd2, s.psi1, s.psi2};
}

template <ControllerKind K, int W>
class LaneGroup {
 public:
  static constexpr int width = W;
  using T = LaneNumber<W>;

  explicit LaneGroup(const Batch& batch)
      : b_(batch), h_(batch.sc.dt()), n_(batch.sc.steps()), envelope_(batch.sc.spec().sim.envelope),
        window_start_(batch.sc.second_half_start()), acc_(batch.sc, batch.setup.weights.settle_band) {
    const Model base = detail::make_model(batch.setup);
    static_cast<detail::ModelConstants&>(m_) = base;
    detail::zip_gain_fields(m_, base, [](T& lanes, double v) { lanes = v; });
    X_[0].fill(0.0), X_[1].fill(0.0);
    sn_ = 0.0, cs_ = 0.0;
    mode2_ = T(0.0) > 0.0;
  }

  bool start(int lane, std::size_t i) {
    const Gains& g = b_.gains[i];
    if (auto infeasible = detail::structurally_infeasible(g)) {
      b_.out[i] = *infeasible;
      if (!b_.residuals.empty()) closed_loop::fill_penalty_residuals(b_.residuals[i], 0, b_.out[i].cost);
      b_.done[i] = 1;
      return false;
    }
    LoopSetup setup = b_.setup;
    setup.gains = g;
    models_[lane] = detail::make_model(setup);
    detail::zip_gain_fields(m_, models_[lane], [lane](T& lanes, double v) { set_lane(lanes, lane, v); });
    const detail::State X0 = detail::initial<K>(b_.sc, models_[lane]);
    for (int j = 0; j < kStateSize; ++j) set_lane(X()[j], lane, X0[j]);
    double sn, cs;
    closed_loop::vecmath::sincos(X0[kTH], sn, cs);
    set_lane(sn_, lane, sn), set_lane(cs_, lane, cs);
    set_lane(mode2_, lane, false);
    k_[lane] = 0;
    candidate_[lane] = i;
    cap_[lane] = b_.caps.empty() ? std::numeric_limits<double>::infinity() : b_.caps[i];
    capping_ = capping_ || cap_[lane] < closed_loop::kSoftCost;  // exceeds() is false for any lane otherwise
    acc_.set_lane(lane, MetricsAccumulator(b_.sc, b_.setup.weights.settle_band));
    return true;
  }

  LaneBits step(LaneBits busy) {
    const Scenario& sc = b_.sc;
    // Each lane at its own time (idle lanes at k = 0); when all busy lanes are at the same
    // time (a group that started together and has not been refilled), one load for all.
    const auto [aligned, k0] = closed_loop::common_index(k_, busy);
    // The signals at t, t + h/2 and t + h: gathered per lane, broadcast, or (width 1) the grid's own.
    SignalsOf<T> g0, gm, g1;
    const SignalsOf<T>*r0 = &g0, *rm = &gm, *r1 = &g1;
    T t;  // each lane's time, and where its sample lies (the metrics' window)
    closed_loop::SamplePosition<T> pos;
    if (aligned) {
      if constexpr (W == 1)
        r0 = &sc.at(k0), rm = &sc.mid(k0), r1 = &sc.end(k0);
      else
        g0 = broadcast<T>(sc.at(k0)), gm = broadcast<T>(sc.mid(k0)), g1 = broadcast<T>(sc.end(k0));
      t = sc.time(k0);
      const closed_loop::SamplePosition<double> p = closed_loop::sample_position(k0, window_start_);
      pos = {closed_loop::uniform_mask<T>(p.has_prev), closed_loop::uniform_mask<T>(p.in_window),
             closed_loop::uniform_mask<T>(p.pair_in_window)};
    } else {
      for (int l = 0; l < W; ++l) {
        set_lane_signals(g0, l, sc.at(k_[l]));
        set_lane_signals(gm, l, sc.mid(k_[l]));
        set_lane_signals(g1, l, sc.end(k_[l]));
        set_lane(t, l, sc.time(k_[l]));
        const closed_loop::SamplePosition<double> p = closed_loop::sample_position(k_[l], window_start_);
        set_lane(pos.has_prev, l, p.has_prev), set_lane(pos.in_window, l, p.in_window);
        set_lane(pos.pair_in_window, l, p.pair_in_window);
      }
    }
    detail::StateOf<T>& Xn = X_[cur_ ^ 1];  // the next state, written in place of the one before
    detail::StageOutOf<T> out;
    detail::rk4_step<K>(m_, *r0, *rm, *r1, h_, mode2_, sn_, cs_, busy, X(), Xn, &out);
    // The metrics of every lane at once (idle lanes add to accumulators that start() resets).
    const T ep = acc_.add(pos, t, X()[kX], X()[kY], r0->xd, r0->yd, out.u1, out.u2, mode2_);
    if (!b_.residuals.empty())
      for (int l = 0; l < W; ++l)
        if (busy >> l & 1u) write_residuals(l, k_[l], lane(ep, l), lane(out.u1, l), lane(out.u2, l));
    if constexpr (W == 1)
      if (b_.series) log_sample(*b_.series, k0, t, X(), *r0, out, mode2_, ep);
    // The capping test every 64 samples of a lane (an aligned group: all lanes at once, or none).
    if (capping_ && (!aligned || (k0 & 63) == 63))
      for (int l = 0; l < W; ++l) {
        if (!(busy >> l & 1u) || (k_[l] & 63) != 63) continue;
        if (acc_.lane(l).exceeds(cap_[l], b_.setup.weights, h_, sc.horizon())) capped_ |= 1u << l;
      }
    // A lane that diverged at this step ends as diverged, as simulate() tests that first.
    const LaneBits diverged = closed_loop::bits(detail::diverged(Xn, envelope_)) & busy;
    capped_ &= ~diverged;
    cur_ ^= 1;  // the accepted step: Xn is the state now
    closed_loop::lane_sincos(X()[kTH], sn_, cs_, busy & ~diverged);
    if constexpr (K == ControllerKind::hob) {  // mode logic after every accepted step (§9, §15)
      SignalsOf<T> gn;
      const SignalsOf<T>* rn = &gn;
      if (!aligned)
        for (int l = 0; l < W; ++l) set_lane_signals(gn, l, sc.at(busy >> l & 1u ? k_[l] + 1 : 0));
      else if constexpr (W == 1)
        rn = &sc.at(k0 + 1);
      else
        gn = broadcast<T>(sc.at(k0 + 1));
      mode2_ = detail::next_mode(m_, mode2_, detail::switching_error(m_, X(), *rn, sn_, cs_));
    }
    LaneBits ended = diverged | (capped_ & busy);
    for (int l = 0; l < W; ++l) k_[l] += busy >> l & 1u;  // branch-free: the compiler vectorises it
    if (!aligned || k0 + 1 == n_)
      for (int l = 0; l < W; ++l) ended |= static_cast<LaneBits>(k_[l] == n_ && (busy >> l & 1u)) << l;
    failed_ = (failed_ & ~busy) | diverged;
    return ended;
  }

  void finish(int lane) {
    const Scenario& sc = b_.sc;
    const std::size_t i = candidate_[lane];
    MetricsAccumulator acc = acc_.lane(lane);
    if (capped_ >> lane & 1u) {
      b_.out[i] = acc.capped(b_.setup.weights, h_, sc.horizon());
      capped_ &= ~(1u << lane);
    } else if (failed_ >> lane & 1u) {
      b_.out[i] = acc.finish(sc, b_.setup.weights, true, sc.time(k_[lane]));
      // Samples 0..k of the step that diverged are written (k_ is past it), the rest is penalty.
      if (!b_.residuals.empty()) closed_loop::fill_penalty_residuals(b_.residuals[i], 3 * k_[lane], b_.out[i].cost);
    } else {  // the control at t_N, for the last sample only (§15), as simulate() does
      State x;
      for (int j = 0; j < kStateSize; ++j) x[j] = closed_loop::lane(X()[j], lane);
      StageOut o;
      const bool mode2 = closed_loop::lane(mode2_, lane);
      const double ep = detail::final_sample<K>(models_[lane], sc, x, mode2, acc, o);
      if (!b_.residuals.empty()) write_residuals(lane, n_, ep, o.u1, o.u2);
      if (b_.series) log_sample(*b_.series, n_, sc.time(n_), x, sc.at(n_), o, mode2, ep);
      b_.out[i] = acc.finish(sc, b_.setup.weights, false, 0.0);
    }
    b_.done[i] = 1;
    for (int j = 0; j < kStateSize; ++j) set_lane(X()[j], lane, 0.0);  // a quiet idle lane (no inf, NaN or subnormals)
    k_[lane] = 0;
  }

 private:
  /// Sample k of the lane's residual vector, as simulate_residuals writes it.
  void write_residuals(int lane, std::size_t k, double ep, double u1, double u2) {
    b_.scale.write(b_.residuals[candidate_[lane]], k, b_.sc.time(k), ep, u1, u2);
  }
  const Batch& b_;
  double h_;
  std::size_t n_;
  double envelope_;
  detail::ModelT<T> m_;
  std::array<Model, W> models_{};
  std::array<detail::StateOf<T>, 2> X_;  // the state (X_[cur_]) and the next one
  int cur_ = 0;
  detail::StateOf<T>& X() { return X_[cur_]; }
  T sn_, cs_;  // sin, cos of X()[kTH] (busy lanes)
  closed_loop::MaskOf<T> mode2_;
  std::array<std::size_t, W> k_{}, candidate_{};
  std::array<double, W> cap_{};
  LaneBits failed_ = 0, capped_ = 0;
  bool capping_ = false;  // some lane since the group started has a cap below kSoftCost
  std::size_t window_start_;  // the metrics' window: the second half (MetricsAccumulator's)
  detail::BasicMetricsAccumulator<T> acc_;
};

template <ControllerKind K>
void run_batch(const Batch& batch, const BatchControl& control, closed_loop::SimdPath path) {
  closed_loop::lockstep_batch(path, batch.gains.size(), control, [&]<int W>() { return LaneGroup<K, W>(batch); });
}

void run_batch(const Batch& batch, const BatchControl& control, closed_loop::SimdPath path) {
  detail::with_controller(batch.setup.controller, [&]<ControllerKind K>() { run_batch<K>(batch, control, path); });
}

/// One closed loop: the kernel at width 1, capped at `cap`, writing residuals into `r` (when
/// not empty) and logging into `series` (when not null).
Metrics simulate_one(const Scenario& sc, const LoopSetup& setup, double cap, std::span<double> r,
                     closed_loop::SeriesRecorder* series) {
  sc.prepare();
  Metrics m;
  unsigned char done = 0;
  const double caps[] = {cap};
  const std::span<double> residuals[] = {r};
  Batch batch{sc, setup, std::span(&setup.gains, 1), std::span(&m, 1), std::span(&done, 1), {}, {}, {}, series};
  if (cap < std::numeric_limits<double>::infinity()) batch.caps = caps;
  if (!r.empty()) batch.residuals = residuals, batch.scale = detail::ResidualScale::of(sc, setup.weights);
  run_batch(batch, BatchControl{}, closed_loop::SimdPath::scalar);
  return m;
}

}  // namespace

Metrics simulate(const Scenario& sc, const LoopSetup& setup) {
  return simulate_one(sc, setup, std::numeric_limits<double>::infinity(), {}, nullptr);
}

Metrics simulate(const Scenario& sc, const LoopSetup& setup, double cap) { return simulate_one(sc, setup, cap, {}, nullptr); }

Metrics simulate_residuals(const Scenario& sc, const LoopSetup& setup, std::span<double> r) {
  if (r.size() != residual_count(sc)) throw std::logic_error("simulate_residuals: a residual vector of the wrong size");
  return simulate_one(sc, setup, std::numeric_limits<double>::infinity(), r, nullptr);
}

std::vector<std::string> series_channels() { return {kChannels.begin(), kChannels.end()}; }

Metrics simulate(const Scenario& sc, const LoopSetup& setup, TimeSeries& series, std::size_t every) {
  closed_loop::SeriesRecorder rec(series_channels(), every, sc.steps());
  const Metrics m = simulate_one(sc, setup, std::numeric_limits<double>::infinity(), {}, &rec);
  series = std::move(rec.series);
  return m;
}

void simulate_batch(const Scenario& sc, const LoopSetup& setup, std::span<const Gains> gains, std::span<Metrics> out,
                    std::span<unsigned char> done, const BatchControl& control, closed_loop::SimdPath path) {
  const std::size_t n = gains.size();
  if (out.size() < n || done.size() < n) throw std::logic_error("simulate_batch: result span smaller than the batch");
  sc.prepare();
  std::fill(done.begin(), done.begin() + static_cast<long>(n), static_cast<unsigned char>(0));
  run_batch(Batch{sc, setup, gains, out, done, control.caps, {}}, control, path);
}

void simulate_residuals_batch(const Scenario& sc, const LoopSetup& setup, std::span<const Gains> gains,
                              std::span<const std::span<double>> residuals, int threads, closed_loop::SimdPath path) {
  const std::size_t n = gains.size();
  if (residuals.size() < n) throw std::logic_error("simulate_residuals_batch: fewer residual vectors than gain sets");
  sc.prepare();
  std::vector<Metrics> out(n);  // the kernel writes them; the residuals are the result
  std::vector<unsigned char> done(n);
  BatchControl control;
  control.threads = threads;
  run_batch(Batch{sc, setup, gains, out, done, {}, residuals, detail::ResidualScale::of(sc, setup.weights)}, control, path);
}

}  // namespace gaintune::pvtol
