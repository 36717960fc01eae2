// Registers the benchmark problems by name for the `NAME[:key=value,...]` syntax of the command
// line: bbob, the textbook functions and CEC 2006 (pvtol and pid register themselves in
// problems/pvtol/problem.cpp and problems/pid/problem.cpp). Adding a problem = adding an entry here or a file
// with its own registrar; no core file changes.
#include "core/registry.hpp"
#include "problems/benchmarks/bbob.hpp"
#include "problems/benchmarks/bbob_biobj.hpp"
#include "problems/benchmarks/constrained.hpp"
#include "problems/benchmarks/multiobjective.hpp"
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
                              .integer("f", &BbobParams::f, 1, 24, "function 1..24 (docs/bbob.md): separable 1-5, moderate 6-9, ill-conditioned 10-14, multimodal 15-19, weakly structured 20-24")
                              .integer("dim", &BbobParams::dim, 2, 200, "dimension (COCO's suite: 2, 3, 5, 10, 20, 40)")
                              .integer("instance", &BbobParams::instance, 1, 100000, "instance (COCO's seeding: xopt, fopt, rotations; the 2009 set 1-15, today's 1-5, 101-110)");
    return t;
  }
};

const ProblemRegistrar bbob_entry{{"bbob", "COCO's 24 BBOB noiseless functions on [-5, 5]^D, equal to COCO's code (docs/bbob.md)",
                                   BbobParams::table().schema(), [](const std::vector<KeyValue>& kvs) -> std::unique_ptr<Problem> {
                                     BbobParams p;
                                     BbobParams::table().set_all(p, kvs);
                                     return std::make_unique<bbob::BbobFunction>(p.f, static_cast<std::size_t>(p.dim),
                                                                                  p.instance);
                                   }}};

struct BiobjParams {
  int f = 1, dim = 10, instance = 1;
  static const OptionTable<BiobjParams>& table() {
    static const auto t = OptionTable<BiobjParams>("problem bbob-biobj")
                              .integer("f", &BiobjParams::f, 1, 55, "function 1..55: a pair of bbob functions (docs/bbob.md, bbob-biobj)")
                              .integer("dim", &BiobjParams::dim, 2, 200, "dimension (COCO's suite: 2, 3, 5, 10, 20, 40)")
                              .integer("instance", &BiobjParams::instance, 1, 100000,
                                       "instance (COCO's mapping to two bbob instances; reference hypervolumes for 1-10)");
    return t;
  }
};

const ProblemRegistrar biobj_entry{{"bbob-biobj", "COCO's 55 bi-objective functions (pairs of bbob functions) on [-100, 100]^D (docs/bbob.md)",
                                    BiobjParams::table().schema(), [](const std::vector<KeyValue>& kvs) -> std::unique_ptr<Problem> {
                                      BiobjParams p;
                                      BiobjParams::table().set_all(p, kvs);
                                      return std::make_unique<bbob::BiobjFunction>(p.f, static_cast<std::size_t>(p.dim), p.instance);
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

/// ZDT: n; DTLZ: M objectives and k distance variables (defaults as in the papers).
struct MultiObjectiveParams {
  int dim = 30, objectives = 3, k = 5;
  static OptionTable<MultiObjectiveParams> table(benchmarks::MultiObjective kind) {
    using benchmarks::MultiObjective;
    auto t = OptionTable<MultiObjectiveParams>("problem " + benchmarks::to_string(kind));
    if (kind == MultiObjective::dtlz1 || kind == MultiObjective::dtlz2)
      return t.integer("objectives", &MultiObjectiveParams::objectives, 2, 10, "objectives M")
          .integer("k", &MultiObjectiveParams::k, 1, 1000, "distance variables (n = M + k - 1)");
    if (kind == MultiObjective::binh_korn) return t;
    return t.integer("dim", &MultiObjectiveParams::dim, 2, 1000, "variables n");
  }
  static MultiObjectiveParams defaults(benchmarks::MultiObjective kind) {
    using benchmarks::MultiObjective;
    MultiObjectiveParams p;
    if (kind == MultiObjective::zdt4 || kind == MultiObjective::zdt6) p.dim = 10;
    if (kind == MultiObjective::dtlz2) p.k = 10;
    return p;
  }
};
ProblemEntry multiobjective_entry(benchmarks::MultiObjective kind, const std::string& summary) {
  MultiObjectiveParams defaults = MultiObjectiveParams::defaults(kind);
  return {benchmarks::to_string(kind), summary, MultiObjectiveParams::table(kind).schema(defaults),
          [kind](const std::vector<KeyValue>& kvs) -> std::unique_ptr<Problem> {
            MultiObjectiveParams p = MultiObjectiveParams::defaults(kind);
            MultiObjectiveParams::table(kind).set_all(p, kvs);
            return std::make_unique<benchmarks::MultiObjectiveProblem>(kind, static_cast<std::size_t>(p.dim),
                                                                       static_cast<std::size_t>(p.objectives),
                                                                       static_cast<std::size_t>(p.k));
          }};
}
using benchmarks::MultiObjective;
const ProblemRegistrar zdt1_entry{multiobjective_entry(MultiObjective::zdt1, "ZDT1: 2 objectives, convex front f2 = 1 - sqrt(f1), n = 30")};
const ProblemRegistrar zdt2_entry{multiobjective_entry(MultiObjective::zdt2, "ZDT2: 2 objectives, concave front f2 = 1 - f1^2, n = 30")};
const ProblemRegistrar zdt3_entry{multiobjective_entry(MultiObjective::zdt3, "ZDT3: 2 objectives, front of five disconnected pieces, n = 30")};
const ProblemRegistrar zdt4_entry{multiobjective_entry(MultiObjective::zdt4, "ZDT4: 2 objectives, 21^9 local fronts (Rastrigin g), n = 10")};
const ProblemRegistrar zdt6_entry{multiobjective_entry(MultiObjective::zdt6, "ZDT6: 2 objectives, non-uniform concave front, n = 10")};
const ProblemRegistrar dtlz1_entry{multiobjective_entry(MultiObjective::dtlz1, "DTLZ1: M objectives, linear front sum f = 1/2, multimodal g")};
const ProblemRegistrar dtlz2_entry{multiobjective_entry(MultiObjective::dtlz2, "DTLZ2: M objectives, spherical front |f| = 1")};
const ProblemRegistrar binh_korn_entry{multiobjective_entry(MultiObjective::binh_korn, "Binh-Korn: 2 objectives, 2 inequality constraints, n = 2")};

const ProblemRegistrar sphere_entry{textbook_entry(benchmarks::Textbook::sphere, "sum z^2 on [-5, 5]^D")};
const ProblemRegistrar ellipsoid_entry{textbook_entry(benchmarks::Textbook::ellipsoid, "sum 1e6^(i/(D-1)) z_i^2 on [-5, 5]^D")};
const ProblemRegistrar rosenbrock_entry{textbook_entry(benchmarks::Textbook::rosenbrock, "Rosenbrock on [-5, 5]^D")};
const ProblemRegistrar rastrigin_entry{textbook_entry(benchmarks::Textbook::rastrigin, "Rastrigin on [-5.12, 5.12]^D")};
const ProblemRegistrar ackley_entry{textbook_entry(benchmarks::Textbook::ackley, "Ackley on [-32.768, 32.768]^D")};
const ProblemRegistrar griewank_entry{textbook_entry(benchmarks::Textbook::griewank, "Griewank on [-600, 600]^D")};

}  // namespace
}  // namespace gaintune
