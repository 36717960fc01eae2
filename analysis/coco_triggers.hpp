#pragma once
// The triggers of COCO's observers (numbbo/coco-experiment, src/coco_observer.c), shared by the
// bbob and the bbob-biobj loggers (analysis/coco.cpp, analysis/coco_biobj.cpp): COCO's defaults,
// 20 log targets per decade down to 1e-8, linear targets every 1e5, 20 evaluation triggers per
// decade and D {1, 2, 5} 10^i. Written from the description of that code, not copied.
#include <cfloat>
#include <climits>
#include <cmath>
#include <cstddef>
#include <iterator>

namespace gaintune::analysis::coco_detail {

constexpr std::size_t kTargetsPerDecade = 20, kEvaluationTriggersPerDecade = 20;
constexpr double kLogPrecision = 1e-8, kLinPrecision = 1e5;
constexpr std::size_t kBase[] = {1, 2, 5};

inline double round_half_up(double v) { return std::floor(v + 0.5); }

/// The log targets: a new one is hit when ceil(20 log10(delta)) falls (COCO's log targets);
/// `value` is the target last hit (10^(e/20), 0, or -10^(e/20) below zero).
struct LogTargets {
  int exponent = INT_MAX;
  double value = DBL_MAX;
  bool trigger(double g) {
    const double n = static_cast<double>(kTargetsPerDecade);
    if (g >= 0) {
      const double v = g == 0 ? kLogPrecision / 10.0 : g < kLogPrecision ? kLogPrecision : g;
      const int e = static_cast<int>(std::ceil(std::log10(v) * n));
      if (e >= exponent) return false;
      exponent = e;
      value = g == 0 ? 0.0 : std::pow(10, static_cast<double>(e) / n);
      return true;
    }
    const double v = g > -kLogPrecision ? kLogPrecision : -g;
    const int e = static_cast<int>(std::floor(std::log10(v) * n));
    const int adjusted = 2 * static_cast<int>(std::ceil(std::log10(kLogPrecision / 10.0) * n)) - e - 1;
    if (adjusted >= exponent) return false;
    exponent = adjusted;
    value = -std::pow(10, static_cast<double>(e) / n);
    return true;
  }
};

/// The linear targets: multiples of 1e5 (COCO's coco_double_round_up_with_precision).
struct LinTargets {
  double value = DBL_MAX;
  bool trigger(double g) {
    const double up = std::ceil(g / kLinPrecision) * kLinPrecision;
    const double rounded = round_half_up(g / kLinPrecision) * kLinPrecision;
    double reached = up;
    if (!(std::fabs(rounded - up) < kLinPrecision) && std::fabs(g - rounded) < 1e-12) reached = rounded;
    if (reached < value) return value = reached, true;
    return false;
  }
};

/// The evaluation triggers: floor(10^(k/20)) and D {1, 2, 5} 10^i.
struct EvaluationTriggers {
  std::size_t value1 = 1, exponent1 = 0, value2, exponent2 = 0, base_index = 0, dimension;
  explicit EvaluationTriggers(std::size_t d) : value2(d * kBase[0]), dimension(d) {}
  static std::size_t at(std::size_t e) {
    return static_cast<std::size_t>(round_half_up(std::floor(std::pow(10, static_cast<double>(e) / static_cast<double>(kEvaluationTriggersPerDecade)))));
  }
  bool trigger(std::size_t n) {
    bool first = false, second = false;
    if (n >= value1) {
      while (at(exponent1) <= value1) ++exponent1;
      value1 = at(exponent1);
      first = true;
    }
    if (n >= value2) {
      if (base_index < std::size(kBase) - 1) ++base_index;
      else base_index = 0, ++exponent2;
      value2 = static_cast<std::size_t>(round_half_up(std::pow(10, static_cast<double>(exponent2)) * static_cast<double>(dimension) *
                                                      static_cast<double>(kBase[base_index])));
      second = true;
    }
    return first || second;
  }
};

}  // namespace gaintune::analysis::coco_detail
