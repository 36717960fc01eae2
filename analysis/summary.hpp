#pragma once
// Descriptive statistics across runs (seeds): the building blocks of convergence tables.
#include <span>

namespace gaintune::analysis {

/// Quantile with linear interpolation between order statistics (Hyndman & Fan type 7, the
/// default of R and numpy). Throws std::invalid_argument for empty input or q outside [0, 1].
double quantile(std::span<const double> values, double q);
double median(std::span<const double> values);
double mean(std::span<const double> values);
/// Sample standard deviation (n - 1); 0 for a single value.
double stddev(std::span<const double> values);

struct Summary {
  std::size_t n;
  double min, q1, median, q3, max, mean, stddev;
};
Summary summarize(std::span<const double> values);

}  // namespace gaintune::analysis
