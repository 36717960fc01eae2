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

namespace {

/// A front as a staircase: f1 ascending with the least f2 among the points up to it, so
/// "is z weakly dominated" is one binary search.
struct Staircase {
  std::vector<double> f1, least_f2;
  explicit Staircase(std::vector<Point2> pts) {
    std::sort(pts.begin(), pts.end());
    double m = std::numeric_limits<double>::infinity();
    for (const auto& p : pts) {
      m = std::min(m, p[1]);
      f1.push_back(p[0]);
      least_f2.push_back(m);
    }
  }
  bool attains(Point2 z) const {
    const auto it = std::upper_bound(f1.begin(), f1.end(), z[0]);
    return it != f1.begin() && least_f2[static_cast<std::size_t>(it - f1.begin() - 1)] <= z[1];
  }
};

double fraction(const std::vector<Staircase>& s, Point2 z) {
  if (s.empty()) return 0.0;
  std::size_t k = 0;
  for (const auto& c : s) k += c.attains(z) ? 1 : 0;
  return static_cast<double>(k) / static_cast<double>(s.size());
}

std::vector<Staircase> staircases(const std::vector<std::vector<Point2>>& fronts) {
  std::vector<Staircase> out;
  for (const auto& f : fronts) out.emplace_back(f);
  return out;
}

}  // namespace

double attainment_fraction(const std::vector<std::vector<Point2>>& fronts, Point2 z) { return fraction(staircases(fronts), z); }

AttainmentDifference attainment_difference(const std::vector<std::vector<Point2>>& a, const std::vector<std::vector<Point2>>& b,
                                           Point2 lo, Point2 hi, std::size_t n) {
  if (n < 2) throw std::invalid_argument("attainment_difference: the grid needs at least 2 points per axis");
  const auto sa = staircases(a), sb = staircases(b);
  AttainmentDifference d;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(n - 1);
    d.x.push_back(lo[0] + (hi[0] - lo[0]) * t);
    d.y.push_back(lo[1] + (hi[1] - lo[1]) * t);
  }
  std::size_t better_a = 0, better_b = 0;
  d.diff.assign(n, std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const double v = fraction(sa, {d.x[i], d.y[j]}) - fraction(sb, {d.x[i], d.y[j]});
      d.diff[i][j] = v;
      better_a += v >= 0.5 ? 1 : 0;
      better_b += v <= -0.5 ? 1 : 0;
    }
  d.a_better = static_cast<double>(better_a) / static_cast<double>(n * n);
  d.b_better = static_cast<double>(better_b) / static_cast<double>(n * n);
  return d;
}

}  // namespace gaintune::analysis
