#include "suites/run_io.hpp"

#include <cstdio>
#include <iostream>

#include "analysis/table.hpp"
#include "core/error.hpp"
#include "core/interrupt.hpp"
#include "core/parse.hpp"
#include "core/registry.hpp"
#include "suites/inputs.hpp"
#include "suites/plugins.hpp"
#include "suites/point_report_io.hpp"
#include "problems/closed_loop/simd.hpp"

namespace gaintune::suites {

results::RunExtras run_extra(const Problem& problem, const RunResult& r, std::ostream& out) {
  results::RunExtras extra;
  if (problem.reporter() && !r.best_x.empty()) {
    extra.closed_loop = closed_loop_record(problem, r.best_x, out);
  } else {
    analysis::Table t({"variable", "best"}, {false, true});
    const auto names = problem.variable_names();
    for (std::size_t i = 0; i < r.best_x.size(); ++i) t.add_row({names[i], analysis::format_number(r.best_x[i], 10)});
    out << t.text();
    if (const auto fstar = problem.known_optimum()) {
      out << "f - f* = " << analysis::format_number(r.best_f - *fstar, 6) << "\n";
      extra.f_minus_fopt = r.best_f - *fstar;
    }
  }
  return extra;
}

namespace {

/// minimize, with a plugin's optimizer behind the boundary (docs/extending.md): whatever its run
/// throws becomes one InputError naming the plugin; a problem's own errors (guarded already)
/// and an interrupt pass unchanged.
RunResult guarded_minimize(const Problem& problem, Optimizer& optimizer, const Budget& budget, const RunOptions& ro) {
  const std::string spec = optimizer.spec();
  const std::string origin = OptimizerRegistry::global().origin_of(spec);
  if (origin.empty() || origin.front() != '/') return minimize(problem, optimizer, budget, ro);
  const std::string where = "plugin " + quote_path(origin) + ": optimizer " + quote_text(OptimizerRegistry::split_spec(spec).first);
  try {
    return minimize(problem, optimizer, budget, ro);
  } catch (const InputError&) {
    throw;
  } catch (const Interrupted&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(where + ": its run failed: " + e.what());
  } catch (...) {
    throw InputError(where + ": its run threw something that is not a std::exception");
  }
}

}  // namespace

RunResult drive_run(const Problem& problem, std::unique_ptr<Problem> pooled, Optimizer& optimizer, const Budget& budget,
                    const RunOptions& ro, const RunOrigin& origin, RunDirectory& unit, std::ostream& text,
                    results::RunExtras* extra_out) {
  unit.check_targets(kRunFiles);
  const RunResult r = guarded_minimize(pooled ? *pooled : problem, optimizer, budget, ro);
  pooled.reset();  // leave the gate now: a cohort's other runs must not wait for this one's files
  text << r.brief() << "\n";
  results::RunExtras extra = run_extra(problem, r, text);
  extra.suite = origin.suite;
  extra.study = origin.study;
  extra.plugins = run_plugins(r.problem, r.optimizer_spec);
  extra.inputs = run_inputs(r.problem);
  for (auto& p : extra.plugins)
    for (const auto& was : origin.recorded_plugins)
      if (was.sha256 == p.sha256 && was.provides == p.provides) p = was;
  const results::RunManifest manifest{origin.command, r.problem, r.optimizer_spec, std::string(closed_loop::to_string(closed_loop::simd_path())),
                                      ro.threads, default_capping(), origin.mpi_rank, origin.pooled,
                                      r.seconds, static_cast<double>(r.evaluations), extra.plugins, extra.inputs};
  write_run(unit, r, extra, manifest);
  if (extra_out) *extra_out = std::move(extra);
  return r;
}

ProgressFn stderr_progress(const std::string& label) {
  return [label](std::size_t done, std::size_t total, double best, double seconds) {
    const double frac = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
    const double eta = frac > 0 ? seconds * (1.0 - frac) / frac : 0.0;
    std::fprintf(stderr, "%s: %zu/%zu evaluations (%.0f%%), best %.10g, %.1f s elapsed, ETA %.0f s\n", label.c_str(),
                 done, total, 100.0 * frac, best, seconds, eta);
  };
}

}  // namespace gaintune::suites
