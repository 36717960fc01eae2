#include "resultstore/run_files.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <map>
#include <stdexcept>

#include "util/files.hpp"
#include "core/error.hpp"
#include "core/json_number.hpp"
#include "core/parse.hpp"

namespace gaintune::results {

nlohmann::json point_record_json(const PointRecord& p) {
  auto by_name = [](const std::vector<std::pair<std::string, double>>& values) {
    nlohmann::json o = nlohmann::json::object();
    for (const auto& [name, v] : values) o[name] = json_number(v);
    return o;
  };
  return {{"status", p.status}, {"variables", by_name(p.variables)}, {"parameters", by_name(p.parameters)},
          {"metrics", by_name(p.metrics)}};
}

nlohmann::json suite_json(const SuiteIdentity& s) {
  return {{"problem", s.problem}, {"optimizer", s.optimizer}, {"budget", s.budget}, {"seed", s.seed}};
}

namespace {
nlohmann::json inputs_json(const std::vector<InputRecord>& inputs) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : inputs) a.push_back({{"file", p.file}, {"sha256", p.sha256}});
  return a;
}
nlohmann::json plugins_json(const std::vector<PluginRecord>& plugins) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : plugins) a.push_back({{"file", p.file}, {"sha256", p.sha256}, {"provides", p.provides}});
  return a;
}
}  // namespace

nlohmann::json manifest_json(const RunManifest& m) {
  nlohmann::json j = {{"format", "gaintune-manifest/1"},
          {"command", m.command},
          {"problem", m.problem},
          {"optimizer", m.optimizer},
          {"threads", m.threads},
          {"simd", m.simd},
          {"capping", m.capping},
          {"mpi_rank", m.mpi_rank},
          {"pooled", m.pooled},
          {"seconds", m.seconds},
          {"evaluations_per_second", m.seconds > 0 ? m.evaluations / m.seconds : 0.0}};
  if (!m.plugins.empty()) j["plugins"] = plugins_json(m.plugins);
  if (!m.inputs.empty()) j["inputs"] = inputs_json(m.inputs);
  return j;
}

namespace {
nlohmann::json extras_json(const RunExtras& e) {
  nlohmann::json j = nlohmann::json::object();
  if (!e.plugins.empty()) j["plugins"] = plugins_json(e.plugins);
  if (!e.inputs.empty()) j["inputs"] = inputs_json(e.inputs);
  if (e.f_minus_fopt) j["f_minus_fopt"] = json_number(*e.f_minus_fopt);
  if (e.closed_loop) {
    nlohmann::json c = {{"best", point_record_json(e.closed_loop->best)}, {"references", nlohmann::json::object()}};
    for (const auto& ref : e.closed_loop->references) {
      nlohmann::json p = point_record_json(ref.point);
      p["description"] = ref.description;
      c["references"][ref.name] = std::move(p);
    }
    j["closed_loop"] = std::move(c);
  }
  if (e.suite && !e.study.is_null()) throw std::logic_error("result_json: a run with a suite and a study origin");
  if (e.suite) j["suite"] = suite_json(*e.suite);
  if (!e.study.is_null()) j["study"] = e.study;
  return j;
}
}  // namespace

nlohmann::json result_json(const RunResult& r, const RunExtras& extras) {
  const nlohmann::json extra = extras_json(extras);
  nlohmann::json j;
  j["format"] = "gaintune-run/1";
  j["algorithm"] = r.algorithm;
  j["optimizer"] = r.optimizer_spec;
  j["options"] = r.options;
  j["problem"] = r.problem;
  j["variables"] = r.variable_names;
  j["seed"] = r.seed;
  j["run"] = r.run;
  j["max_evals"] = r.max_evals;
  j["target"] = r.target ? json_number(*r.target) : nlohmann::json(nullptr);
  j["max_seconds"] = r.max_seconds ? json_number(*r.max_seconds) : nlohmann::json(nullptr);
  j["best_x"] = r.best_x;
  j["best_f"] = json_number(r.best_f);
  if (r.constrained) j["best_violation"] = json_number(r.best_violation);  // 0 = feasible
  j["evaluations"] = r.evaluations;
  j["stop"] = to_string(r.stop);
  j["stop_detail"] = r.stop_detail;
  j["notes"] = r.notes;
  nlohmann::json trace = nlohmann::json::array();
  for (const auto& t : r.trace)
    trace.push_back(r.constrained ? nlohmann::json{t.evals, json_number(t.best_f), json_number(t.violation)}
                                  : nlohmann::json{t.evals, json_number(t.best_f)});
  j["trace"] = trace;
  if (r.objective_names.size() > 1) {  // a front (docs/multiobjective.md): best_f is -hypervolume
    j["objectives"] = r.objective_names;
    j["reference_objectives"] = r.reference_objectives;
    j["hypervolume"] = json_number(r.hypervolume);
    j["igd_plus"] = r.igd_plus ? json_number(*r.igd_plus) : nlohmann::json(nullptr);
    j["epsilon"] = r.epsilon ? json_number(*r.epsilon) : nlohmann::json(nullptr);
    nlohmann::json archive = nlohmann::json::array();
    for (const auto& e : r.archive) {
      nlohmann::json a = {{"evaluation", e.evaluation}, {"x", e.x}};
      a["f"] = nlohmann::json::array();
      for (double v : e.f) a["f"].push_back(json_number(v));
      if (r.constrained) a["violation"] = json_number(e.violation);
      archive.push_back(std::move(a));
    }
    j["archive"] = std::move(archive);
  }
  for (const auto& [k, v] : extra.items()) j[k] = v;
  return j;
}

namespace {

/// The keys result_json writes from a RunResult; the rest of a result document is `extra`.
const std::vector<std::string> kSchemaKeys = {
    "format", "algorithm", "optimizer", "options", "problem", "variables", "seed", "run", "max_evals", "target",
    "max_seconds", "best_x", "best_f", "best_violation", "evaluations", "stop", "stop_detail", "notes", "trace",
    "objectives", "reference_objectives", "hypervolume", "igd_plus", "epsilon", "archive"};

/// A non-negative integer (files hold unsigned ones; documents built in memory may be signed).
bool is_count(const nlohmann::json& v) { return v.is_number_unsigned() || (v.is_number_integer() && v.get<long long>() >= 0); }

/// Reads typed values of one document, naming the key at fault.
struct Fields {
  const nlohmann::json& j;
  const std::string& where;
  [[noreturn]] void bad(const std::string& key, const std::string& why) const {
    throw InputError(where + ": key '" + key + "' " + why);
  }
  const nlohmann::json& at(const std::string& key) const {
    if (!j.contains(key)) bad(key, "is missing");
    return j.at(key);
  }
  std::string text(const std::string& key) const {
    const auto& v = at(key);
    if (!v.is_string()) bad(key, "is not a string");
    return v.get<std::string>();
  }
  std::uint64_t count(const std::string& key) const {
    const auto& v = at(key);
    if (!is_count(v)) bad(key, "is not a count");
    return v.get<std::uint64_t>();
  }
  /// A number; null (a non-finite value, json_number) reads as `null_value`.
  static double number(const nlohmann::json& v, double null_value, const Fields& f, const std::string& key) {
    if (v.is_null()) return null_value;
    if (!v.is_number()) f.bad(key, "holds a value that is not a number");
    return v.get<double>();
  }
  std::optional<double> optional_number(const std::string& key) const {
    const auto& v = at(key);
    if (v.is_null()) return std::nullopt;
    return number(v, 0.0, *this, key);
  }
  std::vector<double> numbers(const nlohmann::json& v, const std::string& key) const {
    if (!v.is_array()) bad(key, "is not a list of numbers");
    std::vector<double> out;
    for (const auto& e : v) out.push_back(number(e, std::numeric_limits<double>::infinity(), *this, key));
    return out;
  }
  std::vector<std::string> names(const std::string& key) const {
    const auto& v = at(key);
    if (!v.is_array()) bad(key, "is not a list of names");
    std::vector<std::string> out;
    for (const auto& e : v) {
      if (!e.is_string()) bad(key, "is not a list of names");
      out.push_back(e.get<std::string>());
    }
    return out;
  }
  std::map<std::string, std::string> texts(const std::string& key) const {
    const auto& v = at(key);
    if (!v.is_object()) bad(key, "is not an object of texts");
    std::map<std::string, std::string> out;
    for (const auto& [k, e] : v.items()) {
      if (!e.is_string()) bad(key + "." + k, "is not a string");
      out[k] = e.get<std::string>();
    }
    return out;
  }
};

StopReason stop_reason(const Fields& f) {
  const std::string s = f.text("stop");
  for (const StopReason r : {StopReason::none, StopReason::max_evals, StopReason::target_reached, StopReason::time_limit,
                             StopReason::converged, StopReason::failed})
    if (to_string(r) == s) return r;
  f.bad("stop", "is " + quote_text(s) + " (allowed: none, max_evals, target_reached, time_limit, converged, failed)");
}

void decode_front(const Fields& f, RunResult& r) {
  r.objective_names = f.names("objectives");
  if (r.objective_names.size() < 2) f.bad("objectives", "is not a list of two or more names");
  r.reference_objectives = f.numbers(f.at("reference_objectives"), "reference_objectives");
  r.hypervolume = Fields::number(f.at("hypervolume"), 0.0, f, "hypervolume");
  r.igd_plus = f.optional_number("igd_plus");
  r.epsilon = f.optional_number("epsilon");
  const auto& archive = f.at("archive");
  if (!archive.is_array()) f.bad("archive", "is not an array");
  for (std::size_t i = 0; i < archive.size(); ++i) {
    const auto& e = archive[i];
    const std::string at = "archive[" + std::to_string(i) + "]";
    if (!e.is_object()) f.bad(at, "is not an object");
    ParetoArchive::Entry p;
    if (!e.contains("evaluation") || !is_count(e.at("evaluation"))) f.bad(at + ".evaluation", "is not a count");
    p.evaluation = e.at("evaluation").get<std::size_t>();
    if (!e.contains("x") || !e.at("x").is_array() || e.at("x").size() != r.variable_names.size())
      f.bad(at + ".x", "is not a list of " + std::to_string(r.variable_names.size()) + " numbers");
    p.x = f.numbers(e.at("x"), at + ".x");
    if (!e.contains("f") || !e.at("f").is_array() || e.at("f").size() != r.objective_names.size())
      f.bad(at + ".f", "is not a list of " + std::to_string(r.objective_names.size()) + " objective values");
    p.f = f.numbers(e.at("f"), at + ".f");
    if (r.constrained) {
      if (!e.contains("violation")) f.bad(at + ".violation", "is missing");
      p.violation = Fields::number(e.at("violation"), std::numeric_limits<double>::infinity(), f, at + ".violation");
    }
    r.archive.push_back(std::move(p));
  }
}

/// The origin's identity block: a suite's {problem, optimizer, budget, seed}, or a study's tune
/// cell (an object with kind "tune"); at most one of them.
void check_blocks(const Fields& f) {
  if (f.j.contains("suite")) {
    const auto& s = f.j.at("suite");
    if (!s.is_object() || s.size() != 4 || !s.contains("problem") || !s.at("problem").is_string() || !s.contains("optimizer") ||
        !s.at("optimizer").is_string() || !s.contains("budget") || !is_count(s.at("budget")) || !s.contains("seed") ||
        !is_count(s.at("seed")))
      f.bad("suite", "is not a suite block {problem, optimizer, budget, seed}");
    if (f.j.contains("study")) f.bad("study", "and 'suite' both given (a run has one origin)");
  }
  if (f.j.contains("study") && (!f.j.at("study").is_object() || f.j.at("study").value("kind", "") != "tune"))
    f.bad("study", "is not a tune cell's study block");
}

/// A point record at `key` (point_record_json's inverse; null reads as NaN).
PointRecord decode_point(const nlohmann::json& p, const Fields& f, const std::string& key) {
  if (!p.is_object() || !p.contains("status") || !p.at("status").is_string())
    f.bad(key, "is not a point report {status, variables, parameters, metrics}");
  PointRecord out;
  out.status = p.at("status").get<std::string>();
  const std::pair<const char*, std::vector<std::pair<std::string, double>>*> lists[] = {
      {"variables", &out.variables}, {"parameters", &out.parameters}, {"metrics", &out.metrics}};
  for (const auto& [name, list] : lists) {
    const std::string at = key + "." + name;
    if (!p.contains(name) || !p.at(name).is_object()) f.bad(at, "is not an object of numbers by name");
    for (const auto& [k, v] : p.at(name).items())
      list->emplace_back(k, Fields::number(v, std::numeric_limits<double>::quiet_NaN(), f, at));
  }
  return out;
}

/// The typed blocks beyond the run (check_blocks has checked the origin's).
void decode_extras(const Fields& f, RunExtras& e) {
  const nlohmann::json& j = f.j;
  if (j.contains("suite")) {
    const auto& s = j.at("suite");
    e.suite = SuiteIdentity{s.at("problem").get<std::string>(), s.at("optimizer").get<std::string>(),
                            s.at("budget").get<std::uint64_t>(), s.at("seed").get<std::uint64_t>()};
  }
  if (j.contains("study")) e.study = j.at("study");
  if (j.contains("plugins")) {
    const auto& a = j.at("plugins");
    if (!a.is_array()) f.bad("plugins", "is not a list of {file, sha256, provides}");
    for (const auto& p : a) {
      if (!p.is_object() || p.size() != 3 || !p.contains("file") || !p.at("file").is_string() || !p.contains("sha256") ||
          !p.at("sha256").is_string() || !p.contains("provides") || !p.at("provides").is_array() ||
          !std::all_of(p.at("provides").begin(), p.at("provides").end(), [](const nlohmann::json& v) { return v.is_string(); }))
        f.bad("plugins", "holds an entry that is not {file, sha256, provides}");
      e.plugins.push_back({p.at("file").get<std::string>(), p.at("sha256").get<std::string>(),
                           p.at("provides").get<std::vector<std::string>>()});
    }
  }
  if (j.contains("inputs")) {
    const auto& a = j.at("inputs");
    if (!a.is_array()) f.bad("inputs", "is not a list of {file, sha256}");
    for (const auto& p : a) {
      if (!p.is_object() || p.size() != 2 || !p.contains("file") || !p.at("file").is_string() || !p.contains("sha256") ||
          !p.at("sha256").is_string())
        f.bad("inputs", "holds an entry that is not {file, sha256}");
      e.inputs.push_back({p.at("file").get<std::string>(), p.at("sha256").get<std::string>()});
    }
  }
  if (j.contains("f_minus_fopt"))
    e.f_minus_fopt = Fields::number(j.at("f_minus_fopt"), std::numeric_limits<double>::quiet_NaN(), f, "f_minus_fopt");
  if (!j.contains("closed_loop")) return;
  const auto& c = j.at("closed_loop");
  if (!c.is_object() || !c.contains("best") || !c.contains("references") || !c.at("references").is_object())
    f.bad("closed_loop", "is not a closed-loop block {best, references}");
  ClosedLoopRecord rec{decode_point(c.at("best"), f, "closed_loop.best"), {}};
  for (const auto& [name, p] : c.at("references").items()) {
    const std::string at = "closed_loop.references." + name;
    if (!p.is_object() || !p.contains("description") || !p.at("description").is_string()) f.bad(at, "has no description");
    rec.references.push_back({name, p.at("description").get<std::string>(), decode_point(p, f, at)});
  }
  e.closed_loop = std::move(rec);
}

}  // namespace

StoredResult decode_result(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object() || j.value("format", "") != "gaintune-run/1")
    throw InputError(where + ": not a gaintune result file (format gaintune-run/1 expected)");
  const Fields f{j, where};
  StoredResult out;
  if (j.value("status", "") == "not_applicable") {
    out.not_applicable = true;
    out.reason = f.text("reason");
    for (const auto& [k, v] : j.items())
      if (k != "format" && k != "status" && k != "reason") out.extra[k] = v;
    if (!out.block("study")) f.bad("study", "is missing (a cell that did not apply names its study cell)");
    check_blocks(f);
    return out;
  }
  RunResult& r = out.run;
  r.algorithm = f.text("algorithm");
  r.optimizer_spec = f.text("optimizer");
  r.options = f.texts("options");
  r.problem = f.text("problem");
  r.variable_names = f.names("variables");
  r.seed = f.count("seed");
  r.run = f.count("run");
  r.max_evals = f.count("max_evals");
  r.target = f.optional_number("target");
  r.max_seconds = f.optional_number("max_seconds");
  r.best_x = f.numbers(f.at("best_x"), "best_x");
  if (r.best_x.size() != r.variable_names.size()) f.bad("best_x", "does not hold one value per variable");
  r.best_f = Fields::number(f.at("best_f"), std::numeric_limits<double>::infinity(), f, "best_f");
  r.constrained = j.contains("best_violation");
  if (r.constrained) r.best_violation = Fields::number(j.at("best_violation"), std::numeric_limits<double>::infinity(), f, "best_violation");
  r.evaluations = f.count("evaluations");
  r.stop = stop_reason(f);
  r.stop_detail = f.text("stop_detail");
  r.notes = f.texts("notes");
  const auto& trace = f.at("trace");
  if (!trace.is_array()) f.bad("trace", "is not an array");
  for (const auto& t : trace) {
    const std::size_t width = r.constrained ? 3 : 2;
    if (!t.is_array() || t.size() != width || !is_count(t.at(0)))
      f.bad("trace", "holds an entry that is not [evaluations, best_f" + std::string(r.constrained ? ", violation]" : "]"));
    TracePoint p{t.at(0).get<std::size_t>(), Fields::number(t.at(1), std::numeric_limits<double>::infinity(), f, "trace"), 0.0};
    if (r.constrained) p.violation = Fields::number(t.at(2), std::numeric_limits<double>::infinity(), f, "trace");
    r.trace.push_back(p);
  }
  if (j.contains("objectives") || j.contains("archive")) decode_front(f, r);
  check_blocks(f);
  decode_extras(f, out.extras);
  for (const auto& [k, v] : j.items())
    if (std::find(kSchemaKeys.begin(), kSchemaKeys.end(), k) == kSchemaKeys.end()) out.extra[k] = v;
  return out;
}

nlohmann::json not_applicable_json(const nlohmann::json& identity, const std::string& reason) {
  return {{"format", "gaintune-run/1"}, {"study", identity}, {"status", "not_applicable"}, {"reason", reason}};
}

void write_not_applicable(RunDirectory& dir, const nlohmann::json& identity, const std::string& reason) {
  dir.check_targets({"result.json", "manifest.json"});
  const nlohmann::json manifest = {{"format", "gaintune-manifest/1"}, {"command", "run"}, {"seconds", 0.0}};
  dir.commit({{"result.json", not_applicable_json(identity, reason).dump(1) + "\n"}, {"manifest.json", manifest.dump(1) + "\n"}});
}

std::string trace_csv(const RunResult& r) {
  std::string out = r.constrained ? "evaluations,best_f,violation\n" : "evaluations,best_f\n";
  auto row = [&](std::size_t evals, double f, double v) {
    out += std::to_string(evals) + "," + format_exact(f) + (r.constrained ? "," + format_exact(v) : "") + "\n";
  };
  for (const auto& t : r.trace) row(t.evals, t.best_f, t.violation);
  if (r.trace.empty() || r.trace.back().evals != r.evaluations)  // each run ends with its last evaluation
    row(r.evaluations, r.best_f, r.best_violation);
  return out;
}

namespace {

/// The files of a unit, refused (InputError) when one is larger than the reader accepts: the
/// writer and the reader agree on kMaxRunFileBytes, so nothing is written that is never read.
void commit_checked(RunDirectory& dir, const std::vector<std::pair<std::string, std::string>>& files) {
  for (const auto& [name, content] : files)
    if (content.size() > kMaxRunFileBytes) {
      char size[64];
      std::snprintf(size, sizeof size, "%.1f MiB", static_cast<double>(content.size()) / 1048576.0);
      throw InputError(quote_path((dir.path() / name).string()) + " would have " + size + ", over the " +
                       std::to_string(kMaxRunFileBytes >> 20) + " MiB a run file may have (fewer points, or a larger every= for series)");
    }
  dir.commit(files);
}

}  // namespace

namespace {
std::string evaluations_csv(const RunResult& r) {
  // One f column, or f1..fm for a front problem's m objectives.
  const std::size_t m = std::max<std::size_t>(1, r.objective_names.size());
  const std::size_t n = r.evaluation_f.size() / m, d = n && !r.evaluation_x.empty() ? r.evaluation_x.size() / n : 0;
  std::string out = "evaluation";
  if (m == 1) out += ",f";
  for (std::size_t k = 0; k < m && m > 1; ++k) out += ",f" + std::to_string(k + 1);
  for (std::size_t k = 0; k < d; ++k) out += ",x" + std::to_string(k);
  out += "\n";
  for (std::size_t i = 0; i < n; ++i) {
    out += std::to_string(i + 1);
    for (std::size_t k = 0; k < m; ++k) out += "," + format_exact(r.evaluation_f[i * m + k]);
    for (std::size_t k = 0; k < d; ++k) out += "," + format_exact(r.evaluation_x[i * d + k]);
    out += "\n";
  }
  return out;
}
}  // namespace

void write_run(RunDirectory& dir, const RunResult& r, const RunExtras& extras, const RunManifest& manifest) {
  std::vector<std::pair<std::string, std::string>> files{{kRunFiles[0], result_json(r, extras).dump(1) + "\n"},
                                                         {kRunFiles[1], trace_csv(r)},
                                                         {kRunFiles[2], manifest_json(manifest).dump(1) + "\n"}};
  if (!r.evaluation_f.empty()) files.insert(files.begin() + 2, {kEvaluationsFile, evaluations_csv(r)});
  commit_checked(dir, files);
}

RecordedEvaluations read_evaluations(const std::filesystem::path& dir, const std::string& what) {
  const auto file = dir / kEvaluationsFile;
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw InputError(what + ": " + quote_path(dir.string()) + " recorded no evaluations (run it with record_evaluations = true: docs/bbob.md)");
  const std::string text = read_text_file(file.string(), what, kMaxRunFileBytes, false);
  RecordedEvaluations out;
  std::size_t line_no = 0, start = 0, columns = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    const std::string line = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    start = end == std::string::npos ? text.size() : end + 1;
    ++line_no;
    const auto cells = split(line, ',');
    const std::string where = what + ": " + quote_path(file.string()) + ":" + std::to_string(line_no);
    if (line_no == 1) {
      if (cells.size() < 2 || cells[0] != "evaluation" || (cells[1] != "f" && cells[1] != "f1")) throw InputError(where + ": not an evaluations file");
      columns = cells.size();
      if (cells[1] == "f1")
        while (out.objectives < columns - 1 && cells[out.objectives + 1] == "f" + std::to_string(out.objectives + 1)) ++out.objectives;
      out.dimension = columns - 1 - out.objectives;
      continue;
    }
    if (cells.size() != columns) throw InputError(where + ": " + std::to_string(cells.size()) + " values, " + std::to_string(columns) + " expected");
    if (parse_double(cells[0], where) != static_cast<double>(line_no - 1)) throw InputError(where + ": evaluations out of order");
    for (std::size_t k = 1; k <= out.objectives; ++k) out.f.push_back(parse_double(cells[k], where));
    for (std::size_t k = 1 + out.objectives; k < columns; ++k) out.x.push_back(parse_double(cells[k], where));
  }
  return out;
}

namespace {

nlohmann::json read_json(const std::filesystem::path& file, const std::string& what) {
  try {
    return nlohmann::json::parse(read_text_file(file.string(), what, kMaxRunFileBytes, false));
  } catch (const nlohmann::json::exception&) {
    throw InputError(what + ": " + quote_path(file.string()) + ": not JSON");
  }
}

void require_complete(const std::filesystem::path& dir, const std::string& what) {
  check_real_directory(dir, what);  // "does not exist", "is a regular file, not a directory"
  check_no_links(dir, what);
  if (!is_complete_run(dir))
    throw InputError(what + ": " + quote_path(dir.string()) + ": not complete (no COMPLETE marker matching its files)");
}

}  // namespace

void check_no_links(const std::filesystem::path& dir, const std::string& what) {
  // A link among a run's files would make another file (or another run's) read as this run's.
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (entry.is_symlink(ec))
      throw InputError(what + ": " + quote_path(entry.path().string()) + ": is a symbolic link; a run's files are regular files (remove it)");
}

StoredRun read_run(const std::filesystem::path& dir, const std::string& what) {
  require_complete(dir, what);
  StoredRun run{dir, read_json(dir / "result.json", what), read_json(dir / "manifest.json", what), {}};
  run.decoded = decode_result(run.result, what + ": " + quote_path((dir / "result.json").string()));
  return run;
}

void write_cell(RunDirectory& dir, const nlohmann::json& cell, const nlohmann::json& manifest) {
  commit_checked(dir, {{kCellFile, cell.dump(1) + "\n"}, {"manifest.json", manifest.dump(1) + "\n"}});
}

StoredRun read_cell(const std::filesystem::path& dir, const std::string& what) {
  require_complete(dir, what);
  return {dir, read_json(dir / kCellFile, what), read_json(dir / "manifest.json", what), {}};
}

}  // namespace gaintune::results
