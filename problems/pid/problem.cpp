#include "problems/pid/problem.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.hpp"
#include "core/parse.hpp"
#include "core/registry.hpp"
#include "core/parallel.hpp"
#include "problems/closed_loop/penalty.hpp"
#include "problems/closed_loop/simd.hpp"
#include "problems/linear_loop/loop_metrics.hpp"

namespace gaintune::pid {

using namespace linear_loop;  // the layer this problem is built of

PidProblem::PidProblem(const PidSpec& spec) : spec_(spec), plant_(spec.plant) {
  if (!(spec.ms_max > 1.0) || !(spec.ms_max <= 10.0))
    throw InputError("problem pid: ms_max: " + format_exact(spec.ms_max) +
                     " must lie in (1, 10] (|S| reaches 1 at high frequency for every loop, so Ms >= 1)");
  const Plant::HalfRule h1 = plant_.half_rule(1);
  theta_ = h1.theta + std::min(h1.tau1, 8.0 * h1.theta);
  // The grid: dt about Theta / 100 with the delay a whole number of steps; 20 Theta by default.
  double dt = spec.dt;
  if (dt == 0.0) {
    dt = theta_ / 100.0;
    if (plant_.delay() > 0.0) dt = plant_.delay() / std::ceil(plant_.delay() / dt);
  }
  // A step longer than the response it samples leaves no loop to simulate: the error names
  // dt (not the horizon it would round to zero).
  if (dt > theta_ / 5.0)
    throw InputError("problem pid: dt: " + format_exact(dt) + " is too coarse for " + plant_.description() +
                     " (at most Theta / 5 = " + format_exact(theta_ / 5.0) + "; 0 = auto, about Theta / 100)");
  double horizon = spec.horizon;
  const double shortest = 5.0 * theta_;
  if (horizon == 0.0) horizon = std::round(20.0 * theta_ / dt) * dt;
  else if (horizon < shortest * (1.0 - 1e-12))
    throw InputError("problem pid: horizon: " + format_exact(horizon) + " is too short for the load response of " +
                     plant_.description() + " (at least 5 Theta = " + format_exact(shortest) + "; 0 = auto, 20 Theta)");
  grid_ = closed_loop::TimeGrid(dt, horizon, 1e3, 1e7, 2000000, "problem pid: dt", "problem pid: horizon");
  loop_ = std::make_unique<SampledLoop>(plant_, grid_);
  freq_ = std::make_unique<FrequencyAnalysis>(plant_, 1e-3 / theta_, 1e3 / theta_, static_cast<std::size_t>(spec.frequencies));
  tangent_ = plant_.fotd_tangent();
  zn_ = ziegler_nichols(tangent_, spec.pid);
  amigo_ = amigo(tangent_, spec.pid);
  simc_ = simc(plant_.half_rule(spec.pid ? 2 : 1), spec.pid);
  // The box: twice the largest gain any rule gives (every baseline is inside; tests show the
  // constrained optimum is too).
  std::vector<std::string> names{"kp", "ki"};
  std::vector<double> lo{0.0, 0.0}, hi{2.0 * std::max({zn_.kp, amigo_.kp, simc_.kp}), 2.0 * std::max({zn_.ki, amigo_.ki, simc_.ki})};
  if (spec.pid) {
    names.push_back("kd");
    lo.push_back(0.0);
    hi.push_back(2.0 * std::max({zn_.kd, amigo_.kd, simc_.kd}));
  }
  set_variables(closed_loop::DecisionVector(names, lo, hi));
  Capabilities caps = capabilities();
  caps.constraints = 2;
  caps.constraint_names = {"1 - ms_max/ms", "instability"};
  auto vec = [&](const RuleGains& g) {
    std::vector<double> x{g.kp, g.ki};
    if (spec_.pid) x.push_back(g.kd);
    return x;
  };
  caps.reference_points = {{"amigo", "AMIGO (Åström & Hägglund 2004) from the tangent FOTD model", vec(amigo_)},
                           {"simc", "SIMC (Skogestad 2003), tau_c = theta, half-rule model", vec(simc_)},
                           {"zn", "Ziegler–Nichols step response from the tangent FOTD model", vec(zn_)}};
  declare(std::move(caps));
}

std::string PidProblem::name() const {
  return "pid:plant=" + to_string(spec_.plant.family) + ",controller=" + (spec_.pid ? "pid" : "pi");
}

Controller PidProblem::controller(std::span<const double> x) const {
  variables().check_size(x, "gain vector");
  Controller c;
  c.kp = x[0], c.ki = x[1], c.kd = spec_.pid ? x[2] : 0.0;
  c.N = spec_.N, c.b = spec_.b;
  return c;
}

void PidProblem::evaluate_point(std::span<const double> x, const PointRequest& request) const {
  refuse_unoffered(request);
  double own[2];
  const double f = constrained_cost(x, request.c.empty() ? std::span<double>(own) : request.c);
  if (!request.f.empty()) request.f[0] = f;
  if (!request.metrics.empty()) metrics_from_report(x, request.metrics);
}

void PidProblem::evaluate_batch(const BatchRequest& request) const {
  // The frequency analysis of every column (in parallel), the stable loops' load responses in
  // SIMD lanes (SampledLoop::run_batch), then the costs and constraints: evaluate_point's values
  // column by column, bit for bit. Metrics come from the report, one point at a time.
  const std::size_t n = request.size();
  if (static_cast<std::size_t>(request.X.rows()) != dimension())
    throw InputError("gain vector: " + std::to_string(request.X.rows()) + " values given, " + std::to_string(dimension()) + " expected");
  if (!request.metrics.empty() || !request.r.empty()) return Problem::evaluate_batch(request);
  std::fill_n(request.done.begin(), n, static_cast<unsigned char>(0));
  struct Point {
    Controller k;
    Robustness rob;
    bool finite = false, started = false;
    long job = -1;
  };
  std::vector<Point> pts(n);
  parallel_for_by_index(static_cast<long>(n), request.control.threads, [&](long li) {
    const auto i = static_cast<std::size_t>(li);
    if (request.control.expired()) return;
    const std::span<const double> x(request.X.col(li).data(), dimension());
    Point& p = pts[i];
    p.started = true;
    p.finite = std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
    if (!p.finite) return;
    p.k = controller(x);
    p.rob = freq_->analyse(p.k);
  });
  std::vector<SampledLoop::Job> jobs;
  for (Point& p : pts)
    if (p.finite && p.rob.stable()) p.job = static_cast<long>(jobs.size()), jobs.push_back({&p.k, 0.0, 1.0, 1.0});
  std::vector<SampledLoop::Result> runs(jobs.size());
  std::vector<unsigned char> ran(jobs.size());
  loop_->run_batch(jobs, runs, ran, request.control, closed_loop::simd_path());
  for (std::size_t i = 0; i < n; ++i) {
    const Point& p = pts[i];
    if (!p.started || (p.job >= 0 && !ran[static_cast<std::size_t>(p.job)])) continue;  // the deadline
    double own[2];
    const std::span<double> c = request.c.empty() ? std::span<double>(own) : request.c.subspan(2 * i, 2);
    // A non-finite column: constrained_cost's own answer (it simulates nothing for one).
    const double f = p.finite ? cost_of(p.rob, p.job >= 0 ? &runs[static_cast<std::size_t>(p.job)] : nullptr, c)
                              : constrained_cost(std::span<const double>(request.X.col(static_cast<long>(i)).data(), dimension()), c);
    if (!request.f.empty()) request.f[i] = f;
    if (!request.violation.empty()) request.violation[i] = violation(c);
    request.done[i] = 1;
  }
}

double PidProblem::constrained_cost(std::span<const double> x, std::span<double> c) const {
  if (!std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); })) {
    // a non-finite gain: infeasible, never NaN downstream
    c[0] = c[1] = closed_loop::kNonFinitePenalty;
    return closed_loop::infeasible_cost(closed_loop::kNonFinitePenalty);
  }
  const Controller k = controller(x);
  const Robustness rob = freq_->analyse(k);
  if (!rob.stable()) return cost_of(rob, nullptr, c);  // not simulated: the loop is unstable (or unresolved)
  const SampledLoop::Result load = loop_->load(k);
  return cost_of(rob, &load, c);
}

double PidProblem::cost_of(const Robustness& rob, const SampledLoop::Result* load, std::span<double> c) const {
  // c0 = 1 - ms_max / Ms: <= 0 exactly when Ms <= ms_max, and below 1 for every stable loop
  // (Ms grows without bound toward the stability boundary; this does not).
  c[0] = 1.0 - spec_.ms_max / rob.ms;
  if (!rob.stable()) {
    // The violation exceeds every stable loop's: c0 = 1, and c1 = the RHP poles plus how far
    // the Nyquist curve reaches beyond -1 (continuous, so the feasibility rules lead back to
    // stable gains; the Ms of an unstable loop would point the wrong way).
    c[0] = 1.0;
    c[1] = std::max(1, rob.rhp_poles) + std::log(std::max(1.0, -rob.crossing));
    return closed_loop::failure_cost(0.0, grid_.horizon());
  }
  if (load->diverged) {  // stable in continuous time, unstable sampled
    c[1] = 1.0;
    return closed_loop::failure_cost(load->t_fail, grid_.horizon());
  }
  c[1] = 0.0;
  return closed_loop::compress_cost(load->error.iae);
}

std::vector<double> PidProblem::default_point() const { return reference_points().front().x; }

std::vector<SeriesLayout> PidProblem::series_layout() const {
  return {{"load", SampledLoop::channels()},
          {"setpoint", SampledLoop::channels()},
          {"frequency", {"w", "abs_L", "abs_S"}},
          {"nyquist", {"w", "re_L", "im_L"}}};
}

namespace {

/// The PID problem's metrics: the linear loop's (loop_metrics.hpp, docs/lti.md "Metrics") with
/// the frequency of Ms, the Nyquist count and four more of the load step (docs/pid.md).
const MetricHelp& pid_metric_help() {
  static const MetricHelp m = [] {
    MetricHelp h = {{"cost", "IAE of the unit load step (the cost; a finite penalty if unstable)"}};
    h.insert(h.end(), frequency_metric_help().begin(), frequency_metric_help().end());
    h.insert(h.end(), {{"w_ms", "frequency of the peak of |S| [rad/time]"}, {"rhp_poles", "closed-loop RHP poles (Nyquist)"}});
    h.insert(h.end(), step_metric_help().begin(), step_metric_help().end());
    h.insert(h.end(), {{"ise_load", "sum y^2 dt, load step"},
                       {"itae_load", "sum t |y| dt, load step"},
                       {"settling_load", "last t with |y| > 0.02, load step"},
                       {"tv_u_load", "total variation of u, load step"}});
    return h;
  }();
  return m;
}

}  // namespace

std::vector<std::string> PidProblem::metric_names() const {
  std::vector<std::string> names;
  for (const auto& m : pid_metric_help()) names.push_back(m.first);
  return names;
}

PointReport PidProblem::report(std::span<const double> x, std::size_t every, bool with_series) const {
  PointReport rep;
  const Controller k = controller(x);
  Margins margins;
  const Robustness rob = freq_->analyse(k, &margins);
  closed_loop::SeriesRecorder load_rec(SampledLoop::channels(), every, grid_.steps());
  closed_loop::SeriesRecorder sp_rec(SampledLoop::channels(), every, grid_.steps());
  // The report simulates even an unstable loop (to show it); the cost comes from the same
  // analysis and simulation as evaluate_constrained's. The set-point step's final value: 1 with
  // integral action, T(0) = kp / (1 + kp) without (every plant of the batch has unit gain).
  const double target = k.ki > 0.0 ? 1.0 : k.kp / (1.0 + k.kp);
  const auto [sp, load] = loop_->setpoint_and_load(k, with_series ? &sp_rec : nullptr, with_series ? &load_rec : nullptr, target);
  double c[2];
  const bool finite = std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
  const double cost = finite ? cost_of(rob, &load, c) : constrained_cost(x, c);
  rep.status = !rob.stable() ? "unstable" : (load.diverged ? "diverged" : (c[0] > 0.0 ? "ms above ms_max" : "ok"));
  std::vector<double> values = {cost};
  for (double v : frequency_metrics(rob.ms, margins)) values.push_back(v);
  values.insert(values.end(), {rob.w_peak, static_cast<double>(rob.rhp_poles)});
  for (double v : step_metrics(sp, load)) values.push_back(v);
  values.insert(values.end(), {load.error.ise, load.error.itae, load.error.settling_time, load.input.tv[0]});
  const MetricHelp& help = pid_metric_help();
  for (std::size_t i = 0; i < values.size(); ++i) rep.metrics.push_back({help[i].first, values[i], help[i].second});
  rep.parameters = {{"kp", k.kp, "proportional gain"},
                    {"ki", k.ki, "integral gain (kp / Ti)"},
                    {"kd", k.kd, "derivative gain (kp Td), filter Tf = Td / N"},
                    {"Ti", k.ki > 0.0 ? k.kp / k.ki : HUGE_VAL, "integral time"},
                    {"Td", k.kp > 0.0 ? k.kd / k.kp : 0.0, "derivative time"},
                    {"Tf", k.filter_time(), "derivative filter time"},
                    {"b", k.b, "set-point weight"},
                    {"fotd_L", tangent_.L, "the plant's tangent FOTD model: apparent delay"},
                    {"fotd_T", tangent_.T, "the plant's tangent FOTD model: lag"},
                    {"tau", tangent_.tau(), "normalised dead time L / (L + T) of that model"}};
  if (with_series) {
    // The refined frequency curve, and its part near the critical point for the Nyquist plot.
    const auto layout = series_layout();
    TimeSeries freq(layout[2].channels), nyq(layout[3].channels);
    for (const auto& [w, l] : freq_->curve(k)) {
      const double f_row[] = {w, std::abs(l), 1.0 / std::abs(1.0 + l)};
      freq.add_row(f_row);
      if (std::abs(l) <= 3.0) {
        const double n_row[] = {w, l.real(), l.imag()};
        nyq.add_row(n_row);
      }
    }
    for (const auto& l : layout) rep.series_names.push_back(l.name);
    rep.series.push_back(std::move(load_rec.series));
    rep.series.push_back(std::move(sp_rec.series));
    rep.series.push_back(std::move(freq));
    rep.series.push_back(std::move(nyq));
    rep.figures = {
        {"load", "unit load step at the process input", "load", {{"t", "y"}, {"t", "u", true}}, "t", "", false},
        {"setpoint", "unit set-point step", "setpoint", {{"t", "r"}, {"t", "y"}, {"t", "u", true}}, "t", "", false},
        {"sensitivity", "|S(jw)| (Ms is its peak) and |L(jw)|", "frequency", {{"w", "abs_S"}, {"w", "abs_L"}}, "w",
         "", false, true},
        {"nyquist", "Nyquist curve L(jw) where |L| <= 3", "nyquist", {{"re_L", "im_L"}}, "Re L", "Im L", true},
    };
  }
  return rep;
}

namespace {

struct PidParams {
  std::string plant = "lag", controller = "pid";
  PidSpec spec;
  static const OptionTable<PidParams>& table() {
    static const auto t = OptionTable<PidParams>("problem pid")
                              .choice("plant", &PidParams::plant, family_names(),
                                      "process family of the Åström–Hägglund batch (docs/pid.md)")
                              .real("T", [](PidParams& p) -> double& { return p.spec.plant.T; }, 1e-3, 1e4,
                                    "fotd, sotd: lag time constant")
                              .real("L", [](PidParams& p) -> double& { return p.spec.plant.L; }, 0.0, 1e3,
                                    "fotd, sotd: delay (a whole number of steps dt)")
                              .real("alpha", [](PidParams& p) -> double& { return p.spec.plant.alpha; }, 0.0, 10.0,
                                    "fourpole: ratio (0, 1]; rhpzero: zero time constant (0, 10]")
                              .choice("controller", &PidParams::controller, {"pi", "pid"}, "PI (kp, ki) or PID (kp, ki, kd)")
                              .real("ms_max", [](PidParams& p) -> double& { return p.spec.ms_max; }, 1.0, 10.0,
                                    "robustness constraint Ms <= ms_max (> 1)")
                              .real("N", [](PidParams& p) -> double& { return p.spec.N; }, 1.0, 1000.0,
                                    "derivative filter Tf = Td / N")
                              .real("b", [](PidParams& p) -> double& { return p.spec.b; }, 0.0, 1.0, "set-point weight")
                              .real("dt", [](PidParams& p) -> double& { return p.spec.dt; }, 0.0, 1e3,
                                    "sampling step (0 = auto, about Theta / 100)")
                              .real("horizon", [](PidParams& p) -> double& { return p.spec.horizon; }, 0.0, 1e7,
                                    "simulated time (0 = auto, 20 Theta; at least 5 Theta)")
                              .integer("n", &PidParams::n, 1, 8, "lag: order of 1/(1+s)^n")
                              .integer("frequencies", &PidParams::frequencies, 50, 100000,
                                       "points of the log frequency grid");
    return t;
  }
  int n = 4, frequencies = 400;
};

std::unique_ptr<Problem> make_pid(const std::vector<KeyValue>& kvs) {
  PidParams p;
  PidParams::table().set_all(p, kvs);
  PidSpec s = p.spec;
  s.plant.family = family_of(p.plant);
  s.plant.n = p.n;
  s.frequencies = p.frequencies;
  s.pid = p.controller == "pid";
  return std::make_unique<PidProblem>(s);
}

/// The parameters of one plant family or controller only (docs/pid.md): given for another,
/// they would be ignored, so they are refused, and the canonical spec leaves them out.
std::string pid_applies_to(const std::string& param, const std::map<std::string, std::string>& v) {
  const std::string& plant = v.at("plant");
  if ((param == "T" || param == "L") && plant != "fotd" && plant != "sotd") return "plant=fotd, sotd";
  if (param == "alpha" && plant != "fourpole" && plant != "rhpzero") return "plant=fourpole, rhpzero";
  if (param == "n" && plant != "lag") return "plant=lag";
  if (param == "N" && v.at("controller") != "pid") return "controller=pid";
  return "";
}

ProblemEntry pid_problem_entry() {
  ProblemEntry e{"pid", "PI/PID on the Åström–Hägglund batch: load-step IAE subject to Ms <= ms_max (docs/pid.md)",
                 PidParams::table().schema(), make_pid};
  e.applies_to = pid_applies_to;
  e.metric_goals = true;  // require=, objectives=, reference= (core/goals.hpp)
  return e;
}
const ProblemRegistrar pid_entry{pid_problem_entry()};

}  // namespace
}  // namespace gaintune::pid
