#pragma once
// JSON has no inf or NaN: every result and report file writes a non-finite double as null
// (core/json_number.hpp, shared with the results module).
#include "core/json_number.hpp"

namespace gaintune::analysis {

using gaintune::json_number;

}  // namespace gaintune::analysis
