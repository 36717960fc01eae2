#pragma once
// The time-series log of a closed-loop run and the residual vectors for least-squares refinement.
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "../../core/point_report.hpp"

namespace gaintune::closed_loop {

/// Records every `every`-th sample k = 0, every, 2 every, ... and the last one (k = last) into
/// a TimeSeries with named channels. Logging allocates (the series); the cost path never logs.
struct SeriesRecorder {
  SeriesRecorder(std::vector<std::string> channels, std::size_t every, std::size_t last)
      : series(std::move(channels)), every(every == 0 ? 1 : every), last(last) {
    series.reserve(last / this->every + 2);
  }
  bool wants(std::size_t k) const { return k % every == 0 || k == last; }
  TimeSeries series;
  std::size_t every, last;
};

/// A run that diverged or was not simulated fills the rest of its residual vector (from
/// `filled` on) with equal entries whose squares add up to its cost, so 1/2 |r|^2 keeps the
/// penalty ordering of the cost tiers.
inline void fill_penalty_residuals(std::span<double> r, std::size_t filled, double cost) {
  if (filled >= r.size()) return;
  const double fill = std::sqrt(cost / static_cast<double>(r.size() - filled));
  for (std::size_t i = filled; i < r.size(); ++i) r[i] = fill;
}

}  // namespace gaintune::closed_loop
