#include "optimizers/reference_point.hpp"

#include "core/error.hpp"
#include "core/parse.hpp"
#include "core/registry.hpp"

namespace gaintune {
namespace {

const NamedPoint* find_point(const std::vector<NamedPoint>& points, const std::string& name) {
  for (const auto& p : points)
    if (name.empty() || p.name == name) return &p;
  return nullptr;
}

}  // namespace

const OptionTable<ReferencePointOptions>& ReferencePointOptions::table(const std::string&) {
  static const auto t = OptionTable<ReferencePointOptions>("optimizer reference")
                            .text("point", &ReferencePointOptions::point,
                                  "name of the problem's reference point (e.g. table1, amigo, simc, zn); empty = the first");
  return t;
}

ReferencePoint::ReferencePoint(ReferencePointOptions options, std::string name) : opt_(std::move(options)), name_(std::move(name)) {}

void ReferencePoint::check_problem(const Problem& problem) const {
  const auto points = problem.reference_points();
  if (find_point(points, opt_.point)) return;
  if (points.empty())
    throw InputError("optimizer reference: evaluates one of a problem's published designs, and problem " + problem.name() +
                     " has none (closed loops have them: pvtol's table1, pid's amigo, simc, zn; see 'gaintune list --problem SPEC')");
  std::vector<std::string> names;
  for (const auto& p : points) names.push_back(p.name);
  throw InputError("optimizer reference: problem " + problem.name() + " has no reference point " + quote_text(opt_.point) +
                   " (allowed: " + join(names) + ")");
}

void ReferencePoint::run(EvaluationContext& ctx, Rng&) {
  const auto points = ctx.problem().reference_points();
  const NamedPoint* p = find_point(points, opt_.point);
  ctx.evaluate(p->x);
  ctx.mark_converged("reference point " + p->name);
}

namespace {
const OptimizerRegistrar registrar{make_entry<ReferencePoint, ReferencePointOptions>(
    "reference", "the problem's reference point (e.g. Table 1, a PID tuning rule), evaluated once")};
}

}  // namespace gaintune
