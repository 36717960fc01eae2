// `gaintune report DIR`: a suite's report from its result files alone (suites/report.hpp).
#include <memory>
#include <ostream>

#include "cli/cli.hpp"
#include "core/error.hpp"
#include "suites/report.hpp"

namespace gaintune::cli {

Action add_report(CLI::App& app) {
  struct Args {
    std::string dir, out, ioh, coco;
    bool quiet = false, coco_only = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("report", "Statistics, tables and figures of a suite's results (report.html)");
  cmd->add_option("dir", a->dir, "a suite's output directory (gaintune run ... --out DIR)")->required()->type_name("DIR");
  cmd->add_option("--out", a->out, "report directory (default DIR/report)")->type_name("REPORT_DIR");
  cmd->add_option("--ioh", a->ioh, "also export the traces in IOHprofiler format into this directory")->type_name("IOH_DIR");
  cmd->add_option("--coco", a->coco, "also write COCO's data format (bbob-new2, for cocopp) of the bbob runs, one folder per optimizer (docs/bbob.md)")
      ->type_name("COCO_DIR");
  cmd->add_flag("--coco-only", a->coco_only, "with --coco: write only COCO's data, no report (a large suite's figures take long)");
  cmd->add_flag("--quiet", a->quiet, "no progress on stderr");
  return [a](std::ostream& out, std::ostream&) {
    if (a->coco_only && a->coco.empty()) throw InputError("--coco-only: needs --coco COCO_DIR");
    if (a->coco_only && (!a->out.empty() || !a->ioh.empty())) throw InputError("--coco-only: writes no report (leave out --out and --ioh)");
    return run_report(a->dir, a->out, a->ioh, a->quiet, out, a->coco, a->coco_only);
  };
}

}  // namespace gaintune::cli
