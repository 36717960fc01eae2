#pragma once
// Empirical attainment surfaces of two-objective fronts (Fonseca & Fleming 1996; Grunert da
// Fonseca, Fonseca & Hall 2001; López-Ibáñez, Paquete & Stützle 2010; docs/multiobjective.md):
// over n runs, the k-attainment surface bounds the region of objective space that at least k of
// the runs' fronts weakly dominate (k = 1: the best, k = n/2: the median, k = n: the worst).
#include <array>
#include <cstddef>
#include <vector>

namespace gaintune::analysis {

using Point2 = std::array<double, 2>;

/// The minimal points (f1 ascending, f2 descending) of the region weakly dominated by at least
/// k of `fronts` (1 <= k <= fronts.size(); minimisation). A sweep over f1 keeps each run's least
/// f2 so far and takes their k-th smallest: O(P n) for P points of n runs.
std::vector<Point2> attainment_surface(const std::vector<std::vector<Point2>>& fronts, std::size_t k);

/// The empirical attainment function at z: the fraction of `fronts` with a point p <= z (both
/// objectives; minimisation).
double attainment_fraction(const std::vector<std::vector<Point2>>& fronts, Point2 z);

/// The difference of two empirical attainment functions (López-Ibáñez, Paquete & Stützle 2010,
/// "EAF differences") on an n x n grid spanning [lo, hi] in each objective: diff[i][j] =
/// EAF_a(x[i], y[j]) - EAF_b(x[i], y[j]). Where it is > 0 the first optimizer's runs attain the
/// point more often. a_better / b_better: the fraction of the grid where the difference is at
/// least +0.5 / at most -0.5 (one attains it in at least half of its runs more than the other).
struct AttainmentDifference {
  std::vector<double> x, y;
  std::vector<std::vector<double>> diff;
  double a_better = 0.0, b_better = 0.0;
};
AttainmentDifference attainment_difference(const std::vector<std::vector<Point2>>& a, const std::vector<std::vector<Point2>>& b,
                                           Point2 lo, Point2 hi, std::size_t n);

}  // namespace gaintune::analysis
