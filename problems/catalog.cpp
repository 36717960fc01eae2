// Registers the problems by name for the `NAME[:key=value,...]` syntax of the command line:
// pvtol, bbob and the textbook functions. Adding a problem = adding an entry here or a file
// with its own registrar; no core file changes.
#include <optional>

#include "core/registry.hpp"
#include "problems/closed_loop/parameters.hpp"
#include "problems/benchmarks/bbob.hpp"
#include "problems/benchmarks/constrained.hpp"
#include "problems/benchmarks/textbook.hpp"
#include "problems/pvtol/cost.hpp"

namespace gaintune {
namespace {

/// The PVTOL problem's parameters: the choices below plus the cost weights and every constant
/// of the specification, each from its catalogue entry (problems/pvtol/params.cpp).
struct PvtolParams {
  // Defaults from the model's own structs (params.hpp): no second copy here.
  std::string controller{pvtol::to_string(pvtol::LoopSetup{}.controller)};
  std::string trajectory{pvtol::to_string(pvtol::TrajectoryParams{}.kind)};
  std::string gains = "all";
  pvtol::SimOptions sim;
  pvtol::CostWeights weights;
  pvtol::Constants constants;
  int scenarios = 0, scenario_seed = 1;
  std::string robust = "mean";
  static const OptionTable<PvtolParams>& table() {
    static const auto t = [] {
      auto t = OptionTable<PvtolParams>("problem pvtol")
                   .choice("controller", &PvtolParams::controller, {"hob", "smc", "ismc"}, "controller")
                   .choice("trajectory", &PvtolParams::trajectory, {"circle", "spiral_circle", "eight", "spiral_eight"},
                           "reference trajectory")
                   .text("gains", &PvtolParams::gains, "tuned gains: all (12), paper (b1+b2+b3) or names joined by '+'")
                   .real("horizon", [](PvtolParams& p) -> double& { return p.sim.horizon; }, 1e-3, 1e4, "simulated time TF [s]")
                   .real("dt", [](PvtolParams& p) -> double& { return p.sim.dt; }, 1e-5, 0.1, "RK4 step [s]");
      closed_loop::add_parameters(t, pvtol::weight_catalogue(),
                                  [](PvtolParams& p, const std::string& n) -> double& { return pvtol::weight_ref(p.weights, n); });
      closed_loop::add_parameters(t, pvtol::constant_catalogue(), [](PvtolParams& p, const std::string& n) -> double& {
        return pvtol::constant_ref(p.constants, n);
      });
      t.integer("scenarios", &PvtolParams::scenarios, 0, pvtol::kMaxScenarios,
                "robust cost over this many sampled scenarios (0 = the nominal one; 5.8 MB each at 30 s; docs/pvtol.md)")
          .integer("scenario_seed", &PvtolParams::scenario_seed, 0, 2000000000, "seed of the scenario set")
          .choice("robust", &PvtolParams::robust, {"mean", "cvar10"}, "robust score: mean of J, or mean of the worst 10 %");
      return t;
    }();
    return t;
  }
};

std::unique_ptr<Problem> make_pvtol(const std::vector<KeyValue>& kvs) {
  PvtolParams p;
  PvtolParams::table().set_all(p, kvs);
  pvtol::CostSpec spec;
  spec.setup.controller = pvtol::parse_controller(p.controller);
  spec.scenario.trajectory.kind = pvtol::parse_trajectory(p.trajectory);
  spec.scenario.sim = p.sim;
  spec.setup.constants = p.constants;
  spec.setup.weights = p.weights;
  spec.robust = {p.scenarios, static_cast<std::uint64_t>(p.scenario_seed), p.robust};
  if (p.gains == "all" || p.gains == "paper") {
    spec.tuned = pvtol::preset_gains(p.gains);
  } else {
    spec.tuned = split(p.gains, '+');
    for (const auto& g : spec.tuned) pvtol::gain_member(g);  // InputError naming the gains
  }
  return std::make_unique<pvtol::PvtolCost>(spec);
}

struct TextbookParams {
  int dim = 10;
  bool shift = false;
  int seed = 1;
  /// The table of one function: Rosenbrock needs two dimensions (its terms couple x_i and
  /// x_{i+1}), the others one; the listing and the check say the same range.
  static OptionTable<TextbookParams> table(benchmarks::Textbook kind) {
    const int min_dim = kind == benchmarks::Textbook::rosenbrock ? 2 : 1;
    return OptionTable<TextbookParams>("problem " + benchmarks::to_string(kind))
        .integer("dim", &TextbookParams::dim, min_dim, 10000, "dimension")
        .boolean("shift", &TextbookParams::shift, "move the optimum (uniform in the inner 80 % of the box)")
        .integer("seed", &TextbookParams::seed, 0, 2000000000, "seed of the shift");
  }
};

struct BbobParams {
  int f = 1, dim = 10, instance = 1;
  static const OptionTable<BbobParams>& table() {
    static const auto t = OptionTable<BbobParams>("problem bbob")
                              .integer("f", &BbobParams::f, 1, 24, "function: 1, 2, 3, 8, 9, 10 or 15")
                              .integer("dim", &BbobParams::dim, 2, 200, "dimension")
                              .integer("instance", &BbobParams::instance, 1, 100000, "instance (seeds xopt, fopt, rotations)");
    return t;
  }
};

/// The signal grids a PVTOL problem will hold: (1 + scenarios) x three grids of horizon / dt
/// samples (5.8 MB per scenario at 30 s and dt = 1 ms).
double pvtol_memory(const std::map<std::string, std::string>& v) {
  // Only values inside their allowed ranges are estimated: a bad one is the builder's to name.
  const auto value = [&](const std::string& name) -> std::optional<double> {
    try {
      const double x = parse_double(v.at(name), name);
      for (const auto& s : PvtolParams::table().schema())
        if (s.name == name && !(x >= s.lower && x <= s.upper)) return std::nullopt;
      return x;
    } catch (const InputError&) {
      return std::nullopt;
    }
  };
  const auto horizon = value("horizon"), dt = value("dt"), scenarios = value("scenarios");
  if (!horizon || !dt || !scenarios) return 0.0;
  return (1.0 + *scenarios) * pvtol::scenario_bytes(*horizon, *dt);
}

ProblemEntry pvtol_problem_entry() {
  ProblemEntry e{"pvtol", "PVTOL closed loop, gains -> tuning cost J (docs/pvtol.md)", PvtolParams::table().schema(), make_pvtol};
  e.memory_estimate = pvtol_memory;
  return e;
}
const ProblemRegistrar pvtol_entry{pvtol_problem_entry()};

const ProblemRegistrar bbob_entry{{"bbob", "COCO BBOB noiseless f1, f2, f3, f8, f9, f10, f15 on [-5, 5]^D",
                                   BbobParams::table().schema(), [](const std::vector<KeyValue>& kvs) -> std::unique_ptr<Problem> {
                                     BbobParams p;
                                     BbobParams::table().set_all(p, kvs);
                                     return std::make_unique<bbob::BbobFunction>(p.f, static_cast<std::size_t>(p.dim),
                                                                                  p.instance);
                                   }}};

ProblemEntry textbook_entry(benchmarks::Textbook kind, const std::string& summary) {
  return {benchmarks::to_string(kind), summary, TextbookParams::table(kind).schema(),
          [kind](const std::vector<KeyValue>& kvs) -> std::unique_ptr<Problem> {
            TextbookParams p;
            TextbookParams::table(kind).set_all(p, kvs);
            return std::make_unique<benchmarks::TextbookFunction>(kind, static_cast<std::size_t>(p.dim), p.shift,
                                                                   static_cast<std::uint64_t>(p.seed));
          }};
}

/// The CEC 2006 problems take no parameters (a key given is refused by the empty table).
struct NoParams {};
ProblemEntry cec2006_entry(benchmarks::Cec2006 kind, const std::string& summary) {
  const std::string name = benchmarks::Cec2006Problem(kind).name();
  return {name, summary, {}, [kind, name](const std::vector<KeyValue>& kvs) -> std::unique_ptr<Problem> {
            NoParams p;
            OptionTable<NoParams>("problem " + name).set_all(p, kvs);
            return std::make_unique<benchmarks::Cec2006Problem>(kind);
          }};
}
const ProblemRegistrar g06_entry{cec2006_entry(benchmarks::Cec2006::g06, "CEC 2006 g06: cubic, 2 nonlinear constraints, f* = -6961.81")};
const ProblemRegistrar g08_entry{cec2006_entry(benchmarks::Cec2006::g08, "CEC 2006 g08: multimodal, 2 constraints, f* = -0.0958")};
const ProblemRegistrar g24_entry{cec2006_entry(benchmarks::Cec2006::g24, "CEC 2006 g24: linear f, 2 polynomial constraints, f* = -5.508")};

const ProblemRegistrar sphere_entry{textbook_entry(benchmarks::Textbook::sphere, "sum z^2 on [-5, 5]^D")};
const ProblemRegistrar ellipsoid_entry{textbook_entry(benchmarks::Textbook::ellipsoid, "sum 1e6^(i/(D-1)) z_i^2 on [-5, 5]^D")};
const ProblemRegistrar rosenbrock_entry{textbook_entry(benchmarks::Textbook::rosenbrock, "Rosenbrock on [-5, 5]^D")};
const ProblemRegistrar rastrigin_entry{textbook_entry(benchmarks::Textbook::rastrigin, "Rastrigin on [-5.12, 5.12]^D")};
const ProblemRegistrar ackley_entry{textbook_entry(benchmarks::Textbook::ackley, "Ackley on [-32.768, 32.768]^D")};
const ProblemRegistrar griewank_entry{textbook_entry(benchmarks::Textbook::griewank, "Griewank on [-600, 600]^D")};

}  // namespace
}  // namespace gaintune
