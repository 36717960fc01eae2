// `gaintune rerun RESULT.json --out DIR`: repeats a run from its result file alone. The file
// names the problem and the optimizer by canonical spec strings (every parameter and option),
// so the rerun's result.json is byte-identical to the original (for any thread count).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <tuple>

#include "util/files.hpp"
#include "core/error.hpp"
#include "core/registry.hpp"
#include "cli/cli.hpp"
#include "resultstore/run_files.hpp"
#include "suites/inputs.hpp"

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
  const results::StoredResult res = results::decode_result(read_json_file(a.file, "rerun", where), where);
  if (res.not_applicable) throw InputError(where + ": a study cell that did not apply (" + res.reason + "): nothing to repeat");
  const RunResult& r = res.run;
  RunRequest req;
  req.label = "rerun";
  req.problem = r.problem;
  std::tie(req.optimizer, req.options) = OptimizerRegistry::split_spec(r.optimizer_spec);
  req.seed = r.seed;
  req.run = r.run;
  req.max_evals = r.max_evals;
  req.target = r.target;
  req.max_seconds = r.max_seconds;
  // A suite's run or a study's tune cell: the identity block is part of the result repeated.
  ensure_plugins(res.extras.plugins, where);  // the problem and optimizer may come from plugins
  ensure_inputs(res.extras.inputs, where);    // and the problem may read files
  req.suite = res.extras.suite;
  req.study = res.extras.study;
  req.plugins = res.extras.plugins;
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
