#include "problems/closed_loop/problem.hpp"


namespace gaintune::closed_loop {

void ClosedLoopProblem::set_variables(DecisionVector variables) {
  variables_ = std::move(variables);
  bounds_ = {variables_.lower(), variables_.upper()};
  Capabilities caps = capabilities();
  caps.variable_names = variables_.names();
  declare(std::move(caps));
}

void ClosedLoopProblem::set_reference_points(std::vector<NamedPoint> points) {
  Capabilities caps = capabilities();
  caps.reference_points = std::move(points);
  declare(std::move(caps));
}

}  // namespace gaintune::closed_loop
