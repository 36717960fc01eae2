#include "resultstore/run_files.hpp"

#include <limits>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/json_number.hpp"
#include "core/parse.hpp"

namespace gaintune::results {

nlohmann::json result_json(const RunResult& r, const nlohmann::json& extra) {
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
  if (extra.is_object())
    for (const auto& [k, v] : extra.items()) j[k] = v;
  return j;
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

void write_run(RunDirectory& dir, const RunResult& r, const nlohmann::json& extra, const nlohmann::json& manifest) {
  dir.commit({{kRunFiles[0], result_json(r, extra).dump(1) + "\n"},
              {kRunFiles[1], trace_csv(r)},
              {kRunFiles[2], manifest.dump(1) + "\n"}});
}

namespace {

nlohmann::json read_json(const std::filesystem::path& file, const std::string& what) {
  try {
    return nlohmann::json::parse(read_text_file(file.string(), what, 64u << 20, false));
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
  return {dir, read_json(dir / "result.json", what), read_json(dir / "manifest.json", what)};
}

std::optional<StoredFront> decode_front(const StoredRun& run, const std::string& what) {
  const nlohmann::json& j = run.result;
  const std::string file = what + ": " + quote_path((run.dir / "result.json").string());
  const bool has_objectives = j.is_object() && j.contains("objectives"), has_archive = j.is_object() && j.contains("archive");
  if (!has_objectives && !has_archive) return std::nullopt;
  auto bad = [&](const std::string& field, const std::string& why) -> InputError { return InputError(file + ": " + field + ": " + why); };
  if (!has_objectives) throw bad("objectives", "missing (the file has an archive)");
  if (!has_archive) throw bad("archive", "missing (the file has objectives)");
  StoredFront out;
  const auto& names = j.at("objectives");
  if (!names.is_array() || names.size() < 2) throw bad("objectives", "not a list of two or more names");
  for (const auto& n : names) {
    if (!n.is_string()) throw bad("objectives", "not a list of names");
    out.objectives.push_back(n.get<std::string>());
  }
  const auto& archive = j.at("archive");
  if (!archive.is_array()) throw bad("archive", "not an array");
  const std::size_t d = j.contains("variables") && j.at("variables").is_array() ? j.at("variables").size() : 0;
  for (std::size_t i = 0; i < archive.size(); ++i) {
    const auto& e = archive[i];
    const std::string at = "archive[" + std::to_string(i) + "]";
    if (!e.is_object()) throw bad(at, "not an object");
    ArchivePoint p;
    if (!e.contains("evaluation") || !e.at("evaluation").is_number_unsigned()) throw bad(at + ".evaluation", "not a count");
    p.evaluation = e.at("evaluation").get<std::size_t>();
    if (!e.contains("x") || !e.at("x").is_array() || (d && e.at("x").size() != d))
      throw bad(at + ".x", "not a list of " + std::to_string(d) + " numbers");
    for (const auto& v : e.at("x")) {
      if (!v.is_number()) throw bad(at + ".x", "holds a value that is not a number");
      p.x.push_back(v.get<double>());
    }
    if (!e.contains("f") || !e.at("f").is_array() || e.at("f").size() != out.objectives.size())
      throw bad(at + ".f", "not a list of " + std::to_string(out.objectives.size()) + " objective values");
    for (const auto& v : e.at("f")) {
      if (!v.is_number() && !v.is_null()) throw bad(at + ".f", "holds a value that is not a number");
      p.f.push_back(v.is_number() ? v.get<double>() : std::numeric_limits<double>::infinity());
    }
    if (e.contains("violation")) {
      if (!e.at("violation").is_number()) throw bad(at + ".violation", "not a number");
      p.violation = e.at("violation").get<double>();
    }
    out.archive.push_back(std::move(p));
  }
  return out;
}

void write_cell(RunDirectory& dir, const nlohmann::json& cell, const nlohmann::json& manifest) {
  dir.commit({{kCellFile, cell.dump(1) + "\n"}, {"manifest.json", manifest.dump(1) + "\n"}});
}

StoredRun read_cell(const std::filesystem::path& dir, const std::string& what) {
  require_complete(dir, what);
  return {dir, read_json(dir / kCellFile, what), read_json(dir / "manifest.json", what)};
}

}  // namespace gaintune::results
