#pragma once
// The firefly algorithm (`fa`, Yang 2008/2010 as fixed by docs/design/optimizers.md §1.4
// and decisions D1-D7, D12, D13, D15) and the paper's fractional-order firefly algorithm
// (`fofa`, eq. (5) applied once per generation to the net FA displacement, D8-D10, D14).
#include <array>
#include <string>
#include <vector>

#include "core/optimizer.hpp"
#include "core/options.hpp"

namespace gaintune {

struct FireflyOptions {
  int population = 50;                     // n: n evaluations per generation (D5)
  double beta0 = 1.0;                      // attractiveness at r = 0
  double beta_min = 0.0;                   // (beta0 - beta_min) exp(-gamma r^m) + beta_min (D1)
  double gamma = 1.0;                      // light absorption, on range-normalised distance (D2)
  double exponent = 2.0;                   // m in exp(-gamma r^m); 1 = the paper's printed eq. (2)
  double alpha = 0.25;                     // random step, times the box range per dimension (D3)
  std::string alpha_schedule = "yang";     // none | geometric | yang (D4, D13)
  double alpha_end = 0.005;                // yang: alpha *= (alpha_end / 0.9)^(1/G) per generation
  double alpha_theta = 0.97;               // geometric: alpha *= theta per generation
  std::string distance = "normalised";     // normalised | raw (D2)
  std::string order = "index";             // visit order of brighter fireflies (D12)
  std::string brightest = "random_walk";   // random_walk | stay (D7)
  // FOFA only (eq. 5, Grünwald-Letnikov memory of 4 past generations):
  double omega = 1.0;                      // fractional order; 1 = FA
  std::string memory = "none";             // none (FA) | positions | displacements | anchored (D9)
  std::string origin = "raw";              // positions variant's coordinate origin: raw | lower | centre | upper (D14)

  /// The FA table for "fa", the FA + FOFA table for names starting with "fofa".
  static const OptionTable<FireflyOptions>& table(const std::string& name);
  static FireflyOptions fa_defaults() { return {}; }
  /// Table 2 of the paper: n = 50, gamma = 0.9, beta0 = 1.8, alpha = 0.25, Omega = 0.7.
  static FireflyOptions fofa_defaults();
};

/// Grünwald-Letnikov coefficients of eq. (5): c1 = Omega, c2 = Omega(1-Omega)/2, ...
std::array<double, 4> gl_coefficients(double omega);

class Firefly final : public AskTellOptimizer {
 public:
  /// `storage` optionally permutes where each firefly's state is stored (identity i lives in
  /// slot storage[i]); results must not depend on it (a test proves memory follows identity).
  explicit Firefly(FireflyOptions options = {}, std::string name = "fa", std::vector<std::size_t> storage = {});
  std::string name() const override { return name_; }
  std::map<std::string, std::string> options() const override { return FireflyOptions::table(name_).to_strings(opt_); }
  void initialize(const Bounds& bounds, std::size_t budget_evals, Rng& rng) override;
  bool supports_start() const override { return true; }
  Eigen::MatrixXd ask() override;
  void tell(const Eigen::MatrixXd& X, std::span<const double> f, std::span<const double> v) override;
  bool supports_constraints() const override { return true; }
  /// Positions, values, the 4-generation memories of positions and displacements and the batch:
  /// about 12 population x n doubles.
  double memory_estimate(const Problem& problem, std::size_t) const override {
    return 8.0 * 12.0 * static_cast<double>(opt_.population) * static_cast<double>(problem.dimension());
  }
  /// alpha of move generation g (g = 1 is the first move).
  double alpha_at(std::size_t g) const;
  std::size_t generation() const { return generation_; }

 private:
  std::size_t slot(std::size_t identity) const { return storage_.empty() ? identity : storage_[identity]; }
  void visit_order(std::vector<std::size_t>& order) const;

  FireflyOptions opt_;
  std::string name_;
  std::vector<std::size_t> storage_;
  Bounds bounds_;
  Eigen::VectorXd lb_, ub_, range_, origin_;
  std::size_t n_ = 0, total_generations_ = 1, generation_ = 0;
  bool initialised_ = false;
  Rng* rng_ = nullptr;
  std::array<double, 4> c_{1, 0, 0, 0};
  Eigen::MatrixXd X_;                  // current positions, columns by slot
  Eigen::VectorXd F_;                  // their values, by slot
  Eigen::VectorXd V_viol_;             // their total violations, by slot (brightness: feasibility_better)
  bool brighter(std::size_t sa, std::size_t sb) const {
    const auto a = static_cast<long>(sa), b = static_cast<long>(sb);
    return feasibility_better(F_[a], V_viol_[a], F_[b], V_viol_[b]);
  }
  std::array<Eigen::MatrixXd, 4> H_;   // clipped positions x(t), x(t-1), x(t-2), x(t-3), by slot
  std::array<Eigen::MatrixXd, 4> V_;   // displacements v(t) .. v(t-3), by slot
};

}  // namespace gaintune
