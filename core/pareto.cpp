#include "core/pareto.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <pagmo/utils/hypervolume.hpp>
#include <stdexcept>

namespace gaintune {

bool dominates(std::span<const double> a, std::span<const double> b) {
  bool better = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] > b[i]) return false;
    if (a[i] < b[i]) better = true;
  }
  return better;
}

bool constrained_dominates(std::span<const double> fa, double va, std::span<const double> fb, double vb) {
  if (va == 0.0 && vb == 0.0) return dominates(fa, fb);
  if (va == 0.0) return true;
  if (vb == 0.0) return false;
  return va < vb;
}

std::vector<std::vector<std::size_t>> nondominated_fronts(const Eigen::MatrixXd& F, std::span<const double> v) {
  const auto n = static_cast<std::size_t>(F.cols());
  const auto m = static_cast<std::size_t>(F.rows());
  if (!v.empty() && v.size() != n) throw std::logic_error("nondominated_fronts: violations and points differ in number");
  auto col = [&](std::size_t i) { return std::span<const double>(F.col(static_cast<long>(i)).data(), m); };
  auto viol = [&](std::size_t i) { return v.empty() ? 0.0 : v[i]; };
  // Deb's fast non-dominated sort: S_p (whom p dominates) and n_p (how many dominate p).
  std::vector<std::vector<std::size_t>> dominated(n);
  std::vector<std::size_t> count(n, 0);
  for (std::size_t p = 0; p < n; ++p)
    for (std::size_t q = p + 1; q < n; ++q) {
      if (constrained_dominates(col(p), viol(p), col(q), viol(q))) {
        dominated[p].push_back(q);
        ++count[q];
      } else if (constrained_dominates(col(q), viol(q), col(p), viol(p))) {
        dominated[q].push_back(p);
        ++count[p];
      }
    }
  std::vector<std::vector<std::size_t>> fronts;
  std::vector<std::size_t> current;
  for (std::size_t p = 0; p < n; ++p)
    if (count[p] == 0) current.push_back(p);
  while (!current.empty()) {
    std::vector<std::size_t> next;
    for (std::size_t p : current)
      for (std::size_t q : dominated[p])
        if (--count[q] == 0) next.push_back(q);
    std::sort(next.begin(), next.end());
    fronts.push_back(std::move(current));
    current = std::move(next);
  }
  return fronts;
}

std::vector<double> crowding_distance(const Eigen::MatrixXd& F, const std::vector<std::size_t>& front) {
  const std::size_t k = front.size();
  std::vector<double> d(k, 0.0);
  if (k <= 2) {
    std::fill(d.begin(), d.end(), std::numeric_limits<double>::infinity());
    return d;
  }
  std::vector<std::size_t> order(k);
  for (long obj = 0; obj < F.rows(); ++obj) {
    std::iota(order.begin(), order.end(), std::size_t{0});
    // Stable: equal values keep the front's (index) order, so the result never depends on threads.
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return F(obj, static_cast<long>(front[a])) < F(obj, static_cast<long>(front[b])); });
    const double lo = F(obj, static_cast<long>(front[order.front()])), hi = F(obj, static_cast<long>(front[order.back()]));
    d[order.front()] = d[order.back()] = std::numeric_limits<double>::infinity();
    if (!(hi > lo)) continue;
    for (std::size_t j = 1; j + 1 < k; ++j)
      d[order[j]] += (F(obj, static_cast<long>(front[order[j + 1]])) - F(obj, static_cast<long>(front[order[j - 1]]))) / (hi - lo);
  }
  return d;
}

double hypervolume(const std::vector<std::vector<double>>& points, std::span<const double> ref) {
  std::vector<std::vector<double>> inside;
  for (const auto& p : points) {
    if (p.size() != ref.size()) throw std::logic_error("hypervolume: a point and the reference differ in dimension");
    bool strictly = true;
    for (std::size_t i = 0; i < p.size(); ++i) strictly = strictly && p[i] < ref[i];
    if (strictly) inside.push_back(p);
  }
  if (inside.empty()) return 0.0;
  if (ref.size() == 1) {
    double best = inside.front()[0];
    for (const auto& p : inside) best = std::min(best, p[0]);
    return ref[0] - best;
  }
  const pagmo::hypervolume hv(inside, true);
  return hv.compute(std::vector<double>(ref.begin(), ref.end()));
}

std::vector<std::vector<double>> simplex_lattice(std::size_t m, std::size_t n) {
  std::vector<std::vector<double>> out;
  if (m == 2) {
    for (std::size_t k = 0; k < n; ++k) {
      const double a = n > 1 ? static_cast<double>(k) / static_cast<double>(n - 1) : 0.5;
      out.push_back({a, 1.0 - a});
    }
    return out;
  }
  auto count = [m](std::size_t h) {  // C(h + m - 1, m - 1)
    double c = 1.0;
    for (std::size_t i = 1; i < m; ++i) c = c * static_cast<double>(h + i) / static_cast<double>(i);
    return c;
  };
  std::size_t h = 1;
  while (count(h) < static_cast<double>(n)) ++h;
  std::vector<std::size_t> j(m, 0);
  auto rec = [&](auto&& self, std::size_t i, std::size_t left) -> void {  // compositions of h into m parts
    if (i + 1 == m) {
      j[i] = left;
      std::vector<double> w(m);
      for (std::size_t a = 0; a < m; ++a) w[a] = static_cast<double>(j[a]) / static_cast<double>(h);
      out.push_back(std::move(w));
      return;
    }
    for (std::size_t v = 0; v <= left; ++v) {
      j[i] = v;
      self(self, i + 1, left - v);
    }
  };
  rec(rec, 0, h);
  return out;
}

namespace {
template <class Distance>
double mean_of_min(const std::vector<std::vector<double>>& approx, const std::vector<std::vector<double>>& truth,
                   Distance dist, bool mean) {
  if (approx.empty()) return std::numeric_limits<double>::infinity();
  double acc = mean ? 0.0 : -std::numeric_limits<double>::infinity();
  for (const auto& z : truth) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& a : approx) best = std::min(best, dist(a, z));
    acc = mean ? acc + best : std::max(acc, best);
  }
  return mean ? acc / static_cast<double>(truth.size()) : acc;
}
}  // namespace

double igd_plus(const std::vector<std::vector<double>>& approx, const std::vector<std::vector<double>>& truth) {
  return mean_of_min(approx, truth, [](const std::vector<double>& a, const std::vector<double>& z) {
    double s = 0.0;
    for (std::size_t i = 0; i < z.size(); ++i) s += std::max(a[i] - z[i], 0.0) * std::max(a[i] - z[i], 0.0);
    return std::sqrt(s);
  }, true);
}

double additive_epsilon(const std::vector<std::vector<double>>& approx, const std::vector<std::vector<double>>& truth) {
  return mean_of_min(approx, truth, [](const std::vector<double>& a, const std::vector<double>& z) {
    double e = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < z.size(); ++i) e = std::max(e, a[i] - z[i]);
    return e;
  }, false);
}

bool ParetoArchive::offer(std::span<const double> x, std::span<const double> f, double violation, std::size_t evaluation) {
  // A point with a non-finite objective (a closed loop that diverged or was not simulated: its
  // RMS error is +inf while its effort may be 0) is comparable with nothing: it never enters.
  for (double v : f)
    if (!std::isfinite(v)) return false;
  for (const Entry& e : entries_) {
    if (constrained_dominates(e.f, e.violation, f, violation)) return false;
    // Equal objectives and violation: the earlier point stays (weak domination refuses).
    if (e.violation == violation && std::equal(e.f.begin(), e.f.end(), f.begin(), f.end())) return false;
  }
  std::erase_if(entries_, [&](const Entry& e) { return constrained_dominates(f, violation, e.f, e.violation); });
  entries_.push_back({{x.begin(), x.end()}, {f.begin(), f.end()}, violation, evaluation});
  return true;
}

std::vector<std::vector<double>> ParetoArchive::feasible_objectives() const {
  std::vector<std::vector<double>> out;
  for (const Entry& e : entries_)
    if (e.violation == 0.0) out.push_back(e.f);
  return out;
}

}  // namespace gaintune
