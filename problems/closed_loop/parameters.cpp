#include "problems/closed_loop/parameters.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "core/parse.hpp"

namespace gaintune::closed_loop {

DecisionVector::DecisionVector(std::vector<std::string> names, std::vector<double> lower, std::vector<double> upper)
    : names_(std::move(names)), lower_(std::move(lower)), upper_(std::move(upper)) {
  for (const auto& n : names_)
    if (std::count(names_.begin(), names_.end(), n) > 1) throw InputError("variables: " + quote_text(n) + " listed twice");
}

std::size_t DecisionVector::index(const std::string& name, const std::string& what) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return i;
  throw InputError(what + ": unknown variable " + quote_text(name) + " (allowed: " + join(names_) + ")");
}

void DecisionVector::check_size(std::span<const double> x, const std::string& what) const {
  if (x.size() != names_.size())
    throw InputError(what + ": " + std::to_string(x.size()) + " values given, " + std::to_string(names_.size()) +
                     " expected (" + join(names_) + ")");
}

}  // namespace gaintune::closed_loop
