#pragma once
// Particle swarm optimisation, the baseline of the gain-tuning literature, in two standard forms
// (docs/optimizers.md, "Particle swarms"):
//   pso       the constriction-factor PSO of Clerc & Kennedy (2002), with pagmo2's defaults
//             (chi = 0.7298, c1 = c2 = 2.05, ring of 4 neighbours, |v| <= 0.5 of the range);
//   spso2011  Standard PSO 2011 (Clerc 2012; Zambrano-Bigiarini, Clerc & Rojas 2013): the
//             rotation-invariant update toward a random point of the hypersphere around the
//             centre of gravity of x, p and l, adaptive random informants, w = 1/(2 ln 2),
//             c = 1/2 + ln 2.
// Both are generational: a whole swarm is asked and evaluated (in parallel) at once, then every
// particle moves with the bests of the previous generation. Personal and neighbourhood bests
// follow the feasibility rules, so both handle constraints.
#include <algorithm>
#include <string>
#include <vector>

#include "core/optimizer.hpp"
#include "core/options.hpp"

namespace gaintune {

struct SwarmOptions {
  int population = 50;             // particles = evaluations per generation
  double omega = 0.7298;           // pso: constriction factor chi; spso2011: inertia w
  double eta1 = 2.05, eta2 = 2.05;  // pso: cognitive and social c1, c2; spso2011: c = eta1
  double max_vel = 0.5;            // pso: |v_d| <= max_vel (u_d - l_d)
  std::string topology = "ring";   // pso: ring | global; spso2011: random (adaptive)
  int neighbours = 4;              // ring: neighbours / 2 on each side; random: informants K

  /// The "pso" table, or the "spso2011" one for that name.
  static const OptionTable<SwarmOptions>& table(const std::string& name);
  static SwarmOptions pso_defaults() { return {}; }
  static SwarmOptions spso2011_defaults();
};

class ParticleSwarm final : public AskTellOptimizer {
 public:
  explicit ParticleSwarm(SwarmOptions options = {}, std::string name = "pso");
  std::string name() const override { return name_; }
  std::map<std::string, std::string> options() const override { return SwarmOptions::table(name_).to_strings(opt_); }
  void initialize(const Bounds& bounds, std::size_t budget_evals, Rng& rng) override;
  Eigen::MatrixXd ask() override;
  void tell(const Eigen::MatrixXd& X, std::span<const double> f, std::span<const double> v) override;
  /// The particles' best values: tell() only asks whether a new value beats them.
  std::vector<double> caps() const override { return {Pf_.data(), Pf_.data() + Pf_.size()}; }
  bool supports_constraints() const override { return true; }
  bool supports_start() const override { return true; }
  std::size_t min_budget(std::size_t) const override { return static_cast<std::size_t>(opt_.population); }
  /// Positions, velocities, personal bests and the batch: about 5 population x n doubles; for
  /// spso2011 also the informant lists (at most population x min(population, K + 1) indices).
  /// Ring and global neighbourhoods are not stored (neighbourhood_bests computes them).
  double memory_estimate(const Problem& problem, std::size_t) const override {
    const double n = static_cast<double>(opt_.population);
    const double lists = spso_ ? 8.0 * n * std::min(n, static_cast<double>(opt_.neighbours) + 1.0) : 0.0;
    return 8.0 * 5.0 * n * static_cast<double>(problem.dimension()) + lists + 8.0 * n;
  }
  /// The informants of particle i (itself included), in the order they are scanned; for tests.
  std::vector<std::size_t> informants(std::size_t i) const;
  /// The best personal best among each particle's informants, as a scan of informants(i) from
  /// the particle itself would find it (the first strictly better one in list order): for
  /// ring and global neighbourhoods in O(population) by a sliding-window minimum, so a swarm of
  /// 10^5 particles needs neither 10^10 list entries nor 10^10 comparisons per generation.
  std::vector<long> neighbourhood_bests() const;

 private:
  bool better(long a, long b) const;  // personal best of a before that of b (feasibility rules)
  void draw_random_topology();
  void move_constriction(long i, long best);
  void move_spso2011(long i, long best);

  SwarmOptions opt_;
  std::string name_;
  bool spso_;
  Bounds bounds_;
  Eigen::VectorXd lb_, ub_, vmax_;
  Rng* rng_ = nullptr;
  Eigen::MatrixXd X_, V_, P_;  // positions, velocities, personal bests (columns = particles)
  Eigen::VectorXd Pf_, Pv_;    // personal best values and violations
  std::vector<std::vector<std::size_t>> informants_;  // spso2011 only
  long radius_ = 0;                                   // ring: neighbours on each side
  double best_f_ = 0.0, best_v_ = 0.0;  // the swarm's best so far (adaptive topology)
  bool have_best_ = false;
};

}  // namespace gaintune
