// The two-by-two linear loop (docs/lti.md, "Two-by-two plants"): x' = A x + B u(t - L), y = C x
// with two inputs and two outputs, under
//   mimo=diagonal   one PI/PID block per channel, e_i -> u_i (the PID problem's form, each
//                   channel's own set-point weight b and filter N),
//   mimo=decoupled  the same blocks behind the static decoupler W = G(0)^-1: u = W v,
//   mimo=full       u = Kp e + Ki int e with full 2 x 2 matrices (controller=pi).
// Scored on the exact continuous loop — the singular-value peaks of S = (I + G K)^-1, T and K S,
// the margins of each loop broken at its plant input with the other closed (the delay exact), the
// closed-loop poles (the delay by a Pade approximant) — and the sampled loop (exact ZOH, the
// delay as whole samples): set-point steps on each output and load steps at each input.
#include "problems/lti/mimo.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "core/error.hpp"
#include "core/parse.hpp"
#include "problems/closed_loop/metrics.hpp"
#include "problems/closed_loop/penalty.hpp"
#include "problems/closed_loop/problem.hpp"
#include "problems/closed_loop/series.hpp"
#include "problems/closed_loop/time_grid.hpp"
#include "problems/linear_loop/loop.hpp"
#include "problems/linear_loop/loop_metrics.hpp"
#include "problems/linear_loop/loop_step.hpp"
#include "problems/linear_loop/rules.hpp"

namespace gaintune::lti {
namespace {

using closed_loop::TimeGrid;
using Mat2 = Eigen::Matrix2d;
using Mat2c = Eigen::Matrix2cd;
using Eigen::MatrixXd;

inline constexpr double kUnstableMetric = 1e6;  // as the single loop's (docs/lti.md, "Unstable loops")
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// The largest and smallest singular values of a 2 x 2 matrix (the eigenvalues of M^H M in
/// closed form).
std::pair<double, double> singular_values(const Mat2c& M) {
  const Mat2c H = M.adjoint() * M;
  const double a = H(0, 0).real(), d = H(1, 1).real(), b = std::abs(H(0, 1));
  const double m = 0.5 * (a + d), r = std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  return {std::sqrt(m + r), std::sqrt(std::max(0.0, m - r))};
}

/// A state space (A, B, C, D) of any size, for the closed-loop poles.
struct Ss {
  MatrixXd A, B, C, D;
};
/// b after a: u -> a -> b -> y.
Ss series(const Ss& a, const Ss& b) {
  const long na = a.A.rows(), nb = b.A.rows();
  Ss s;
  s.A = MatrixXd::Zero(na + nb, na + nb);
  s.A.topLeftCorner(na, na) = a.A;
  s.A.bottomLeftCorner(nb, na) = b.B * a.C;
  s.A.bottomRightCorner(nb, nb) = b.A;
  s.B = MatrixXd(na + nb, a.B.cols());
  s.B << a.B, b.B * a.D;
  s.C = MatrixXd(b.C.rows(), na + nb);
  s.C << b.D * a.C, b.C;
  s.D = b.D * a.D;
  return s;
}
/// Block diagonal: two systems side by side.
Ss append(const Ss& a, const Ss& b) {
  auto diag = [](const MatrixXd& x, const MatrixXd& y) {
    MatrixXd m = MatrixXd::Zero(x.rows() + y.rows(), x.cols() + y.cols());
    m.topLeftCorner(x.rows(), x.cols()) = x;
    m.bottomRightCorner(y.rows(), y.cols()) = y;
    return m;
  };
  return {diag(a.A, b.A), diag(a.B, b.B), diag(a.C, b.C), diag(a.D, b.D)};
}
/// A proper SISO transfer function num / den (deg num <= deg den): model.hpp's realisation.
Ss siso(const Polynomial& num, const Polynomial& den) {
  const StateSpace r = realise(TransferFunction{num, den, 0.0});
  return {r.A, r.B, r.C, MatrixXd::Constant(1, 1, r.D)};
}

/// The controller of a point.
struct MimoController {
  bool full = false;
  std::array<linear_loop::Controller, 2> ch;  // diagonal, decoupled: the channel blocks
  Mat2 W = Mat2::Identity(), Winv = Mat2::Identity();
  Mat2 Kp = Mat2::Zero(), Ki = Mat2::Zero();  // full
  double u_max = kInf, rate_max = kInf, tt = 0.0;
  bool limited() const { return u_max < kInf || rate_max < kInf; }
  Mat2c response(double w) const {
    if (full) return Kp.cast<cplx>() + Ki.cast<cplx>() / cplx(0.0, w);
    Mat2c d = Mat2c::Zero();
    d(0, 0) = ch[0].response(w), d(1, 1) = ch[1].response(w);
    return W.cast<cplx>() * d;
  }
  /// K(inf): |C S| tends to it at high frequency.
  Mat2 high_frequency() const {
    if (full) return Kp;
    Mat2 d = Mat2::Zero();
    for (int i = 0; i < 2; ++i) d(i, i) = ch[static_cast<std::size_t>(i)].high_frequency_gain();
    return W * d;
  }
  bool integral(int i) const { return full ? Ki.determinant() != 0.0 : ch[static_cast<std::size_t>(i)].ki > 0.0; }
  /// The controller as a state space (for the poles): a PI/PID channel has an integrator when ki > 0
  /// and a derivative filter state when kd > 0.
  Ss state_space() const {
    if (full) {
      if (Ki.isZero(0.0)) return {MatrixXd::Zero(0, 0), MatrixXd::Zero(0, 2), MatrixXd::Zero(2, 0), Kp};
      return {MatrixXd::Zero(2, 2), MatrixXd::Identity(2, 2), Ki, Kp};
    }
    auto channel = [](const linear_loop::Controller& c) {
      const double tf = c.filter_time();
      const bool d = c.kd > 0.0 && std::isfinite(tf) && tf > 0.0;
      const long n = (c.ki > 0.0 ? 1 : 0) + (d ? 1 : 0);
      Ss s{MatrixXd::Zero(n, n), MatrixXd::Ones(n, 1), MatrixXd::Zero(1, n), MatrixXd::Constant(1, 1, c.kp + (d ? c.kd / tf : 0.0))};
      long k = 0;
      if (c.ki > 0.0) s.C(0, k++) = c.ki;  // x' = e, ki x
      if (d) s.A(k, k) = -1.0 / tf, s.C(0, k) = -c.kd / (tf * tf);  // x' = -x / Tf + e: kd s / (1 + s Tf) = kd / Tf - kd / Tf^2 x
      return s;
    };
    Ss s = append(channel(ch[0]), channel(ch[1]));
    s.C = W * s.C, s.D = W * s.D;
    return s;
  }
};

/// One response of the sampled loop: a unit set-point step on output `channel` or a unit load
/// step at input `channel`.
struct MimoRun {
  closed_loop::ErrorMetrics error;  // of |e1| + |e2|
  closed_loop::InputMetrics<2> input;
  closed_loop::StepMetrics step;    // the stepped output's (set-point runs)
  double coupling = 0.0;            // max |y_j| of the other output (set-point runs)
  double peak_y = 0.0;              // max_j max |y_j|
  bool diverged = false;
  double t_fail = 0.0;
};

class MimoProblem final : public closed_loop::ClosedLoopProblem {
 public:
  MimoProblem(const LtiSpec& spec, const MimoStateSpace& plant) : spec_(spec), plant_(plant) {
    const std::string ctl = spec.controller;
    if (ctl != "pi" && ctl != "pid")
      throw InputError("problem lti: controller=" + ctl + " on the 2 x 2 plant " + quote_path(spec.plant) +
                       ": one loop per channel takes controller=pi or pid (docs/lti.md, two-by-two plants)");
    if (spec.mimo == "full" && ctl != "pi")
      throw InputError("problem lti: mimo=full is a multivariable PI: give controller=pi (not " + ctl + ")");
    n_ = plant.A.rows();
    const Eigen::EigenSolver<MatrixXd> es(plant.A, false);
    theta_ = time_scale(std::vector<cplx>(es.eigenvalues().begin(), es.eigenvalues().end()), plant.delay);
    grid_ = loop_grid(spec.dt, spec.horizon, theta_, plant.delay, "problem lti");
    ds_ = grid_.whole_steps(plant.delay, "problem lti: delay with dt");
    if (ds_ > linear_loop::SampledLoop::kMaxDelaySteps)
      throw InputError("problem lti: the delay is " + std::to_string(ds_) + " steps of dt, at most " +
                       std::to_string(linear_loop::SampledLoop::kMaxDelaySteps) + " allowed (raise dt)");
    // Exact ZOH of both inputs (Van Loan): exp([[A, B], [0, 0]] h).
    MatrixXd M = MatrixXd::Zero(n_ + 2, n_ + 2);
    M.topLeftCorner(n_, n_) = plant.A * grid_.dt();
    M.topRightCorner(n_, 2) = plant.B * grid_.dt();
    const MatrixXd E = M.exp();
    phi_ = E.topLeftCorner(n_, n_), gamma_ = E.topRightCorner(n_, 2);
    const Eigen::FullPivLU<MatrixXd> lu(plant.A);
    if (lu.isInvertible()) g0_ = -plant.C * lu.solve(plant.B);
    if (spec.mimo == "decoupled") {
      if (!g0_ || std::abs(g0_->determinant()) < 1e-12 * g0_->cwiseAbs().maxCoeff() * g0_->cwiseAbs().maxCoeff())
        throw InputError("problem lti: mimo=decoupled needs a finite, invertible static gain G(0) = -C A^-1 B; the plant " +
                         quote_path(spec.plant) + (g0_ ? " has a singular one" : " integrates (A is singular)"));
      W_ = g0_->inverse();
    }
    if (spec.mimo != "full" && g0_)
      for (int i = 0; i < 2; ++i)
        if ((*g0_ * W_)(i, i) <= 0.0)
          throw InputError("problem lti: channel " + std::to_string(i + 1) + " of " + quote_path(spec.plant) + " has the static gain " +
                           format_exact((*g0_ * W_)(i, i)) + " <= 0: the blocks' gains are >= 0, so pair input " +
                           std::to_string(i + 1) + " with an output it raises (reorder C's rows, or negate one)");
    const double lo = 1e-3 / theta_, hi = 1e3 / theta_;
    const auto points = static_cast<std::size_t>(spec.frequencies);
    for (std::size_t k = 0; k < points; ++k) {
      const double w = lo * std::pow(hi / lo, static_cast<double>(k) / static_cast<double>(points - 1));
      w_.push_back(w), g_.push_back(plant_response(w));
    }
    make_box();
    set_reference_points(zn_points());
  }

  std::string name() const override { return "lti:mimo=" + spec_.mimo + ",controller=" + spec_.controller; }
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override {
    refuse_unoffered(request);
    linear_loop::answer_point(x, request, [this](std::span<const double> p, std::vector<double>* v) { return score(p, v); });
  }
  std::vector<double> default_point() const override { return linear_loop::reference_or_middle(*this); }
  /// The Ziegler-Nichols point, declared by the constructor.
  std::vector<NamedPoint> zn_points() const {
    // Ziegler & Nichols (1942) on each channel's own loop, the other open (the frequency-response
    // rule, linear_loop::ziegler_nichols_ultimate); full: those gains on the diagonals of Kp and Ki.
    if (!ultimate_[0].found || !ultimate_[1].found) return {};
    const bool pid = spec_.controller == "pid";
    std::vector<double> x;
    std::array<std::array<double, 3>, 2> g{};
    for (std::size_t i = 0; i < 2; ++i) {
      const linear_loop::RuleGains r = linear_loop::ziegler_nichols_ultimate(ultimate_[i].ku, ultimate_[i].tu, pid);
      g[i] = {r.kp, r.ki, r.kd};
    }
    if (spec_.mimo == "full") x = {g[0][0], 0.0, 0.0, g[1][0], g[0][1], 0.0, 0.0, g[1][1]};
    else
      for (std::size_t i = 0; i < 2; ++i) x.insert(x.end(), g[i].begin(), g[i].begin() + (pid ? 3 : 2));
    if (!bounds().contains(x)) return {};
    return {{"zn", "Ziegler-Nichols frequency-response rule on each channel's own loop (the other open)", x}};
  }
  std::vector<SeriesLayout> series_layout() const override {
    return {{"setpoint_1", channels()}, {"setpoint_2", channels()}, {"load_1", channels()}, {"load_2", channels()},
            {"frequency", {"w", "sv_max_S", "sv_max_T", "sv_min_T", "sv_max_CS", "one"}}};
  }
  std::vector<std::string> metric_names() const override {
    std::vector<std::string> names;
    for (const auto& m : metric_help()) names.push_back(m.first);
    return names;
  }
  PointReport report(std::span<const double> x, std::size_t every, bool with_series) const override {
    std::array<std::optional<closed_loop::SeriesRecorder>, 4> rec;
    if (with_series)
      for (auto& r : rec) r.emplace(channels(), every, grid_.steps());
    std::vector<double> values;
    std::string status;
    score(x, &values, &status, with_series ? &rec : nullptr);
    PointReport rep;
    rep.status = status;
    const auto help = metric_help();
    for (std::size_t k = 0; k < values.size(); ++k) rep.metrics.push_back({help[k].first, values[k], help[k].second});
    const MimoController c = controller(x);
    const auto& names = variables().names();
    for (std::size_t k = 0; k < names.size(); ++k) rep.parameters.push_back({names[k], x[k], "tuned"});
    if (!c.full)
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) rep.parameters.push_back({"W" + std::to_string(i + 1) + std::to_string(j + 1), c.W(i, j), "decoupler"});
    rep.parameters.push_back({"theta", theta_, "the time scale Theta of the grid (docs/lti.md)"});
    if (with_series && status != "unstable") {
      for (const auto& l : series_layout()) rep.series_names.push_back(l.name);
      for (auto& r : rec) rep.series.push_back(std::move(r->series));
      TimeSeries freq(series_layout()[4].channels);
      for (std::size_t k = 0; k < w_.size(); ++k) {
        const Parts p = parts(c, k);
        const double row[] = {w_[k], p.s.first, p.t.first, p.t.second, p.cs.first, 1.0};
        freq.add_row(row);
      }
      rep.series.push_back(std::move(freq));
      auto step = [](int i) {
        return Figure{"setpoint_" + std::to_string(i), "unit set-point step on output " + std::to_string(i), "setpoint_" + std::to_string(i),
                      {{"t", "y1"}, {"t", "y2"}, {"t", "u1"}, {"t", "u2"}}, "t", "", false};
      };
      auto load = [](int i) {
        return Figure{"load_" + std::to_string(i), "unit load step at input " + std::to_string(i), "load_" + std::to_string(i),
                      {{"t", "y1"}, {"t", "y2"}, {"t", "u1"}, {"t", "u2"}}, "t", "", false};
      };
      rep.figures = {step(1), step(2), load(1), load(2),
                     {"sensitivity", "singular values of S (peak Ms = " + format_exact(std::round(values[1] * 1000.0) / 1000.0) +
                                         "), T and K S", "frequency", {{"w", "sv_max_S"}, {"w", "sv_max_T"}, {"w", "sv_min_T"}, {"w", "one"}},
                      "w [rad/s]", "", false, true}};
    }
    return rep;
  }

 private:
  static std::vector<std::string> channels() { return {"t", "r1", "r2", "d1", "d2", "y1", "y2", "u1", "u2"}; }
  static const std::vector<std::pair<std::string, std::string>>& metric_help() {
    static const std::vector<std::pair<std::string, std::string>> m = {
        {"cost", "the objective (cost=...; summed over the two steps; a finite penalty when the loop is unstable, docs/lti.md)"},
        {"ms", "max over w of the largest singular value of S = (I + G K)^-1"},
        {"mt", "max over w of the largest singular value of T = G K (I + G K)^-1"},
        {"gm", "gain margin, a ratio: the least of the two loops broken at their plant inputs, the other closed"},
        {"gm_db", "gain margin, dB"},
        {"pm", "phase margin, degrees: the least of the two loops (each broken at its input, the other closed)"},
        {"dm", "delay margin pm / wc, s: the least of the two loops"},
        {"wc", "gain crossover of the loop with the least phase margin, rad/s"},
        {"bandwidth", "first w with the smallest singular value of T below its low-frequency value / sqrt 2, rad/s"},
        {"cs_peak", "max over w of the largest singular value of K S: noise to the control inputs"},
        {"rhp_poles", "closed-loop poles in the right half plane (the delay by a Pade approximant)"},
        {"spectral_abscissa", "largest real part of the closed-loop poles, 1/s"},
        {"damping_min", "least damping ratio -Re p / |p| of the closed-loop poles"},
        {"overshoot", "the larger set-point overshoot of the two outputs (each stepped alone), % of the final value"},
        {"rise_time", "the longer 10-90 % rise time of the two set-point steps, s"},
        {"settling_time", "the longer settling time (settle_band) of the two set-point steps, s"},
        {"iae_setpoint", "sum |r1 - y1| + |r2 - y2| dt over both set-point steps"},
        {"itae_setpoint", "sum t (|r1 - y1| + |r2 - y2|) dt over both set-point steps"},
        {"peak_u", "max |u_j|, set-point steps"},
        {"iae_load", "sum |y1| + |y2| dt over unit load steps at each input"},
        {"peak_load", "max |y_j|, load steps"},
        {"interaction", "max |y_j| of the output not stepped, set-point steps (coupling; a fraction of the step)"},
    };
    return m;
  }

  Mat2c plant_response(double w) const {
    const Eigen::MatrixXcd R = (cplx(0.0, w) * Eigen::MatrixXcd::Identity(n_, n_) - plant_.A.cast<cplx>()).partialPivLu().solve(plant_.B.cast<cplx>());
    return (plant_.C.cast<cplx>() * R) * std::polar(1.0, -w * plant_.delay);
  }
  /// Per channel: kp, ki (, kd) from the channel's ultimate point ((G W)_ii with the other loop
  /// open), 3 x Ziegler-Nichols, unless kp_max, ki_max, kd_max are given; full: Kp, Ki entries
  /// in [-kp_max, kp_max], [-ki_max, ki_max] (required).
  void make_box() {
    const bool pid = spec_.controller == "pid";
    for (int i = 0; i < 2; ++i)
      ultimate_[static_cast<std::size_t>(i)] =
          ultimate_point([&](double w) { return (plant_response(w) * W_.cast<cplx>())(i, i); }, 1e-3 / theta_, 1e3 / theta_);
    std::vector<std::string> names;
    std::vector<double> lo, hi;
    if (spec_.mimo == "full") {
      if (spec_.kp_max == 0.0 || spec_.ki_max == 0.0)
        throw InputError("problem lti: mimo=full: give the bounds kp_max and ki_max of the gain matrices' entries (docs/lti.md)");
      for (const char* m : {"kp", "ki"})
        for (const char* ij : {"11", "12", "21", "22"}) {
          names.push_back(std::string(m) + ij);
          const double b = m[1] == 'p' ? spec_.kp_max : spec_.ki_max;
          lo.push_back(-b), hi.push_back(b);
        }
      set_variables(closed_loop::DecisionVector(names, lo, hi));
      return;
    }
    for (std::size_t i = 0; i < 2; ++i) {
      const Ultimate& u = ultimate_[i];
      const bool auto_box = spec_.kp_max == 0.0 || spec_.ki_max == 0.0 || (pid && spec_.kd_max == 0.0);
      if (auto_box && !u.found)
        throw InputError("problem lti: channel " + std::to_string(i + 1) + " of " + quote_path(spec_.plant) +
                         " has no ultimate point (its phase never reaches -180 degrees, or it integrates): give the bounds kp_max, ki_max" +
                         (pid ? ", kd_max" : "") + " (docs/lti.md)");
      const std::string k = std::to_string(i + 1);
      names.push_back("kp" + k), lo.push_back(0.0), hi.push_back(spec_.kp_max > 0.0 ? spec_.kp_max : 3.0 * 0.6 * u.ku);
      names.push_back("ki" + k), lo.push_back(0.0), hi.push_back(spec_.ki_max > 0.0 ? spec_.ki_max : 3.0 * 1.2 * u.ku / u.tu);
      if (pid) names.push_back("kd" + k), lo.push_back(0.0), hi.push_back(spec_.kd_max > 0.0 ? spec_.kd_max : 3.0 * 0.075 * u.ku * u.tu);
    }
    set_variables(closed_loop::DecisionVector(names, lo, hi));
  }
  MimoController controller(std::span<const double> x) const {
    variables().check_size(x, "gain vector");
    MimoController c;
    c.full = spec_.mimo == "full";
    if (spec_.u_max > 0.0) c.u_max = spec_.u_max;
    if (spec_.rate_max > 0.0) c.rate_max = spec_.rate_max;
    if (c.full) {
      c.Kp << x[0], x[1], x[2], x[3];
      c.Ki << x[4], x[5], x[6], x[7];
      c.tt = spec_.tt > 0.0 ? spec_.tt : spec_.tt < 0.0 && c.limited() ? theta_ : 0.0;  // auto: Theta
      return c;
    }
    c.W = W_, c.Winv = W_.inverse();
    const std::size_t per = spec_.controller == "pid" ? 3 : 2;
    for (std::size_t i = 0; i < 2; ++i) {
      linear_loop::Controller& k = c.ch[i];
      k.kp = x[i * per], k.ki = x[i * per + 1], k.kd = per == 3 ? x[i * per + 2] : 0.0;
      k.N = spec_.N, k.b = spec_.b;
      // The channel's tracking time by the single loop's rule (its limits act on u, below).
      linear_loop::set_actuator(k, spec_.u_max, spec_.rate_max, spec_.tt);
    }
    return c;
  }

  /// S, T and K S at grid point k (their largest, and T's smallest, singular values).
  struct Parts {
    std::pair<double, double> s, t, cs;
  };
  Parts parts_at(const MimoController& c, const Mat2c& G, double w) const {
    const Mat2c K = c.response(w);
    const Mat2c S = (Mat2c::Identity() + G * K).inverse();
    return {singular_values(S), singular_values(Mat2c::Identity() - S), singular_values(K * S)};
  }
  Parts parts(const MimoController& c, std::size_t k) const { return parts_at(c, g_[k], w_[k]); }
  /// The loop broken at plant input i with the other closed: l_i = 1 / [(I + K G)^-1]_ii - 1.
  cplx input_loop(const MimoController& c, int i, double w) const {
    const Mat2c KG = c.response(w) * plant_response(w);
    return 1.0 / (Mat2c::Identity() + KG).inverse()(i, i) - 1.0;
  }

  struct Frequency {
    double ms = 0.0, mt = 0.0, cs = 0.0, bandwidth = kInf;
    linear_loop::Margins m;  // the least of the two loops
  };
  Frequency frequency(const MimoController& c, bool margins) const {
    Frequency f;
    // The peaks on the grid, each refined by Brent's method on log w between its neighbours.
    std::array<std::size_t, 3> at{};
    std::array<double, 3> peak{-1.0, -1.0, -1.0};
    const double t0 = parts(c, 0).t.second;
    double prev_tmin = t0;
    for (std::size_t k = 0; k < w_.size(); ++k) {
      const Parts p = parts(c, k);
      const double v[3] = {p.s.first, p.t.first, p.cs.first};
      for (std::size_t j = 0; j < 3; ++j)
        if (v[j] > peak[j]) peak[j] = v[j], at[j] = k;
      if (margins && !std::isfinite(f.bandwidth) && k > 0 && prev_tmin >= t0 / std::sqrt(2.0) && p.t.second < t0 / std::sqrt(2.0))
        f.bandwidth = linear_loop::bisect_log([&](double w) { return parts_at(c, plant_response(w), w).t.second - t0 / std::sqrt(2.0); }, w_[k - 1], w_[k]);
      prev_tmin = p.t.second;
    }
    for (std::size_t j = 0; j < (margins ? 3u : 1u); ++j) {
      const std::size_t k = at[j];
      const double a = w_[k == 0 ? 0 : k - 1], b = w_[std::min(k + 1, w_.size() - 1)];
      if (b > a) {
        auto value = [&](double w) {
          const Parts p = parts_at(c, plant_response(w), w);
          return j == 0 ? p.s.first : j == 1 ? p.t.first : p.cs.first;
        };
        peak[j] = std::max(peak[j], linear_loop::max_on_log(value, a, b).first);
      }
    }
    f.ms = std::max(peak[0], 1.0);  // S -> I as w -> inf (a strictly proper plant): its supremum is at least 1
    f.mt = peak[1], f.cs = peak[2];
    if (!margins) return f;
    Eigen::JacobiSVD<Mat2> svd(c.high_frequency());
    f.cs = std::max(f.cs, svd.singularValues()(0));  // K S -> K(inf) at high frequency
    f.m.pm = f.m.dm = f.m.gm = kInf;
    for (int i = 0; i < 2; ++i) {
      // Each input's loop through the single loop's analysis (a unit controller around l_i).
      const linear_loop::FrequencyAnalysis fa([&, i](double w) { return input_loop(c, i, w); }, w_.front(), w_.back(), w_.size(), 0, 1.0, 0);
      linear_loop::Margins m;
      linear_loop::Controller unit;
      unit.kp = 1.0;
      fa.analyse(unit, &m);
      if (m.pm < f.m.pm) f.m.pm = m.pm, f.m.wc = m.wc;
      f.m.dm = std::min(f.m.dm, m.dm);
      f.m.gm = std::min(f.m.gm, m.gm);
    }
    return f;
  }

  /// The closed-loop poles: the loop K -> delay (Pade) -> plant closed by e = r - y.
  std::pair<double, int> poles(const MimoController& c, double* damping) const {
    Ss delay{MatrixXd::Zero(0, 0), MatrixXd::Zero(0, 2), MatrixXd::Zero(2, 0), MatrixXd::Identity(2, 2)};
    if (plant_.delay > 0.0) {
      const auto [qn, qd] = pade(plant_.delay, spec_.pade);
      const Ss one = siso(qn, qd);
      delay = append(one, one);
    }
    const Ss p{plant_.A, plant_.B, plant_.C, MatrixXd::Zero(2, 2)};
    const Ss l = series(series(c.state_space(), delay), p);
    const MatrixXd Acl = l.A - l.B * l.C;  // D_L = 0: x' = A x + B (r - C x)
    const Eigen::EigenSolver<MatrixXd> es(Acl, false);
    double abscissa = -kInf, zeta = 1.0;
    int rhp = 0;
    for (long i = 0; i < es.eigenvalues().size(); ++i) {
      const cplx z = es.eigenvalues()[i];
      abscissa = std::max(abscissa, z.real());
      zeta = std::min(zeta, std::abs(z) > 0.0 ? -z.real() / std::abs(z) : 0.0);
      rhp += z.real() > 0.0;
    }
    if (damping) *damping = zeta;
    return {abscissa, rhp};
  }

  /// The sampled loop: a set-point step on output `channel` (load = false) or a load step at
  /// input `channel`; each channel's law is the linear-loop layer's (linear_loop::Channel, unlimited:
  /// the actuator acts on the input vector below).
  MimoRun simulate(const MimoController& c, int channel, bool load, closed_loop::SeriesRecorder* rec, double target) const {
    const double h = grid_.dt();
    const std::size_t steps = grid_.steps(), ws = grid_.second_half_start();
    const Eigen::Vector2d unit = Eigen::Vector2d::Unit(channel), zero = Eigen::Vector2d::Zero();
    const Eigen::Vector2d r = load ? zero : unit, dist = load ? unit : zero;
    std::array<linear_loop::Channel, 2> law;
    for (std::size_t i = 0; i < 2; ++i) {
      law[i] = linear_loop::Channel(c.ch[i], h);
      law[i].shape = linear_loop::LoopShape{};  // the PID law, unlimited: the actuator acts on u below
    }
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n_);
    Eigen::Vector2d integral = Eigen::Vector2d::Zero(), u_prev = Eigen::Vector2d::Zero();
    std::vector<Eigen::Vector2d> line(std::max<std::size_t>(ds_, 1), Eigen::Vector2d::Zero());
    std::size_t head = 0;
    closed_loop::ErrorAccumulator err(ws, 0.02);
    closed_loop::InputAccumulator<2> inp(ws, {0.0, 0.0});
    closed_loop::StepAccumulator step(target, spec_.settle_band);
    MimoRun run;
    for (std::size_t k = 0; k <= steps; ++k) {
      const double t = grid_.time(k);
      const Eigen::Vector2d y = plant_.C * x;
      if (!(std::abs(y[0]) <= 1e6 && std::abs(y[1]) <= 1e6)) {
        run.diverged = true, run.t_fail = t;
        break;
      }
      const Eigen::Vector2d e = r - y;
      Eigen::Vector2d v;  // the controller's unlimited output
      if (c.full) {
        v = c.Kp * e + integral;
        integral += c.Ki * e * h;
      } else {
        Eigen::Vector2d w;
        for (int i = 0; i < 2; ++i) {
          const auto ui = static_cast<std::size_t>(i);
          w[i] = law[ui].step(r[i], y[i], e[i], k == 0, h);
        }
        v = c.W * w;
      }
      Eigen::Vector2d u = v;
      if (c.limited()) {  // rate limit and saturation per input, then back-calculation of the integrators
        for (int j = 0; j < 2; ++j)
          u[j] = std::clamp(std::clamp(u[j], u_prev[j] - c.rate_max * h, u_prev[j] + c.rate_max * h), -c.u_max, c.u_max);
        u_prev = u;
        if (c.full) {
          if (c.tt > 0.0) integral += (h / c.tt) * (u - v);
        } else {
          const Eigen::Vector2d back = c.Winv * (u - v);  // in the channels' coordinates
          for (std::size_t i = 0; i < 2; ++i)
            if (c.ch[i].tt > 0.0) law[i].state.integral += h / c.ch[i].tt * back[static_cast<long>(i)];
        }
      }
      err.add(k, t, std::abs(e[0]) + std::abs(e[1]));
      inp.add(k, {u[0], u[1]});
      step.add(t, y[channel]);
      run.peak_y = std::max({run.peak_y, std::abs(y[0]), std::abs(y[1])});
      run.coupling = std::max(run.coupling, std::abs(y[1 - channel]));
      if (rec && rec->wants(k)) {
        const double row[] = {t, r[0], r[1], dist[0], dist[1], y[0], y[1], u[0], u[1]};
        rec->series.add_row(row);
      }
      Eigen::Vector2d now = u + dist;  // the load enters at the plant input
      if (ds_) {
        std::swap(now, line[head]);
        head = head + 1 == ds_ ? 0 : head + 1;
      }
      x = phi_ * x + gamma_ * now;
    }
    run.error = err.finish(h, run.diverged);
    run.input = inp.finish(h);
    run.step = step.finish(h, run.diverged);
    return run;
  }

  double score(std::span<const double> x, std::vector<double>* values, std::string* status = nullptr,
               std::array<std::optional<closed_loop::SeriesRecorder>, 4>* rec = nullptr) const {
    if (!std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); })) {
      if (values) values->assign(metric_help().size(), kInf);
      if (status) *status = "infeasible";
      return closed_loop::infeasible_cost(closed_loop::kNonFinitePenalty);
    }
    const MimoController c = controller(x);
    double damping = 1.0;
    const auto [abscissa, rhp] = poles(c, &damping);
    const bool stable = abscissa < 0.0;
    if (!stable) {
      const double sa = std::max(0.0, abscissa * theta_);
      const double cost = closed_loop::kFailureBase + closed_loop::kFailureSpan * sa / (1.0 + sa);
      if (status) *status = "unstable";
      if (values) {
        const double p = kUnstableMetric;
        *values = {cost, p, p, 0.0, -p, -180.0, 0.0, 0.0, 0.0, p, static_cast<double>(rhp), abscissa, damping, p, p, p, p, p, p, p, p, p};
      }
      return cost;
    }
    const bool want_sp = values || spec_.cost != "iae_load", want_load = values || spec_.cost == "iae_load";
    auto recorder = [&](std::size_t i) { return rec ? &*(*rec)[i] : nullptr; };
    std::array<MimoRun, 2> sp, ld;
    for (int i = 0; i < 2; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (want_sp) sp[ui] = simulate(c, i, false, recorder(ui), c.integral(i) ? 1.0 : static_target(c, i));
      if (want_load) ld[ui] = simulate(c, i, true, recorder(2 + ui), 1.0);
    }
    const std::array<MimoRun, 2>& runs = spec_.cost == "iae_load" ? ld : sp;
    double cost;
    if (runs[0].diverged || runs[1].diverged) {
      cost = closed_loop::failure_cost(std::min(runs[0].diverged ? runs[0].t_fail : kInf, runs[1].diverged ? runs[1].t_fail : kInf),
                                       grid_.horizon());
    } else {
      const double j = spec_.cost == "itae_setpoint" ? runs[0].error.itae + runs[1].error.itae : runs[0].error.iae + runs[1].error.iae;
      cost = closed_loop::compress_cost(j);
    }
    const bool diverged = sp[0].diverged || sp[1].diverged || ld[0].diverged || ld[1].diverged;
    if (status) *status = diverged ? "diverged" : "ok";
    if (!values) return cost;
    const Frequency f = frequency(c, true);
    auto step = [&](double v) { return diverged ? kInf : v; };
    *values = {cost,
               f.ms,
               f.mt,
               f.m.gm,
               20.0 * std::log10(f.m.gm),
               f.m.pm,
               f.m.dm,
               f.m.wc,
               f.bandwidth,
               f.cs,
               static_cast<double>(rhp),
               abscissa,
               damping,
               step(100.0 * std::max(sp[0].step.overshoot, sp[1].step.overshoot)),
               step(std::max(sp[0].step.rise_time, sp[1].step.rise_time)),
               step(std::max(sp[0].step.settling_time, sp[1].step.settling_time)),
               step(sp[0].error.iae + sp[1].error.iae),
               step(sp[0].error.itae + sp[1].error.itae),
               step(std::max({sp[0].input.peak[0], sp[0].input.peak[1], sp[1].input.peak[0], sp[1].input.peak[1]})),
               step(ld[0].error.iae + ld[1].error.iae),
               step(std::max(ld[0].peak_y, ld[1].peak_y)),
               step(std::max(sp[0].coupling, sp[1].coupling))};
    return cost;
  }
  /// The final value of output i after a unit step on r_i without integral action there: T(0)_ii
  /// (read at w = 1e-9 / Theta, where K's integrators of the other channel are finite).
  double static_target(const MimoController& c, int i) const {
    const double w = 1e-9 / theta_;
    const Mat2c GK = plant_response(w) * c.response(w);
    const double v = (GK * (Mat2c::Identity() + GK).inverse())(i, i).real();
    return v != 0.0 && std::isfinite(v) ? v : 1.0;
  }

  LtiSpec spec_;
  MimoStateSpace plant_;
  long n_ = 0;
  double theta_ = 1.0;
  TimeGrid grid_;
  std::size_t ds_ = 0;
  MatrixXd phi_, gamma_;
  std::optional<Mat2> g0_;
  Mat2 W_ = Mat2::Identity();
  std::vector<double> w_;
  std::vector<Mat2c> g_;
  std::array<Ultimate, 2> ultimate_{};
};

}  // namespace

std::unique_ptr<Problem> make_mimo(const LtiSpec& spec, const MimoStateSpace& plant) { return std::make_unique<MimoProblem>(spec, plant); }

}  // namespace gaintune::lti
