// A plugin that misbehaves on request, for the boundary's tests (docs/extending.md, "What
// gaintune does with a misbehaving plugin"). Its problem `misbehave:mode=M,after=N` is a
// sphere on [-1, 1]^3 whose evaluations after the first N do what `mode` says; its optimizer
// `misbehave_opt:mode=M` throws from its run. Built once per definition:
//   (none)            the problem and the optimizer above;
//   BAD_NAME_COMMA    registers the problem "a,b";  BAD_NAME_PYTHON  registers "python";
//   BAD_NAME_DOTS     registers "..";               BAD_TWICE        registers "twin" twice.
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/error.hpp"
#include "core/optimizer.hpp"
#include "core/plugin.hpp"
#include "core/registry.hpp"

namespace {

using gaintune::KeyValue;

std::string param(const std::vector<KeyValue>& kvs, const std::string& key, const std::string& fallback) {
  for (const auto& kv : kvs)
    if (kv.key == key) return kv.value;
  return fallback;
}

class Misbehave final : public gaintune::Problem {
 public:
  Misbehave(std::string mode, long after) : mode_(std::move(mode)), after_(after) {
    bounds_ = {{-1, -1, -1}, {1, 1, 1}};
  }
  std::string name() const override { return "misbehave"; }
  const gaintune::Bounds& bounds() const override { return bounds_; }
  void evaluate_point(std::span<const double> x, const gaintune::PointRequest& request) const override { request.f[0] = value(x); }
  double value(std::span<const double> x) const {
    double f = 0.0;
    for (double v : x) f += v * v;
    if (count_.fetch_add(1) < after_) return f;
    if (mode_ == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (mode_ == "inf") return std::numeric_limits<double>::infinity();
    if (mode_ == "throw_int") throw 42;
    if (mode_ == "throw_runtime") throw std::runtime_error("the simulation\nfailed");
    return f;
  }

 private:
  std::string mode_;
  long after_;
  mutable std::atomic<long> count_{0};
  gaintune::Bounds bounds_;
};

class MisbehaveOptimizer final : public gaintune::Optimizer {
 public:
  explicit MisbehaveOptimizer(std::string mode) : mode_(std::move(mode)) {}
  std::string name() const override { return "misbehave_opt"; }
  void run(gaintune::EvaluationContext&, gaintune::Rng&) override {
    if (mode_ == "throw_int") throw 7;
    throw std::runtime_error("the optimizer failed");
  }

 private:
  std::string mode_;
};

gaintune::ProblemEntry problem_entry(const std::string& name) {
  gaintune::ProblemEntry e;
  e.name = name;
  e.summary = "a sphere that misbehaves on request";
  e.params = {{"mode", gaintune::OptionType::choice, "ok", 0, 0,
               {"ok", "nan", "inf", "throw_int", "throw_runtime", "factory_null", "factory_throw", "factory_int"}, "what goes wrong"},
              {"after", gaintune::OptionType::integer, "0", 0, 1e9, {}, "evaluations that behave first"}};
  e.make = [](const std::vector<KeyValue>& kvs) -> std::unique_ptr<gaintune::Problem> {
    const std::string mode = param(kvs, "mode", "ok");
    if (mode == "factory_null") return nullptr;
    if (mode == "factory_throw") throw std::runtime_error("cannot build the model");
    if (mode == "factory_int") throw 3;
    return std::make_unique<Misbehave>(mode, std::stol(param(kvs, "after", "0")));
  };
  return e;
}

void register_problems(void* registry) {
  auto* r = static_cast<gaintune::ProblemRegistry*>(registry);
#if defined(BAD_NAME_COMMA)
  r->add(problem_entry("a,b"));
#elif defined(BAD_NAME_PYTHON)
  r->add(problem_entry("python"));
#elif defined(BAD_NAME_DOTS)
  r->add(problem_entry(".."));
#elif defined(BAD_TWICE)
  r->add(problem_entry("twin"));
  r->add(problem_entry("twin"));
#else
  r->add(problem_entry("misbehave"));
#endif
}

void register_optimizers(void* registry) {
  gaintune::OptimizerEntry e;
  e.name = "misbehave_opt";
  e.summary = "an optimizer that throws";
  e.options = {{"mode", gaintune::OptionType::choice, "throw_runtime", 0, 0, {"throw_runtime", "throw_int", "null"}, "what goes wrong"}};
  e.make = [](const std::vector<KeyValue>& kvs) -> std::unique_ptr<gaintune::Optimizer> {
    const std::string mode = param(kvs, "mode", "throw_runtime");
    if (mode == "null") return nullptr;
    return std::make_unique<MisbehaveOptimizer>(mode);
  };
  static_cast<gaintune::OptimizerRegistry*>(registry)->add(std::move(e));
}

}  // namespace

extern "C" const gaintune_plugin_v1* gaintune_plugin_entry(void) {
  static const gaintune_plugin_v1 info{GAINTUNE_PLUGIN_ABI_VERSION, "misbehave", "misbehaves on request (tests)",
                                       &register_optimizers, &register_problems};
  return &info;
}
