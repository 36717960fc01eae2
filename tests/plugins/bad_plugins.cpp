// Deliberately broken plugins for the loader's negative tests; one is compiled per definition:
// BAD_MISSING_SYMBOL (no entry point), BAD_VERSION (ABI 99), BAD_DUPLICATE (registers "fa").
#include "core/plugin.hpp"
#include "core/registry.hpp"

#if defined(BAD_MISSING_SYMBOL)
extern "C" int not_the_entry_point(void) { return 0; }
#elif defined(BAD_VERSION)
extern "C" const gaintune_plugin_v1* gaintune_plugin_entry(void) {
  static const gaintune_plugin_v1 info{99u, "future", "built against a newer gaintune", nullptr};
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
  static const gaintune_plugin_v1 info{GAINTUNE_PLUGIN_ABI_VERSION, "dup", "registers a taken name", &register_dup};
  return &info;
}
#endif
