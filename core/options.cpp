#include "core/options.hpp"

#include <cmath>

namespace gaintune {

std::string OptionSpec::type_name() const {
  switch (type) {
    case OptionType::real: return "real";
    case OptionType::integer: return "integer";
    case OptionType::boolean: return "bool";
    case OptionType::choice: return "choice";
    case OptionType::text: return "text";
    case OptionType::path: return "path";
  }
  return "?";
}

std::string OptionSpec::allowed() const {
  auto num = [](double v) { return format_exact(v); };
  switch (type) {
    case OptionType::real:
    case OptionType::integer: return "[" + num(lower) + ", " + num(upper) + "]";
    case OptionType::boolean: return "true | false";
    case OptionType::choice: return join(choices, " | ");
    case OptionType::text: return "text";
    case OptionType::path: return "a file path";
  }
  return "";
}

}  // namespace gaintune
