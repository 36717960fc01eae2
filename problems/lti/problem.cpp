// The linear-loop problem `lti:` (docs/lti.md): a plant given as data under a tunable PI/PID
// block of the PID problem's form, scored on the exact continuous loop (margins, peaks,
// closed-loop poles) and the exact zero-order-hold sampled loop (set-point and load steps).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <tuple>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "core/error.hpp"
#include "core/options.hpp"
#include "core/parse.hpp"
#include "core/registry.hpp"
#include "core/parallel.hpp"
#include "problems/closed_loop/penalty.hpp"
#include "problems/closed_loop/simd.hpp"
#include "problems/closed_loop/problem.hpp"
#include "problems/closed_loop/time_grid.hpp"
#include "problems/lti/model.hpp"
#include "problems/lti/mimo.hpp"
#include "problems/lti/spec.hpp"
#include "problems/linear_loop/loop.hpp"
#include "problems/linear_loop/loop_metrics.hpp"
#include "problems/linear_loop/plant.hpp"
#include "problems/linear_loop/rules.hpp"

namespace gaintune::lti {
namespace {

using closed_loop::TimeGrid;
using linear_loop::Controller;

/// The value of an unstable loop's peaks and responses (docs/lti.md, "Unstable loops").
inline constexpr double kUnstableMetric = 1e6;

/// A plant of the Astrom-Hagglund batch (the PID problem's families, problems/linear_loop/plant.hpp) as
/// a transfer function: (1 + z s) e^(-sL) / prod (1 + tau_i s).
TransferFunction batch_plant(const LtiSpec& s) {
  linear_loop::PlantSpec ps;
  ps.family = linear_loop::family_of(s.family);
  ps.T = s.T, ps.L = s.L, ps.n = s.n, ps.alpha = s.alpha;
  const linear_loop::Plant plant(ps);
  TransferFunction tf;
  tf.den = {1.0};
  for (double tau : plant.lags()) tf.den = multiply(tf.den, {tau, 1.0});
  tf.num = plant.zero() != 0.0 ? Polynomial{plant.zero(), 1.0} : Polynomial{1.0};
  tf.delay = plant.delay();
  return tf;
}

class LtiProblem final : public closed_loop::ClosedLoopProblem {
 public:
  /// `file`: the plant file (plant=) already read, or nullptr.
  LtiProblem(const LtiSpec& spec, const PlantFile* file)
      : spec_(spec),
        file_ss_(file && file->A.size() ? StateSpace{file->A, file->B, file->C, file->D} : StateSpace{}),
        tf_(file ? file->tf
            : spec.family != "none" ? batch_plant(spec)
                                    : make_transfer_function(spec.num, spec.den, spec.delay, "problem lti")) {
    if (tf_.den.size() - 1 > linear_loop::SampledLoop::kMaxStates)
      throw InputError("problem lti: den: a plant of order " + std::to_string(tf_.den.size() - 1) + "; at most " +
                       std::to_string(linear_loop::SampledLoop::kMaxStates));
    integrators_ = tf_.integrators();
    if (integrators_ < 0) throw InputError("problem lti: num: a zero at s = 0 (the loop could not remove a steady error); not supported");
    unstable_ = tf_.unstable_poles();
    theta_ = time_scale(tf_.poles(), tf_.delay);
    grid_ = loop_grid(spec.dt, spec.horizon, theta_, tf_.delay, "problem lti");
    sf_ = spec.controller == "sf";
    if (sf_ && file_ss_.A.size() == 0)
      throw InputError("problem lti: controller=sf feeds back the plant's state: it needs a state-space plant (plant=FILE.toml with A, B, C); "
                       "this plant is " + std::string(spec.plant.empty() ? "a transfer function" : "not a state space"));
    if (sf_ && tf_.delay > 0.0) throw InputError("problem lti: controller=sf with a delay is not supported (give delay = 0)");
    if (sf_ && tf_.feedthrough() != 0.0)
      throw InputError("problem lti: controller=sf on a plant with direct feedthrough (D != 0) is not supported (give D = 0)");
    const StateSpace ss = sf_ ? file_ss_ : realise(tf_);
    loop_ = std::make_unique<linear_loop::SampledLoop>(
        linear_loop::discretise(ss.A, ss.B, ss.C, ss.D, grid_.dt(), grid_.whole_steps(tf_.delay, "problem lti: delay with dt")), grid_,
        "problem lti");
    freq_ = std::make_unique<linear_loop::FrequencyAnalysis>([this](double w) { return tf_.response(w); }, 1e-3 / theta_, 1e3 / theta_,
                                                     static_cast<std::size_t>(spec.frequencies), integrators_, tf_.static_gain(),
                                                     unstable_, tf_.feedthrough());
    make_box();
    set_reference_points(zn_points());
  }

  std::string name() const override { return "lti:controller=" + spec_.controller; }
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override {
    refuse_unoffered(request);
    linear_loop::answer_point(x, request, [this](std::span<const double> p, std::vector<double>* v) { return score(p, v); });
  }
  std::vector<double> default_point() const override { return linear_loop::reference_or_middle(*this); }
  /// The Ziegler-Nichols point, declared by the constructor.
  std::vector<NamedPoint> zn_points() const {
    if (!ultimate_.found || unstable_ > 0 || general_) return {};
    // Ziegler & Nichols (1942), the frequency-response rule from the ultimate point.
    const linear_loop::RuleGains r = linear_loop::ziegler_nichols_ultimate(ultimate_.ku, ultimate_.tu, pid_);
    std::vector<double> x = pid_ ? std::vector<double>{r.kp, r.ki, r.kd} : std::vector<double>{r.kp, r.ki};
    if (two_dof_) x.insert(x.end(), {1.0, 0.0});  // the rule's set-point weights: b = 1, c = 0
    if (!bounds().contains(x)) return {};
    return {{"zn", "Ziegler-Nichols frequency-response rule from the ultimate point (Ku, Tu)", x}};
  }
  std::vector<SeriesLayout> series_layout() const override {
    return {{"setpoint", linear_loop::SampledLoop::channels()},
            {"load", linear_loop::SampledLoop::channels()},
            {"frequency", {"w", "mag_L_db", "zero_db", "phase_L_deg", "minus_180", "abs_S", "abs_T"}},
            {"nyquist", {"re_L", "im_L", "re_ms", "im_ms"}}};
  }
  std::vector<std::string> metric_names() const override {
    std::vector<std::string> names;
    for (const auto& m : metric_help()) names.push_back(m.first);
    return names;
  }
  PointReport report(std::span<const double> x, std::size_t every, bool with_series) const override {
    closed_loop::SeriesRecorder sp_rec(linear_loop::SampledLoop::channels(), every, grid_.steps());
    closed_loop::SeriesRecorder load_rec(linear_loop::SampledLoop::channels(), every, grid_.steps());
    std::vector<double> values;
    std::string status;
    score(x, &values, &status, with_series ? &sp_rec : nullptr, with_series ? &load_rec : nullptr);
    PointReport rep;
    rep.status = status;
    const auto help = metric_help();
    for (std::size_t k = 0; k < values.size(); ++k) rep.metrics.push_back({help[k].first, values[k], help[k].second});
    const Controller c = controller(x);
    rep.parameters = {{"kp", c.kp, "proportional gain"},
                      {"ki", c.ki, "integral gain"},
                      {"kd", c.kd, "derivative gain, filter Tf = kd / (kp N)"},
                      {"Tf", c.filter_time(), "derivative filter time"},
                      {"b", c.b, "set-point weight of the proportional part"},
                      {"c", c.c, "set-point weight of the derivative part"},
                      {"tt", c.tt, "back-calculation tracking time (0: none)"},
                      {"integrators", static_cast<double>(integrators_), "the plant's integrators (poles at s = 0)"},
                      {"unstable_poles", static_cast<double>(unstable_), "the plant's poles in the right half plane"},
                      {"theta", theta_, "the time scale Theta of the grid (docs/lti.md)"},
                      {"dt", grid_.dt(), "the sampling step of the loop, s (dt=0: horizon / 2000)"},
                      {"horizon", grid_.horizon(), "the simulated time of each step response, s (horizon=0: 20 Theta)"}};
    if (with_series && status != "unstable") {
      for (const auto& l : series_layout()) rep.series_names.push_back(l.name);
      rep.series.push_back(std::move(sp_rec.series));
      rep.series.push_back(std::move(load_rec.series));
      add_frequency_series(c, values, rep);
    }
    return rep;
  }

 private:
  /// The refined curve as Bode data (|L| in dB with the 0 dB line, the unwrapped phase with the
  /// -180 deg line, |S|, |T|) and the Nyquist curve where |L| <= 3 with the Ms circle (centre -1,
  /// radius 1/Ms: the curve touches it at the peak of |S|); the figures' titles give the margins.
  void add_frequency_series(const Controller& c, const std::vector<double>& v, PointReport& rep) const {
    const auto layout = series_layout();
    TimeSeries freq(layout[2].channels), nyq(layout[3].channels);
    double phase = 0.0;
    cplx prev{};
    bool first = true;
    std::vector<cplx> near;
    const auto own = sf_ ? feedback_analysis(c) : nullptr;
    for (const auto& [w, l] : (own ? *own : *freq_).curve(sf_ ? unit_controller() : c)) {
      // Unwrapped: the rational part's phase step by step, then the delay's -w L exactly.
      const cplx rational = l * std::polar(1.0, w * tf_.delay);
      phase = first ? std::arg(rational) : phase + std::arg(rational / prev);
      first = false, prev = rational;
      const cplx sens = 1.0 / (1.0 + l);
      const double deg = (phase - w * tf_.delay) * 180.0 / std::numbers::pi;
      const double row[] = {w, 20.0 * std::log10(std::abs(l)), 0.0, deg, -180.0, std::abs(sens), std::abs(l * sens)};
      // The Bode plot ends where the loop no longer matters: |L| < 0.01 and the phase (a delay
      // turns it without bound) past -900 deg.
      if (deg >= -900.0 || std::abs(l) >= 0.01) freq.add_row(row);
      if (std::abs(l) <= 3.0) near.push_back(l);
    }
    const double radius = 1.0 / v[1];
    for (std::size_t i = 0; i < near.size(); ++i) {
      const double a = near.size() > 1 ? 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(near.size() - 1) : 0.0;
      const double row[] = {near[i].real(), near[i].imag(), -1.0 + radius * std::cos(a), radius * std::sin(a)};
      nyq.add_row(row);
    }
    rep.series.push_back(std::move(freq));
    rep.series.push_back(std::move(nyq));
    auto num = [](double x) { return std::isfinite(x) ? format_exact(std::round(x * 1000.0) / 1000.0) : std::string("inf"); };
    rep.figures = {
        {"setpoint", "unit set-point step", "setpoint", {{"t", "r"}, {"t", "y"}, {"t", "u", true}}, "t", "", false},
        {"load", "unit load step at the plant input", "load", {{"t", "y"}, {"t", "u", true}}, "t", "", false},
        {"bode_magnitude", "|L(jw)| in dB: gm " + num(v[4]) + " dB, crossover " + num(v[7]) + " rad/s",
         "frequency", {{"w", "mag_L_db"}, {"w", "zero_db"}}, "w [rad/s]", "dB", false, true},
        {"bode_phase", "arg L(jw): pm " + num(v[5]) + " deg at " + num(v[7]) + " rad/s, delay margin " + num(v[6]) + " s",
         "frequency", {{"w", "phase_L_deg"}, {"w", "minus_180"}}, "w [rad/s]", "deg", false, true},
        {"sensitivity", "|S(jw)| (Ms = " + num(v[1]) + ") and |T(jw)| (Mt = " + num(v[2]) + ")", "frequency",
         {{"w", "abs_S"}, {"w", "abs_T"}}, "w [rad/s]", "", false, true},
        {"nyquist", "Nyquist curve L(jw) where |L| <= 3, and the Ms circle", "nyquist", {{"re_L", "im_L"}, {"re_ms", "im_ms"}}, "Re L",
         "Im L", true},
    };
  }

  static const linear_loop::MetricHelp& metric_help() {
    static const linear_loop::MetricHelp m = [] {
      linear_loop::MetricHelp h = {{"cost", "the objective (cost=...; a finite penalty when the loop is unstable, docs/lti.md)"}};
      h.insert(h.end(), linear_loop::frequency_metric_help().begin(), linear_loop::frequency_metric_help().end());
      h.insert(h.end(), {{"rhp_poles", "closed-loop poles in the right half plane (Nyquist, the delay exact)"},
                         {"spectral_abscissa", "largest real part of the closed-loop poles (the delay by a Pade approximant), 1/s"},
                         {"damping_min", "least damping ratio -Re p / |p| of the closed-loop poles"}});
      h.insert(h.end(), linear_loop::step_metric_help().begin(), linear_loop::step_metric_help().end());
      return h;
    }();
    return m;
  }

  void make_box() {
    pid_ = spec_.controller == "pid" || spec_.controller == "pid2";
    two_dof_ = spec_.controller == "pid2";
    general_ = spec_.controller == "leadlag" || spec_.controller == "tf2";
    ultimate_ = unstable_ == 0 && integrators_ == 0 ? ultimate_point([this](double w) { return tf_.response(w); }, 1e-3 / theta_, 1e3 / theta_) : Ultimate{};
    if (general_) return make_general_box();
    if (sf_) return make_feedback_box();
    const bool auto_box = spec_.kp_max == 0.0 || spec_.ki_max == 0.0 || (pid_ && spec_.kd_max == 0.0);
    if (auto_box && !ultimate_.found)
      throw InputError("problem lti: the plant " + tf_.description() + " has no ultimate point (" +
                       (unstable_ ? "it is unstable" : integrators_ ? "it integrates" : "its phase never reaches -180 degrees") +
                       "): give the bounds kp_max, ki_max" + (pid_ ? ", kd_max" : "") + " (docs/lti.md)");
    const double ku = ultimate_.ku, tu = ultimate_.tu;
    std::vector<std::string> names{"kp", "ki"};
    std::vector<double> lo{0.0, 0.0};
    std::vector<double> hi{spec_.kp_max > 0.0 ? spec_.kp_max : 3.0 * 0.6 * ku, spec_.ki_max > 0.0 ? spec_.ki_max : 3.0 * 1.2 * ku / tu};
    if (pid_) names.push_back("kd"), lo.push_back(0.0), hi.push_back(spec_.kd_max > 0.0 ? spec_.kd_max : 3.0 * 0.075 * ku * tu);
    if (two_dof_) names.insert(names.end(), {"b", "c"}), lo.insert(lo.end(), {0.0, 0.0}), hi.insert(hi.end(), {1.0, 1.0});
    set_variables(closed_loop::DecisionVector(names, lo, hi));
  }
  /// leadlag (k, T1, T2): k in [0, kp_max], T1 in [0, 10 Theta], T2 in [Theta / 100, 10 Theta].
  /// tf2 (b2, b1, b0, a1, a0) in units of Theta, C = (b2 (s Theta)^2 + b1 s Theta + b0) /
  /// ((s Theta)^2 + a1 s Theta + a0): b's in [-kp_max, kp_max], a1 in [0.01, 20], a0 in [0, 100]
  /// (the controller's poles in the open left half plane or at 0: an integrator).
  void make_general_box() {
    if (spec_.kp_max == 0.0 && !ultimate_.found)
      throw InputError("problem lti: the plant " + tf_.description() + " has no ultimate point: give the bound kp_max (docs/lti.md)");
    const double k = spec_.kp_max > 0.0 ? spec_.kp_max : 3.0 * 0.6 * ultimate_.ku;
    if (spec_.controller == "leadlag")
      set_variables(closed_loop::DecisionVector({"k", "T1", "T2"}, {0.0, 0.0, theta_ / 100.0}, {k, 10.0 * theta_, 10.0 * theta_}));
    else
      set_variables(closed_loop::DecisionVector({"b2", "b1", "b0", "a1", "a0"}, {-k, -k, -k, 0.01, 0.0}, {k, k, k, 20.0, 100.0}));
  }
  /// sf: the state gains K in [-kp_max, kp_max], and with integrator=true ki in [0, ki_max];
  /// without, kr makes the closed loop's static gain 1.
  void make_feedback_box() {
    if (spec_.kp_max == 0.0 || (spec_.integrator && spec_.ki_max == 0.0))
      throw InputError(std::string("problem lti: controller=sf: give the bound kp_max of the state gains") +
                       (spec_.integrator ? " and ki_max of the integrator" : "") + " (docs/lti.md)");
    const auto n = static_cast<std::size_t>(file_ss_.A.rows());
    std::vector<std::string> names;
    for (std::size_t i = 0; i < n; ++i) names.push_back("k" + std::to_string(i + 1));
    std::vector<double> lo(n, -spec_.kp_max), hi(n, spec_.kp_max);
    if (spec_.integrator) names.push_back("ki"), lo.push_back(0.0), hi.push_back(spec_.ki_max);
    set_variables(closed_loop::DecisionVector(names, lo, hi));
  }
  /// The closed-loop state matrix of state feedback: A - B K, augmented by the integrator's
  /// state z' = r - y (u gets + ki z).
  Eigen::MatrixXd feedback_matrix(const Controller& c) const {
    const auto& A = file_ss_.A;
    const long n = A.rows();
    Eigen::RowVectorXd K(n);
    for (long i = 0; i < n; ++i) K[i] = c.state_gain[static_cast<std::size_t>(i)];
    if (!spec_.integrator) return A - file_ss_.B * K;
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);
    M.topLeftCorner(n, n) = A - file_ss_.B * K;
    M.topRightCorner(n, 1) = file_ss_.B * c.ki;
    M.bottomLeftCorner(1, n) = -file_ss_.C;
    return M;
  }
  /// The loop broken at the plant input: L = K (sI - A)^-1 B (+ ki/s C (sI - A)^-1 B), as the
  /// "plant" of a frequency analysis under a unit controller, with the open loop's integrators
  /// (A's poles at 0, and the integrator's) and unstable poles.
  std::unique_ptr<linear_loop::FrequencyAnalysis> feedback_analysis(const Controller& c) const {
    const auto& A = file_ss_.A;
    const long n = A.rows();
    Eigen::RowVectorXcd K(n);
    for (long i = 0; i < n; ++i) K[i] = c.state_gain[static_cast<std::size_t>(i)];
    const Eigen::MatrixXcd Ac = A.cast<cplx>();
    const Eigen::VectorXcd Bc = file_ss_.B.cast<cplx>();
    const Eigen::RowVectorXcd Cc = file_ss_.C.cast<cplx>();
    const double ki = spec_.integrator ? c.ki : 0.0;
    auto L = [=](double w) {
      const Eigen::VectorXcd v = (cplx(0.0, w) * Eigen::MatrixXcd::Identity(n, n) - Ac).partialPivLu().solve(Bc);
      return cplx((K * v)(0)) + ki / cplx(0.0, w) * cplx((Cc * v)(0));
    };
    int zeros = 0;  // A's poles at 0 (exact: charpoly's trailing zeros)
    while (static_cast<std::size_t>(zeros) + 1 < tf_.den.size() && tf_.den[tf_.den.size() - 1 - static_cast<std::size_t>(zeros)] == 0.0) ++zeros;
    const int m = zeros + (ki > 0.0 ? 1 : 0);
    const double w0 = 1e-6 / theta_;
    const double g0 = (std::pow(cplx(0.0, w0), m) * L(w0)).real();
    return std::make_unique<linear_loop::FrequencyAnalysis>(L, 1e-3 / theta_, 1e3 / theta_, static_cast<std::size_t>(spec_.frequencies), m,
                                                    g0, unstable_);
  }
  Controller controller(std::span<const double> x) const {
    variables().check_size(x, "gain vector");
    Controller c;
    if (sf_) {
      const auto n = static_cast<std::size_t>(file_ss_.A.rows());
      c.state_gain.assign(x.begin(), x.begin() + static_cast<long>(n));
      c.ki = spec_.integrator ? x[n] : 0.0;
      if (!spec_.integrator) {  // kr for a unit static gain: y(inf) = -kr C (A - B K)^-1 B
        const Eigen::MatrixXd M = feedback_matrix(c);
        const Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
        const double g = lu.isInvertible() ? -(file_ss_.C * lu.solve(file_ss_.B))(0) : 0.0;
        c.kr = g != 0.0 && std::isfinite(g) ? 1.0 / g : 0.0;
      }
      if (spec_.u_max > 0.0) c.u_max = spec_.u_max;
      if (spec_.rate_max > 0.0) c.rate_max = spec_.rate_max;
      if (spec_.tt > 0.0) c.tt = spec_.tt;
      return c;
    }
    if (general_) {
      if (spec_.controller == "leadlag") {
        if (!(x[2] > 0.0))  // outside the box (a point given by hand): T2 >= Theta / 100 inside it
          throw InputError("problem lti: controller=leadlag: T2 = " + format_exact(x[2]) +
                           " must be > 0 (k (1 + s T1) / (1 + s T2) is improper without its pole)");
        c.set_transfer_function({x[0] * x[1], x[0]}, {x[2], 1.0}, grid_.dt());
      } else {
        const double t = theta_;
        c.set_transfer_function({x[0] * t * t, x[1] * t, x[2]}, {t * t, x[3] * t, x[4]}, grid_.dt());
      }
      if (spec_.u_max > 0.0) c.u_max = spec_.u_max;
      if (spec_.rate_max > 0.0) c.rate_max = spec_.rate_max;
      return c;
    }
    c.kp = x[0], c.ki = x[1], c.kd = pid_ ? x[2] : 0.0;
    c.N = spec_.N, c.b = two_dof_ ? x[3] : spec_.b, c.c = two_dof_ ? x[4] : 0.0;
    linear_loop::set_actuator(c, spec_.u_max, spec_.rate_max, spec_.tt);
    return c;
  }
  /// The closed-loop characteristic polynomial den_P den_C Q(sL) + num_P num_C Q(-sL) (Q the
  /// Pade polynomial of the delay) and its poles' spectral abscissa and least damping.
  std::pair<double, double> closed_loop_poles(const Controller& c) const {
    Polynomial num_c, den_c;
    const double tf = c.filter_time();
    const bool d = c.kd > 0.0 && std::isfinite(tf) && tf > 0.0;
    if (c.state_feedback()) {
      double abscissa = -std::numeric_limits<double>::infinity(), damping = 1.0;
      const Eigen::EigenSolver<Eigen::MatrixXd> es(feedback_matrix(c), false);
      for (long i = 0; i < es.eigenvalues().size(); ++i) {
        const cplx p = es.eigenvalues()[i];
        abscissa = std::max(abscissa, p.real());
        damping = std::min(damping, std::abs(p) > 0.0 ? -p.real() / std::abs(p) : 0.0);
      }
      return {abscissa, damping};
    }
    if (c.general()) num_c = c.num, den_c = c.den;
    else if (c.ki > 0.0 && d) num_c = {c.kd + c.kp * tf, c.kp + c.ki * tf, c.ki}, den_c = {tf, 1.0, 0.0};
    else if (c.ki > 0.0) num_c = {c.kp, c.ki}, den_c = {1.0, 0.0};
    else if (d) num_c = {c.kp * tf + c.kd, c.kp}, den_c = {tf, 1.0};
    else num_c = {c.kp}, den_c = {1.0};
    const auto [qn, qd] = pade(tf_.delay, spec_.pade);
    const Polynomial chr = add(multiply(multiply(tf_.den, den_c), qd), multiply(multiply(tf_.num, num_c), qn));
    double abscissa = -std::numeric_limits<double>::infinity(), damping = 1.0;
    for (const cplx& p : roots(chr)) {
      abscissa = std::max(abscissa, p.real());
      damping = std::min(damping, std::abs(p) > 0.0 ? -p.real() / std::abs(p) : 0.0);
    }
    return {abscissa, damping};
  }
  /// What the frequency domain says of a point, before its responses are simulated.
  struct Analysis {
    Controller c;
    linear_loop::Robustness rob;
    linear_loop::Margins m;
    double abscissa = 0.0, damping = 0.0;  // with metrics only
    double target = 1.0;                   // the set-point response's final value
  };
  /// The responses a point needs: both with metrics, else the cost's.
  struct Needs {
    bool setpoint = false, load = false;
  };
  Needs needs(bool metrics) const { return {metrics || spec_.cost != "iae_load", metrics || spec_.cost == "iae_load"}; }
  Analysis analyse(std::span<const double> x, bool metrics) const {
    Analysis a;
    a.c = controller(x);
    const auto own = sf_ ? feedback_analysis(a.c) : nullptr;  // sf: the loop at the plant input depends on K
    a.rob = (own ? *own : *freq_).analyse(sf_ ? unit_controller() : a.c, metrics ? &a.m : nullptr);
    if (metrics) std::tie(a.abscissa, a.damping) = closed_loop_poles(a.c);
    const double lf = a.c.low_frequency_gain();
    // The final value: 1 with an integrator in the loop, or under state feedback (kr or ki makes it so).
    a.target = sf_ || integrators_ > 0 || a.c.integrators() > 0 ? 1.0 : tf_.static_gain() * lf / (1.0 + tf_.static_gain() * lf);
    return a;
  }
  /// The cost and (with `values`) every metric from the analysis and the responses it needed
  /// (none for an unstable loop: its metrics are the documented penalties).
  double finish(const Analysis& a, const linear_loop::SampledLoop::Result* sp_run, const linear_loop::SampledLoop::Result* load_run,
                std::vector<double>* values, std::string* status) const {
    const linear_loop::Robustness& rob = a.rob;
    const linear_loop::Margins& m = a.m;
    const linear_loop::SampledLoop::Result none{};
    const linear_loop::SampledLoop::Result& sp = sp_run ? *sp_run : none;
    const linear_loop::SampledLoop::Result& load = load_run ? *load_run : none;
    double cost = 0.0;
    if (!rob.stable()) {
      // Less unstable is cheaper: 1e6 + 1e4 s/(1 + s), s = the spectral abscissa x Theta (> 0).
      const double sa = std::max(0.0, (values ? a.abscissa : closed_loop_poles(a.c).first) * theta_);
      cost = closed_loop::kFailureBase + closed_loop::kFailureSpan * sa / (1.0 + sa);
    } else {
      // The cost's own response only: the same cost whether or not the metrics (and so the
      // other response) are wanted.
      const linear_loop::SampledLoop::Result& run = spec_.cost == "iae_load" ? load : sp;
      if (run.diverged)
        cost = closed_loop::failure_cost(run.t_fail, grid_.horizon());
      else
        cost = closed_loop::compress_cost(spec_.cost == "iae_load" ? load.error.iae : spec_.cost == "iae_setpoint" ? sp.error.iae : sp.error.itae);
    }
    if (status) *status = !rob.stable() ? "unstable" : (sp.diverged || load.diverged ? "diverged" : "ok");
    if (values && !rob.stable()) {
      // An unstable loop's margins, peaks and responses mean nothing: the documented penalty
      // values (docs/lti.md, "Unstable loops"), the same for every unstable loop and worse than
      // any stable loop's, so a requirement on them ranks unstable loops by their cost (the
      // spectral abscissa) and below every stable one.
      const double p = kUnstableMetric;
      *values = {cost, p, p, 0.0, -p, -180.0, 0.0, 0.0, 0.0, p, static_cast<double>(rob.rhp_poles), a.abscissa, a.damping,
                 p, p, p, p, p, p, p, p};
    } else if (values) {
      *values = {cost};
      for (double v : linear_loop::frequency_metrics(rob.ms, m)) values->push_back(v);
      values->insert(values->end(), {static_cast<double>(rob.rhp_poles), a.abscissa, a.damping});
      for (double v : linear_loop::step_metrics(sp, load)) values->push_back(v);
    }
    return cost;
  }
  /// A non-finite gain: infeasible, every metric +inf.
  double nonfinite(std::vector<double>* values, std::string* status) const {
    if (values) values->assign(metric_help().size(), std::numeric_limits<double>::infinity());
    if (status) *status = "infeasible";
    return closed_loop::infeasible_cost(closed_loop::kNonFinitePenalty);
  }
  /// The cost and (with `values`) every metric of x; the sampled responses are simulated only
  /// for a stable loop.
  double score(std::span<const double> x, std::vector<double>* values, std::string* status = nullptr,
               closed_loop::SeriesRecorder* sp_rec = nullptr, closed_loop::SeriesRecorder* load_rec = nullptr) const {
    if (!std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); })) return nonfinite(values, status);
    const Analysis a = analyse(x, values != nullptr);
    if (!a.rob.stable()) return finish(a, nullptr, nullptr, values, status);
    const Needs want = needs(values != nullptr);
    linear_loop::SampledLoop::Result sp, load;
    if (want.setpoint && want.load) std::tie(sp, load) = loop_->setpoint_and_load(a.c, sp_rec, load_rec, a.target, spec_.settle_band);
    else if (want.setpoint) sp = loop_->setpoint(a.c, sp_rec, a.target, spec_.settle_band);
    else load = loop_->load(a.c, load_rec);
    return finish(a, want.setpoint ? &sp : nullptr, want.load ? &load : nullptr, values, status);
  }

 public:
  /// The batch: every column's frequency analysis (in parallel), the stable loops' responses in
  /// SIMD lanes (linear_loop::SampledLoop::run_batch), then the costs and metrics: the values of
  /// evaluate_point column by column, bit for bit.
  void evaluate_batch(const BatchRequest& request) const override {
    const std::size_t n = request.size();
    if (static_cast<std::size_t>(request.X.rows()) != dimension())
      throw InputError("gain vector: " + std::to_string(request.X.rows()) + " values given, " + std::to_string(dimension()) + " expected");
    if (!request.c.empty() || !request.r.empty()) return Problem::evaluate_batch(request);  // refused there, one point at a time
    const std::size_t nm = request.metrics.empty() ? 0 : request.metrics.size() / n;
    const bool metrics = nm > 0;
    std::fill_n(request.done.begin(), n, static_cast<unsigned char>(0));
    if (!request.violation.empty()) std::fill_n(request.violation.begin(), n, 0.0);
    auto column = [&](std::size_t i) { return std::span<const double>(request.X.col(static_cast<long>(i)).data(), dimension()); };
    std::vector<std::optional<Analysis>> analysed(n);
    std::vector<unsigned char> started(n, 0);
    parallel_for_by_index(static_cast<long>(n), request.control.threads, [&](long li) {
      const auto i = static_cast<std::size_t>(li);
      if (request.control.expired()) return;
      started[i] = 1;
      const auto x = column(i);
      if (std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); })) analysed[i].emplace(analyse(x, metrics));
    });
    // The stable loops' responses: job j of column i (set-point first).
    const Needs want = needs(metrics);
    std::vector<linear_loop::SampledLoop::Job> jobs;
    std::vector<std::array<long, 2>> job_of(n, {-1, -1});
    for (std::size_t i = 0; i < n; ++i) {
      if (!analysed[i] || !analysed[i]->rob.stable()) continue;
      const Analysis& a = *analysed[i];
      if (want.setpoint) job_of[i][0] = static_cast<long>(jobs.size()), jobs.push_back({&a.c, 1.0, 0.0, a.target});
      if (want.load) job_of[i][1] = static_cast<long>(jobs.size()), jobs.push_back({&a.c, 0.0, 1.0, 1.0});
    }
    std::vector<linear_loop::SampledLoop::Result> runs(jobs.size());
    std::vector<unsigned char> ran(jobs.size());
    loop_->run_batch(jobs, runs, ran, request.control, closed_loop::simd_path(), spec_.settle_band);
    parallel_for_by_index(static_cast<long>(n), request.control.threads, [&](long li) {
      const auto i = static_cast<std::size_t>(li);
      if (!started[i]) return;
      const auto [js, jl] = job_of[i];
      if ((js >= 0 && !ran[static_cast<std::size_t>(js)]) || (jl >= 0 && !ran[static_cast<std::size_t>(jl)])) return;  // the deadline
      std::vector<double> values;
      const double f = analysed[i] ? finish(*analysed[i], js >= 0 ? &runs[static_cast<std::size_t>(js)] : nullptr,
                                            jl >= 0 ? &runs[static_cast<std::size_t>(jl)] : nullptr, metrics ? &values : nullptr, nullptr)
                                   : nonfinite(metrics ? &values : nullptr, nullptr);
      if (!request.f.empty()) request.f[i] = f;
      if (metrics) std::copy(values.begin(), values.end(), request.metrics.begin() + static_cast<long>(i * nm));
      request.done[i] = 1;
    });
  }

 private:
  LtiSpec spec_;
  StateSpace file_ss_;  // a state-space plant file's own A, B, C (sf feeds back its state)
  TransferFunction tf_;
  int integrators_ = 0, unstable_ = 0;
  double theta_ = 1.0;
  bool pid_ = true, two_dof_ = false, general_ = false, sf_ = false;
  static Controller unit_controller() {
    Controller u;
    u.kp = 1.0;
    return u;
  }
  TimeGrid grid_;
  std::unique_ptr<linear_loop::SampledLoop> loop_;
  std::unique_ptr<linear_loop::FrequencyAnalysis> freq_;
  Ultimate ultimate_;
};

std::unique_ptr<Problem> make_lti(const std::vector<KeyValue>& kvs) {
  LtiSpec s;
  LtiSpec::table().set_all(s, kvs);
  linear_loop::check_tracking_time(s.tt, "problem lti");
  if (!s.plant.empty()) {
    const PlantFile file = load_plant_file(s.plant, "problem lti");
    if (file.is_mimo) return make_mimo(s, file.mimo);
    if (s.mimo != "diagonal")
      throw InputError("problem lti: mimo=" + s.mimo + " needs a 2 x 2 plant (a plant file with B n x 2 and C 2 x n); " + quote_path(s.plant) +
                       " has one input and one output");
    return std::make_unique<LtiProblem>(s, &file);
  }
  if (s.mimo != "diagonal")
    throw InputError("problem lti: mimo=" + s.mimo + " needs a 2 x 2 plant (plant=FILE.toml with B n x 2 and C 2 x n; docs/lti.md)");
  return std::make_unique<LtiProblem>(s, nullptr);
}

std::string lti_applies_to(const std::string& param, const std::map<std::string, std::string>& v) {
  const bool batch = v.at("family") != "none";
  if ((param == "num" || param == "den" || param == "delay") && (!v.at("plant").empty() || batch)) return "a plant given inline, without plant= or family=";
  if (param == "family" && !v.at("plant").empty()) return "a plant without plant=";
  if (param == "mimo" && v.at("plant").empty()) return "plant=FILE.toml with a 2 x 2 plant";
  const std::string& fam = v.at("family");
  if ((param == "T" || param == "L") && fam != "fotd" && fam != "sotd") return "family=fotd, sotd";
  if (param == "n" && fam != "lag") return "family=lag";
  if (param == "alpha" && fam != "fourpole" && fam != "rhpzero") return "family=fourpole, rhpzero";
  if ((param == "N" || param == "kd_max") && v.at("controller") == "pi") return "controller=pid, pid2";
  if (param == "b" && v.at("controller") == "pid2") return "controller=pi, pid (pid2 tunes b)";
  const std::string& ctl = v.at("controller");
  if (param == "integrator" && ctl != "sf") return "controller=sf";
  if ((param == "N" || param == "kd_max" || param == "b") && ctl == "sf") return "controller=pid, pid2";
  const bool general = ctl == "leadlag" || ctl == "tf2";
  if ((param == "ki_max" || param == "b" || param == "tt") && general) return "controller=pi, pid, pid2";
  if ((param == "N" || param == "kd_max") && general) return "controller=pid, pid2";
  auto zero = [](const std::string& t) {
    char* end = nullptr;
    const double d = std::strtod(t.c_str(), &end);
    return end != t.c_str() && *end == '\0' && d == 0.0;
  };
  if (param == "tt" && zero(v.at("u_max")) && zero(v.at("rate_max"))) return "u_max > 0 or rate_max > 0";
  return "";
}

ProblemEntry lti_entry() {
  ProblemEntry e{"lti", "a linear plant from data (a transfer function) under a tunable PI/PID: margins, peaks, steps (docs/lti.md)",
                 LtiSpec::table().schema(), make_lti};
  e.applies_to = lti_applies_to;
  e.metric_goals = true;  // require=, objectives=, reference= on the metrics
  return e;
}
const ProblemRegistrar lti_registrar{lti_entry()};

}  // namespace
}  // namespace gaintune::lti
