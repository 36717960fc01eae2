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

}  // namespace gaintune::analysis
