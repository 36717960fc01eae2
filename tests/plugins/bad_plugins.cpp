// Deliberately broken plugins for the loader's negative tests; one is compiled per definition:
// BAD_MISSING_SYMBOL (no entry point), BAD_VERSION (ABI 99), BAD_DUPLICATE (registers "fa"),
// BAD_PROBLEM_DUPLICATE (registers a problem "pvtol" next to a new optimizer: nothing is added).
#include "core/plugin.hpp"
#include "core/registry.hpp"

#if defined(BAD_MISSING_SYMBOL)
extern "C" int not_the_entry_point(void) { return 0; }
#elif defined(BAD_VERSION)
extern "C" const gaintune_plugin_v1* gaintune_plugin_entry(void) {
  static const gaintune_plugin_v1 info{99u, "future", "built against a newer gaintune", nullptr, nullptr};
  return &info;
}
#elif defined(BAD_DUPLICATE)
namespace {
class Dummy final : public gaintune::Optimizer {
 public:
  std::string name() const override { return "fa"; }
  void run(gaintune::EvaluationContext&, gaintune::Rng&) override {}
};
void register_dup(void* registry) {
  gaintune::OptimizerEntry e;
  e.name = "fa";
  e.summary = "a second 'fa'";
  e.make = [](const std::vector<gaintune::KeyValue>&) -> std::unique_ptr<gaintune::Optimizer> { return std::make_unique<Dummy>(); };
  static_cast<gaintune::OptimizerRegistry*>(registry)->add(std::move(e));
}
}  // namespace
extern "C" const gaintune_plugin_v1* gaintune_plugin_entry(void) {
  static const gaintune_plugin_v1 info{GAINTUNE_PLUGIN_ABI_VERSION, "dup", "registers a taken name", &register_dup, nullptr};
  return &info;
}
#elif defined(BAD_PROBLEM_DUPLICATE)
namespace {
void register_new_optimizer(void* registry) {
  gaintune::OptimizerEntry e;
  e.name = "never_added";
  e.summary = "refused with its plugin";
  e.make = [](const std::vector<gaintune::KeyValue>&) -> std::unique_ptr<gaintune::Optimizer> { return nullptr; };
  static_cast<gaintune::OptimizerRegistry*>(registry)->add(std::move(e));
}
void register_pvtol(void* registry) {
  gaintune::ProblemEntry e;
  e.name = "pvtol";
  e.summary = "a second 'pvtol'";
  e.make = [](const std::vector<gaintune::KeyValue>&) -> std::unique_ptr<gaintune::Problem> { return nullptr; };
  static_cast<gaintune::ProblemRegistry*>(registry)->add(std::move(e));
}
}  // namespace
extern "C" const gaintune_plugin_v1* gaintune_plugin_entry(void) {
  static const gaintune_plugin_v1 info{GAINTUNE_PLUGIN_ABI_VERSION, "dup-problem", "registers a taken problem name",
                                       &register_new_optimizer, &register_pvtol};
  return &info;
}
#endif
