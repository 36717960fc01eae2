#include "analysis/attainment.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace gaintune::analysis {

std::vector<Point2> attainment_surface(const std::vector<std::vector<Point2>>& fronts, std::size_t k) {
  const std::size_t n = fronts.size();
  if (k < 1 || k > n) throw std::invalid_argument("attainment_surface: k must be in [1, number of fronts]");
  struct Tagged {
    Point2 p;
    std::size_t run;
  };
  std::vector<Tagged> all;
  for (std::size_t r = 0; r < n; ++r)
    for (const auto& p : fronts[r]) all.push_back({p, r});
  std::sort(all.begin(), all.end(), [](const Tagged& a, const Tagged& b) {
    return a.p[0] < b.p[0] || (a.p[0] == b.p[0] && (a.p[1] < b.p[1] || (a.p[1] == b.p[1] && a.run < b.run)));
  });
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::vector<double> least(n, inf), scratch(n);
  std::vector<Point2> out;
  for (std::size_t i = 0; i < all.size();) {
    const double x = all[i].p[0];
    for (; i < all.size() && all[i].p[0] == x; ++i) least[all[i].run] = std::min(least[all[i].run], all[i].p[1]);
    scratch = least;
    std::nth_element(scratch.begin(), scratch.begin() + static_cast<long>(k - 1), scratch.end());
    const double y = scratch[k - 1];
    if (y < inf && (out.empty() || y < out.back()[1])) out.push_back({x, y});
  }
  return out;
}

}  // namespace gaintune::analysis
