#pragma once
// JSON has no inf or NaN: every result and report file writes a non-finite double as null.
#include <cmath>
#include <nlohmann/json.hpp>

namespace gaintune {

inline nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace gaintune
