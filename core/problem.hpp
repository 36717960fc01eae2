#pragma once
// The problem interface every optimizer sees (pagmo-style: a user problem needs little more
// than bounds and a fitness). `evaluate` must be thread-safe: batches are evaluated in
// parallel by index.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace gaintune {

/// Box bounds, lower[i] <= upper[i].
struct Bounds {
  std::vector<double> lower;
  std::vector<double> upper;
  std::size_t size() const { return lower.size(); }
};

class Problem {
 public:
  virtual ~Problem() = default;
  /// Stable identifier, e.g. "pvtol:controller=hob,trajectory=spiral_eight".
  virtual std::string name() const = 0;
  virtual const Bounds& bounds() const = 0;
  std::size_t dimension() const { return bounds().size(); }
  /// Names of the decision variables, in order.
  virtual std::vector<std::string> variable_names() const {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < dimension(); ++i) names.push_back("x" + std::to_string(i));
    return names;
  }
  /// Objective to minimise. Thread-safe; finite for every x inside the bounds.
  virtual double evaluate(std::span<const double> x) const = 0;
};

}  // namespace gaintune
