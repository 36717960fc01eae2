// Specs and files that stay readable (issue 28; docs/experiments.md, "Bad input"): every canonical
// spec parses back to itself, numbers with exponents survive the '+'-joined lists, two specs that
// differ are told apart by key, and every number a run or report writes is finite or one of the
// documented nulls.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <map>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/goals.hpp"
#include "core/parse.hpp"
#include "core/registry.hpp"
#include "resultstore/run_dir.hpp"
#include "tests/cli_test_util.hpp"

namespace fs = std::filesystem;
using run_cli = decltype(&cli_test::cli);
const run_cli cli_run = &cli_test::cli;
using cli_test::read;
using cli_test::temp_dir;
using namespace gaintune;

namespace {

/// Values of a real or integer parameter to try: its bounds, the awkward doubles clipped into
/// its range, and random ones (log-uniform in magnitude).
std::vector<double> values_of(const OptionSpec& p, std::mt19937_64& rng) {
  const double lo = std::isfinite(p.lower) ? p.lower : -1e300, hi = std::isfinite(p.upper) ? p.upper : 1e300;
  std::vector<double> out = {lo, hi};
  for (double v : {1e5, 1e-7, 1e300, -0.0, 100000.0, 2.5e-3, -1e5, 1e21, 123456789.0})
    if (v >= lo && v <= hi) out.push_back(v);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 4; ++i) out.push_back(lo + (hi - lo) * u(rng));
  if (p.type == OptionType::integer)
    for (double& v : out) v = std::round(v);
  return out;
}

/// canonical(spec) parses back to itself; a spec that builds builds from its canonical form
/// into the same spec. Returns false when the registry refuses `spec` (out of range).
bool round_trips(const std::string& spec, bool build) {
  const auto& reg = ProblemRegistry::global();
  std::string c1;
  try {
    c1 = reg.canonical(spec);
  } catch (const InputError&) {
    return false;
  }
  INFO(spec << "\n -> " << c1);
  CHECK(reg.canonical(c1) == c1);
  if (!build) return true;
  std::string built;
  try {
    built = reg.make(spec)->spec();
  } catch (const InputError&) {
    CHECK_THROWS_AS(reg.make(c1), InputError);  // refused alike
    return true;
  }
  CHECK(built == c1);
  CHECK(reg.make(c1)->spec() == c1);
  return true;
}

}  // namespace

TEST_CASE("spec lists: a '+' that is an exponent's sign stays in its number", "[specs]") {
  CHECK(split_list("1e+05+3") == std::vector<std::string>{"1e+05", "3"});
  CHECK(split_list("rms_error<1e+05+effort<2.5E+3+x>1.e+2") ==
        std::vector<std::string>{"rms_error<1e+05", "effort<2.5E+3", "x>1.e+2"});
  CHECK(split_list("a+b") == std::vector<std::string>{"a", "b"});
  CHECK(split_list("e+1") == std::vector<std::string>{"e", "1"});  // no mantissa before the 'e'
  CHECK(split_list("") == std::vector<std::string>{""});
  const MetricGoals g = parse_metric_goals("rms_error<1e+05+effort>-1e-07", "a+b", "1e+300+-0", "test");
  REQUIRE(g.require.size() == 2);
  CHECK(g.require[0].bound == 1e5);
  CHECK(g.require[1].bound == -1e-7);
  CHECK(g.reference == std::vector<double>{1e300, -0.0});
  CHECK(std::signbit(g.reference[1]));
}

TEST_CASE("every registered problem family: parse -> canonical -> parse is the same canonical spec", "[specs]") {
  std::mt19937_64 rng(28);
  std::size_t tried = 0;
  for (const ProblemEntry* e : ProblemRegistry::global().entries()) {
    const bool cheap = e->name != "pvtol";  // PVTOL builds its signal grids: built for a subset
    for (const OptionSpec& p : e->params) {
      if (p.type == OptionType::real || p.type == OptionType::integer) {
        for (double v : values_of(p, rng)) {
          tried += round_trips(e->name + ":" + p.name + "=" + format_exact(v), cheap || tried % 7 == 0);
        }
      } else if (p.type == OptionType::boolean) {
        for (const char* v : {"true", "0", "yes", "off"}) tried += round_trips(e->name + ":" + p.name + "=" + v, cheap);
      } else if (p.type == OptionType::choice) {
        for (const auto& c : p.choices) tried += round_trips(e->name + ":" + p.name + "=" + c, cheap || tried % 5 == 0);
      }
    }
    if (!e->metric_goals) continue;
    // Requirements and references with every awkward bound, on the family's own metrics.
    // A family whose problems need a file gets one: a test FMU (tests/fmu/, built with the tree).
    const std::string base = e->name == "fmu" ? "fmu:path=" GAINTUNE_FMU_DIR "/oscillator.fmu,cost=final_x," : e->name + ":";
    const auto problem = ProblemRegistry::global().make(base.substr(0, base.size() - 1));
    const auto names = problem->reporter()->metric_names();
    REQUIRE(names.size() >= 3);
    for (double b : {1e5, 1e-7, 1e300, -0.0, 0.0033, -2.5e-300, 100000.0}) {
      const std::string bound = format_exact(b);
      tried += round_trips(base + "require=" + names[1] + "<" + bound + "+" + names[2] + ">" + bound, true);
      tried += round_trips(base + "objectives=" + names[1] + "+" + names[2] + ",reference=" + bound + "+" + format_exact(b / 3), true);
    }
  }
  CHECK(tried > 300);
}

TEST_CASE("a finished run whose spec holds 1e+05 is read back: rerun, simulate --front, results, report, --resume", "[specs]") {
  const auto dir = temp_dir("specs_exponent");
  const auto file = dir / "s.toml";
  {
    std::ofstream(file) << "name = \"exp\"\nbudget = 60\nseeds = 2\n[[problems]]\nlabel = \"pid\"\n"
                           "spec = \"pvtol:horizon=2,gains=paper,objectives=rms_error+effort,reference=100000+1e+05,require=rms_error<100000\"\n"
                           "[[optimizers]]\nlabel = \"nsga2\"\nname = \"nsga2\"\noptions = { population = 12 }\n";
  }
  const auto out = dir / "suite";
  auto r = cli_run({"run", file.string(), "--out", out.string(), "--quiet"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto run = out / "runs/pid/nsga2/b60/s1";
  const auto j = nlohmann::json::parse(read(run / "result.json"));
  CHECK(j.at("problem").get<std::string>().find("reference=1e+05+1e+05") != std::string::npos);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"results", out.string()}, {"report", out.string(), "--quiet"},
        {"run", file.string(), "--out", out.string(), "--resume", "--quiet"}, {"simulate", "--front", run.string()},
        {"rerun", (run / "result.json").string(), "--out", (dir / "again").string(), "--quiet"}}) {
    r = cli_run(args);
    INFO(args.front() << ": " << r.err);
    CHECK(r.status == 0);
  }
  CHECK(read(dir / "again/result.json") == read(run / "result.json"));
}

TEST_CASE("two specs that differ are told apart by their first differing key", "[specs]") {
  CHECK(spec_difference("pid:a=1,b=2", "pid:a=1,b=2").empty());
  CHECK(spec_difference("pid:a=1,b=2", "pid:a=1,b=3") == "parameter 'b' is '2' here, '3' there");
  CHECK(spec_difference("pid:a=1,b=2", "pid:a=1") == "parameter 'b' is '2' here, not given there");
  CHECK(spec_difference("pid:a=1", "pid:a=1,c=x") == "parameter 'c' is not given here, 'x' there");
  CHECK(spec_difference("pid", "pvtol") == "problem 'pid' here, 'pvtol' there");
}

TEST_CASE("bounds and reference points that would overflow are refused with one line", "[specs]") {
  const auto& reg = ProblemRegistry::global();
  CHECK_THROWS_WITH(reg.make("pvtol:require=rms_error<1e-320"), Catch::Contains("below the smallest normal double"));
  CHECK_NOTHROW(reg.make("pvtol:require=rms_error<0"));
  CHECK_THROWS_WITH(reg.make("pid:objectives=iae_load+ms,reference=1e155+1e155"), Catch::Contains("too large for a finite hypervolume"));
  CHECK_NOTHROW(reg.make("pid:objectives=iae_load+ms,reference=1e100+1e100"));
  CHECK_THROWS_WITH(parse_metric_goals("ms<=1.4", "", "", "x"), Catch::Contains("without '='"));
}

namespace {

/// Every null of a JSON document, as the path of keys above it ("problems/optimizers/ert").
void nulls(const nlohmann::json& j, const std::string& at, std::set<std::string>& out) {
  if (j.is_object())
    for (const auto& [k, v] : j.items()) nulls(v, at.empty() ? k : at + "/" + k, out);
  else if (j.is_array())
    for (const auto& v : j) nulls(v, at, out);
  else if (j.is_null())
    out.insert(at);
  else if (j.is_number_float())
    CHECK(std::isfinite(j.get<double>()));
}

}  // namespace

TEST_CASE("writers: every number in result.json, trace.csv, cell files and report.json is finite or a documented null", "[specs]") {
  const auto dir = temp_dir("specs_finite");
  const auto file = dir / "s.toml";
  {
    std::ofstream(file) << "name = \"finite\"\nbudget = 60\nseeds = 2\n"
                           "[[problems]]\nlabel = \"front\"\nspec = \"pid:objectives=iae_load+ms\"\n"
                           "[[problems]]\nlabel = \"req\"\nspec = \"pid:require=ms<1.2\"\n"
                           "[[optimizers]]\nlabel = \"nsga2\"\nname = \"nsga2\"\noptions = { population = 12 }\nproblems = [\"front\"]\n"
                           "[[optimizers]]\nlabel = \"cmaes\"\nname = \"cmaes\"\nproblems = [\"req\"]\n"
                           "[[studies]]\nlabel = \"grid\"\nkind = \"simulate\"\nproblems = [\"req\"]\nvary.kp = [0.5, 1.0]\n";
  }
  const auto out = dir / "suite";
  auto r = cli_run({"run", file.string(), "--out", out.string(), "--quiet"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  REQUIRE(cli_run({"report", out.string(), "--quiet"}).status == 0);
  // The nulls docs/experiments.md ("Numbers in files") documents: in result.json an absent target
  // or time limit, an indicator without a known front, a metric or parameter that does not exist
  // (PID's Tf without derivative action); in cell.json the same for a point's metrics; in
  // report.json +inf (a run with no feasible point, a target no run reached) and the statistics
  // of samples that hold it, and the win-rate matrix's diagonal. Never in best_f or a trace.
  const auto documented = [](const std::string& file, const std::string& at) {
    if (file == "result.json")
      return at == "target" || at == "max_seconds" || at == "igd_plus" || at == "epsilon" || at.starts_with("closed_loop/best/metrics/") ||
             at.starts_with("closed_loop/best/parameters/");
    if (file == "cell.json") return at.starts_with("points/metrics/") || at.starts_with("points/parameters/");
    for (const char* family : {"problems/optimizers/ert/", "problems/optimizers/final/", "problems/optimizers/curve/",
                               "problems/optimizers/front/"})
      if (at.starts_with(family)) return true;
    return at == "problems/optimizers/finals" || at == "problems/optimizers/best_run/best_f" || at == "problems/targets" ||
           at == "problems/win_rate/matrix" || at == "problems/target_baseline";
  };
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    if (name == "result.json" || name == "cell.json" || name == "report.json") {
      std::set<std::string> found;
      nulls(nlohmann::json::parse(read(e.path())), "", found);
      for (const auto& n : found) {
        INFO(e.path() << ": null at " << n);
        CHECK(documented(name, n));
      }
      ++files;
    } else if (name == "trace.csv") {
      std::istringstream in(read(e.path()));
      std::string line;
      std::getline(in, line);  // header
      while (std::getline(in, line))
        for (const auto& field : split(line, ',')) {
          INFO(e.path() << ": " << line);
          CHECK(std::isfinite(parse_double(field, "trace")));
        }
      ++files;
    }
  }
  CHECK(files >= 9);  // 4 runs x (result.json, trace.csv), 2 cells, the report
}

namespace {

fs::path suite_file(const fs::path& dir, const std::string& name, const std::string& text) {
  const auto f = dir / name;
  std::ofstream(f) << text;
  return f;
}

}  // namespace

TEST_CASE("everything that can be checked is checked before the first run, and nothing is written", "[specs]") {
  const auto dir = temp_dir("specs_before");
  const auto out = dir / "out";
  // pagmo's own constraints (moead's grid of weights, its neighbourhood): before the folder.
  cli_test::expect_refused({"tune", "--problem", "dtlz2", "--optimizer", "pagmo:moead", "--opt", "population=50", "--budget", "1000", "--out",
           (out / "a/b").string()},
          "optimizer pagmo:moead: Population size of 50 is detected, but not supported by the 'grid' weight generation method");
  cli_test::expect_refused({"tune", "--problem", "zdt1", "--optimizer", "pagmo:moead", "--opt", "population=10", "--budget", "1000", "--out", out.string()},
          "The neighbourhood size specified (T) is 20: too large for the input population having size 10");
  CHECK(!fs::exists(out));
  const std::string head = "name = \"x\"\nbudget = 60\nseeds = 1\n[[problems]]\nlabel = \"p\"\nspec = \"pid\"\n"
                           "[[optimizers]]\nlabel = \"cmaes\"\nname = \"cmaes\"\n";
  // A study's metric that the problem does not have, at load, with the file's line.
  auto f = suite_file(dir, "metric.toml", head + "[[studies]]\nlabel = \"s\"\nkind = \"simulate\"\n"
                                                 "vary.kp = [{ metric = \"no_such_metric\", of = \"cmaes\" }]\n");
  cli_test::expect_refused({"run", f.string(), "--out", out.string(), "--quiet"}, "metric.toml:13: key 'studies[0].vary.kp.metric': problem 'p' has no metric 'no_such_metric' (allowed: ");
  // Objectives varied onto a single-objective optimizer in a tune study.
  f = suite_file(dir, "objectives.toml", head + "[[studies]]\nlabel = \"s\"\nkind = \"tune\"\nvary.objectives = [\"iae_load+ms\"]\n");
  cli_test::expect_refused({"run", f.string(), "--out", out.string(), "--quiet"},
          "key 'studies[0].vary.objectives': optimizer 'cmaes' on problem 'p' with objectives=iae_load+ms: optimizer cmaes: minimises one objective");
  // A value never becomes spec syntax.
  f = suite_file(dir, "splice.toml", head + "[[studies]]\nlabel = \"s\"\nkind = \"simulate\"\nvary.plant = [\"fotd,require=ms<1\"]\n");
  cli_test::expect_refused({"run", f.string(), "--out", out.string(), "--quiet"}, "splice.toml:13: key 'studies[0].vary.plant': 'fotd,require=ms<1' holds ',' or '='");
  CHECK(!fs::exists(out));
  // A finished suite resumed with a study that is refused keeps its suite.toml.
  {
    const auto done = dir / "done";
    const auto ok = suite_file(dir, "ok.toml", head);
    REQUIRE(cli_run({"run", ok.string(), "--out", done.string(), "--quiet"}).status == 0);
    const std::string before = read(done / "suite.toml");
    const auto changed = suite_file(dir, "changed.toml", head + "[[studies]]\nlabel = \"s\"\nkind = \"tune\"\nvary.objectives = [\"iae_load+ms\"]\n");
    cli_test::expect_refused({"run", changed.string(), "--out", done.string(), "--resume", "--quiet"}, "minimises one objective");
    CHECK(read(done / "suite.toml") == before);
    CHECK(!fs::exists(done / "studies"));
  }
  // A suite whose optimizer pagmo refuses: nothing written either.
  f = suite_file(dir, "pagmo.toml", "name = \"x\"\nbudget = 1000\nseeds = 1\n[[problems]]\nlabel = \"z\"\nspec = \"zdt1\"\n"
                                    "[[optimizers]]\nlabel = \"m\"\nname = \"pagmo:moead\"\noptions = { population = 10 }\n");
  cli_test::expect_refused({"run", f.string(), "--out", out.string(), "--quiet"}, "too large for the input population having size 10");
  CHECK(!fs::exists(out));
}

TEST_CASE("simulate --front: a malformed archive or a linked file is one line naming the file and field", "[specs]") {
  const auto dir = temp_dir("specs_front");
  const auto run = dir / "run";
  REQUIRE(cli_run({"tune", "--problem", "zdt1:dim=3", "--optimizer", "nsga2", "--opt", "population=8", "--budget", "40", "--out",
                   run.string(), "--quiet"})
              .status == 0);
  const auto good = nlohmann::json::parse(read(run / "result.json"));
  const auto forge = [&](const std::string& name, const nlohmann::json& j) {
    const auto d = dir / name;
    fs::create_directories(d);
    gaintune::RunDirectory unit(d, "test");
    unit.commit({{"result.json", j.dump(1) + "\n"}, {"trace.csv", read(run / "trace.csv")}, {"manifest.json", read(run / "manifest.json")}});
    return d.string();
  };
  auto j = good;
  j["archive"][0]["f"] = {1.0};
  cli_test::expect_refused({"simulate", "--front", forge("short_f", j)}, "result.json': key 'archive[0].f' is not a list of 2 objective values");
  j = good;
  j["archive"] = "none";
  cli_test::expect_refused({"simulate", "--front", forge("not_array", j)}, "result.json': key 'archive' is not an array");
  j = good;
  j.erase("archive");
  cli_test::expect_refused({"simulate", "--front", forge("no_archive", j)}, "result.json': key 'archive' is missing");
  j = good;
  j["archive"][1]["x"] = {0.5};
  cli_test::expect_refused({"simulate", "--front", forge("short_x", j)}, "key 'archive[1].x' is not a list of 3 numbers");
  // A linked result.json is not followed.
  const auto linked = dir / "linked";
  fs::create_directories(linked);
  for (const char* f : {"trace.csv", "manifest.json", "COMPLETE"}) fs::copy_file(run / f, linked / f);
  fs::create_symlink(run / "result.json", linked / "result.json");
  cli_test::expect_refused({"simulate", "--front", linked.string()}, "linked/result.json': is a symbolic link");
}

TEST_CASE("messages a user can act on", "[specs]") {
  const auto dir = temp_dir("specs_messages");
  { std::ofstream(dir / "file.txt") << "x"; }
  cli_test::expect_refused({"results", (dir / "file.txt").string()}, "file.txt': is a regular file, not a directory");
  cli_test::expect_refused({"results", (dir / "missing").string()}, "missing': does not exist");
  cli_test::expect_refused({"simulate", "--front", (dir / "missing").string()}, "does not exist");
  for (const char* flag : {"--pick", "--least", "--front"}) cli_test::expect_refused({"simulate", flag, ""}, std::string(flag) + ": an empty value");
  cli_test::expect_refused({"results", dir.string(), "--study", ""}, "--study: an empty value");
  cli_test::expect_refused({"simulate", "--problem", "pid:objectives=iae_load+ms", "--front", dir.string(), "--pick", "ms<=1.4"},
          "the problem and the point come from the run");
  cli_test::expect_refused({"tune", "--problem", "zdt1", "--optimizer", "nsga2", "--target", "-0.5", "--budget", "200", "--out", (dir / "t").string()},
          "--target: problem zdt1 has 2 objectives; a front's best f is -hypervolume");
  cli_test::expect_refused({"tune", "--problem", "zdt1", "--optimizer", "cmaes+sweep", "--opt", "sweep.points=1", "--budget", "200", "--out",
           (dir / "t").string()},
          "optimizer cmaes+sweep: option 'points'");
  cli_test::expect_refused({"tune", "--problem", "zdt1", "--optimizer", "reference+sweep", "--budget", "200", "--out", (dir / "t").string()},
          "reference evaluates one fixed design, the same for every subproblem");
  cli_test::expect_refused({"tune", "--problem", "sphere", "--optimizer", "reference", "--budget", "200", "--out", (dir / "t").string()},
          "has none (closed loops have them");
  // Lists of allowed names are whole: the unknown-optimizer line ends with its pointer.
  const auto r = cli_run({"tune", "--problem", "sphere", "--optimizer", std::string(200, 'q'), "--out", (dir / "t").string()});
  CHECK(r.err.find("<name>+sweep; see 'gaintune optimizers')\n") != std::string::npos);
  CHECK(!fs::exists(dir / "t"));
  // Metric descriptions cite docs/ pages, not the design notes' section numbers alone.
  const auto sim = cli_run({"simulate", "--problem", "pvtol:horizon=2,scenarios=2"});
  CHECK(sim.out.find("(spec §") == std::string::npos);
  CHECK(sim.out.find("docs/design/pvtol-control.md §12") != std::string::npos);
}

TEST_CASE("suite pools: identical result files with --pool 1, 3 and 16 and capping on and off", "[specs][capping]") {
  // The pool's gate carries the caps (issue 29): capping works in every pool and moves no bit.
  const auto dir = temp_dir("specs_pools");
  const auto file = suite_file(dir, "s.toml",
                               "name = \"pools\"\nbudget = 200\nseeds = 2\n[[problems]]\nlabel = \"pv\"\nspec = \"pvtol:gains=all,horizon=6\"\n"
                               "[[optimizers]]\nname = \"random\"\n[[optimizers]]\nname = \"pso\"\n");
  std::map<std::string, std::string> first;
  for (const std::string pool : {"1", "3", "16"})
    for (const std::string capping : {"on", "off"}) {
      const auto out = dir / ("p" + pool + capping);
      const auto r = cli_run({"--capping", capping, "run", file.string(), "--out", out.string(), "--pool", pool, "--threads", "2", "--quiet"});
      INFO(r.err);
      REQUIRE(r.status == 0);
      std::map<std::string, std::string> files;
      for (const auto& e : fs::recursive_directory_iterator(out / "runs"))
        if (e.path().filename() == "result.json" || e.path().filename() == "trace.csv")
          files[fs::relative(e.path(), out).string()] = read(e.path());
      CHECK(files.size() == 8);
      if (first.empty()) first = files;
      INFO("--pool " << pool << " --capping " << capping);
      CHECK(files == first);
    }
}

#include "resultstore/run_files.hpp"

TEST_CASE("result files: the decoder is the writer's inverse, byte for byte, and names the key at fault", "[specs][results]") {
  const auto dir = temp_dir("specs_decoder");
  struct Case {
    const char* problem;
    const char* optimizer;
    const char* budget;
  };
  const Case cases[] = {{"sphere:dim=3", "cmaes", "200"},
                        {"rosenbrock:dim=2", "random", "50"},
                        {"pid", "cmaes", "120"},
                        {"zdt1:dim=4", "nsga2:population=8", "80"},
                        {"pvtol:horizon=2,gains=paper,objectives=rms_error+effort,require=rms_error<0.5", "nsga2:population=8", "40"},
                        {"pvtol:horizon=2,gains=paper,require=settling_time<1", "random", "20"}};
  std::size_t i = 0;
  for (const auto& c : cases) {
    const auto out = dir / ("r" + std::to_string(i++));
    const auto [name, options] = OptimizerRegistry::split_spec(c.optimizer);
    std::vector<std::string> args = {"tune", "--problem", c.problem, "--optimizer", name, "--budget", c.budget, "--out", out.string(), "--quiet"};
    for (const auto& kv : options) args.insert(args.end(), {"--opt", kv.key + "=" + kv.value});
    const auto r = cli_run(args);
    INFO(c.problem << " " << c.optimizer << ": " << r.err);
    REQUIRE(r.status == 0);
    const std::string text = read(out / "result.json");
    const auto stored = results::read_run(out, "test");
    CHECK(results::result_json(stored.decoded.run, stored.decoded.extras).dump(1) + "\n" == text);
    CHECK(results::trace_csv(stored.decoded.run) == read(out / "trace.csv"));
  }
  // Each key of the schema, broken, is named.
  const auto good = nlohmann::json::parse(read(dir / "r2/result.json"));
  for (const auto& [key, value] : std::vector<std::pair<std::string, nlohmann::json>>{
           {"seed", -1}, {"best_x", "x"}, {"stop", "later"}, {"trace", {{1}}}, {"options", {{"a", 1}}}, {"suite", {{"problem", 1}}},
           {"best_violation", "none"}, {"variables", 3}}) {
    auto j = good;
    j[key] = value;
    INFO(key);
    CHECK_THROWS_WITH(results::decode_result(j, "test"), Catch::StartsWith("test: key '" + key));
  }
  auto j = good;
  j.erase("evaluations");
  CHECK_THROWS_WITH(results::decode_result(j, "test"), "test: key 'evaluations' is missing");
  CHECK_THROWS_WITH(results::decode_result(nlohmann::json::array(), "test"), Catch::Contains("not a gaintune result file"));
}
