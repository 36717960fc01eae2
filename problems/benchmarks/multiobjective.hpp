#pragma once
// Multi-objective test problems with known Pareto fronts (docs/multiobjective.md):
//   ZDT1-4, ZDT6: Zitzler, Deb & Thiele, "Comparison of multiobjective evolutionary
//     algorithms: empirical results", Evolutionary Computation 8(2), 2000;
//   DTLZ1, DTLZ2: Deb, Thiele, Laumanns & Zitzler, "Scalable test problems for evolutionary
//     multiobjective optimization", 2005 (M objectives, k distance variables);
//   Binh-Korn: Binh & Korn, "MOBES: a multiobjective evolution strategy for constrained
//     optimization problems", 1997 (two objectives, two inequality constraints).
// Each gives its true front (sampled) for IGD+ and epsilon, and a fixed hypervolume reference
// point slightly worse than the front's nadir.
#include <string>
#include <vector>

#include "core/problem.hpp"

namespace gaintune::benchmarks {

enum class MultiObjective { zdt1, zdt2, zdt3, zdt4, zdt6, dtlz1, dtlz2, binh_korn };
std::string to_string(MultiObjective kind);

class MultiObjectiveProblem final : public Problem {
 public:
  /// `dim`: ZDT's n (ZDT1-3: 30, ZDT4 and ZDT6: 10 in the paper); DTLZ: M objectives and k
  /// distance variables (n = M + k - 1); Binh-Korn has n = 2 and ignores them.
  MultiObjectiveProblem(MultiObjective kind, std::size_t dim, std::size_t objectives = 3, std::size_t k = 5);
  std::string name() const override;
  const Bounds& bounds() const override { return bounds_; }
  MultiObjectiveProblem(const MultiObjectiveProblem&) = delete;  // the declared front refers to this problem
  MultiObjectiveProblem& operator=(const MultiObjectiveProblem&) = delete;
  /// The objectives and (Binh-Korn) the two constraints.
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override;

 private:
  std::vector<double> reference() const;
  std::vector<std::vector<double>> front(std::size_t n) const;
  void objectives(std::span<const double> x, std::span<double> f, std::span<double> c) const;
  MultiObjective kind_;
  std::size_t m_;
  Bounds bounds_;
};

}  // namespace gaintune::benchmarks
