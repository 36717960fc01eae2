#include "resultstore/run_files.hpp"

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
    return nlohmann::json::parse(read_text_file(file.string(), what));
  } catch (const nlohmann::json::exception&) {
    throw InputError(what + ": " + quote_path(file.string()) + ": not JSON");
  }
}

void require_complete(const std::filesystem::path& dir, const std::string& what) {
  if (!is_complete_run(dir))
    throw InputError(what + ": " + quote_path(dir.string()) + ": not complete (no COMPLETE marker matching its files)");
}

}  // namespace

StoredRun read_run(const std::filesystem::path& dir, const std::string& what) {
  require_complete(dir, what);
  return {dir, read_json(dir / "result.json", what), read_json(dir / "manifest.json", what)};
}

void write_cell(RunDirectory& dir, const nlohmann::json& cell, const nlohmann::json& manifest) {
  dir.commit({{kCellFile, cell.dump(1) + "\n"}, {"manifest.json", manifest.dump(1) + "\n"}});
}

StoredRun read_cell(const std::filesystem::path& dir, const std::string& what) {
  require_complete(dir, what);
  return {dir, read_json(dir / kCellFile, what), read_json(dir / "manifest.json", what)};
}

}  // namespace gaintune::results
