// COCO's bbob-biobj logger replayed on recorded evaluations (docs/bbob.md, "COCO's data
// format"): the archive of nondominated normalised objective vectors, the hypervolume indicator
// kept up to date as points enter and leave it, the distance to the region of interest before a
// point reaches it, and the rows of src/logger_biobj.c (numbbo/coco-experiment) with the
// triggers of src/coco_observer.c and the helpers of src/mo_utilities.c, COCO's default
// precisions (15 digits for f, 8 for x) and its archive option `log_nondominated: final`.
// Written from the description of that code, not copied.
#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>

#include "analysis/coco.hpp"
#include "analysis/coco_triggers.hpp"
#include "util/files.hpp"

namespace gaintune::analysis {
namespace {

using namespace coco_detail;

constexpr double kPrecision = 1e-13, kDiscretization = 5e-13;
constexpr int kPrecisionF = 15, kPrecisionX = 8;
constexpr std::size_t kMaxLoggedVariables = 5;  // COCO's log_decision_variables: low_dim

bool almost_equal(double a, double b) { return std::fabs(a - b) < kPrecision; }

/// COCO's normalisation: ideal -> 0, nadir -> 1, rounded to 5e-13, clamped at 0; a point on one
/// axis (0) inside the other's range moves to the nadir's value there (mo_normalize).
std::array<double, 2> normalise(const double* y, const double* ideal, const double* nadir) {
  std::array<double, 2> n{};
  for (int i = 0; i < 2; ++i) {
    n[i] = (y[i] - ideal[i]) / (nadir[i] - ideal[i]);
    n[i] = round_half_up(n[i] / kDiscretization) * kDiscretization;
    if (n[i] < 0) n[i] = 0;
  }
  for (int i = 0; i < 2; ++i)
    if (almost_equal(n[i], 0) && n[1 - i] < 1) n[1 - i] = 1;
  return n;
}

/// 1: a dominates b, -1: b dominates a, 0: incomparable, -2: equal (within 1e-13).
int dominance(const std::array<double, 2>& a, const std::array<double, 2>& b) {
  bool better = false, worse = false;
  for (int i = 0; i < 2; ++i) {
    if (almost_equal(a[i], b[i])) continue;
    if (a[i] < b[i]) better = true;
    else worse = true;
  }
  return better && !worse ? 1 : !better && worse ? -1 : better && worse ? 0 : -2;
}

bool within_roi(const std::array<double, 2>& n) {
  for (double v : n)
    if (!(almost_equal(v, 0) || almost_equal(v, 1) || (v > 0 && v < 1))) return false;
  return true;
}

double distance_to_roi(const std::array<double, 2>& n) {
  if (within_roi(n)) return 0;
  const double d0 = n[0] - 1, d1 = n[1] - 1;
  if (d0 > 0 && d1 > 0) return std::sqrt(std::pow(d0, 2) + std::pow(d1, 2));
  return d0 > 0 ? d0 : d1;
}

struct Item {
  std::size_t evaluation;  // 1-based
  std::array<double, 2> n;
  bool roi;
  double contribution = 0;
};

/// The archive ordered by the second normalised objective (the first then falls), and the
/// hypervolume of its points in the region of interest, updated as COCO's logger updates it.
class Archive {
 public:
  /// Offers a point; true when it entered the archive.
  bool offer(Item p) {
    // The last point whose second objective is not larger (COCO's avl_item_search_right).
    auto it = std::partition_point(items_.begin(), items_.end(), [&](const Item& a) { return !(p.n[1] < a.n[1]) || almost_equal(p.n[1], a.n[1]); });
    std::size_t next;  // the first candidate the new point may dominate
    if (it == items_.begin()) {
      next = 0;
    } else {
      const std::size_t at = static_cast<std::size_t>(it - items_.begin()) - 1;
      const int d = dominance(p.n, items_[at].n);
      if (d <= -1) return false;
      next = at + 1;
      if (d == 1) {
        remove(at);
        next = at;
      }
    }
    while (next < items_.size() && dominance(p.n, items_[next].n) == 1) remove(next);
    items_.insert(items_.begin() + static_cast<long>(next), p);
    Item& q = items_[next];
    if (!q.roi) return true;
    if (next + 1 < items_.size() && items_[next + 1].roi) {
      Item& r = items_[next + 1];
      hv_ -= r.contribution;
      r.contribution = (q.n[0] - r.n[0]) * (1 - r.n[1]);
      hv_ += r.contribution;
    }
    if (next > 0 && items_[next - 1].roi) q.contribution = (items_[next - 1].n[0] - q.n[0]) * (1 - q.n[1]);
    else q.contribution = (1 - q.n[0]) * (1 - q.n[1]);
    hv_ += q.contribution;
    return true;
  }
  double hypervolume() const { return hv_; }
  const std::vector<Item>& items() const { return items_; }

 private:
  void remove(std::size_t i) {
    hv_ -= items_[i].contribution;
    items_.erase(items_.begin() + static_cast<long>(i));
  }
  std::vector<Item> items_;
  double hv_ = 0;
};

std::string fmt_e(double v, int precision) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*e", precision, v);
  return buf;
}

std::string problem_name(const CocoBiobjRun& r) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "bbob_f%03d_i%02d_d%02zu__bbob_f%03d_i%02d_d%02zu", r.first, r.first_instance, r.dimension, r.second,
                r.second_instance, r.dimension);
  return buf;
}

std::string stem(const CocoBiobjRun& r) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "bbob-biobj_f%02d_d%02zu", r.function, r.dimension);
  return buf;
}

/// COCO's problem index in its default bbob-biobj suite (dimensions 2, 3, 5, 10, 20, 40;
/// instances 1-15): instance, then function, then dimension.
std::size_t suite_index(const CocoBiobjRun& r) {
  static const std::size_t dims[] = {2, 3, 5, 10, 20, 40};
  const std::size_t d = static_cast<std::size_t>(std::find(std::begin(dims), std::end(dims), r.dimension) - std::begin(dims));
  return (d * 55 + static_cast<std::size_t>(r.function - 1)) * 15 + static_cast<std::size_t>(r.instance - 1);
}

std::string data_header(const CocoBiobjRun& r, bool targets) {
  return "%\n% index = " + std::to_string(suite_index(r)) + ", name = " + problem_name(r) + "\n% instance = " + std::to_string(r.instance) +
         ", reference value = " + fmt_e(r.reference_hv, kPrecisionF) + "\n% function evaluation | indicator value" +
         (targets ? " | target hit\n" : "\n");
}

const char* const kTypes[] = {"1-separable", "2-moderate", "3-ill-conditioned", "4-multi-modal", "5-weakly-structured"};
int type_of(int bbob_function) { return bbob_function <= 5 ? 0 : bbob_function <= 9 ? 1 : bbob_function <= 14 ? 2 : bbob_function <= 19 ? 3 : 4; }

}  // namespace

std::string coco_biobj_folder(int first, int second) { return std::string(kTypes[type_of(first)]) + "_" + kTypes[type_of(second)]; }

namespace {

/// The logger's state after every evaluation of a run: the indicator value (HV_ref - HV + the
/// distance to the region of interest), whether the archive changed, the last target hit.
struct Replay {
  std::vector<double> overall, last_target;
  std::vector<unsigned char> hit;
  Archive archive;
};

Replay replay(const CocoBiobjRun& run) {
  const std::size_t n = run.y.size() / 2;
  Replay r;
  LogTargets log_targets;
  LinTargets lin_targets;
  double penalty = DBL_MAX, overall = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto normal = normalise(&run.y[2 * i], run.ideal, run.nadir);
    bool target_hit = false;
    if (r.archive.offer({i + 1, normal, within_roi(normal)})) {
      if (almost_equal(r.archive.hypervolume(), 0)) penalty = std::min(penalty, distance_to_roi(normal));
      else penalty = 0;
      overall = run.reference_hv - r.archive.hypervolume() + penalty;
      const bool a = log_targets.trigger(overall);
      const bool b = lin_targets.trigger(overall);
      target_hit = a || b;
    }
    r.overall.push_back(overall);
    r.hit.push_back(target_hit);
    r.last_target.push_back(std::min(lin_targets.value, log_targets.value));
  }
  return r;
}

}  // namespace

RunTrace coco_biobj_indicator_trace(const CocoBiobjRun& run) {
  const Replay r = replay(run);
  RunTrace t;
  t.evaluations = r.overall.size();
  for (std::size_t i = 0; i < r.overall.size(); ++i)
    if (t.trace.empty() || r.overall[i] < t.trace.back().best_f) t.trace.push_back({i + 1, r.overall[i]});
  return t;
}

CocoBiobjText coco_biobj_run_text(const CocoBiobjRun& run) {
  const std::size_t n = run.y.size() / 2, d = run.dimension;
  const bool log_vars = d <= kMaxLoggedVariables;
  if (log_vars && run.x.size() != n * d) throw std::logic_error("coco_biobj_run_text: the points of a run up to 5 variables are needed");
  CocoBiobjText t;
  t.dat = data_header(run, true);
  t.tdat = data_header(run, false);
  t.rdat = t.tdat;  // no restarts signalled
  t.mdat = "% instance = " + std::to_string(run.instance) + ", name = " + problem_name(run) + "\n% function evaluation | 2 objectives" +
           (log_vars ? " | " + std::to_string(d) + " variables" : std::string()) + "\n";
  const Replay r = replay(run);
  EvaluationTriggers evaluations(d);
  bool evaluation_logged = false;
  const double overall = n ? r.overall.back() : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = i + 1;
    if (r.hit[i]) t.dat += std::to_string(k) + "\t" + fmt_e(r.overall[i], kPrecisionF) + "\t" + fmt_e(r.last_target[i], kPrecisionF) + "\n";
    evaluation_logged = evaluations.trigger(k);
    if (evaluation_logged) t.tdat += std::to_string(k) + "\t" + fmt_e(r.overall[i], kPrecisionF) + "\n";
  }
  if (n && !r.hit.back()) t.dat += std::to_string(n) + "\t" + fmt_e(overall, kPrecisionF) + "\t" + fmt_e(r.last_target.back(), kPrecisionF) + "\n";
  if (!evaluation_logged) t.tdat += std::to_string(n) + "\t" + fmt_e(overall, kPrecisionF) + "\n";
  char buf[96];
  std::snprintf(buf, sizeof buf, ", %d:%zu|%.1e", run.instance, n, overall);
  t.info_entry = buf;
  // The final archive in the order its points were evaluated (log_nondominated: final).
  std::vector<Item> final_items = r.archive.items();
  std::sort(final_items.begin(), final_items.end(), [](const Item& a, const Item& b) { return a.evaluation < b.evaluation; });
  t.adat = "% instance = " + std::to_string(run.instance) + ", name = " + problem_name(run) + "\n% function evaluation | 2 objectives " +
           (log_vars ? "| " + std::to_string(d) + " variables\n" : std::string("\n"));
  for (const Item& it : final_items) {
    t.adat += std::to_string(it.evaluation) + "\t";
    for (int j = 0; j < 2; ++j) t.adat += fmt_e(run.y[2 * (it.evaluation - 1) + static_cast<std::size_t>(j)], kPrecisionF) + "\t";
    if (log_vars)
      for (std::size_t j = 0; j < d; ++j) t.adat += fmt_e(run.x[(it.evaluation - 1) * d + j], kPrecisionX) + "\t";
    t.adat += "\n";
  }
  t.adat += "% evaluations = " + std::to_string(n) + "\n";
  return t;
}

void write_coco_biobj(const std::vector<CocoBiobjRun>& runs, const std::string& algorithm, const std::string& info,
                      const std::string& version, const std::filesystem::path& folder) {
  // COCO's suite order: dimension, function, instance (then seed); one .info per folder (the
  // pair of the two functions' groups), a line per (function, dimension) in it.
  std::vector<const CocoBiobjRun*> order;
  for (const auto& r : runs) order.push_back(&r);
  std::stable_sort(order.begin(), order.end(), [](const CocoBiobjRun* a, const CocoBiobjRun* b) {
    return std::tie(a->dimension, a->function, a->instance, a->seed) < std::tie(b->dimension, b->function, b->instance, b->seed);
  });
  std::map<std::string, std::string> info_files, dat, tdat, rdat, mdat;
  std::map<std::string, std::pair<int, std::size_t>> previous;  // per info file: the last (function, dimension)
  std::map<std::string, std::string> adat;
  for (const CocoBiobjRun* r : order) {
    const std::string type = coco_biobj_folder(r->first, r->second), s = stem(*r);
    const CocoBiobjText t = coco_biobj_run_text(*r);
    std::string& text = info_files[type];
    if (text.empty())
      text = "suite = 'bbob-biobj', algorithm = '" + algorithm + "', indicator = 'hyp', folder = '" + type + "', coco_version = '" + version +
             "' \n% " + info;  // COCO's logger also writes "settings = ''", which cocopp warns about
    const auto key = std::make_pair(r->function, r->dimension);
    if (!previous.count(type) || previous[type] != key) {
      char line[160];
      std::snprintf(line, sizeof line, "\nfunction = %2d, dim = %2zu, %s_hyp.dat", r->function, r->dimension, s.c_str());
      text += line;
      previous[type] = key;
    }
    text += t.info_entry;
    const std::string base = type + "/" + s;
    dat[base + "_hyp.dat"] += t.dat;
    tdat[base + "_hyp.tdat"] += t.tdat;
    rdat[base + "_hyp.rdat"] += t.rdat;
    mdat[base + ".mdat"] += t.mdat;
    char name[96];
    std::snprintf(name, sizeof name, "archive/bbob-biobj_f%02d_i%02d_d%02zu_nondom_final.adat", r->function, r->instance, r->dimension);
    adat[name] += t.adat;
  }
  ensure_directory(folder / "archive", "--coco");
  for (const auto& [type, text] : info_files) {
    ensure_directory(folder / type, "--coco");
    write_file_atomic(folder / (type + "_hyp.info"), text, "--coco");
  }
  for (const auto* files : {&dat, &tdat, &rdat, &mdat, &adat})
    for (const auto& [name, text] : *files) write_file_atomic(folder / name, text, "--coco");
}

}  // namespace gaintune::analysis
