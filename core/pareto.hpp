#pragma once
// Pareto dominance, non-dominated sorting, crowding, the run's non-dominated archive and the
// quality indicators of a front (docs/multiobjective.md). All objectives are minimised.
//   Deb, Pratap, Agarwal & Meyarivan, "A fast and elitist multiobjective genetic algorithm:
//     NSGA-II", IEEE TEC 6(2), 2002 (sorting, crowding, constrained domination);
//   Ishibuchi et al., "Modified distance calculation in generational distance and inverted
//     generational distance", EMO 2015 (IGD+);
//   Zitzler et al., "Performance assessment of multiobjective optimizers", IEEE TEC 7(2), 2003
//     (the additive epsilon indicator).
// The hypervolume is pagmo2's exact `hypervolume` (its best algorithm per dimension).
#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <vector>

namespace gaintune {

/// Points of a known true front the indicators use (Problem::true_front's request).
inline constexpr std::size_t kTrueFrontPoints = 1000;

/// a Pareto-dominates b: no worse in every objective and better in one.
bool dominates(std::span<const double> a, std::span<const double> b);
/// Deb's constrained domination: a feasible point (violation 0) dominates an infeasible one;
/// of two infeasible points the smaller violation dominates; two feasible ones by Pareto.
bool constrained_dominates(std::span<const double> fa, double va, std::span<const double> fb, double vb);

/// The fronts of the columns of F (objectives x n) under constrained domination with violations
/// v (empty = all feasible): front 0 is the non-dominated set, front 1 the non-dominated set of
/// the rest, ...; indices ascending within a front.
std::vector<std::vector<std::size_t>> nondominated_fronts(const Eigen::MatrixXd& F, std::span<const double> v = {});

/// Crowding distance of each member of `front` (same order): the sum over objectives of the
/// normalised gap between its neighbours; +inf at each objective's extremes (ties by index).
std::vector<double> crowding_distance(const Eigen::MatrixXd& F, const std::vector<std::size_t>& front);

/// The volume dominated by `points` (each of ref.size() objectives) up to `ref`: points that do
/// not strictly dominate ref contribute nothing and are dropped; 0 for none.
double hypervolume(const std::vector<std::vector<double>>& points, std::span<const double> ref);

/// The simplex lattice of Das & Dennis: every w >= 0 with sum 1 and w_i = j_i / h, for the
/// smallest h that gives at least n points of m components (lexicographic order); for m = 2,
/// exactly n evenly spaced points.
std::vector<std::vector<double>> simplex_lattice(std::size_t m, std::size_t n);

/// IGD+ of `approx` against the reference front `truth`: the mean over z in truth of
/// min over a in approx of |max(a - z, 0)|_2 (0 when approx weakly dominates truth; +inf if approx is empty).
double igd_plus(const std::vector<std::vector<double>>& approx, const std::vector<std::vector<double>>& truth);
/// Additive epsilon indicator: the least eps such that every z in truth is weakly dominated by
/// some a - eps, a in approx (+inf if approx is empty).
double additive_epsilon(const std::vector<std::vector<double>>& approx, const std::vector<std::vector<double>>& truth);

/// The non-dominated set of every point offered (constrained domination): feasible points once
/// one exists, before that the least-violating ones. A point equal to or dominated by a member is
/// refused; members it dominates leave. Members keep the order they arrived in.
class ParetoArchive {
 public:
  struct Entry {
    std::vector<double> x, f;
    double violation = 0.0;
    std::size_t evaluation = 0;  // 1-based index of the evaluation that found it
  };
  /// True when the point entered the archive. A point with a non-finite objective never does.
  bool offer(std::span<const double> x, std::span<const double> f, double violation, std::size_t evaluation);
  const std::vector<Entry>& entries() const { return entries_; }
  bool empty() const { return entries_.empty(); }
  /// The feasible members' objective vectors (for the indicators).
  std::vector<std::vector<double>> feasible_objectives() const;

 private:
  std::vector<Entry> entries_;
};

}  // namespace gaintune
