// Reliability of the command line against bad files and hostile paths (docs/experiments.md,
// "Bad input"): outputs only as regular files under the directory named, resources refused
// before anything runs, no crash or hang on a bad file, validation that names what is wrong.
// Every case: exit status 2, one line "gaintune: error: ...", and no pre-existing file changed.
#include <catch2/catch.hpp>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <nlohmann/json.hpp>

#include "util/files.hpp"
#include "core/parse.hpp"
#include "core/registry.hpp"
#include "resultstore/run_dir.hpp"
#include "tests/cli_test_util.hpp"

namespace fs = std::filesystem;
using cli_test::cli;
using cli_test::expect_refused;
using cli_test::one_line;
using cli_test::read;
using cli_test::temp_dir;

namespace {

/// Every regular file under `root` (not following links) with its content.
std::map<std::string, std::string> snapshot(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const auto st = it->symlink_status();
    if (fs::is_regular_file(st)) files[fs::relative(it->path(), root).string()] = read(it->path());
    if (fs::is_symlink(st)) files[fs::relative(it->path(), root).string()] = "-> " + fs::read_symlink(it->path()).string();
    if (fs::is_fifo(st)) files[fs::relative(it->path(), root).string()] = "fifo";
  }
  return files;
}


/// A small finished suite (sphere, two optimizers, 3 seeds) in `dir`.
void small_suite(const fs::path& dir, const fs::path& file) {
  { std::ofstream(file) << "name = \"small\"\nbudget = 40\nseeds = 3\n[[problems]]\nlabel = \"sph\"\nspec = \"sphere:dim=2\"\n"
                           "[[optimizers]]\nname = \"random\"\n[[optimizers]]\nname = \"cmaes\"\n"; }
  REQUIRE(cli({"run", file.string(), "--out", dir.string(), "--quiet"}).status == 0);
}

}  // namespace

TEST_CASE("outputs: report figures and files only as regular files, staged and installed as a unit", "[cli][reliability]") {
  const auto root = temp_dir("gaintune_rel_report");
  const auto suite = root / "suite";
  small_suite(suite, root / "s.toml");
  const auto victim = root / "victim.txt";
  { std::ofstream(victim) << "not a figure\n"; }
  // A symlink, a FIFO or a directory in a figure's (or a document's) place: refused before
  // anything is written, the link's target untouched, no report file created.
  for (const std::string kind : {"symlink", "fifo", "dir"}) {
    for (const std::string name : {"p0_final.png", "report.html"}) {
      INFO(kind << " at " << name);
      const auto rep = root / ("rep_" + kind + "_" + name);
      fs::create_directories(rep);
      if (kind == "symlink") fs::create_symlink(victim, rep / name);
      if (kind == "fifo") REQUIRE(::mkfifo((rep / name).c_str(), 0644) == 0);
      if (kind == "dir") fs::create_directories(rep / name);
      const auto before = snapshot(root);
      expect_refused({"report", suite.string(), "--out", rep.string(), "--quiet"}, name);
      CHECK(snapshot(root) == before);
      CHECK(read(victim) == "not a figure\n");
    }
  }
  // A whole report, then a second one over it: every file replaced in place, no staging left.
  const auto rep = root / "rep_ok";
  REQUIRE(cli({"report", suite.string(), "--out", rep.string(), "--quiet"}).status == 0);
  for (const char* f : {"report.json", "report.md", "report.html", "p0_convergence.png", "p0_ecdf.png", "p0_final.png"})
    CHECK(fs::is_regular_file(fs::symlink_status(rep / f)));
  REQUIRE(cli({"report", suite.string(), "--out", rep.string(), "--quiet"}).status == 0);
  for (const auto& e : fs::directory_iterator(rep)) CHECK(e.path().filename().string().find(".staging") == std::string::npos);
  // Symlinked directories: the suite, the report's --out and --ioh are refused; nothing is
  // written through them.
  const auto real = root / "real";
  fs::create_directories(real);
  fs::create_symlink(real, root / "link_out");
  fs::create_symlink(suite, root / "link_suite");
  expect_refused({"report", (root / "link_suite").string(), "--out", (root / "r2").string(), "--quiet"}, "not a directory");
  expect_refused({"report", suite.string(), "--out", (root / "link_out").string(), "--quiet"}, "not a directory");
  expect_refused({"report", suite.string(), "--out", (root / "r3").string(), "--ioh", (root / "link_out").string(), "--quiet"},
                 "--ioh");
  expect_refused({"tune", "--problem", "sphere", "--budget", "10", "--out", (root / "link_out").string()}, "not a directory");
  expect_refused({"run", (root / "s.toml").string(), "--out", (root / "link_out").string(), "--quiet"}, "not a directory");
  CHECK(fs::is_empty(real));
  CHECK_FALSE(fs::exists(root / "r2"));
  fs::remove_all(root);
}

TEST_CASE("outputs: tune and rerun never replace a finished run or write into a suite", "[cli][reliability]") {
  const auto root = temp_dir("gaintune_rel_tune");
  const auto suite = root / "suite";
  small_suite(suite, root / "s.toml");
  const auto run_dir = suite / "runs/sph/random/b40/s1";
  const auto before = snapshot(suite);
  expect_refused({"tune", "--problem", "sphere:dim=2", "--budget", "10", "--out", suite.string(), "--quiet"}, "holds a finished run");
  expect_refused({"tune", "--problem", "sphere:dim=2", "--budget", "10", "--out", run_dir.string(), "--quiet"}, "holds a finished run");
  expect_refused({"rerun", (run_dir / "result.json").string(), "--out", run_dir.string(), "--quiet"}, "holds a finished run");
  // A run folder of the suite without its marker is still the suite's.
  const auto fresh = suite / "runs/sph/random/b40/s9";
  expect_refused({"tune", "--problem", "sphere:dim=2", "--budget", "10", "--out", fresh.string(), "--quiet"},
                 "lies inside the suite output");
  CHECK(snapshot(suite) == before);
  CHECK_FALSE(fs::exists(fresh));
  // A suite directory whose manifest is missing (a killed suite) is still a suite.
  fs::remove(suite / gaintune::kCompleteMarker);
  expect_refused({"tune", "--problem", "sphere:dim=2", "--budget", "10", "--out", suite.string(), "--quiet"}, "holds a suite");
  fs::remove_all(root);
}

TEST_CASE("resources: refused before anything runs or is written", "[cli][reliability]") {
  const auto root = temp_dir("gaintune_rel_mem");
  const auto out = root / "out";
  // PVTOL's signal grids: 501 scenarios x 300 s would be about 29 GB.
  expect_refused({"tune", "--problem", "pvtol:scenarios=500,horizon=300", "--budget", "10", "--max-memory", "1", "--out", out.string()},
                 "problem pvtol: needs about");
  expect_refused({"tune", "--problem", "pvtol:scenarios=500,horizon=300", "--budget", "10", "--out", out.string()},
                 "over the limit of 4096 MiB");
  expect_refused({"simulate", "--problem", "pvtol:scenarios=500,horizon=300"}, "problem pvtol: needs about");
  // The nominal problem fits, but not in 1 MiB: the run's check counts the problem's grids.
  expect_refused({"tune", "--problem", "pvtol", "--budget", "10", "--max-memory", "1", "--out", out.string()},
                 "problem pvtol: needs about 5 MiB (estimate), over the limit of 1 MiB");
  // Swarms: spso2011's informant lists are estimated; K may not exceed the swarm.
  expect_refused({"tune", "--problem", "sphere:dim=2", "--optimizer", "spso2011", "--opt", "population=100000",
                  "--opt", "neighbours=100000", "--budget", "200000", "--max-memory", "1000", "--out", out.string()},
                 "optimizer spso2011: needs about");
  expect_refused({"tune", "--problem", "sphere:dim=2", "--optimizer", "spso2011", "--opt", "population=10", "--opt", "neighbours=11",
                  "--out", out.string()},
                 "'neighbours': 11 informants for a swarm of 10");
  CHECK_FALSE(fs::exists(out));
  // A suite of 10^8 runs: refused at validation, no lock or copy of the suite left behind.
  { std::ofstream(root / "huge.toml") << "budgets = [10, 20, 30, 40, 50, 60, 70, 80, 90, 100]\nseeds = 100000\n"
                                         "[[problems]]\nspec = \"sphere:dim=2\"\n"
                                         "[[problems]]\nlabel = \"b\"\nspec = \"sphere:dim=3\"\n"
                                         "[[optimizers]]\nname = \"random\"\n"; }
  expect_refused({"run", (root / "huge.toml").string(), "--out", out.string(), "--quiet"}, "the suite has 2000000 runs");
  CHECK_FALSE(fs::exists(out));
  fs::remove_all(root);
}

TEST_CASE("simulate --points --series streams its lines in order, equal to the points one at a time", "[cli][reliability]") {
  const auto root = temp_dir("gaintune_rel_points");
  { std::ofstream(root / "p.json") << "[{\"b1\": 8}, {\"b1\": 9}, {\"b1\": 10}, {\"b1\": 11}, {\"b1\": 12}, {\"b1\": 13}, {\"b1\": 14}]"; }
  const auto r = cli({"simulate", "--problem", "pvtol:horizon=1,gains=paper", "--points", (root / "p.json").string(), "--series",
                      "run", "--every", "100", "--threads", "2"});
  REQUIRE(r.status == 0);
  std::istringstream lines(r.out);
  std::string line;
  int k = 0;
  for (; std::getline(lines, line); ++k) {
    const auto j = nlohmann::json::parse(line);
    CHECK(j.at("variables").at("b1") == 8 + k);
    CHECK(j.at("series").at("rows").size() == 11u);
    const auto one = cli({"simulate", "--problem", "pvtol:horizon=1,gains=paper", "--point", "b1=" + std::to_string(8 + k), "--json"});
    CHECK(nlohmann::json::parse(one.out).at("metrics") == j.at("metrics"));
  }
  CHECK(k == 7);
  fs::remove_all(root);
}

TEST_CASE("bad files: no crash, no hang, one line naming the file and the key", "[cli][reliability]") {
  const auto root = temp_dir("gaintune_rel_files");
  const auto fifo = root / "fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  const auto out = root / "out";
  // Plugins: a truncated shared object, text, a directory, a FIFO.
  const char* example = GAINTUNE_TEST_PLUGIN;
  {
    const std::string so = read(example);
    REQUIRE(so.size() > 20000);
    { std::ofstream(root / "truncated.so", std::ios::binary) << so.substr(0, so.size() / 3); }
    { std::ofstream(root / "header_only.so", std::ios::binary) << so.substr(0, 64); }
    expect_refused({"--plugin", (root / "truncated.so").string(), "optimizers"}, "a truncated file?");
    expect_refused({"--plugin", (root / "header_only.so").string(), "optimizers"}, "a truncated file?");
    { std::ofstream(root / "suite_plugin.toml") << "budget = 10\nseeds = 1\n[[problems]]\nspec = \"sphere\"\n[[optimizers]]\n"
                                                   "name = \"de\"\nplugin = \"truncated.so\"\n"; }
    expect_refused({"run", (root / "suite_plugin.toml").string(), "--out", out.string()}, "key 'optimizers[0].plugin'");
  }
  { std::ofstream(root / "text.so") << "#!/bin/sh\necho hello\n"; }
  expect_refused({"--plugin", (root / "text.so").string(), "optimizers"}, "no ELF header");
  expect_refused({"--plugin", root.string(), "optimizers"}, "is a directory, not a shared object");
  expect_refused({"--plugin", fifo.string(), "optimizers"}, "is a FIFO, not a shared object");
  // Every file read: a FIFO is refused at once (the test would hang otherwise).
  expect_refused({"run", fifo.string(), "--out", out.string()}, "is a FIFO, not a regular file");
  expect_refused({"rerun", fifo.string(), "--out", out.string()}, "is a FIFO, not a regular file");
  expect_refused({"compare", fifo.string()}, "is a FIFO, not a regular file");
  expect_refused({"simulate", "--points", fifo.string()}, "is a FIFO, not a regular file");
  expect_refused({"tune", "--problem", "sphere", "--opt-file", fifo.string(), "--out", out.string()}, "is a FIFO");
  // JSON that cannot be represented: named by file and key.
  const auto json_case = [&](const std::string& name, const std::string& text) {
    const auto f = root / name;
    std::ofstream(f) << text;
    return f.string();
  };
  const auto big = json_case("big.json", R"({"comparisons": [{"name": "x", "a": [1e400, 2], "b": [1, 2]}]})");
  expect_refused({"compare", big}, "compare: '" + big + "': key 'a': a number outside the range of a double");
  const auto yes = json_case("yes.json", R"({"comparisons": [{"name": "x", "a": [1, 2], "b": [1, 2], "paired": "yes"}]})");
  expect_refused({"compare", yes}, "comparisons[0].paired: expected true or false");
  const auto dup = json_case("dup.json", R"({"comparisons": [{"name": "x", "a": [1, 2], "a": [3, 4], "b": [1, 2]}]})");
  expect_refused({"compare", dup}, "compare: '" + dup + "': key 'a' is given twice in one object");
  const auto dup_points = json_case("dup_points.json", R"([{"b1": 1, "b1": 2}])");
  expect_refused({"simulate", "--problem", "pvtol:gains=paper", "--points", dup_points}, "key 'b1' is given twice");
  const auto dup_result = json_case("dup_result.json", R"({"format": "gaintune-run/1", "seed": 1, "seed": 2})");
  expect_refused({"rerun", dup_result, "--out", out.string()}, "key 'seed' is given twice");
  CHECK_FALSE(fs::exists(out));
  fs::remove_all(root);
}

TEST_CASE("validation says what is wrong", "[cli][reliability]") {
  const auto root = temp_dir("gaintune_rel_valid");
  const auto out = root / "out";
  // A label longer than a directory name allows: refused at validation, nothing created.
  const std::string long_label(240, 'a');
  { std::ofstream(root / "long.toml") << "budget = 10\nseeds = 1\n[[problems]]\nlabel = \"" << long_label
                                      << "\"\nspec = \"sphere\"\n[[optimizers]]\nname = \"random\"\n"; }
  expect_refused({"run", (root / "long.toml").string(), "--out", out.string()}, "a label of 240 characters; at most 200");
  // targets.count: the documented range [2, 1000], both ends accepted.
  for (const auto& [count, ok] : std::vector<std::pair<int, bool>>{{1, false}, {2, true}, {1000, true}, {1001, false}}) {
    INFO("count " << count);
    const auto f = root / ("count" + std::to_string(count) + ".toml");
    { std::ofstream(f) << "budget = 10\nseeds = 1\n[targets]\ncount = " << count
                       << "\n[[problems]]\nspec = \"sphere:dim=2\"\n[[optimizers]]\nname = \"random\"\n"; }
    const auto r = cli({"run", f.string(), "--out", (root / ("o" + std::to_string(count))).string(), "--quiet"});
    CHECK(r.status == (ok ? 0 : 2));
    if (!ok) CHECK(r.err.find("key 'targets.count': " + std::to_string(count) + " outside [2, 1000]") != std::string::npos);
  }
  // pid: a step too coarse names dt; a parameter of another plant family is refused, and the
  // canonical spec leaves it out.
  expect_refused({"simulate", "--problem", "pid:dt=1000"}, "problem pid: dt: 1000 is too coarse");
  expect_refused({"simulate", "--problem", "pid:plant=lag,T=2"}, "problem pid: parameter 'T' does not apply here (it applies to plant=fotd, sotd)");
  expect_refused({"simulate", "--problem", "pid:plant=fotd,n=3"}, "parameter 'n' does not apply here (it applies to plant=lag)");
  expect_refused({"simulate", "--problem", "pid:controller=pi,N=5"}, "parameter 'N' does not apply here (it applies to controller=pid)");
  const auto& reg = gaintune::ProblemRegistry::global();
  const std::string lag = reg.canonical("pid:plant=lag,n=3");
  CHECK(lag.find(",T=") == std::string::npos);
  CHECK(lag.find(",alpha=") == std::string::npos);
  CHECK(lag.find(",n=3") != std::string::npos);
  CHECK(reg.canonical(lag) == lag);
  const std::string fotd = reg.canonical("pid:plant=fotd,T=0.3,controller=pi");
  CHECK(fotd.find(",T=0.3,L=") != std::string::npos);
  CHECK(fotd.find(",n=") == std::string::npos);
  CHECK(fotd.find(",N=") == std::string::npos);
  CHECK(reg.make(fotd)->spec() == fotd);
  // The default value of such a parameter is accepted (specs recorded by earlier versions).
  CHECK(reg.canonical("pid:plant=lag,n=3,T=1,L=1,alpha=0.5") == lag);
  // Ranges: the check and the listing agree; an overflowing integer is out of range.
  expect_refused({"tune", "--problem", "rosenbrock:dim=1", "--out", out.string()}, "option 'dim': 1 not allowed (allowed: [2, 10000])");
  const auto listing = cli({"list", "--problem", "rosenbrock"});
  CHECK(listing.out.find("[2, 10000]") != std::string::npos);
  expect_refused({"tune", "--problem", "sphere:dim=99999999999999999999", "--out", out.string()}, "out of range (allowed: [1, 10000])");
  expect_refused({"tune", "--problem", "sphere", "--optimizer", "fa", "--opt", "population=99999999999999999999", "--out", out.string()},
                 "out of range");
  CHECK_FALSE(fs::exists(out));
  fs::remove_all(root);
}

TEST_CASE("report: control characters in a suite name are made visible, table pipes escaped", "[cli][reliability]") {
  const auto root = temp_dir("gaintune_rel_ctrl");
  { std::ofstream(root / "s.toml") << "name = \"evil\\u001b[2J|name\"\nbudget = 30\nseeds = 2\n[[problems]]\nspec = \"sphere:dim=2\"\n"
                                      "[[optimizers]]\nname = \"random\"\n"; }
  REQUIRE(cli({"run", (root / "s.toml").string(), "--out", (root / "suite").string(), "--quiet"}).status == 0);
  REQUIRE(cli({"report", (root / "suite").string(), "--quiet"}).status == 0);
  const std::string md = read(root / "suite/report/report.md");
  const std::string html = read(root / "suite/report/report.html");
  CHECK(md.find('\x1b') == std::string::npos);
  CHECK(html.find('\x1b') == std::string::npos);
  CHECK(md.find("# Suite evil\\x1b[2J|name") != std::string::npos);
  fs::remove_all(root);
}

TEST_CASE("report statistics as documented: targets from the reference point, ERT, ECDF and the IOH export recomputed",
          "[cli][reliability][report]") {
  const auto root = temp_dir("gaintune_rel_stats");
  // The demo suite in miniature: its problem (5-s flights), five algorithms, paired seeds.
  const std::string spec = "pvtol:controller=hob,trajectory=spiral_eight,gains=all,horizon=5";
  { std::ofstream(root / "s.toml") << "name = \"mini-demo\"\nbudget = 60\nseeds = [3, 10, 2]\n[targets]\nrule = \"log\"\ncount = 7\n"
                                      "[[problems]]\nlabel = \"pvtol-hob\"\nspec = \"" << spec << "\"\n"
                                      "[[optimizers]]\nname = \"fofa\"\noptions = { population = 10 }\n"
                                      "[[optimizers]]\nname = \"cmaes\"\n[[optimizers]]\nlabel = \"CRS2\"\nname = \"nlopt:GN_CRS2_LM\"\n"
                                      "[[optimizers]]\nname = \"random\"\n"; }
  const auto suite = root / "suite";
  REQUIRE(cli({"run", (root / "s.toml").string(), "--out", suite.string(), "--quiet"}).status == 0);
  REQUIRE(cli({"report", suite.string(), "--ioh", (root / "ioh").string(), "--quiet"}).status == 0);
  const auto rep = nlohmann::json::parse(read(suite / "report/report.json"));
  const auto& p = rep.at("problems").at(0);
  // The rule: log-spaced from J at Table 1 to the best J found, `count` targets.
  const auto table1 = nlohmann::json::parse(cli({"simulate", "--problem", spec, "--json"}).out);
  const double hi = table1.at("metrics").at("cost").get<double>();
  struct Run {
    std::vector<std::pair<std::size_t, double>> trace;
    std::size_t evaluations;
    double best_f;
    std::uint64_t seed;
  };
  std::map<std::string, std::vector<Run>> runs;  // by optimizer label, in seed order
  double best = std::numeric_limits<double>::infinity();
  for (const auto& o : p.at("optimizers")) {
    const std::string label = o.at("label");
    for (const std::uint64_t seed : {2, 3, 10}) {
      const auto j = nlohmann::json::parse(read(suite / "runs/pvtol-hob" / label / "b60" / ("s" + std::to_string(seed)) / "result.json"));
      Run r{{}, j.at("evaluations"), j.at("best_f"), seed};
      for (const auto& t : j.at("trace")) r.trace.emplace_back(t.at(0).get<std::size_t>(), t.at(1).get<double>());
      best = std::min(best, r.best_f);
      runs[label].push_back(r);
    }
  }
  CHECK(p.at("target_rule").get<std::string>().find("reference point 'table1'") != std::string::npos);
  CHECK(p.at("target_baseline").at("value").get<double>() == hi);
  const auto& targets = p.at("targets");
  REQUIRE(targets.size() == 7);
  CHECK(targets.front().get<double>() == hi);
  CHECK(targets.back().get<double>() == best);
  for (std::size_t k = 0; k < targets.size(); ++k)
    CHECK(targets[k].get<double>() == Approx(hi * std::pow(best / hi, static_cast<double>(k) / 6.0)).epsilon(1e-12));
  // ERT and the ECDF from the traces (COCO's definitions, docs/experiments.md).
  auto hit = [](const Run& r, double t) -> std::optional<std::size_t> {
    for (const auto& [e, f] : r.trace)
      if (f <= t) return e;
    return std::nullopt;
  };
  for (const auto& o : p.at("optimizers")) {
    const auto& mine = runs.at(o.at("label").get<std::string>());
    for (std::size_t k = 0; k < targets.size(); ++k) {
      double total = 0;
      std::size_t ok = 0;
      for (const auto& r : mine) {
        const auto h = hit(r, targets[k].get<double>());
        total += static_cast<double>(h ? *h : r.evaluations);
        ok += h ? 1 : 0;
      }
      const auto& e = o.at("ert").at(k);
      CHECK(e.at("successes").get<std::size_t>() == ok);
      if (ok) CHECK(e.at("ert").get<double>() == Approx(total / static_cast<double>(ok)).epsilon(1e-14));
      else CHECK(e.at("ert").is_null());
    }
    const auto& grid = p.at("grid");
    for (std::size_t g = 0; g < grid.size(); ++g) {
      std::size_t solved = 0;
      for (const auto& r : mine)
        for (const auto& t : targets)
          if (const auto h = hit(r, t.get<double>()); h && *h <= grid[g].get<std::size_t>()) ++solved;
      CHECK(o.at("ecdf").at(g).get<double>() == Approx(static_cast<double>(solved) / (3.0 * 7.0)).epsilon(1e-14));
    }
  }
  // One problem, paired seeds: the seeds are the Friedman blocks.
  CHECK(rep.at("ranking").at("block_kind") == "seeds");
  CHECK(rep.at("ranking").at("blocks").size() == 3u);
  CHECK(rep.at("ranking").contains("friedman"));
  CHECK(read(suite / "report/report.md").find("a tie counts 1/2") != std::string::npos);
  // The flat rows carry the closed loop's metrics at each run's best point.
  const auto rows = nlohmann::json::parse(cli({"results", suite.string(), "--format", "json"}).out).at("rows");
  REQUIRE(rows.size() == 12);
  for (const auto& row : rows) {
    CHECK(row.at("metric.cost") == row.at("best_f"));
    CHECK(row.contains("metric.rms_error"));
    CHECK(row.at("problem.controller") == "hob");
  }
  // The IOH export, field by field: instances in seed order, each run's length its evaluations.
  for (const auto& [label, mine] : runs) {
    const std::string info = read(root / "ioh" / label / "IOHprofiler_f1_pvtol-hob.info");
    INFO(info);
    CHECK(info.rfind("suite = \"gaintune\", funcId = 1, funcName = \"pvtol-hob\", DIM = 12, maximization = \"F\", algId = \"" +
                         label + "\"", 0) == 0);
    std::string runs_line = info.substr(info.rfind('\n', info.size() - 2) + 1);
    std::string expect = "data_f1_pvtol-hob/IOHprofiler_f1_DIM12.dat";
    for (const auto& r : mine) expect += ", " + std::to_string(r.seed) + ":" + std::to_string(r.evaluations) + "|" + gaintune::format_exact(r.best_f);
    CHECK(runs_line == expect + "\n");
    // .dat: one header per run, one row per improvement, the run's last evaluation last.
    std::istringstream dat(read(root / "ioh" / label / "data_f1_pvtol-hob/IOHprofiler_f1_DIM12.dat"));
    std::string line;
    std::size_t run = 0, rows = 0, last = 0;
    std::vector<std::size_t> lengths;
    while (std::getline(dat, line)) {
      if (line.rfind("\"function evaluation\"", 0) == 0) {
        if (run) lengths.push_back(last);
        ++run, rows = 0;
        continue;
      }
      std::istringstream f(line);
      double y, best_y, q, best_q;
      f >> last >> y >> best_y >> q >> best_q;
      CHECK(y == best_y);
      ++rows;
    }
    lengths.push_back(last);
    REQUIRE(lengths.size() == mine.size());
    for (std::size_t k = 0; k < mine.size(); ++k) CHECK(lengths[k] == mine[k].evaluations);
  }
  fs::remove_all(root);
}

TEST_CASE("the reader trusts nothing it did not declare: report and --resume read exactly the suite's runs",
          "[cli][reliability][results]") {
  const auto root = temp_dir("gaintune_rel_declared");
  const auto file = root / "s.toml";
  const auto pristine = root / "pristine";
  small_suite(pristine, file);  // sphere:dim=2, random and cmaes, seeds 1-3
  const auto report_json = [&](const fs::path& suite) {
    REQUIRE(cli({"report", suite.string(), "--quiet"}).status == 0);
    return nlohmann::json::parse(read(suite / "report/report.json"));
  };
  const auto finals = [](const nlohmann::json& rep) {
    std::map<std::string, nlohmann::json> out;
    for (const auto& o : rep.at("problems").at(0).at("optimizers")) out[o.at("label")] = o.at("finals");
    return out;
  };
  const auto expected = finals(report_json(pristine));
  const auto copy = [&](const std::string& name) {
    const auto d = root / name;
    fs::copy(pristine, d, fs::copy_options::recursive);
    fs::remove_all(d / "report");
    return d;
  };
  const fs::path runs = "runs/sph";
  // An undeclared copy (another seed's folder, a folder of an optimizer not in the suite) is
  // not read: the numbers stay those of the declared runs.
  {
    const auto d = copy("extra");
    fs::copy(d / runs / "random/b40/s1", d / runs / "random/b40/s7", fs::copy_options::recursive);
    fs::create_directories(d / runs / "ghost");
    fs::copy(d / runs / "random/b40", d / runs / "ghost/b40", fs::copy_options::recursive);
    const auto rep = report_json(d);
    CHECK(finals(rep) == expected);
    CHECK(rep.at("runs") == 6);
  }
  // A folder that holds another run than the one declared there: refused, naming the folder.
  const auto refused = [&](const fs::path& d, const std::string& message) {
    const auto before = snapshot(d);
    expect_refused({"report", d.string(), "--quiet"}, message);
    expect_refused({"run", file.string(), "--out", d.string(), "--resume", "--quiet"}, message);
    CHECK(snapshot(d) == before);
  };
  {
    const auto d = copy("swapped");  // two seed folders swapped
    fs::rename(d / runs / "random/b40/s1", d / runs / "random/b40/tmp");
    fs::rename(d / runs / "random/b40/s2", d / runs / "random/b40/s1");
    fs::rename(d / runs / "random/b40/tmp", d / runs / "random/b40/s2");
    refused(d, "random/b40/s1': holds the run {\"budget\":40,\"optimizer\":\"random\",\"problem\":\"sph\",\"seed\":2}");
  }
  {
    const auto d = copy("replaced");  // cmaes's seed 1 replaced by random's
    fs::remove_all(d / runs / "cmaes/b40/s1");
    fs::copy(d / runs / "random/b40/s1", d / runs / "cmaes/b40/s1", fs::copy_options::recursive);
    refused(d, "cmaes/b40/s1': holds the run");
  }
  {
    const auto d = copy("linked_run");  // a run folder that is a symbolic link (to a valid copy)
    fs::rename(d / runs / "random/b40/s3", root / "elsewhere_s3");
    fs::create_symlink(root / "elsewhere_s3", d / runs / "random/b40/s3");
    refused(d, "random/b40/s3': is a symbolic link");
  }
  for (const std::string name : {"result.json", "trace.csv", "COMPLETE"}) {
    // One file of a run that is a link (to an identical copy: the marker's checksums match).
    const auto d = copy("linked_file_" + name);
    const auto at = d / runs / "random/b40/s2";
    fs::rename(at / name, root / ("elsewhere_" + name));
    fs::create_symlink(root / ("elsewhere_" + name), at / name);
    refused(d, "random/b40/s2/" + name + "': is a symbolic link");
  }
  {
    const auto d = copy("linked_problem");  // the problem folder is a link
    fs::rename(d / runs, root / "elsewhere_sph");
    fs::create_symlink(root / "elsewhere_sph", d / runs);
    refused(d, "runs/sph': is a symbolic link");
  }
  {
    // A run of another problem spec under the declared labels (a forged but intact unit).
    const auto d = copy("other_spec");
    const auto run = d / runs / "random/b40/s1";
    auto j = nlohmann::json::parse(read(run / "result.json"));
    j["problem"] = gaintune::ProblemRegistry::global().canonical("sphere:dim=3");
    {
      gaintune::RunDirectory unit(run, "test");
      unit.commit({{"result.json", j.dump(1) + "\n"}, {"trace.csv", read(run / "trace.csv")}, {"manifest.json", read(run / "manifest.json")}});
    }
    refused(d, "its problem is not the suite's (parameter 'dim' is '3' here, '2' there");
  }
  {
    // A killed suite: the report says how many of the declared runs it covers.
    const auto d = copy("killed");
    fs::remove(d / runs / "random/b40/s2" / gaintune::kCompleteMarker);
    fs::remove_all(d / runs / "cmaes/b40/s3");
    const auto rep = report_json(d);
    CHECK(rep.at("runs") == 4);
    CHECK(rep.at("declared_runs") == 6);
    CHECK(rep.at("incomplete_runs_skipped") == 2);
    CHECK(read(d / "report/report.md").find("4 of the suite's 6 runs complete (2 missing or incomplete") != std::string::npos);
    // --resume completes exactly those two; the result equals the pristine suite's.
    REQUIRE(cli({"run", file.string(), "--out", d.string(), "--resume", "--quiet"}).status == 0);
    for (const char* r : {"random/b40/s2", "cmaes/b40/s3"})
      CHECK(read(d / runs / r / "result.json") == read(pristine / runs / r / "result.json"));
  }
  // `gaintune results`: the declared complete runs as flat rows.
  {
    const auto csv = cli({"results", pristine.string()});
    REQUIRE(csv.status == 0);
    std::istringstream lines(csv.out);
    std::string header, line;
    std::getline(lines, header);
    CHECK(header.rfind("suite,problem,optimizer,algorithm,problem_spec,optimizer_spec,problem.dim,problem.shift,problem.seed,", 0) == 0);
    CHECK(header.find(",budget,seed,best_f,evaluations,stop,seconds") != std::string::npos);
    std::size_t n = 0;
    while (std::getline(lines, line)) {
      ++n;
      CHECK(line.rfind("small,sph,", 0) == 0);
    }
    CHECK(n == 6);
    const auto j = nlohmann::json::parse(cli({"results", pristine.string(), "--format", "json"}).out);
    CHECK(j.at("format") == "gaintune-results/1");
    REQUIRE(j.at("rows").size() == 6);
    const auto& row = j.at("rows").at(4);  // cmaes, seed 2
    CHECK(row.at("optimizer") == "cmaes");
    CHECK(row.at("seed") == 2);
    const auto res = nlohmann::json::parse(read(pristine / runs / "cmaes/b40/s2/result.json"));
    CHECK(row.at("best_f") == res.at("best_f"));
    CHECK(row.at("evaluations") == res.at("evaluations"));
    CHECK(row.at("problem.dim") == "2");
    CHECK(row.at("algorithm") == "cmaes");
    CHECK(row.at("x.x0") == res.at("best_x").at(0));
    CHECK(row.at("x.x1") == res.at("best_x").at(1));
    expect_refused({"results", pristine.string(), "--format", "xml"}, "--format: 'xml' not allowed (allowed: csv, json)");
    expect_refused({"results", root.string()}, "no suite.toml");
    const auto d = root / "swapped";  // a folder holding another run is refused here too
    expect_refused({"results", d.string()}, "holds the run");
  }
  // rerun of a suite's run is byte-identical, its suite block included.
  const auto again = root / "again";
  REQUIRE(cli({"rerun", (pristine / runs / "cmaes/b40/s2/result.json").string(), "--out", again.string(), "--quiet"}).status == 0);
  CHECK(read(again / "result.json") == read(pristine / runs / "cmaes/b40/s2/result.json"));
  CHECK(read(again / "trace.csv") == read(pristine / runs / "cmaes/b40/s2/trace.csv"));
  fs::remove_all(root);
}

TEST_CASE("COMPLETE markers: SHA-256 lines as sha256sum writes them, markers of format /1 still read", "[cli][reliability][results]") {
  const auto dir = temp_dir("gaintune_rel_marker");
  {
    gaintune::RunDirectory unit(dir, "test");
    unit.commit({{"a.txt", "alpha\n"}, {"b.txt", "beta\n"}});
  }
  const std::string marker = read(dir / gaintune::kCompleteMarker);
  CHECK(marker == "gaintune-run-complete/2\n" + gaintune::sha256_hex("alpha\n") + "  a.txt\n" + gaintune::sha256_hex("beta\n") + "  b.txt\n");
  CHECK(gaintune::sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(gaintune::sha256_hex("alpha\n") == "b6a98d9ce9a2d9149288fa3df42d377c3e42737afdcdaf714e33c0a100b51060");  // sha256sum
  CHECK(gaintune::is_complete_run(dir));
  // The earlier format (size and the FNV-style checksum) is still a complete unit ...
  { std::ofstream(dir / gaintune::kCompleteMarker) << "gaintune-run-complete/1\na.txt 6 " << gaintune::fnv1a_hex("alpha\n") << "\n"; }
  CHECK(gaintune::is_complete_run(dir));
  // ... and a marker that names a file outside the directory never is.
  { std::ofstream(dir / gaintune::kCompleteMarker) << "gaintune-run-complete/2\n" << gaintune::sha256_hex("alpha\n") << "  ../a.txt\n"; }
  CHECK_FALSE(gaintune::is_complete_run(dir));
  { std::ofstream(dir / "a.txt") << "alpha!\n"; }
  { std::ofstream(dir / gaintune::kCompleteMarker) << marker; }
  CHECK_FALSE(gaintune::is_complete_run(dir));
  fs::remove_all(dir);
}
