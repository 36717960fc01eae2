#pragma once
// COCO's bbob-biobj suite (docs/bbob.md, "bbob-biobj"): 55 bi-objective functions, each a pair
// of bbob functions from {f1, f2, f6, f8, f13, f14, f15, f17, f20, f21} on [-100, 100]^D, COCO's
// mapping of a bi-objective instance to two bbob instances (numbbo/coco-experiment,
// src/suite_biobj.c, src/suite_biobj_utilities.c), the ideal and nadir points, and COCO's
// reference hypervolume of the normalised objectives where it knows one.
#include <optional>
#include <utility>

#include "problems/benchmarks/bbob.hpp"

namespace gaintune::bbob {

/// The two bbob functions of bbob-biobj function f (1..55).
std::pair<int, int> biobj_functions(int f);
/// The two bbob instances of bbob-biobj instance `instance` (COCO's table for 1-15; beyond it,
/// 2 i + 1 and the first later instance whose pairs are all apart enough, as COCO searches).
std::pair<int, int> biobj_instances(int instance);
/// COCO's reference hypervolume of (function, dimension, instance), if it has one (instances 1-10).
std::optional<double> biobj_reference_hypervolume(int function, std::size_t dim, int instance);

class BiobjFunction final : public Problem {
 public:
  /// function in 1..55, dim in [2, kMaxDim], instance >= 1; InputError otherwise.
  BiobjFunction(int function, std::size_t dim, int instance);
  std::string name() const override;
  const Bounds& bounds() const override { return bounds_; }
  /// Both objectives. Declared: the nadir point as the reference objectives (COCO's
  /// normalisation maps it to (1, 1), the ideal to (0, 0)); the two single-objective optima
  /// (each objective's xopt) as the reference points.
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override;
  const std::vector<double>& ideal() const { return ideal_; }
  const std::vector<double>& nadir() const { return nadir_; }
  /// COCO's reference hypervolume of the normalised objectives (instances 1-10).
  const std::optional<double>& reference_hypervolume() const { return reference_hv_; }
  int function() const { return function_; }
  int instance() const { return instance_; }
  const BbobFunction& first() const { return f1_; }
  const BbobFunction& second() const { return f2_; }

 private:
  int function_, instance_;
  std::size_t dim_;
  BbobFunction f1_, f2_;
  Bounds bounds_;
  std::vector<double> ideal_, nadir_;
  std::optional<double> reference_hv_;
};

}  // namespace gaintune::bbob
