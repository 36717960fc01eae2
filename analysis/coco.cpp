// COCO's bbob logger replayed on recorded evaluations (docs/bbob.md): the triggers of
// src/coco_observer.c and the rows of src/logger_bbob.c, with COCO's defaults (20 targets per
// decade down to 1e-8, linear targets every 1e5, 20 evaluation triggers per decade and
// D {1, 2, 5} 10^i) and number formats. Written from the description of that code, not copied.
#include "analysis/coco.hpp"

#include <algorithm>
#include <cfloat>
#include <climits>
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>

#include "analysis/coco_triggers.hpp"
#include "core/error.hpp"
#include "util/files.hpp"

namespace gaintune::analysis {
namespace {

using namespace coco_detail;

void row(std::string& out, std::size_t evaluations, double best, double optimal, double current, const double* x, std::size_t d) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%zu %zu %+10.9e %+10.9e ", evaluations, std::size_t{0}, best - optimal, current);
  out += buf;
  std::snprintf(buf, sizeof buf, "%+10.9e", best);
  out += buf;
  if (d < 7)
    for (std::size_t i = 0; i < d; ++i) {
      std::snprintf(buf, sizeof buf, " %+5.4e", x[i]);
      out += buf;
    }
  out += "\n";
}

std::string header(double optimal) {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%% f evaluations | g evaluations | best noise-free fitness - Fopt (%13.12e) + sum g_i+ | measured fitness | "
                "best measured fitness or single-digit g-values | x1 | x2...\n",
                optimal);
  return buf;
}

}  // namespace

CocoRunText coco_run_text(const CocoRun& run) {
  const std::size_t d = run.dimension, n = run.f.size();
  const bool with_x = d < 7;
  if (with_x && run.x.size() != n * d) throw std::logic_error("coco_run_text: the points of a run below 7 variables are needed");
  static const std::vector<double> none(7, 0.0);
  auto x_of = [&](std::size_t i) { return with_x ? run.x.data() + i * d : none.data(); };
  CocoRunText t;
  t.dat = header(run.optimal_value);
  t.tdat = t.dat;
  LogTargets log_targets;
  LinTargets lin_targets;
  EvaluationTriggers evaluations(d);
  double best = DBL_MAX;
  std::size_t best_at = 0, last_dat = 0, last_tdat = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = i + 1;
    const double y = run.f[i];
    const double value = y >= run.optimal_value ? y : run.optimal_value;  // COCO's max(y, f_opt)
    if (k == 1 || value < best) {
      best = value;
      best_at = i;
      // COCO evaluates the target triggers only after the first evaluation (short-circuit).
      if (k == 1 || [&] {
            const bool a = log_targets.trigger(best - run.optimal_value);
            const bool b = lin_targets.trigger(best - run.optimal_value);
            return a || b;
          }()) {
        row(t.dat, k, best, run.optimal_value, y, x_of(i), d);
        last_dat = k;
      }
    }
    if (evaluations.trigger(k)) {
      row(t.tdat, k, best, run.optimal_value, y, x_of(i), d);
      last_tdat = k;
    }
  }
  if (n != last_dat) row(t.dat, n, best, run.optimal_value, best, x_of(best_at), d);
  if (n != last_tdat) row(t.tdat, n, best, run.optimal_value, best, x_of(best_at), d);
  char buf[96];
  std::snprintf(buf, sizeof buf, ", %d:%zu|%.1e", run.instance, n, best - run.optimal_value);
  t.info_entry = buf;
  return t;
}

void write_coco_bbob(const std::vector<CocoRun>& runs, const std::string& algorithm, const std::string& info,
                     const std::string& version, const std::filesystem::path& folder) {
  // Dimensions outer, then functions (COCO's suite order); runs by instance, then seed.
  std::map<std::tuple<std::size_t, int>, std::vector<const CocoRun*>> blocks;
  for (const auto& r : runs) blocks[{r.dimension, r.function}].push_back(&r);
  std::map<int, std::string> info_files;
  for (auto& [key, rs] : blocks) {
    const auto [d, f] = key;
    std::stable_sort(rs.begin(), rs.end(), [](const CocoRun* a, const CocoRun* b) { return std::tie(a->instance, a->seed) < std::tie(b->instance, b->seed); });
    const std::string stem = "bbobexp_f" + std::to_string(f) + "_DIM" + std::to_string(d);
    const std::string data_dir = "data_f" + std::to_string(f);
    std::string dat, tdat, headers, entries;
    for (const CocoRun* r : rs) {
      const CocoRunText t = coco_run_text(*r);
      dat += t.dat;
      tdat += t.tdat;
      headers += header(r->optimal_value);
      entries += t.info_entry;
    }
    ensure_directory(folder / data_dir, "--coco");
    write_file_atomic(folder / data_dir / (stem + ".dat"), dat, "--coco");
    write_file_atomic(folder / data_dir / (stem + ".tdat"), tdat, "--coco");
    write_file_atomic(folder / data_dir / (stem + ".rdat"), headers, "--coco");  // no restarts signalled
    write_file_atomic(folder / data_dir / (stem + ".mdat"), headers, "--coco");  // no recommendations
    std::string& text = info_files[f];
    if (!text.empty()) text += "\n";
    char line[512];
    std::snprintf(line, sizeof line,
                  "suite = 'bbob', funcId = %d, DIM = %zu, Precision = %.3e, algId = '%s', coco_version = '%s', logger = 'bbob', "
                  "data_format = 'bbob-new2'\n",
                  f, d, std::pow(10, -8), algorithm.c_str(), version.c_str());
    text += line;
    text += "% " + info + "\n" + data_dir + "/" + stem + ".dat" + entries;
  }
  for (const auto& [f, text] : info_files) write_file_atomic(folder / ("bbobexp_f" + std::to_string(f) + ".info"), text, "--coco");
}

}  // namespace gaintune::analysis
