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

#include "core/error.hpp"
#include "util/files.hpp"

namespace gaintune::analysis {
namespace {

constexpr std::size_t kTargetsPerDecade = 20, kEvaluationTriggersPerDecade = 20;
constexpr double kLogPrecision = 1e-8, kLinPrecision = 1e5;
constexpr std::size_t kBase[] = {1, 2, 5};

double round_half_up(double v) { return std::floor(v + 0.5); }

/// The log targets: a new one is hit when ceil(20 log10(delta)) falls (COCO's log targets).
struct LogTargets {
  int exponent = INT_MAX;
  bool trigger(double g) {
    const double n = static_cast<double>(kTargetsPerDecade);
    if (g >= 0) {
      const double v = g == 0 ? kLogPrecision / 10.0 : g < kLogPrecision ? kLogPrecision : g;
      const int e = static_cast<int>(std::ceil(std::log10(v) * n));
      if (e < exponent) return exponent = e, true;
      return false;
    }
    const double v = g > -kLogPrecision ? kLogPrecision : -g;
    const int e = static_cast<int>(std::floor(std::log10(v) * n));
    const int adjusted = 2 * static_cast<int>(std::ceil(std::log10(kLogPrecision / 10.0) * n)) - e - 1;
    if (adjusted < exponent) return exponent = adjusted, true;
    return false;
  }
};

/// The linear targets: multiples of 1e5 (COCO's coco_double_round_up_with_precision).
struct LinTargets {
  double value = DBL_MAX;
  bool trigger(double g) {
    const double up = std::ceil(g / kLinPrecision) * kLinPrecision;
    const double rounded = round_half_up(g / kLinPrecision) * kLinPrecision;
    double reached = up;
    if (!(std::fabs(rounded - up) < kLinPrecision) && std::fabs(g - rounded) < 1e-12) reached = rounded;
    if (reached < value) return value = reached, true;
    return false;
  }
};

/// The evaluation triggers: floor(10^(k/20)) and D {1, 2, 5} 10^i.
struct EvaluationTriggers {
  std::size_t value1 = 1, exponent1 = 0, value2, exponent2 = 0, base_index = 0, dimension;
  explicit EvaluationTriggers(std::size_t d) : value2(d * kBase[0]), dimension(d) {}
  static std::size_t at(std::size_t e) {
    return static_cast<std::size_t>(round_half_up(std::floor(std::pow(10, static_cast<double>(e) / static_cast<double>(kEvaluationTriggersPerDecade)))));
  }
  bool trigger(std::size_t n) {
    bool first = false, second = false;
    if (n >= value1) {
      while (at(exponent1) <= value1) ++exponent1;
      value1 = at(exponent1);
      first = true;
    }
    if (n >= value2) {
      if (base_index < std::size(kBase) - 1) ++base_index;
      else base_index = 0, ++exponent2;
      value2 = static_cast<std::size_t>(round_half_up(std::pow(10, static_cast<double>(exponent2)) * static_cast<double>(dimension) *
                                                      static_cast<double>(kBase[base_index])));
      second = true;
    }
    return first || second;
  }
};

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
