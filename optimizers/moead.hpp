#pragma once
// MOEA/D-DE (Zhang & Li, IEEE TEC 11(6), 2007; Li & Zhang, IEEE TEC 13(2), 2009;
// docs/multiobjective.md): the front as N scalar subproblems, each a Tchebycheff
// decomposition g(x | w, z*) = max_k w_k |f_k(x) - z*_k| with its weight vector w from the simplex
// lattice and the ideal point z* of every point evaluated; each subproblem mates within its
// neighbourhood (the T nearest weight vectors) with probability delta, a child from DE/rand/1
// and polynomial mutation replaces at most nr neighbours it improves on. Constraints by the
// feasibility rules (a feasible point beats an infeasible one, the smaller violation beats the
// larger, two feasible ones compare by g).
//
// Batched: each generation visits the subproblems in a random order, `batch` at a time: their
// children are bred from the same population and evaluated as one batch of the context (in
// parallel), then the replacements are made child by child in that order. batch = 1 is the
// steady-state original (every child sees every earlier replacement); batch = 0 is the
// synchronous variant, one batch per generation: the most parallel, and far slower to converge
// on ZDT2 (docs/multiobjective.md measures them). The default, 16, fills two threads' 8 SIMD
// lanes and converges as the steady-state one does. Every draw comes from the
// run's generator on the calling thread, so the run does not depend on the thread count.
#include <string>
#include <vector>

#include "core/optimizer.hpp"
#include "core/options.hpp"

namespace gaintune {

struct MoeadOptions {
  int population = 100;     // subproblems: the simplex lattice's size for this many (m = 2: exactly this many)
  int neighbours = 20;      // T, the neighbourhood size (Li & Zhang 2009: 20)
  double cr = 1.0;          // DE crossover rate (Li & Zhang 2009: 1.0)
  double f = 0.5;           // DE scale factor (0.5)
  double eta_m = 20.0;      // polynomial mutation distribution index (20)
  double pm = 0.0;          // mutation probability per variable (0 = 1/n)
  double delta = 0.9;       // probability of mating within the neighbourhood (0.9)
  int replacements = 2;     // nr, the most subproblems one child replaces (2)
  int batch = 16;           // children bred and evaluated together (0 = the population: one batch per generation)
  static const OptionTable<MoeadOptions>& table(const std::string& name);
};

/// Ask/tell: the first ask() is the random initial population, each later one the children of
/// the next `batch` subproblems of the generation (a new random order at each generation's
/// start); tell_objectives() updates the ideal point and makes their replacements. So Python's
/// AskTell steps it, and run() is the generic loop.
class Moead final : public AskTellOptimizer {
 public:
  explicit Moead(MoeadOptions options = {}, std::string name = "moead");
  std::string name() const override { return name_; }
  std::map<std::string, std::string> options() const override { return MoeadOptions::table(name_).to_strings(opt_); }
  void initialize(const Bounds& bounds, std::size_t budget_evals, Rng& rng) override;
  Eigen::MatrixXd ask() override;
  void tell(const Eigen::MatrixXd& X, std::span<const double> f, std::span<const double> v) override;
  void tell_objectives(const Eigen::MatrixXd& X, const Eigen::MatrixXd& F, std::span<const double> v) override;
  bool supports_constraints() const override { return true; }  // the feasibility rules
  bool supports_multiobjective() const override { return true; }
  std::size_t min_budget(std::size_t) const override { return static_cast<std::size_t>(opt_.population); }
  /// Population, children, weights and objectives (the lattice may exceed `population` for
  /// m > 2 by less than a factor of two); the archive is the context's.
  double memory_estimate(const Problem& problem, std::size_t) const override {
    const auto m = static_cast<double>(problem.objective_count());
    const double row = 8.0 * (2.0 * static_cast<double>(problem.dimension()) + 3.0 * m + opt_.neighbours + 2.0);
    return 2.0 * static_cast<double>(opt_.population) * row;
  }

 private:
  void breed(std::size_t i, long c);
  void replace(std::size_t i, long c, const Eigen::MatrixXd& FQ, std::span<const double> vq);
  void update_ideal(const Eigen::Ref<const Eigen::VectorXd>& f);
  MoeadOptions opt_;
  std::string name_;
  Bounds bounds_;
  Rng* rng_ = nullptr;
  double pm_ = 0.0;
  std::vector<std::vector<double>> weights_;
  std::vector<std::vector<std::size_t>> neighbours_;
  std::vector<std::size_t> all_, order_;
  std::vector<char> local_;  // each chunk child mated (and replaces) within its neighbourhood
  std::vector<double> ideal_;
  Eigen::MatrixXd P_, FP_, Q_;
  std::vector<double> vp_;
  std::size_t chunk_ = 0, next_ = 0, asked_ = 0;  // the generation's next subproblem, the chunk asked
  bool initial_ = true;
};

}  // namespace gaintune
