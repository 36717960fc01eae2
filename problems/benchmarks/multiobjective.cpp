#include "problems/benchmarks/multiobjective.hpp"

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/pareto.hpp"

namespace gaintune::benchmarks {

std::string to_string(MultiObjective kind) {
  switch (kind) {
    case MultiObjective::zdt1: return "zdt1";
    case MultiObjective::zdt2: return "zdt2";
    case MultiObjective::zdt3: return "zdt3";
    case MultiObjective::zdt4: return "zdt4";
    case MultiObjective::zdt6: return "zdt6";
    case MultiObjective::dtlz1: return "dtlz1";
    case MultiObjective::dtlz2: return "dtlz2";
    case MultiObjective::binh_korn: return "binh_korn";
  }
  return "?";
}

namespace {
constexpr double kPi = std::numbers::pi;
bool is_dtlz(MultiObjective k) { return k == MultiObjective::dtlz1 || k == MultiObjective::dtlz2; }

/// The non-dominated members of a 2-objective curve sampled with f1 ascending: a sweep keeps
/// each point whose f2 is below every earlier one (O(n), where sorting all pairs is O(n^2)).
std::vector<std::vector<double>> nondominated_sweep(const std::vector<std::vector<double>>& curve) {
  std::vector<std::vector<double>> out;
  for (const auto& p : curve)
    if (out.empty() || p[1] < out.back()[1]) out.push_back(p);
  return out;
}
}  // namespace

MultiObjectiveProblem::MultiObjectiveProblem(MultiObjective kind, std::size_t dim, std::size_t objectives, std::size_t k)
    : kind_(kind), m_(is_dtlz(kind) ? objectives : 2) {
  std::size_t n = dim;
  if (is_dtlz(kind)) {
    if (objectives < 2) throw InputError("problem " + to_string(kind) + ": objectives must be >= 2");
    if (k < 1) throw InputError("problem " + to_string(kind) + ": k must be >= 1");
    n = objectives + k - 1;
  }
  if (kind == MultiObjective::binh_korn) n = 2;
  if (n < 2) throw InputError("problem " + to_string(kind) + ": dim must be >= 2");
  bounds_.lower.assign(n, 0.0);
  bounds_.upper.assign(n, 1.0);
  if (kind == MultiObjective::zdt4)
    for (std::size_t i = 1; i < n; ++i) bounds_.lower[i] = -5.0, bounds_.upper[i] = 5.0;
  if (kind == MultiObjective::binh_korn) bounds_ = {{0.0, 0.0}, {5.0, 3.0}};
  Capabilities caps;
  caps.objectives = m_;
  caps.constraints = kind == MultiObjective::binh_korn ? 2 : 0;
  caps.reference_objectives = reference();
  caps.true_front = [this](std::size_t points) { return front(points); };
  declare(std::move(caps));
}

std::string MultiObjectiveProblem::name() const { return to_string(kind_); }

void MultiObjectiveProblem::evaluate_point(std::span<const double> x, const PointRequest& request) const {
  refuse_unoffered(request);
  double c[2];
  std::vector<double> f(request.f.empty() ? m_ : 0);
  objectives(x, request.f.empty() ? std::span<double>(f) : request.f, request.c.empty() ? std::span<double>(c) : request.c);
}

void MultiObjectiveProblem::objectives(std::span<const double> x, std::span<double> f, std::span<double> c) const {
  const std::size_t n = x.size();
  double tail = 0.0;  // ZDT: the sum over x_2..x_n
  for (std::size_t i = 1; i < n; ++i) tail += x[i];
  switch (kind_) {
    case MultiObjective::zdt1:
    case MultiObjective::zdt2:
    case MultiObjective::zdt3: {
      const double g = 1.0 + 9.0 * tail / static_cast<double>(n - 1), r = x[0] / g;
      f[0] = x[0];
      f[1] = kind_ == MultiObjective::zdt1   ? g * (1.0 - std::sqrt(r))
             : kind_ == MultiObjective::zdt2 ? g * (1.0 - r * r)
                                             : g * (1.0 - std::sqrt(r) - r * std::sin(10.0 * kPi * x[0]));
      return;
    }
    case MultiObjective::zdt4: {
      double g = 1.0 + 10.0 * static_cast<double>(n - 1);
      for (std::size_t i = 1; i < n; ++i) g += x[i] * x[i] - 10.0 * std::cos(4.0 * kPi * x[i]);
      f[0] = x[0];
      f[1] = g * (1.0 - std::sqrt(x[0] / g));
      return;
    }
    case MultiObjective::zdt6: {
      const double s = std::sin(6.0 * kPi * x[0]);
      f[0] = 1.0 - std::exp(-4.0 * x[0]) * std::pow(s, 6);
      const double g = 1.0 + 9.0 * std::pow(tail / static_cast<double>(n - 1), 0.25), r = f[0] / g;
      f[1] = g * (1.0 - r * r);
      return;
    }
    case MultiObjective::dtlz1:
    case MultiObjective::dtlz2: {
      const std::size_t m = m_;
      double g = 0.0;
      for (std::size_t i = m - 1; i < n; ++i) {
        const double d = x[i] - 0.5;
        g += kind_ == MultiObjective::dtlz1 ? d * d - std::cos(20.0 * kPi * d) : d * d;
      }
      if (kind_ == MultiObjective::dtlz1) g = 100.0 * (static_cast<double>(n - m + 1) + g);
      for (std::size_t j = 0; j < m; ++j) {
        // f_j: the product over the first m - 1 - j position variables, times one closing factor.
        double v = kind_ == MultiObjective::dtlz1 ? 0.5 * (1.0 + g) : 1.0 + g;
        for (std::size_t i = 0; i + 1 + j < m; ++i)
          v *= kind_ == MultiObjective::dtlz1 ? x[i] : std::cos(x[i] * kPi / 2.0);
        if (j > 0) {
          const double y = x[m - 1 - j];
          v *= kind_ == MultiObjective::dtlz1 ? 1.0 - y : std::sin(y * kPi / 2.0);
        }
        f[j] = v;
      }
      return;
    }
    case MultiObjective::binh_korn: {
      const double a = x[0], b = x[1];
      f[0] = 4.0 * a * a + 4.0 * b * b;
      f[1] = (a - 5.0) * (a - 5.0) + (b - 5.0) * (b - 5.0);
      c[0] = (a - 5.0) * (a - 5.0) + b * b - 25.0;
      c[1] = 7.7 - (a - 8.0) * (a - 8.0) - (b + 3.0) * (b + 3.0);
      return;
    }
  }
}

std::vector<double> MultiObjectiveProblem::reference() const {
  switch (kind_) {
    case MultiObjective::dtlz1: return std::vector<double>(m_, 1.0);  // the front is sum f = 1/2
    case MultiObjective::dtlz2: return std::vector<double>(m_, 1.1);  // the unit sphere's octant
    case MultiObjective::binh_korn: return {140.0, 55.0};            // the front's nadir is (136, 50)
    default: return {1.1, 1.1};                                       // ZDT: the front lies in [0, 1]^2 (ZDT3: f2 >= -0.78)
  }
}

std::vector<std::vector<double>> MultiObjectiveProblem::front(std::size_t n) const {
  std::vector<std::vector<double>> out;
  const double last = static_cast<double>(std::max<std::size_t>(n, 2) - 1);
  switch (kind_) {
    case MultiObjective::zdt1:
    case MultiObjective::zdt4:
      for (std::size_t i = 0; i < n; ++i) out.push_back({static_cast<double>(i) / last, 1.0 - std::sqrt(static_cast<double>(i) / last)});
      return out;
    case MultiObjective::zdt2:
      for (std::size_t i = 0; i < n; ++i) out.push_back({static_cast<double>(i) / last, 1.0 - (static_cast<double>(i) / last) * (static_cast<double>(i) / last)});
      return out;
    case MultiObjective::zdt6: {
      const double lo = 0.2807753191;  // f1's least value on the front (x1 with sin^6 = 1 first)
      for (std::size_t i = 0; i < n; ++i) {
        const double f1 = lo + (1.0 - lo) * static_cast<double>(i) / last;
        out.push_back({f1, 1.0 - f1 * f1});
      }
      return out;
    }
    case MultiObjective::zdt3: {
      // The front is the non-dominated part of f2 = 1 - sqrt(f1) - f1 sin(10 pi f1): five pieces.
      std::vector<std::vector<double>> curve;
      const std::size_t dense = 20 * std::max<std::size_t>(n, 2);
      for (std::size_t i = 0; i < dense; ++i) {
        const double f1 = static_cast<double>(i) / static_cast<double>(dense - 1);
        curve.push_back({f1, 1.0 - std::sqrt(f1) - f1 * std::sin(10.0 * kPi * f1)});
      }
      return nondominated_sweep(curve);
    }
    case MultiObjective::dtlz1:
    case MultiObjective::dtlz2:
      for (auto w : simplex_lattice(m_, n)) {
        double norm = 0.0;
        for (double wi : w) norm += wi * wi;
        for (double& wi : w) wi = kind_ == MultiObjective::dtlz1 ? 0.5 * wi : wi / std::sqrt(norm);
        out.push_back(std::move(w));
      }
      return out;
    case MultiObjective::binh_korn: {
      // The Pareto set: x1 = x2 in [0, 3], then x2 = 3 with x1 in [3, 5] (arc length 3 sqrt 2 + 2).
      const double l1 = 3.0 * std::sqrt(2.0), total = l1 + 2.0;
      double f[2], c[2];
      for (std::size_t i = 0; i < n; ++i) {
        const double s = total * static_cast<double>(i) / last;
        const double x[2] = {s <= l1 ? s / std::sqrt(2.0) : 3.0 + (s - l1), s <= l1 ? s / std::sqrt(2.0) : 3.0};
        evaluate_objectives(x, f, c);
        out.push_back({f[0], f[1]});
      }
      return out;
    }
  }
  return out;
}

}  // namespace gaintune::benchmarks
