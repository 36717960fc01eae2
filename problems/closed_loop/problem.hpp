#pragma once
// The problem adapter of the closed-loop layer: a closed-loop problem is a plant, a controller
// whose parameters form the decision vector, a scenario on a fixed time grid and a cost. This
// base class gives every such problem the Problem interface from one DecisionVector (names,
// box), the report capability (PointReporter) and the named reference points; the problem
// implements the simulation (evaluate_point, for what it declares) and report().
#include <string>
#include <vector>

#include "../../core/problem.hpp"
#include "parameters.hpp"

namespace gaintune::closed_loop {

class ClosedLoopProblem : public Problem, public PointReporter {
 public:
  const Bounds& bounds() const override { return bounds_; }
  const PointReporter* reporter() const override { return this; }
  const DecisionVector& variables() const { return variables_; }

  /// The point a user gets without choosing one (e.g. the paper's gains); reference_points()
  /// lists it first.
  virtual std::vector<double> default_point() const = 0;

 protected:
  /// Sets the decision vector: the box and the variable names (Capabilities::variable_names).
  void set_variables(DecisionVector variables);
  /// Declares the named reference points (Capabilities::reference_points), after set_variables.
  void set_reference_points(std::vector<NamedPoint> points);

 private:
  DecisionVector variables_;
  Bounds bounds_;
};

}  // namespace gaintune::closed_loop
