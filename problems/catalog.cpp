// Registers the benchmark problems by name for the `NAME[:key=value,...]` syntax of the command
// line: bbob, the textbook functions and CEC 2006 (pvtol and pid register themselves in
// problems/pvtol/problem.cpp and problems/pid/problem.cpp). Adding a problem = adding an entry here or a file
// with its own registrar; no core file changes.
#include "core/registry.hpp"
#include "problems/benchmarks/bbob.hpp"
#include "problems/benchmarks/constrained.hpp"
#include "problems/benchmarks/textbook.hpp"

namespace gaintune {
namespace {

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
