// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
// The PVTOL problem's batch path: the columns in lockstep SIMD lanes on the machine's path
// (problems/closed_loop/simd.hpp), robust scenarios one lockstep batch each; the same values as
// evaluate() column by column.
#include "problems/closed_loop/simd.hpp"
#include "problems/pvtol/problem.hpp"

namespace gaintune::pvtol {

void PvtolProblem::evaluate_batch(const Eigen::Ref<const Eigen::MatrixXd>& X, std::span<double> f,
                               std::span<double> violation, std::span<unsigned char> done,
                               const BatchControl& control) const {
  const closed_loop::SimdPath path = closed_loop::simd_path();
  if (path == closed_loop::SimdPath::scalar) return ClosedLoopProblem::evaluate_batch(X, f, violation, done, control);
  const auto n = static_cast<std::size_t>(X.cols());
  const auto d = static_cast<std::size_t>(X.rows());
  // The columns with finite gains go to the lanes; the others are infeasible at once.
  std::vector<std::size_t> column;
  std::vector<Gains> gains;
  for (std::size_t i = 0; i < n; ++i) {
    const std::span<const double> x(X.col(static_cast<long>(i)).data(), d);
    const Gains g = gains_at(x);
    if (all_finite(x)) {
      column.push_back(i);
      gains.push_back(g);
    } else {
      f[i] = nonfinite_metrics().cost;
      done[i] = 1;
    }
  }
  std::vector<Metrics> out(gains.size());
  std::vector<unsigned char> ran(gains.size());
  if (robust_.empty()) {
    simulate_batch(*scenario_, spec_.setup, gains, out, ran, control, path);
    for (std::size_t j = 0; j < gains.size(); ++j) {
      done[column[j]] = ran[j];
      if (ran[j]) f[column[j]] = out[j].cost;
    }
    return;
  }
  // Robust: one lockstep batch per scenario (all candidates share it); a candidate is done when
  // every scenario ran. Structurally infeasible candidates keep their own tier, as in evaluate().
  std::vector<std::vector<double>> costs(gains.size());
  std::vector<unsigned char> all(gains.size(), 1);
  for (const RobustCase& c : robust_) {
    simulate_batch(*c.scenario, c.setup, gains, out, ran, control, path);
    for (std::size_t j = 0; j < gains.size(); ++j) {
      all[j] = all[j] && ran[j];
      if (ran[j]) costs[j].push_back(out[j].cost);
    }
  }
  for (std::size_t j = 0; j < gains.size(); ++j) {
    done[column[j]] = all[j];
    if (!all[j]) continue;
    // Infeasibility does not depend on the scenario: the last batch's answer (not simulated, its
    // own cost) stands for all of them.
    f[column[j]] = out[j].infeasible ? out[j].cost : robust_score(std::move(costs[j]));
  }
}

}  // namespace gaintune::pvtol
