// `gaintune rerun RESULT.json --out DIR`: repeats a run from its result file alone. The file
// names the problem and the optimizer by canonical spec strings (every parameter and option),
// so the rerun's result.json is byte-identical to the original (for any thread count).
#include <filesystem>

#include "cli/cli.hpp"
#include "suites/run_driver.hpp"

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
  RunRequest req = rerun_request(a.file);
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
