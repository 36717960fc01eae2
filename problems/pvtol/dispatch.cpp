// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
// The PVTOL problem's batch path: the columns in lockstep SIMD lanes on the machine's path
// (problems/closed_loop/simd.hpp; scalar: the kernel at width 1), robust scenarios one lockstep
// batch each (robust_costs, which a point's robust cost runs too); the same values as
// evaluate() column by column.
#include <algorithm>
#include <stdexcept>

#include "core/error.hpp"
#include "problems/closed_loop/simd.hpp"
#include "problems/pvtol/problem.hpp"

namespace gaintune::pvtol {

void PvtolProblem::evaluate_batch(const BatchRequest& request) const {
  const std::size_t n = request.size();
  if (static_cast<std::size_t>(request.X.rows()) != dimension())
    throw InputError("gain vector: " + std::to_string(request.X.rows()) + " values given, " + std::to_string(dimension()) + " expected");
  if (!request.violation.empty()) std::fill_n(request.violation.begin(), n, 0.0);
  if (request.control.expired()) {  // nothing started before the deadline
    std::fill_n(request.done.begin(), n, static_cast<unsigned char>(0));
    return;
  }
  if (!request.f.empty()) cost_batch(request);  // done[i] as the lanes ran (a deadline may pass)
  else std::fill_n(request.done.begin(), n, static_cast<unsigned char>(1));
  if (!request.r.empty()) residual_batch(request);
  if (!request.metrics.empty()) metric_batch(request);
}

void PvtolProblem::cost_batch(const BatchRequest& request) const {
  const closed_loop::SimdPath path = closed_loop::simd_path();
  const auto& X = request.X;
  const std::span<double> f = request.f;
  const std::span<unsigned char> done = request.done;
  const BatchControl& control = request.control;
  const auto n = static_cast<std::size_t>(X.cols());
  const auto d = static_cast<std::size_t>(X.rows());
  // The columns with finite gains go to the lanes; the others are infeasible at once.
  std::vector<std::size_t> column;
  std::vector<Gains> gains;
  std::vector<double> caps;  // of the columns in `gains` (control.caps, when given)
  for (std::size_t i = 0; i < n; ++i) {
    const std::span<const double> x(X.col(static_cast<long>(i)).data(), d);
    const Gains g = gains_at(x);
    if (all_finite(x)) {
      column.push_back(i);
      gains.push_back(g);
      if (!control.caps.empty()) caps.push_back(control.caps[i]);
    } else {
      f[i] = nonfinite_metrics().cost;
      done[i] = 1;
    }
  }
  std::vector<double> score(gains.size());
  std::vector<unsigned char> ran(gains.size());
  if (robust_.empty()) {
    std::vector<Metrics> out(gains.size());
    BatchControl lanes = control;
    lanes.caps = caps;
    simulate_batch(*scenario_, spec_.setup, gains, out, ran, lanes, path);
    for (std::size_t j = 0; j < gains.size(); ++j) score[j] = out[j].cost;
  } else {
    robust_costs(gains, caps, control, path, score, ran);
  }
  for (std::size_t j = 0; j < gains.size(); ++j) {
    done[column[j]] = ran[j];
    if (ran[j]) f[column[j]] = score[j];
  }
}

void PvtolProblem::robust_costs(std::span<const Gains> gains, std::span<const double> caps, const BatchControl& control,
                                closed_loop::SimdPath path, std::span<double> f, std::span<unsigned char> done) const {
  // One lockstep batch per scenario (the candidates still open share it); a candidate is done
  // when every scenario ran, or — with caps — as soon as the scenarios so far prove its score
  // above its cap (robust_lower_bound). Structurally infeasible candidates keep their own tier:
  // every scenario's answer (not simulated, its own cost) is the same.
  std::vector<std::vector<double>> costs(gains.size());
  std::vector<unsigned char> all(gains.size(), 1);
  std::vector<std::size_t> open(gains.size());  // indices into gains
  for (std::size_t j = 0; j < open.size(); ++j) open[j] = j, done[j] = 0;
  BatchControl scenario_control = control;
  scenario_control.caps = {};  // the caps bound the score, not one scenario's J
  for (std::size_t s = 0; s < robust_.size() && !open.empty(); ++s) {
    std::vector<Gains> g(open.size());
    for (std::size_t j = 0; j < open.size(); ++j) g[j] = gains[open[j]];
    std::vector<Metrics> o(open.size());
    std::vector<unsigned char> r(open.size());
    simulate_batch(*robust_[s].scenario, robust_[s].setup, g, o, r, scenario_control, path);
    std::vector<std::size_t> still;
    for (std::size_t j = 0; j < open.size(); ++j) {
      const std::size_t c = open[j];
      all[c] = all[c] && r[j];
      if (!r[j]) continue;
      if (o[j].infeasible) {
        f[c] = o[j].cost;
        done[c] = all[c];
        continue;
      }
      costs[c].push_back(o[j].cost);
      if (costs[c].size() == robust_.size()) {
        f[c] = robust_score(std::move(costs[c]));
        done[c] = all[c];
      } else if (const double cap = caps.empty() ? HUGE_VAL : caps[c],
                 bound = cap < HUGE_VAL ? robust_lower_bound(costs[c]) : -HUGE_VAL;
                 bound > cap) {
        f[c] = bound;
        done[c] = all[c];
      } else {
        still.push_back(c);
      }
    }
    open = std::move(still);
  }
}

void PvtolProblem::metric_batch(const BatchRequest& request) const {
  const closed_loop::SimdPath path = closed_loop::simd_path();
  const std::size_t n = request.size(), d = dimension(), nm = request.metrics.size() / n;
  auto put = [&](std::size_t i, const Metrics& nominal, const std::vector<Metrics>& cases) {  // report()'s metric values
    const std::vector<Metric> metrics = report_metrics(nominal, cases);
    if (metrics.size() != nm) throw std::logic_error("PvtolProblem: a metric request of the wrong size");
    for (std::size_t k = 0; k < nm; ++k) request.metrics[i * nm + k] = metrics[k].value;
  };
  std::vector<std::size_t> column;
  std::vector<Gains> gains;
  for (std::size_t i = 0; i < n; ++i) {
    const std::span<const double> x(request.X.col(static_cast<long>(i)).data(), d);
    if (all_finite(x)) {
      column.push_back(i);
      gains.push_back(gains_at(x));
    } else {
      put(i, nonfinite_metrics(), {});  // as report(): metrics(x) of a non-finite x
    }
  }
  BatchControl control;
  control.threads = request.control.threads;
  auto run = [&](const Scenario& sc, const LoopSetup& setup) {  // bit for bit simulate()'s, point by point
    std::vector<Metrics> out(gains.size());
    std::vector<unsigned char> ran(gains.size());
    simulate_batch(sc, setup, gains, out, ran, control, path);
    return out;
  };
  const std::vector<Metrics> nominal = run(*scenario_, spec_.setup);
  std::vector<std::vector<Metrics>> per_case;  // [scenario][point]
  // trajectory=all: the first case is the nominal scenario itself (the circle), not run twice.
  for (std::size_t k = 0; k < robust_.size(); ++k)
    per_case.push_back(spec_.robust.trajectories && k == 0 ? nominal : run(*robust_[k].scenario, robust_[k].setup));
  for (std::size_t j = 0; j < gains.size(); ++j) {
    std::vector<Metrics> cases;  // none for an infeasible point (report() simulates none)
    if (!nominal[j].infeasible)
      for (const auto& c : per_case) cases.push_back(c[j]);
    put(column[j], nominal[j], cases);
  }
}

void PvtolProblem::residual_batch(const BatchRequest& request) const {
  const std::size_t n = request.size(), d = dimension(), nr = residual_count();
  if (nr == 0) throw std::logic_error("problem '" + name() + "' offers no residuals with robust scenarios");
  if (request.r.size() != n * nr) throw std::logic_error("PvtolProblem: a residual request of the wrong size");
  std::vector<Gains> gains;
  std::vector<std::span<double>> spans;
  for (std::size_t i = 0; i < n; ++i) {
    gains.push_back(gains_at(std::span<const double>(request.X.col(static_cast<long>(i)).data(), d)));
    spans.push_back(request.r.subspan(i * nr, nr));
  }
  simulate_residuals_batch(*scenario_, spec_.setup, gains, spans, request.control.threads, closed_loop::simd_path());
}

}  // namespace gaintune::pvtol
