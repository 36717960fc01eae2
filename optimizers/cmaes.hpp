#pragma once
// CMA-ES, (mu/mu_w, lambda) with cumulative step-size adaptation and rank-one + rank-mu
// covariance updates, following Hansen's tutorial (arXiv:1604.00772, Table 1 defaults), with
// optional IPOP restarts (Auger & Hansen 2005) or BIPOP restarts (Hansen 2009, "Benchmarking a
// BI-population CMA-ES on the BBOB-2009 function testbed": after the first run and a first large
// restart, each restart takes the regime that has used fewer evaluations so far — a large population, doubled at each
// such restart, with sigma0; or a small one, floor(lambda0 (lambda_large / (2 lambda0))^(U^2))
// with sigma0 10^(-2 U'), U and U' uniform in [0, 1]). No CMA-ES library is packaged for Debian, so
// this one is ours, written on Eigen.
//
// Works in the range-normalised box [0, 1]^n by default (sigma0 = 0.3). Bounds: the evaluated
// point is the sample clipped to the box (never outside); the ranking adds a quadratic penalty
// bound_penalty * |x - clip(x)|^2 * (1 + |f|) (working units), and the update uses the
// unclipped samples.
//
// Weights: `active` (the default, the tutorial's Table 1 and pycma's default) gives the
// lambda - mu worst samples negative weights in the covariance update (active CMA, Jastrebski &
// Arnold 2006); `positive` uses the mu best only (the original rank-mu update).
// Termination (tutorial, Annex B.3; every criterion restarts IPOP): tol_x (relative to sigma0),
// tol_x_up, tol_fun, equal_fun_values, stagnation, no_effect_axis, no_effect_coord, condition.
#include <optional>
#include <string>
#include <vector>

#include "core/optimizer.hpp"
#include "core/options.hpp"

namespace gaintune {

struct CmaesOptions {
  int lambda = 0;              // population; 0 = 4 + floor(3 ln n)
  double sigma0 = 0.3;         // initial step size in working units
  bool normalize = true;       // work in [0, 1]^n (true) or raw coordinates
  double x0_inner = 1.0;       // initial mean uniform in this central fraction of the box (0 = centre)
  std::string weights = "active";  // active | positive
  double tol_x = 1e-12;        // stop when sigma * max(|pc|, sqrt(diag C)) < tol_x * sigma0
  double tol_x_up = 1e4;       // stop when sigma * max(D) grew by more than this (sigma0 far too small)
  double tol_fun = 1e-12;      // stop when best values of recent generations and the population span < tol_fun
  double max_condition = 1e14; // stop when cond(C) exceeds this
  bool ipop = false;           // restart with a larger population instead of stopping (= restarts=ipop)
  std::string restarts = "none";  // none | ipop | bipop
  int max_restarts = 9;
  double ipop_factor = 2.0;    // lambda multiplier per restart
  double bound_penalty = 1.0;
  static const OptionTable<CmaesOptions>& table(const std::string& name);
};

/// CMA-ES's option table for any options struct T that derives from CmaesOptions (lqcmaes adds
/// its surrogate's options to the same table).
template <class T>
OptionTable<T> cmaes_option_table(const std::string& owner) {
  using O = CmaesOptions;
  // CmaesOptions' members as members of T (a base's member pointer converts to the derived's).
  auto d = [](double O::*p) { return static_cast<double T::*>(p); };
  auto i = [](int O::*p) { return static_cast<int T::*>(p); };
  auto b = [](bool O::*p) { return static_cast<bool T::*>(p); };
  auto c = [](std::string O::*p) { return static_cast<std::string T::*>(p); };
  return OptionTable<T>(owner)
      .integer("lambda", i(&O::lambda), 0, 1000000, "population; 0 = 4 + floor(3 ln n)")
      .real("sigma0", d(&O::sigma0), 1e-12, 1e12, "initial step size (working units)")
      .boolean("normalize", b(&O::normalize), "work in the range-normalised box [0, 1]^n")
      .real("x0_inner", d(&O::x0_inner), 0.0, 1.0, "initial mean uniform in this central fraction of the box")
      .choice("weights", c(&O::weights), {"active", "positive"}, "active = negative weights for the worst (tutorial Table 1); positive = mu best only")
      .real("tol_x", d(&O::tol_x), 0.0, 1.0, "step-size tolerance, relative to sigma0")
      .real("tol_x_up", d(&O::tol_x_up), 1.0, 1e300, "stop when sigma max(D) grows by this factor")
      .real("tol_fun", d(&O::tol_fun), 0.0, 1e12, "function-value tolerance")
      .real("max_condition", d(&O::max_condition), 1.0, 1e300, "condition-number limit of C")
      .boolean("ipop", b(&O::ipop), "IPOP: restart with a larger population on stagnation (restarts=ipop)")
      .choice("restarts", c(&O::restarts), {"none", "ipop", "bipop"},
              "none; ipop: a larger population each time; bipop: Hansen's BI-population regimes under one budget")
      .integer("max_restarts", i(&O::max_restarts), 0, 1000, "restarts at most (IPOP or BIPOP)")
      .real("ipop_factor", d(&O::ipop_factor), 1.0, 100.0, "population multiplier per restart")
      .real("bound_penalty", d(&O::bound_penalty), 0.0, 1e12, "ranking penalty on the distance to the box");
}

class Cmaes final : public AskTellOptimizer {
 public:
  explicit Cmaes(CmaesOptions options = {}, std::string name = "cmaes");
  std::string name() const override { return name_; }
  std::map<std::string, std::string> options() const override { return CmaesOptions::table(name_).to_strings(opt_); }
  void initialize(const Bounds& bounds, std::size_t budget_evals, Rng& rng) override;
  Eigen::MatrixXd ask() override;
  void tell(const Eigen::MatrixXd& X, std::span<const double> f, std::span<const double> v) override;
  bool supports_constraints() const override { return true; }
  bool supports_start() const override { return true; }
  bool converged() const override { return stopped_; }
  std::string convergence_detail() const override { return last_stop_.empty() ? "" : "cmaes " + last_stop_; }
  void run(EvaluationContext& ctx, Rng& rng) override;
  double memory_estimate(const Problem& problem, std::size_t budget) const override;

  /// Puts x (problem coordinates) into the next ask() as column 0, its step shortened to the
  /// expected sample length when longer (lqcmaes injects its model's minimiser).
  void inject(const Eigen::VectorXd& x);
  int lambda() const { return lambda_; }
  double sigma() const { return sigma_; }
  /// Generations since the current (re)start: the g of h_sigma's bias correction.
  long generations_since_restart() const { return generation_; }

 private:
  void begin_run(int lambda, double sigma);  // (re)start with population lambda and step size sigma
  void restart();                         // the next run of the restart regime, or stop
  void update_eigen();
  /// The first termination criterion that holds after a generation ("" if none).
  std::string termination(const std::vector<double>& sorted_fit) const;
  Eigen::VectorXd to_raw(const Eigen::VectorXd& u) const;
  Eigen::VectorXd to_working(const Eigen::VectorXd& x) const;

  CmaesOptions opt_;
  std::string name_;
  std::optional<Eigen::VectorXd> injected_;  // the next ask()'s column 0 (working units)
  Rng* rng_ = nullptr;
  Eigen::VectorXd lb_, ub_, range_, wlo_, whi_;  // raw bounds; working-box bounds
  int n_ = 0, lambda_ = 0, mu_ = 0;
  Eigen::VectorXd w_;  // lambda weights: mu positive (sum 1), then zero or negative
  double mueff_ = 0, cs_ = 0, ds_ = 0, cc_ = 0, c1_ = 0, cmu_ = 0, chin_ = 0;
  Eigen::VectorXd m_, ps_, pc_, D_;
  Eigen::MatrixXd C_, B_, invsqrtC_, arx_;
  Eigen::VectorXd dist2_;
  double sigma_ = 0;
  long counteval_ = 0, eigeneval_ = 0, budget_ = 0;
  long generation_ = 0;  // generations since the current (re)start: h_sigma's bias correction
  std::vector<double> best_history_, median_history_;
  std::vector<int> lambda_history_;
  int restarts_ = 0;
  // BIPOP: the default population, the large regime's population and restarts, the evaluations
  // each regime has used, where the current run started and whether it is a small one.
  int lambda0_ = 0, lambda_large_ = 0, large_runs_ = 0;
  long evals_large_ = 0, evals_small_ = 0, run_start_ = 0;
  bool small_run_ = false;
  double sigma_start_ = 0.0;
  bool stopped_ = false;
  std::string last_stop_;
};

}  // namespace gaintune
