// `gaintune rerun RESULT.json --out DIR`: repeats a run from its result file alone. The file
// names the problem and the optimizer by canonical spec strings (every parameter and option),
// so the rerun's result.json is byte-identical to the original (for any thread count).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <tuple>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/registry.hpp"
#include "experiments/cli.hpp"

namespace gaintune::cli {
namespace {

struct RerunArgs {
  std::string file, out;
  std::uint64_t threads = 1;
  bool quiet = false;
};

int run_rerun(const RerunArgs& given, std::ostream& out) {
  RerunArgs a = given;
  // A run's folder stands for its result.json (the file rerun reads).
  std::error_code ec;
  if (!a.file.empty() && a.file.find('\0') == std::string::npos && std::filesystem::is_directory(a.file, ec) &&
      !std::filesystem::is_symlink(a.file, ec))
    a.file = (std::filesystem::path(a.file) / "result.json").string();
  const std::string where = "rerun: " + quote_path(a.file);
  const nlohmann::json j = read_json_file(a.file, "rerun", where);
  if (!j.is_object() || j.value("format", "") != "gaintune-run/1")
    throw InputError(where + ": not a gaintune result file (format gaintune-run/1 expected)");
  auto need = [&](const char* key, nlohmann::json::value_t type) -> const nlohmann::json& {
    if (!j.contains(key)) throw InputError(where + ": key '" + key + "' is missing");
    const auto& v = j.at(key);
    const bool ok = type == nlohmann::json::value_t::number_unsigned ? v.is_number_unsigned() : v.type() == type;
    if (!ok) throw InputError(where + ": key '" + key + "' has the wrong type");
    return v;
  };
  RunRequest req;
  req.label = "rerun";
  req.problem = need("problem", nlohmann::json::value_t::string).get<std::string>();
  std::tie(req.optimizer, req.options) =
      OptimizerRegistry::split_spec(need("optimizer", nlohmann::json::value_t::string).get<std::string>());
  req.seed = need("seed", nlohmann::json::value_t::number_unsigned).get<std::uint64_t>();
  req.run = need("run", nlohmann::json::value_t::number_unsigned).get<std::uint64_t>();
  req.max_evals = need("max_evals", nlohmann::json::value_t::number_unsigned).get<std::uint64_t>();
  for (const char* key : {"target", "max_seconds"}) {
    if (!j.contains(key) || j.at(key).is_null()) continue;
    if (!j.at(key).is_number()) throw InputError(where + ": key '" + std::string(key) + "' has the wrong type");
    (std::string(key) == "target" ? req.target : req.max_seconds) = j.at(key).get<double>();
  }
  if (j.contains("suite")) {  // a suite's run: the block is part of the result being repeated
    const auto& s = j.at("suite");
    if (!s.is_object() || s.size() != 4 || !s.contains("problem") || !s.at("problem").is_string() || !s.contains("optimizer") ||
        !s.at("optimizer").is_string() || !s.contains("budget") || !s.at("budget").is_number_unsigned() || !s.contains("seed") ||
        !s.at("seed").is_number_unsigned())
      throw InputError(where + ": key 'suite' is not a suite block {problem, optimizer, budget, seed}");
    req.block_name = "suite";
    req.block = s;
  } else if (j.contains("study")) {  // a study's tune cell (docs/experiments.md, "Studies")
    if (!j.at("study").is_object() || j.at("study").value("kind", "") != "tune")
      throw InputError(where + ": key 'study' is not a tune cell's study block");
    req.block_name = "study";
    req.block = j.at("study");
  }
  req.threads = static_cast<int>(a.threads);
  req.out = a.out;
  req.quiet = a.quiet;
  return execute_run(req, out);
}

}  // namespace

Action add_rerun(CLI::App& app) {
  auto a = std::make_shared<RerunArgs>();
  auto* cmd = app.add_subcommand("rerun", "Repeat a run from its result.json (byte-identical result)");
  cmd->add_option("file", a->file, "a result.json written by tune, run or rerun, or the run's folder")->required()->type_name("RESULT.json");
  cmd->add_option("--out", a->out, "directory for the new result files")->required();
  add_uint_flag(cmd, "--threads", a->threads, 0, 1024, "evaluation threads (0 = all cores); results do not depend on it");
  cmd->add_flag("--quiet", a->quiet, "no progress on stderr");
  return [a](std::ostream& out, std::ostream&) { return run_rerun(*a, out); };
}

}  // namespace gaintune::cli
