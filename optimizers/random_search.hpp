#pragma once
// Uniform random search in the box: the floor every method must beat.
#include <limits>

#include "core/optimizer.hpp"
#include "core/options.hpp"

namespace gaintune {

struct RandomSearchOptions {
  int batch = 50;  // points per ask(); evaluated in parallel
  static const OptionTable<RandomSearchOptions>& table(const std::string& name);
};

class RandomSearch final : public AskTellOptimizer {
 public:
  explicit RandomSearch(RandomSearchOptions options = {}, std::string name = "random");
  std::string name() const override { return name_; }
  std::map<std::string, std::string> options() const override { return RandomSearchOptions::table(name_).to_strings(opt_); }
  void initialize(const Bounds& bounds, std::size_t budget_evals, Rng& rng) override;
  Eigen::MatrixXd ask() override;
  void tell(const Eigen::MatrixXd&, std::span<const double>, std::span<const double>) override {}
  /// Only the best so far counts (the evaluation context keeps it): every point may be capped there.
  std::vector<double> caps() const override {
    return std::vector<double>(opt_.batch, -std::numeric_limits<double>::infinity());
  }
  bool supports_constraints() const override { return true; }  // the context keeps the best by the feasibility rules
  bool supports_start() const override { return true; }
  /// One batch and its copy in the run loop.
  double memory_estimate(const Problem& problem, std::size_t) const override {
    return 8.0 * 2.0 * static_cast<double>(opt_.batch) * static_cast<double>(problem.dimension());
  }

 private:
  RandomSearchOptions opt_;
  std::string name_;
  Bounds bounds_;
  Rng* rng_ = nullptr;
  bool first_ = true;  // the next ask() is the run's first (a warm start goes into it)
};

}  // namespace gaintune
