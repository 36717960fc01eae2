#pragma once
// NSGA-II (Deb, Pratap, Agarwal & Meyarivan, IEEE TEC 6(2), 2002; docs/multiobjective.md):
// binary crowded tournaments, simulated binary crossover and polynomial mutation (Deb & Agrawal
// 1995, the bounded forms of Deb's reference code), and (mu + lambda) survival by constrained
// non-dominated sorting and crowding distance. Generational: each offspring population is one
// batch of the evaluation context (in parallel; ties are broken by index, so the run never
// depends on the thread count). The context keeps the archive and the hypervolume trace.
#include <string>
#include <vector>

#include "core/optimizer.hpp"
#include "core/options.hpp"

namespace gaintune {

struct Nsga2Options {
  int population = 100;  // a multiple of 4 (two tournaments per pair of parents, pagmo's rule)
  double cr = 0.9;       // crossover probability per pair (Deb 2002: 0.9)
  double eta_c = 20.0;   // SBX distribution index (Deb 2002: 20)
  double pm = 0.0;       // mutation probability per variable (0 = 1/n, Deb 2002)
  double eta_m = 20.0;   // polynomial mutation distribution index (Deb 2002: 20)
  static const OptionTable<Nsga2Options>& table(const std::string& name);
};

/// Ask/tell (docs/multiobjective.md): the first ask() is the random initial population, each
/// later one an offspring population; tell_objectives() makes the (mu + lambda) survival. So
/// Python's AskTell steps it, and run() is the generic loop.
class Nsga2 final : public AskTellOptimizer {
 public:
  explicit Nsga2(Nsga2Options options = {}, std::string name = "nsga2");
  std::string name() const override { return name_; }
  std::map<std::string, std::string> options() const override { return Nsga2Options::table(name_).to_strings(opt_); }
  void initialize(const Bounds& bounds, std::size_t budget_evals, Rng& rng) override;
  Eigen::MatrixXd ask() override;
  void tell(const Eigen::MatrixXd& X, std::span<const double> f, std::span<const double> v) override;
  void tell_objectives(const Eigen::MatrixXd& X, const Eigen::MatrixXd& F, std::span<const double> v) override;
  /// Ranks (front index) and crowding distances of the population, for the tournaments.
  struct Standing {
    std::vector<std::size_t> rank;
    std::vector<double> crowding;
  };
  bool supports_constraints() const override { return true; }  // Deb's constrained domination
  bool supports_multiobjective() const override { return true; }
  std::size_t min_budget(std::size_t) const override { return static_cast<std::size_t>(opt_.population); }
  /// Parents and offspring (twice, for the survival) with objectives and ranks; the archive
  /// is the context's (check_run counts it).
  double memory_estimate(const Problem& problem, std::size_t) const override {
    const double row = 8.0 * static_cast<double>(problem.dimension() + problem.objective_count() + 4);
    return 4.0 * static_cast<double>(opt_.population) * row;
  }

 private:
  void survive(const Eigen::MatrixXd& X, const Eigen::MatrixXd& F, std::span<const double> v);
  void crossover(long p1, long p2, long c1, long c2);
  Nsga2Options opt_;
  std::string name_;
  Bounds bounds_;
  Rng* rng_ = nullptr;
  double pm_ = 0.0;
  Eigen::MatrixXd P_, FP_, Q_;  // the population (and its objectives), the offspring
  std::vector<double> vp_;
  Standing standing_;
  bool initial_ = true;  // the next tell is the initial population's
};

}  // namespace gaintune
