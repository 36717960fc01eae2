// `gaintune run SUITE.toml`: every run of a suite, resumable (suites/runner.hpp).
#include "cli/cli.hpp"
#include "suites/runner.hpp"
#include "suites/suite.hpp"

namespace gaintune::cli {

Action add_run(CLI::App& app) {
  struct Args {
    std::string suite, out;
    std::uint64_t threads = 0, pool = static_cast<std::uint64_t>(RunnerOptions{}.pool);
    bool resume = false, quiet = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("run", "Run an experiment suite (problems x optimizers x budgets x seeds) from a TOML file");
  cmd->add_option("suite", a->suite, "the suite file (docs/experiments.md; e.g. experiments/demo.toml)")
      ->required()
      ->type_name("SUITE.toml");
  cmd->add_option("--out", a->out, "output directory (default: the suite's `output`)")->type_name("DIR");
  add_uint_flag(cmd, "--threads", a->threads, 0, 1024, "threads (0 = all cores); results do not depend on it");
  add_uint_flag(cmd, "--pool", a->pool, 1, 256,
                "runs per thread evaluated together as one batch (1 = each run alone); results do not depend on it");
  cmd->add_flag("--resume", a->resume, "skip the runs that are complete; refuse if the suite changed");
  cmd->add_flag("--quiet", a->quiet, "no progress on stderr");
  return [a](std::ostream& out, std::ostream&) {
    const Suite suite = load_suite(a->suite);  // every error before any run
    RunnerOptions o;
    o.out = a->out;
    o.threads = static_cast<int>(a->threads);
    o.pool = static_cast<int>(a->pool);
    o.resume = a->resume;
    o.quiet = a->quiet;
    o.command_line = current_command_line();
    return run_suite(suite, o, out);
  };
}

}  // namespace gaintune::cli
