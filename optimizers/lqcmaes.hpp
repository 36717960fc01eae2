#pragma once
// lq-CMA-ES (docs/optimizers.md, "lq-CMA-ES"): CMA-ES with a global linear-quadratic surrogate
// (Hansen, "A global surrogate assisted CMA-ES", GECCO 2019). A model fitted by rank-weighted
// least squares to the most recent true evaluations — linear, then with the squares, then full
// quadratic as data accrue — ranks each population; the population is evaluated in the model's
// order, a growing number at a time (1, 2, 3, 5, 8, ... after the first), until Kendall's tau
// between the model and the true values of the most recent points reaches a threshold (0.85);
// CMA-ES is told the true values if every candidate was evaluated, otherwise the model's values
// shifted onto the best true one; the model's minimiser is injected into the next population.
// IPOP and BIPOP restarts as cmaes'. Written from the paper and a reading of pycma's
// cma/fitness_models.py, not copied.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "optimizers/cmaes.hpp"

namespace gaintune {

struct LqCmaesOptions : CmaesOptions {
  double tau = 0.85;               // Kendall tau between model and truth that ends a generation's true evaluations
  double min_evals_percent = 2.0;  // at least 1 + this percentage of the population is evaluated
  double max_weight = 20.0;        // regression weight of the best point (the worst used: 1)
  double truncation = 0.75;        // the model is fitted to this best fraction of its data
  double max_relative_size = 2.0;  // data kept: this many times the full model's coefficients (or the population)
  double min_relative_size = 1.1;  // a model type is used once its data exceed this many times its coefficients
  bool inject = true;              // inject the model's minimiser into the next population
  static const OptionTable<LqCmaesOptions>& table(const std::string& name);
};

/// The surrogate: rank-weighted least squares of the features 1, x, x^2, x_i x_j on the data
/// kept, newest first. Exposed for tests.
class LqModel {
 public:
  explicit LqModel(const LqCmaesOptions& options) : opt_(options) {}
  void reset();
  /// Adds a true evaluation (in front); drops the oldest data beyond the model's size.
  void add(const Eigen::VectorXd& x, double f);
  /// Sorts the newest `count` data by f (they become the order the next pruning respects).
  void sort_newest(std::size_t count);
  double eval(const Eigen::VectorXd& x);
  /// Kendall's tau-b between the true and the model values of the newest `count` data (0 with
  /// fewer than 3).
  double kendall(std::size_t count);
  /// The model's minimiser (its stationary point; pseudo-inverse of the Hessian); empty for a
  /// linear model.
  std::vector<double> minimiser();
  std::size_t size() const { return f_.size(); }
  /// Coefficients of the current model type: 1, x (n), then x^2 (n) and x_i x_j (i < j).
  std::size_t coefficients();
  void set_max_absolute_size(std::size_t n) { max_absolute_ = n; }
  std::size_t max_absolute_size() const { return max_absolute_; }

 private:
  std::size_t df(int type) const;  // 0 linear, 1 + squares, 2 full
  Eigen::VectorXd features(const Eigen::VectorXd& x) const;
  void fit();

  LqCmaesOptions opt_;
  std::vector<Eigen::VectorXd> x_;
  std::vector<double> f_;
  int type_ = 0;
  std::size_t n_ = 0, max_absolute_ = 0;
  bool fitted_ = false;
  Eigen::VectorXd beta_;
};

class LqCmaes final : public Optimizer {
 public:
  explicit LqCmaes(LqCmaesOptions options = {}, std::string name = "lqcmaes");
  std::string name() const override { return name_; }
  std::map<std::string, std::string> options() const override { return LqCmaesOptions::table(name_).to_strings(opt_); }
  void run(EvaluationContext& ctx, Rng& rng) override;
  bool supports_start() const override { return true; }
  double memory_estimate(const Problem& problem, std::size_t budget) const override;

 private:
  LqCmaesOptions opt_;
  std::string name_;
};

}  // namespace gaintune
