#pragma once
// The budget of one run, counted in objective evaluations (COCO's convention), plus optional
// target value and wall-clock limit. A wall-clock limit makes the result depend on the
// machine's speed; use it for safety, not in comparisons.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "error.hpp"

namespace gaintune {

/// The largest evaluation budget any command or binding accepts (the CLI's --budget bound).
inline constexpr std::uint64_t kMaxBudget = 1000000000000ull;

struct Budget {
  std::size_t max_evals = 1000;       // every evaluation counts, penalised ones included
  std::optional<double> target;       // stop once best f <= target
  std::optional<double> max_seconds;  // stop after this much wall-clock time

  void validate() const {
    if (max_evals == 0) throw InputError("budget: max_evals must be >= 1");
    if (target && !std::isfinite(*target)) throw InputError("budget: target must be finite");
    if (max_seconds && !(*max_seconds > 0.0)) throw InputError("budget: max_seconds must be > 0");
  }
};

}  // namespace gaintune
