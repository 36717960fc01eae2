#pragma once
// Options from TOML: a table of scalars becomes `key=value` pairs for an OptionTable, nested
// tables become dotted keys ([ceres] max_iterations = 50 -> "ceres.max_iterations=50").
#include <string>
#include <string_view>
#include <vector>

#include "core/parse.hpp"

namespace gaintune {

/// Parses TOML text; InputError "WHERE:LINE:COL: message" on a syntax error or on a value that
/// is not a scalar (arrays are not options).
std::vector<KeyValue> options_from_toml(std::string_view text, const std::string& where);

}  // namespace gaintune
