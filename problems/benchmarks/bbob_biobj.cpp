// COCO's bbob-biobj suite: the pairs of bbob functions, the instance mapping and the reference
// hypervolumes (numbbo/coco-experiment, src/suite_biobj_utilities.c; docs/bbob.md).
#include "problems/benchmarks/bbob_biobj.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>

#include "core/error.hpp"

namespace gaintune::bbob {
namespace {

constexpr std::array<int, 10> kSelected = {1, 2, 6, 8, 13, 14, 15, 17, 20, 21};
// COCO's suite_biobj_instances: bi-objective instance -> its two bbob instances.
constexpr std::array<std::array<int, 3>, 15> kInstances = {{{1, 2, 4},    {2, 3, 5},    {3, 7, 8},    {4, 9, 10},   {5, 11, 12},
                                                            {6, 13, 14},  {7, 15, 16},  {8, 17, 18},  {9, 19, 21},  {10, 21, 22},
                                                            {11, 23, 24}, {12, 25, 26}, {13, 27, 28}, {14, 29, 30}, {15, 31, 34}}};
constexpr std::array<std::size_t, 6> kSuiteDims = {2, 3, 5, 10, 20, 40};

struct BestHv {
  int f, i, d;
  double value;
};
constexpr BestHv kBestHv[] = {
#include "problems/benchmarks/data/bbob_biobj_best_hv.inc"
};

double norm(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += std::pow(a[i] - b[i], 2);
  return std::sqrt(s);
}

/// COCO's suite_biobj_check_inst_consistency: the ideal and nadir points at least 0.1 apart and
/// the two optima at least 1e-4 apart.
bool apart_enough(std::size_t dim, int f1, int i1, int f2, int i2) {
  const BbobFunction p1(f1, dim, i1), p2(f2, dim, i2);
  const auto& x1 = *p1.known_minimizer();
  const auto& x2 = *p2.known_minimizer();
  const std::vector<double> ideal{p1.best_value(), p2.best_value()}, nadir{p1.evaluate_unbounded(x2), p2.evaluate_unbounded(x1)};
  return norm(ideal, nadir) >= 1e-1 && norm(x1, x2) >= 1e-4;
}

/// COCO's suite_biobj_get_new_instance: the first instance after `instance1` whose every pair of
/// bbob functions (and the selected functions with themselves) is apart enough in every dimension
/// of the suite.
int new_second_instance(int instance, int instance1) {
  for (int tries = 1; tries <= 1000; ++tries) {
    const int instance2 = instance1 + tries;
    bool ok = true;
    for (int f1 = 1; f1 < 24 && ok; ++f1)
      for (int f2 = f1 + 1; f2 <= 24 && ok; ++f2)
        for (std::size_t d : kSuiteDims)
          if (!(ok = apart_enough(d, f1, instance1, f2, instance2))) break;
    for (int f : kSelected)
      for (std::size_t d : kSuiteDims)
        if (ok && !(ok = apart_enough(d, f, instance1, f, instance2))) break;
    if (ok) return instance2;
  }
  throw InputError("problem bbob-biobj: instance=" + std::to_string(instance) + ": no suitable second bbob instance in 1000 tries");
}

}  // namespace

std::pair<int, int> biobj_functions(int f) {
  const int idx = f - 1;
  const int f1 = 10 - static_cast<int>(std::floor(std::floor(-0.5 + std::sqrt(0.25 + 2.0 * static_cast<double>(55 - idx - 1))) + 0.5)) - 1;
  const int f2 = idx - (f1 * 10) + (f1 * (f1 + 1)) / 2;
  return {kSelected[static_cast<std::size_t>(f1)], kSelected[static_cast<std::size_t>(f2)]};
}

std::pair<int, int> biobj_instances(int instance) {
  for (const auto& row : kInstances)
    if (row[0] == instance) return {row[1], row[2]};
  static std::mutex m;
  static std::map<int, int> found;
  const std::lock_guard lock(m);
  const int instance1 = 2 * instance + 1;
  auto it = found.find(instance);
  if (it == found.end()) it = found.emplace(instance, new_second_instance(instance, instance1)).first;
  return {instance1, it->second};
}

std::optional<double> biobj_reference_hypervolume(int function, std::size_t dim, int instance) {
  for (const BestHv& b : kBestHv)
    if (b.f == function && b.i == instance && static_cast<std::size_t>(b.d) == dim) return b.value;
  return std::nullopt;
}

namespace {
BbobFunction member(int function, std::size_t dim, int instance, bool first) {
  if (function < 1 || function > 55)
    throw InputError("problem bbob-biobj: f=" + std::to_string(function) + " not allowed (allowed: 1..55)");
  if (dim < 2 || dim > kMaxDim)
    throw InputError("problem bbob-biobj: dim=" + std::to_string(dim) + " not allowed (allowed: 2.." + std::to_string(kMaxDim) + ")");
  if (instance < 1) throw InputError("problem bbob-biobj: instance=" + std::to_string(instance) + " not allowed (allowed: >= 1)");
  const auto [fa, fb] = biobj_functions(function);
  const auto [ia, ib] = biobj_instances(instance);
  return first ? BbobFunction(fa, dim, ia) : BbobFunction(fb, dim, ib);
}
}  // namespace

BiobjFunction::BiobjFunction(int function, std::size_t dim, int instance)
    : function_(function), instance_(instance), dim_(dim), f1_(member(function, dim, instance, true)), f2_(member(function, dim, instance, false)) {
  bounds_.lower.assign(dim, -100.0);  // COCO's region of interest of bbob-biobj
  bounds_.upper.assign(dim, 100.0);
  ideal_ = {f1_.best_value(), f2_.best_value()};
  nadir_ = {f1_.evaluate_unbounded(*f2_.known_minimizer()), f2_.evaluate_unbounded(*f1_.known_minimizer())};
  reference_hv_ = biobj_reference_hypervolume(function, dim, instance);
  Capabilities caps;
  caps.objectives = 2;
  caps.objective_names = {"f1", "f2"};
  caps.ideal_objectives = ideal_;
  if (reference_hv_) caps.known_optimum = -*reference_hv_;  // f - f* = COCO's HV_ref - HV
  caps.reference_objectives = nadir_;
  caps.reference_points = {{"xopt1", "the first objective's optimum (its f_opt, the ideal point's f1)", *f1_.known_minimizer()},
                           {"xopt2", "the second objective's optimum", *f2_.known_minimizer()}};
  declare(std::move(caps));
}

std::string BiobjFunction::name() const {
  return "bbob-biobj:f=" + std::to_string(function_) + ",dim=" + std::to_string(dim_) + ",instance=" + std::to_string(instance_);
}


void BiobjFunction::evaluate_point(std::span<const double> x, const PointRequest& request) const {
  if (!request.r.empty()) throw std::logic_error("problem '" + name() + "' offers no residuals");
  if (!request.f.empty()) {
    request.f[0] = f1_.evaluate_unbounded(x);
    request.f[1] = f2_.evaluate_unbounded(x);
  }
}

}  // namespace gaintune::bbob
