#include "analysis/convergence.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "analysis/summary.hpp"
#include "core/rng.hpp"

namespace gaintune::analysis {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

double best_at(const RunTrace& run, std::size_t evals) {
  double best = kInf;
  for (const auto& t : run.trace) {
    if (t.evals > evals) break;
    best = t.best_f;
  }
  return best;
}

std::optional<std::size_t> runtime_to(const RunTrace& run, double target) {
  for (const auto& t : run.trace)  // a target counts only when reached by a feasible point
    if (t.violation == 0.0 && std::isfinite(t.best_f) && t.best_f <= target) return t.evals;
  return std::nullopt;
}

std::vector<std::size_t> log_grid(std::size_t max_evals, std::size_t per_decade) {
  if (max_evals == 0 || per_decade == 0) throw std::invalid_argument("log_grid: max_evals and per_decade must be >= 1");
  std::vector<std::size_t> grid;
  const double top = std::log10(static_cast<double>(max_evals));
  const auto steps = static_cast<std::size_t>(std::ceil(top * static_cast<double>(per_decade)));
  for (std::size_t i = 0; i <= steps; ++i) {
    const auto e = static_cast<std::size_t>(
        std::llround(std::pow(10.0, std::min(top, static_cast<double>(i) / static_cast<double>(per_decade)))));
    const std::size_t v = std::clamp<std::size_t>(e, 1, max_evals);
    if (grid.empty() || v > grid.back()) grid.push_back(v);
  }
  if (grid.back() != max_evals) grid.push_back(max_evals);
  return grid;
}

std::vector<double> log_targets(double hi, double lo, std::size_t count) {
  if (!(hi > lo && lo > 0.0) || count < 2) throw std::invalid_argument("log_targets: needs hi > lo > 0 and count >= 2");
  std::vector<double> t(count);
  const double a = std::log10(hi), b = std::log10(lo);
  for (std::size_t i = 0; i < count; ++i)
    t[i] = std::pow(10.0, a + (b - a) * static_cast<double>(i) / static_cast<double>(count - 1));
  t.front() = hi, t.back() = lo;
  return t;
}

CurveBand convergence_band(const std::vector<RunTrace>& runs, const std::vector<std::size_t>& grid) {
  if (runs.empty()) throw std::invalid_argument("convergence_band: no runs");
  CurveBand band;
  band.evals = grid;
  std::vector<double> v(runs.size());
  for (std::size_t g : grid) {
    bool all_finite = true;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      v[r] = best_at(runs[r], g);
      all_finite = all_finite && std::isfinite(v[r]);
    }
    band.median.push_back(median(v));
    band.q1.push_back(quantile(v, 0.25));
    band.q3.push_back(quantile(v, 0.75));
    band.mean.push_back(all_finite ? mean(v) : kInf);
    band.sd.push_back(all_finite ? stddev(v) : kInf);
  }
  return band;
}

namespace {

double ert_of(const std::vector<RunTrace>& runs, const std::vector<std::size_t>& pick, double target,
              std::size_t* successes) {
  double total = 0.0;
  std::size_t ok = 0;
  for (std::size_t i : pick) {
    const auto rt = runtime_to(runs[i], target);
    total += static_cast<double>(rt ? *rt : runs[i].evaluations);
    ok += rt ? 1 : 0;
  }
  if (successes) *successes = ok;
  return ok ? total / static_cast<double>(ok) : kInf;
}

}  // namespace

Ert expected_runtime(const std::vector<RunTrace>& runs, double target, std::uint64_t seed, std::size_t resamples) {
  if (runs.empty()) throw std::invalid_argument("expected_runtime: no runs");
  Ert out;
  out.runs = runs.size();
  std::vector<std::size_t> all(runs.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  out.ert = ert_of(runs, all, target, &out.successes);
  if (out.successes == 0) {
    out.low = out.high = kInf;
    return out;
  }
  if (resamples == 0) {  // no interval asked for
    out.low = out.high = out.ert;
    return out;
  }
  // COCO's simulated restarts: draw runs uniformly with replacement until a successful one is
  // drawn; the sample is the sum of the drawn failures' lengths plus the success's runtime. Their
  // mean is the ERT; the interval is their 10th and 90th percentile.
  std::vector<std::optional<std::size_t>> rt(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) rt[i] = runtime_to(runs[i], target);
  Rng rng(seed);
  std::vector<double> samples(resamples);
  for (auto& sample : samples) {
    double total = 0.0;
    while (true) {
      const auto i = static_cast<std::size_t>(rng.below(runs.size()));
      if (rt[i]) {
        total += static_cast<double>(*rt[i]);
        break;
      }
      total += static_cast<double>(runs[i].evaluations);
    }
    sample = total;
  }
  out.low = quantile(samples, 0.1);
  out.high = quantile(samples, 0.9);
  return out;
}

std::vector<double> runtime_ecdf(const std::vector<RunTrace>& runs, const std::vector<double>& targets,
                                 const std::vector<std::size_t>& budgets) {
  std::vector<std::size_t> rts;
  std::size_t pairs = 0;
  for (const auto& r : runs)
    for (double t : targets) {
      ++pairs;
      if (const auto rt = runtime_to(r, t)) rts.push_back(*rt);
    }
  std::sort(rts.begin(), rts.end());
  std::vector<double> out;
  for (std::size_t b : budgets) {
    const auto solved = static_cast<std::size_t>(std::upper_bound(rts.begin(), rts.end(), b) - rts.begin());
    out.push_back(pairs ? static_cast<double>(solved) / static_cast<double>(pairs) : 0.0);
  }
  return out;
}

}  // namespace gaintune::analysis
