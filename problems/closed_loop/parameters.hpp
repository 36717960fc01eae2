#pragma once
// One description of a closed-loop problem's parameters — name, default, bounds, help — from
// which the problem spec (OptionTable), the decision vector's names and box, `gaintune list
// --problem`, `simulate --point` and the docs' tables are all produced.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "../../core/options.hpp"

namespace gaintune::closed_loop {

struct Parameter {
  std::string_view name;
  double default_value;
  double lower;  // tuning box (tunable) or validity range (fixed constants)
  double upper;
  bool tunable;
  std::string_view help;
};


/// Adds every parameter of `params` to `table` as a real option with its validity range;
/// `ref(t, name)` returns the field the parameter sets.
template <class T, class Ref>
void add_parameters(OptionTable<T>& table, std::span<const Parameter> params, Ref ref) {
  for (const auto& p : params) {
    const std::string name(p.name);
    table.real(name, [ref, name](T& t) -> double& { return ref(t, name); }, p.lower, p.upper, std::string(p.help));
  }
}

/// The decision vector of a closed-loop problem: named variables with their box.
class DecisionVector {
 public:
  DecisionVector() = default;
  DecisionVector(std::vector<std::string> names, std::vector<double> lower, std::vector<double> upper);
  const std::vector<std::string>& names() const { return names_; }
  std::size_t size() const { return names_.size(); }
  const std::vector<double>& lower() const { return lower_; }
  const std::vector<double>& upper() const { return upper_; }
  /// Index of `name`, or InputError naming the variables.
  std::size_t index(const std::string& name, const std::string& what) const;
  /// InputError unless x.size() == size() (naming the variables).
  void check_size(std::span<const double> x, const std::string& what) const;

 private:
  std::vector<std::string> names_;
  std::vector<double> lower_, upper_;
};

}  // namespace gaintune::closed_loop
