// The `quadrotor` problem plugin (examples/quadrotor/README.md): the geometric tracking
// controller of Lee, Leok & McClamroch (IEEE CDC 2010) on the paper's quadrotor, its gains
// (kx, kv, kR, kW) tuned by gaintune. Built out of tree against the installed package
// (find_package(gaintune)); loaded with `gaintune --plugin quadrotor.so`.
//
// The time loop is one lane kernel of gaintune's closed-loop layer
// (gaintune/problems/closed_loop/lockstep.hpp): width 1 is the one-loop (scalar) path, 2, 4
// and 8 the SIMD lanes, each lane the bits of the scalar run.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gaintune/core/error.hpp>
#include <gaintune/core/options.hpp>
#include <gaintune/core/parse.hpp>
#include <gaintune/core/plugin.hpp>
#include <gaintune/core/registry.hpp>
#include <gaintune/core/rk4.hpp>
#include <gaintune/problems/closed_loop/lockstep.hpp>
#include <gaintune/problems/closed_loop/metrics.hpp>
#include <gaintune/problems/closed_loop/penalty.hpp>
#include <gaintune/problems/closed_loop/problem.hpp>
#include <gaintune/problems/closed_loop/series.hpp>
#include <gaintune/problems/closed_loop/simd.hpp>
#include <gaintune/problems/closed_loop/time_grid.hpp>

#include "dynamics.hpp"

namespace quadrotor {
namespace {

namespace cl = gaintune::closed_loop;
using gaintune::InputError;

/// The problem's parameters (the spec's keys).
struct Spec {
  double horizon = 10.0, dt = 1e-3;
  double w_e = 1.0, w_u = 0.0;       // J = w_e ITAE / TF^2 + w_u (effort about hover) / TF
  double mass_error = 0.0, inertia_error = 0.0;  // the plant's m and J = the model's (1 + error)
  double robust = 0.0;  // > 0: also the plants m (1 +- robust) x J (1 +- robust); the worst case counts
  double band = 0.05;                // settling band of |ex|, m
  bool command_rates = true;         // false: Wc = Wc' = 0 (the loop diverges; a check)
};

/// The paper's case 1: xd = (0.4 t, 0.4 sin pi t, 0.6 cos pi t), b1d = (cos pi t, sin pi t, 0).
Reference case1(double t) {
  const double pi = std::numbers::pi, s = std::sin(pi * t), c = std::cos(pi * t);
  Reference r;
  r.x[0] = {0.4 * t, 0.4 * s, 0.6 * c};
  r.x[1] = {0.4, 0.4 * pi * c, -0.6 * pi * s};
  r.x[2] = {0.0, -0.4 * pi * pi * s, -0.6 * pi * pi * c};
  r.x[3] = {0.0, -0.4 * pi * pi * pi * c, 0.6 * pi * pi * pi * s};
  r.x[4] = {0.0, 0.4 * pi * pi * pi * pi * s, 0.6 * pi * pi * pi * pi * c};
  r.b1[0] = {c, s, 0.0};
  r.b1[1] = {-pi * s, pi * c, 0.0};
  r.b1[2] = {-pi * pi * c, -pi * pi * s, 0.0};
  return r;
}

/// One run's metrics (docs: examples/quadrotor/README.md).
struct Result {
  bool diverged = false, infeasible = false;
  double t_fail = 0.0;
  cl::ErrorMetrics position, attitude;
  double effort_thrust = 0.0, effort_moment = 0.0, effort_dev = 0.0;
  double peak_thrust = 0.0, peak_moment = 0.0, rotor_max = 0.0, rotor_min = 0.0;
  double cost = 0.0;
};

/// The worst case of two scenarios' results, metric by metric (the larger; the smaller for
/// rotor_min): a robust design is judged by the plant it does worst on.
Result worst_of(const Result& a, const Result& b) {
  Result r = a;
  r.diverged = a.diverged || b.diverged, r.infeasible = a.infeasible || b.infeasible;
  r.t_fail = std::max(a.t_fail, b.t_fail);
  auto hi = [](double& x, double y) { x = std::max(x, y); };
  for (auto [x, y] : {std::pair{&r.position, &b.position}, std::pair{&r.attitude, &b.attitude}})
    hi(x->rms_window, y->rms_window), hi(x->max_window, y->max_window), hi(x->settling_time, y->settling_time), hi(x->itae, y->itae);
  hi(r.effort_thrust, b.effort_thrust), hi(r.effort_moment, b.effort_moment), hi(r.effort_dev, b.effort_dev);
  hi(r.peak_thrust, b.peak_thrust), hi(r.peak_moment, b.peak_moment), hi(r.rotor_max, b.rotor_max), hi(r.cost, b.cost);
  r.rotor_min = std::min(a.rotor_min, b.rotor_min);
  return r;
}

/// The metrics of one loop, sample by sample (T: one loop or lanes).
template <class T>
struct Accumulator {
  Accumulator() : Accumulator(0, 0.05) {}
  Accumulator(std::size_t window_start, double band) : position(window_start, band), attitude(window_start, band) {}
  cl::BasicErrorAccumulator<T> position, attitude;
  T f2 = 0.0, m2 = 0.0, dev = 0.0, peak_f = 0.0, peak_m = 0.0, rotor_max = -HUGE_VAL, rotor_min = HUGE_VAL;
  /// A sample at pos, time t, of control c; `hover` = m g.
  void add(const cl::SamplePosition<T>& pos, const T& t, const Control<T>& c, const Params& p) {
    position.add(pos, t, norm(c.ex));
    attitude.add(pos, t, norm(c.eR));
    const T mm = dot(c.M, c.M), fd = c.f - p.m * p.g;
    f2 = f2 + c.f * c.f, m2 = m2 + mm, dev = dev + (fd * fd + mm);
    peak_f = cl::max_of(peak_f, cl::abs_of(c.f)), peak_m = cl::max_of(peak_m, cl::sqrt_of(mm));
    for (const T& fi : rotor_thrusts(p, c.f, c.M)) rotor_max = cl::max_of(rotor_max, fi), rotor_min = cl::min_of(rotor_min, fi);
  }
  template <class A, class B, class F>
  static void zip(A& a, B& b, F&& f) {
    f(a.f2, b.f2), f(a.m2, b.m2), f(a.dev, b.dev), f(a.peak_f, b.peak_f), f(a.peak_m, b.peak_m);
    f(a.rotor_max, b.rotor_max), f(a.rotor_min, b.rotor_min);
  }
  Accumulator<double> lane(int i) const {
    Accumulator<double> a(0, 0.0);
    a.position = position.lane(i), a.attitude = attitude.lane(i);
    zip(a, *this, [i](double& x, const T& v) { x = cl::lane(v, i); });
    return a;
  }
  void set_lane(int i, const Accumulator<double>& a) {
    position.set_lane(i, a.position), attitude.set_lane(i, a.attitude);
    zip(*this, a, [i](T& x, double v) { cl::set_lane(x, i, v); });
  }
  Result finish(const Spec& s, double dt, bool diverged, double t_fail) const requires std::is_same_v<T, double> {
    Result r;
    r.diverged = diverged;
    r.t_fail = diverged ? t_fail : 0.0;
    r.position = position.finish(dt, diverged), r.attitude = attitude.finish(dt, diverged);
    r.effort_thrust = f2 * dt, r.effort_moment = m2 * dt, r.effort_dev = dev * dt;
    r.peak_thrust = peak_f, r.peak_moment = peak_m, r.rotor_max = rotor_max, r.rotor_min = rotor_min;
    const double tf = s.horizon;
    auto term = [](double w, double v, double d) { return w == 0.0 ? 0.0 : w * v / d; };
    r.cost = diverged ? cl::failure_cost(t_fail, tf)
                      : cl::compress_cost(term(s.w_e, r.position.itae, tf * tf) + term(s.w_u, r.effort_dev, tf));
    return r;
  }
};

/// The precomputed reference at t_k, t_k + h/2 and t_k + h.
struct Grid {
  cl::TimeGrid time;
  std::vector<Reference> at, mid, end;
};

/// Where the kernel writes: the candidates' gains and results (and the logged series of a
/// one-candidate run).
struct Batch {
  const Spec& spec;
  const Params& model;  // the controller's
  const Params& plant;  // the plant's
  const Grid& grid;
  std::span<const Gains<double>> gains;
  std::span<Result> out;
  std::span<unsigned char> done;
  cl::SeriesRecorder* series = nullptr;
  /// One candidate's residual vector (width 1), 5 per sample: sqrt(2 w_e dt t |ex|) / TF and
  /// sqrt(2 w_u dt / TF) (f - m g, M1, M2, M3): 1/2 |r|^2 = w_e ITAE / TF^2 + w_u effort / TF,
  /// the sum J compresses (a monotone surrogate of J: residuals for Ceres).
  std::span<double> residuals = {};
};

inline constexpr std::size_t kResidualsPerSample = 5;

void residual_sample(std::span<double> r, std::size_t k, double t, const Control<double>& c, const Params& p, const Spec& s,
                     double dt) {
  const double tf = s.horizon, ku = std::sqrt(2.0 * s.w_u * dt / tf);
  double* out = r.data() + kResidualsPerSample * k;
  out[0] = std::sqrt(2.0 * s.w_e * dt * t * norm(c.ex)) / tf;
  out[1] = ku * (c.f - p.m * p.g), out[2] = ku * c.M[0], out[3] = ku * c.M[1], out[4] = ku * c.M[2];
}

const std::vector<std::string>& channels() {
  static const std::vector<std::string> c{"t",  "x",  "y",  "z",  "xd", "yd", "zd", "ex", "eR",
                                          "f",  "M1", "M2", "M3", "f1", "f2", "f3", "f4"};
  return c;
}

void log_sample(cl::SeriesRecorder& rec, std::size_t k, double t, const State<double>& X, const Reference& r,
                const Control<double>& c, const Params& p) {
  if (!rec.wants(k)) return;
  const auto rotors = rotor_thrusts(p, c.f, c.M);
  const double row[] = {t, X[0], X[1], X[2], r.x[0][0], r.x[0][1], r.x[0][2], norm(c.ex), norm(c.eR),
                        c.f, c.M[0], c.M[1], c.M[2], rotors[0], rotors[1], rotors[2], rotors[3]};
  rec.series.add_row(row);
}

/// Diverged: a non-finite state, or 100 m off the reference, or spinning beyond 1000 rad/s.
template <class T>
cl::MaskOf<T> diverged(const State<T>& X, const ReferenceOf<T>& r) {
  T zeros = X[0] * 0.0;
  for (std::size_t i = 1; i < kStateSize; ++i) zeros = zeros + X[i] * 0.0;
  const cl::MaskOf<T> finite = cl::abs_of(zeros) <= 0.0;
  return !finite || norm(pos(X) - r.x[0]) > 100.0 || norm(rate(X)) > 1e3;
}

template <int W>
class Kernel {
 public:
  static constexpr int width = W;
  using T = cl::LaneNumber<W>;

  explicit Kernel(const Batch& b) : b_(b), h_(b.grid.time.dt()), n_(b.grid.time.steps()) {
    X_.fill(0.0);
    k_.fill(0);
  }

  bool start(int lane, std::size_t i) {
    const Gains<double>& g = b_.gains[i];
    if (!(g.kx > 0.0 && g.kv > 0.0 && g.kR > 0.0 && g.kW > 0.0) ||
        !(g.kx < HUGE_VAL && g.kv < HUGE_VAL && g.kR < HUGE_VAL && g.kW < HUGE_VAL)) {
      Result r;  // a gain that is not positive and finite: not simulated
      r.infeasible = true;
      r.cost = cl::infeasible_cost(cl::kStructuralUnit);
      const double inf = HUGE_VAL;
      r.position.rms_window = r.position.settling_time = r.attitude.rms_window = inf;
      r.effort_thrust = r.effort_moment = r.peak_thrust = r.peak_moment = r.rotor_max = inf;
      r.rotor_min = -inf;
      if (!b_.residuals.empty()) cl::fill_penalty_residuals(b_.residuals, 0, r.cost);
      b_.out[i] = r, b_.done[i] = 1;
      return false;
    }
    cl::set_lane(k_g_.kx, lane, g.kx), cl::set_lane(k_g_.kv, lane, g.kv);
    cl::set_lane(k_g_.kR, lane, g.kR), cl::set_lane(k_g_.kW, lane, g.kW);
    State<double> x0{};  // at rest at the origin, R = I
    x0[6] = x0[10] = x0[14] = 1.0;
    for (std::size_t j = 0; j < kStateSize; ++j) cl::set_lane(X_[j], lane, x0[j]);
    k_[lane] = 0, candidate_[lane] = i;
    acc_.set_lane(lane, Accumulator<double>(b_.grid.time.second_half_start(), b_.spec.band));
    return true;
  }

  cl::LaneBits step(cl::LaneBits busy) {
    const auto [aligned, k0] = cl::common_index(k_, busy);  // all lanes at one time?
    ReferenceOf<T> r0, rm, r1;
    T t;
    cl::SamplePosition<T> pos;
    if (aligned) {
      r0 = broadcast<T>(b_.grid.at[k0]), rm = broadcast<T>(b_.grid.mid[k0]), r1 = broadcast<T>(b_.grid.end[k0]);
      t = b_.grid.time.time(k0);
      const auto p = cl::sample_position(k0, b_.grid.time.second_half_start());
      pos = {cl::uniform_mask<T>(p.has_prev), cl::uniform_mask<T>(p.in_window), cl::uniform_mask<T>(p.pair_in_window)};
    } else {
      for (int l = 0; l < W; ++l) {
        set_lane(r0, l, b_.grid.at[k_[l]]), set_lane(rm, l, b_.grid.mid[k_[l]]), set_lane(r1, l, b_.grid.end[k_[l]]);
        cl::set_lane(t, l, b_.grid.time.time(k_[l]));
        const auto p = cl::sample_position(k_[l], b_.grid.time.second_half_start());
        cl::set_lane(pos.has_prev, l, p.has_prev), cl::set_lane(pos.in_window, l, p.in_window);
        cl::set_lane(pos.pair_in_window, l, p.pair_in_window);
      }
    }
    Control<T> first{};
    State<T> Xn;
    gaintune::rk4_step(
        X_, h_,
        [&](int stage, const State<T>& Xs, State<T>& dX) {
          const ReferenceOf<T>& r = stage == 0 ? r0 : (stage == 3 ? r1 : rm);
          const Control<T> c = control_at(r, Xs);
          if (stage == 0) first = c;
          plant_rates(b_.plant, Xs, c.f, c.M, dX);
        },
        Xn);
    acc_.add(pos, t, first, b_.model);
    if constexpr (W == 1) {
      if (b_.series) log_sample(*b_.series, k0, t, X_, b_.grid.at[k0], first, b_.model);
      if (!b_.residuals.empty()) residual_sample(b_.residuals, k0, t, first, b_.model, b_.spec, h_);
    }
    // Diverged against the reference at t + h (where the state now is).
    const cl::LaneBits div = cl::bits(diverged(Xn, r1)) & busy;
    orthonormalise(Xn);
    X_ = Xn;
    for (int l = 0; l < W; ++l) k_[l] += busy >> l & 1u;
    cl::LaneBits ended = div;
    for (int l = 0; l < W; ++l) ended |= static_cast<cl::LaneBits>(k_[l] == n_ && (busy >> l & 1u)) << l;
    failed_ = (failed_ & ~busy) | div;
    return ended;
  }

  void finish(int lane) {
    const std::size_t i = candidate_[lane];
    Accumulator<double> acc = acc_.lane(lane);
    const double dt = h_;
    if (failed_ >> lane & 1u) {
      b_.out[i] = acc.finish(b_.spec, dt, true, b_.grid.time.time(k_[lane]));
      if (!b_.residuals.empty()) cl::fill_penalty_residuals(b_.residuals, kResidualsPerSample * k_[lane], b_.out[i].cost);
    } else {  // the sample at t_N: the control evaluated once more, for the metrics and the log
      State<double> x;
      for (std::size_t j = 0; j < kStateSize; ++j) x[j] = cl::lane(X_[j], lane);
      const Gains<double> g{cl::lane(k_g_.kx, lane), cl::lane(k_g_.kv, lane), cl::lane(k_g_.kR, lane), cl::lane(k_g_.kW, lane)};
      const Reference& r = b_.grid.at[n_];
      const Control<double> c = control_of(b_.model, g, broadcast<double>(r), x, b_.spec.command_rates);
      acc.add(cl::sample_position(n_, b_.grid.time.second_half_start()), b_.grid.time.time(n_), c, b_.model);
      if (b_.series) log_sample(*b_.series, n_, b_.grid.time.time(n_), x, r, c, b_.model);
      if (!b_.residuals.empty()) residual_sample(b_.residuals, n_, b_.grid.time.time(n_), c, b_.model, b_.spec, dt);
      b_.out[i] = acc.finish(b_.spec, dt, false, 0.0);
    }
    b_.done[i] = 1;
    for (std::size_t j = 0; j < kStateSize; ++j) cl::set_lane(X_[j], lane, (j == 6 || j == 10 || j == 14) ? 1.0 : 0.0);
    k_[lane] = 0;
  }

  /// The controller with or without the command's rates (Spec::command_rates).
  template <class U>
  static Control<U> control_of(const Params& p, const Gains<U>& g, const ReferenceOf<U>& r, const State<U>& X, bool rates) {
    return rates ? control<U, true>(p, g, r, X) : control<U, false>(p, g, r, X);
  }

 private:
  Control<T> control_at(const ReferenceOf<T>& r, const State<T>& X) const {
    return control_of(b_.model, k_g_, r, X, b_.spec.command_rates);
  }
  const Batch& b_;
  double h_;
  std::size_t n_;
  State<T> X_;
  Gains<T> k_g_{T(1.0), T(1.0), T(1.0), T(1.0)};
  std::array<std::size_t, W> k_{}, candidate_{};
  cl::LaneBits failed_ = 0;
  Accumulator<T> acc_;
};

void run(const Batch& b, const gaintune::BatchControl& control, cl::SimdPath path) {
  cl::lockstep_batch(path, b.gains.size(), control, [&]<int W>() { return Kernel<W>(b); });
}

/// The report's metrics of a result, in metric_names() order.
struct MetricDef {
  const char* name;
  double (*value)(const Result&);
  const char* help;
};
const MetricDef kMetrics[] = {
    {"cost", [](const Result& r) { return r.cost; }, "J = w_e ITAE / TF^2 + w_u effort about hover / TF (a finite penalty if diverged)"},
    {"rms_error", [](const Result& r) { return r.position.rms_window; }, "RMS of |x - xd| over the second half, m"},
    {"max_error", [](const Result& r) { return r.position.max_window; }, "max |x - xd| over the second half, m"},
    {"settling_time", [](const Result& r) { return r.position.settling_time; }, "last t with |x - xd| > band, s"},
    {"itae", [](const Result& r) { return r.position.itae; }, "sum t |x - xd| dt"},
    {"attitude_rms", [](const Result& r) { return r.attitude.rms_window; }, "RMS of |eR| over the second half"},
    {"effort_thrust", [](const Result& r) { return r.effort_thrust; }, "sum f^2 dt, N^2 s"},
    {"effort_moment", [](const Result& r) { return r.effort_moment; }, "sum |M|^2 dt, N^2 m^2 s"},
    {"peak_thrust", [](const Result& r) { return r.peak_thrust; }, "max |f|, N"},
    {"peak_moment", [](const Result& r) { return r.peak_moment; }, "max |M|, N m"},
    {"rotor_max", [](const Result& r) { return r.rotor_max; }, "largest rotor thrust through the allocation matrix, N"},
    {"rotor_min", [](const Result& r) { return r.rotor_min; }, "smallest rotor thrust (negative: not realisable), N"},
};

class QuadrotorProblem final : public cl::ClosedLoopProblem {
 public:
  explicit QuadrotorProblem(const Spec& spec) : spec_(spec) {
    grid_.time = cl::TimeGrid(spec.dt, spec.horizon, 0.01, 100.0, 10000000, "problem quadrotor: dt", "problem quadrotor: horizon");
    const std::size_t n = grid_.time.steps();
    const double h = grid_.time.dt();
    for (std::size_t k = 0; k <= n; ++k) grid_.at.push_back(case1(grid_.time.time(k)));
    for (std::size_t k = 0; k < n; ++k) {
      grid_.mid.push_back(case1(grid_.time.time(k) + 0.5 * h));
      grid_.end.push_back(case1(grid_.time.time(k + 1)));
    }
    grid_.end.push_back(grid_.at[n]), grid_.mid.push_back(grid_.at[n]);  // never read (k < n)
    // The plants: the nominal one (the model's m and J x (1 + error)), and with robust > 0 the
    // four corners m (1 +- robust) x J (1 +- robust) about it.
    auto plant = [&](double dm, double dj) {
      Params p = model_;
      p.m = model_.m * (1.0 + spec.mass_error) * (1.0 + dm);
      for (double& j : p.J) j *= (1.0 + spec.inertia_error) * (1.0 + dj);
      return p;
    };
    plants_.push_back(plant(0.0, 0.0));
    if (spec.robust > 0.0)
      for (double dm : {-spec.robust, spec.robust})
        for (double dj : {-spec.robust, spec.robust}) plants_.push_back(plant(dm, dj));
    set_variables(cl::DecisionVector({"kx", "kv", "kR", "kW"}, {1.0, 1.0, 0.1, 0.05}, {400.0, 150.0, 60.0, 20.0}));
    gaintune::Capabilities caps = capabilities();
    caps.memory_bytes = 3.0 * static_cast<double>(n + 1) * sizeof(Reference);  // one grid for every plant
    // Residuals for least-squares refinement (+ceres): the one plant's cost is a sum of squares;
    // the worst case over several plants is not, so robust > 0 offers none.
    caps.residuals = plants_.size() == 1 ? kResidualsPerSample * (n + 1) : 0;
    caps.reference_points = {{"lee2010", "Lee, Leok & McClamroch (2010): kx = 16 m, kv = 5.6 m, kR = 8.81, kW = 2.54",
                              {16.0 * model_.m, 5.6 * model_.m, 8.81, 2.54}}};
    declare(std::move(caps));
  }

  std::string name() const override { return "quadrotor"; }

  void evaluate_point(std::span<const double> x, const gaintune::PointRequest& request) const override {
    refuse_unoffered(request);
    const Result r = simulate(x, nullptr, request.r);
    if (!request.f.empty()) request.f[0] = r.cost;
    if (!request.metrics.empty()) metric_values(r, request.metrics);
  }

  /// The columns in SIMD lanes (the machine's path), every want from the same runs.
  void evaluate_batch(const gaintune::BatchRequest& request) const override {
    if (!request.r.empty()) return Problem::evaluate_batch(request);  // residuals: point by point (width 1)
    const std::size_t n = request.size(), nm = request.metrics.size() / std::max<std::size_t>(n, 1);
    std::vector<Gains<double>> gains(n);
    for (std::size_t i = 0; i < n; ++i)
      gains[i] = gains_at({request.X.col(static_cast<long>(i)).data(), static_cast<std::size_t>(request.X.rows())});
    std::vector<Result> out(n), scenario(n);
    std::vector<unsigned char> done(n, 0);
    for (std::size_t s = 0; s < plants_.size(); ++s) {  // each plant over the whole batch, in lanes
      std::vector<unsigned char> ran(n, 0);
      const Batch b{spec_, model_, plants_[s], grid_, gains, s == 0 ? std::span<Result>(out) : std::span<Result>(scenario), ran};
      run(b, request.control, cl::simd_path());
      for (std::size_t i = 0; i < n; ++i) {
        if (s > 0 && done[i] && ran[i]) out[i] = worst_of(out[i], scenario[i]);
        done[i] = s == 0 ? ran[i] : static_cast<unsigned char>(done[i] && ran[i]);
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!request.done.empty()) request.done[i] = done[i];
      if (!request.violation.empty()) request.violation[i] = 0.0;
      if (!done[i]) continue;
      if (!request.f.empty()) request.f[i] = out[i].cost;
      if (nm) metric_values(out[i], request.metrics.subspan(i * nm, nm));
    }
  }

  std::vector<double> default_point() const override { return reference_points().front().x; }
  std::vector<gaintune::SeriesLayout> series_layout() const override { return {{"run", channels()}}; }
  std::vector<std::string> metric_names() const override {
    std::vector<std::string> names;
    for (const auto& m : kMetrics) names.emplace_back(m.name);
    return names;
  }

  gaintune::PointReport report(std::span<const double> x, std::size_t every, bool with_series) const override {
    variables().check_size(x, "gain vector");
    cl::SeriesRecorder rec(channels(), every, grid_.time.steps());
    const Result r = simulate(x, with_series ? &rec : nullptr);
    gaintune::PointReport rep;
    rep.status = r.infeasible ? "infeasible" : (r.diverged ? "diverged" : "ok");
    for (const auto& m : kMetrics) rep.metrics.push_back({m.name, m.value(r), m.help});
    const Gains<double> g = gains_at(x);
    rep.parameters = {{"kx", g.kx, "position gain, N/m"},       {"kv", g.kv, "velocity gain, N s/m"},
                      {"kR", g.kR, "attitude gain, N m"},       {"kW", g.kW, "angular-rate gain, N m s"},
                      {"m", model_.m, "the controller's mass, kg"}, {"plant_m", plants_[0].m, "the plant's mass, kg"},
                      {"scenarios", static_cast<double>(plants_.size()), "plants the metrics are the worst case over (the series: the first)"}};
    if (with_series && !r.infeasible) {
      rep.series_names = {"run"};
      rep.series.push_back(std::move(rec.series));
      rep.figures = {{"position", "position and reference (e3 down)", "run", {{"t", "x"}, {"t", "xd"}, {"t", "y"}, {"t", "yd"}, {"t", "z"}, {"t", "zd"}}, "t", "m"},
                     {"errors", "position and attitude errors", "run", {{"t", "ex"}, {"t", "eR"}}, "t", ""},
                     {"rotors", "rotor thrusts", "run", {{"t", "f1"}, {"t", "f2"}, {"t", "f3"}, {"t", "f4"}}, "t", "N"}};
    }
    return rep;
  }

 private:
  Gains<double> gains_at(std::span<const double> x) const {
    variables().check_size(x, "gain vector");
    return {x[0], x[1], x[2], x[3]};
  }
  /// One loop: the kernel at width 1, on each plant (the series and residuals: the nominal plant's).
  Result simulate(std::span<const double> x, cl::SeriesRecorder* series = nullptr, std::span<double> residuals = {}) const {
    const Gains<double> g[] = {gains_at(x)};
    Result worst;
    for (std::size_t s = 0; s < plants_.size(); ++s) {
      Result out[1];
      unsigned char done[1] = {0};
      const Batch b{spec_, model_, plants_[s], grid_, g, out, done, s == 0 ? series : nullptr, s == 0 ? residuals : std::span<double>()};
      run(b, gaintune::BatchControl{}, cl::SimdPath::scalar);
      worst = s == 0 ? out[0] : worst_of(worst, out[0]);
    }
    return worst;
  }
  static void metric_values(const Result& r, std::span<double> values) {
    if (values.size() != std::size(kMetrics)) throw std::logic_error("quadrotor: a metric request of the wrong size");
    for (std::size_t k = 0; k < values.size(); ++k) values[k] = kMetrics[k].value(r);
  }
  Spec spec_;
  Params model_;
  std::vector<Params> plants_;
  Grid grid_;
};

const gaintune::OptionTable<Spec>& table() {
  static const auto t = gaintune::OptionTable<Spec>("problem quadrotor")
                            .real("horizon", &Spec::horizon, 0.1, 100.0, "simulated time TF, s (the paper: 10)")
                            .real("dt", &Spec::dt, 1e-5, 0.01, "RK4 step, s (TF a whole number of steps)")
                            .real("w_e", &Spec::w_e, 0.0, 1e12, "weight of ITAE / TF^2 in J")
                            .real("w_u", &Spec::w_u, 0.0, 1e12, "weight of the effort about hover / TF in J")
                            .real("mass_error", &Spec::mass_error, -0.5, 1.0, "the plant's mass is m (1 + mass_error)")
                            .real("inertia_error", &Spec::inertia_error, -0.5, 1.0, "the plant's inertia is J (1 + inertia_error)")
                            .real("robust", &Spec::robust, 0.0, 0.5,
                                  "0: one plant; > 0: also m (1 +- robust) x J (1 +- robust), metrics the worst case over the 5")
                            .real("band", &Spec::band, 1e-6, 10.0, "settling band of |x - xd|, m")
                            .boolean("command_rates", &Spec::command_rates,
                                     "use the commanded attitude's rates Wc, Wc' (false: zero, the loop diverges)");
  return t;
}

void register_problems(void* registry) {
  gaintune::ProblemEntry e{"quadrotor",
                           "quadrotor on SE(3) under Lee, Leok & McClamroch's geometric controller (examples/quadrotor)",
                           table().schema(), [](const std::vector<gaintune::KeyValue>& kvs) -> std::unique_ptr<gaintune::Problem> {
                             Spec s;
                             table().set_all(s, kvs);
                             return std::make_unique<QuadrotorProblem>(s);
                           }};
  e.metric_goals = true;  // require=, objectives=, reference= on the metrics
  static_cast<gaintune::ProblemRegistry*>(registry)->add(std::move(e));
}

}  // namespace
}  // namespace quadrotor

extern "C" const gaintune_plugin_v1* gaintune_plugin_entry(void) {
  static const gaintune_plugin_v1 info{GAINTUNE_PLUGIN_ABI_VERSION, "quadrotor",
                                       "a quadrotor on SE(3) under the geometric tracking controller (Lee et al. 2010)",
                                       nullptr, &quadrotor::register_problems};
  return &info;
}
