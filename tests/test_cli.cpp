// The `gaintune` command line, run in-process: outputs, exit codes, one-line errors.
#include <catch2/catch.hpp>
#include <filesystem>
#include <functional>
#include <map>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/types.h>
#include <unistd.h>

#include "resultstore/run_dir.hpp"

#include "cli/cli.hpp"
#include "tests/cli_test_util.hpp"

namespace {

using cli_test::cli;
using cli_test::one_line;
using cli_test::read;
using cli_test::Result;
using cli_test::temp_dir;

/// Every command line in `bad` fails with status 2 and one line "gaintune: error: ..."; `after`
/// checks that nothing was damaged.
void expect_bad_input(const std::vector<std::vector<std::string>>& bad, const std::function<void()>& after) {
  for (const auto& args : bad) {
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    INFO(joined);
    const auto r = cli(args);
    CHECK(r.status == 2);
    CHECK(one_line(r.err));
    CHECK(r.err.rfind("gaintune: error: ", 0) == 0);
    after();
  }
}

}  // namespace

TEST_CASE("simulate --json prints one object with the documented keys", "[cli][simulate]") {
  const auto r = cli({"simulate", "--problem", "pvtol:controller=hob,trajectory=spiral_eight", "--json"});
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j.at("problem").get<std::string>().starts_with("pvtol:controller=hob,trajectory=spiral_eight,gains=all,"));
  CHECK(j.at("status") == "ok");
  CHECK(j.at("variables").at("b1") == 9.0);
  CHECK(j.at("parameters").at("b1") == 9.0);
  const auto& m = j.at("metrics");
  for (const char* key : {"cost", "rms_error", "max_error", "settling_time", "itae", "effort", "effort_dev", "tv_u1",
                          "tv_u2", "tv_u1_half", "tv_u2_half", "max_u2_half", "mode2_fraction", "t_fail", "penalty"}) {
    INFO(key);
    CHECK(m.contains(key));
  }
  CHECK(m.at("cost").get<double>() == Approx(2.045).margin(0.005));
}

TEST_CASE("simulate writes the time series and applies the point, horizon and disturbance", "[cli][simulate]") {
  const auto dir = temp_dir("gaintune_cli_sim");
  const auto csv = dir / "run.csv";
  const auto r = cli({"simulate", "--problem", "pvtol:controller=smc,trajectory=circle,horizon=2,disturbance=0", "--point",
                      "a1=2.5", "w11=7", "--out", csv.string(), "--every", "10"});
  REQUIRE(r.status == 0);
  CHECK(r.out.find("pvtol:controller=smc,trajectory=circle") != std::string::npos);
  CHECK(r.out.find("disturbance=0") != std::string::npos);
  const std::string text = read(csv);
  std::istringstream lines(text);
  std::string header, row;
  std::getline(lines, header);
  CHECK(header.rfind("t,x,vx,y,vy,th,om,z1x", 0) == 0);
  CHECK(header.find("psi1,psi2,u1,u2,s1,s2,th_d,ep,mode") != std::string::npos);
  int rows = 0;
  while (std::getline(lines, row)) ++rows;
  CHECK(rows == 201);  // samples 0, 10, ..., 2000
  const auto j = nlohmann::json::parse(cli({"simulate", "--problem", "pvtol:controller=smc", "--point", "a1=2.5", "--json"}).out);
  CHECK(j.at("variables").at("a1") == 2.5);
  // psi = 0 with disturbance=0 (the last two reference columns of every row are psi1, psi2).
  std::istringstream again(text);
  std::getline(again, header);
  std::getline(again, row);
  const auto cols = gaintune::split(row, ',');
  CHECK(cols[24] == "0");
  CHECK(cols[25] == "0");
  std::filesystem::remove_all(dir);
}

TEST_CASE("simulate --points: one JSON line per point, equal to simulate --json of each point", "[cli][simulate]") {
  const auto dir = temp_dir("gaintune_cli_points");
  const auto file = dir / "points.json";
  { std::ofstream(file) << R"([{"b2": 10, "b3": 12}, {}, {"a1": 2.5}])"; }
  const std::string spec = "pvtol:controller=hob,trajectory=circle,horizon=3";
  for (const char* threads : {"1", "2"}) {
    const auto r = cli({"simulate", "--problem", spec, "--points", file.string(), "--threads", threads});
    REQUIRE(r.status == 0);
    std::istringstream lines(r.out);
    std::vector<std::string> got;
    for (std::string l; std::getline(lines, l);) got.push_back(l);
    REQUIRE(got.size() == 3);
    const std::vector<std::vector<std::string>> single = {{"--point", "b2=10", "b3=12"}, {}, {"--point", "a1=2.5"}};
    for (std::size_t k = 0; k < 3; ++k) {
      std::vector<std::string> args{"simulate", "--problem", spec, "--json"};
      args.insert(args.end(), single[k].begin(), single[k].end());
      CHECK(nlohmann::json::parse(got[k]) == nlohmann::json::parse(cli(args).out));
    }
  }
  // A series per point: the Monte-Carlo table of a scenario set.
  const auto r = cli({"simulate", "--problem", spec + ",scenarios=3", "--points", file.string(), "--series", "scenarios"});
  REQUIRE(r.status == 0);
  const auto first = nlohmann::json::parse(r.out.substr(0, r.out.find('\n')));
  CHECK(first.at("series").at("rows").size() == 3);
  CHECK(first.at("series").at("channels")[0] == "k");
  CHECK(first.at("metrics").contains("failure_rate"));

  const auto keep = dir / "keep.csv";
  { std::ofstream(keep) << "precious\n"; }
  auto write = [&](const char* name, const char* text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const std::vector<std::vector<std::string>> bad = {
      {"simulate", "--points", write("a.json", "not json")},
      {"simulate", "--points", write("b.json", R"({"b1": 1})")},
      {"simulate", "--points", write("c.json", "[1, 2]")},
      {"simulate", "--points", write("d.json", R"([{"b9": 1}])")},
      {"simulate", "--points", write("e.json", R"([{"b1": "x"}])")},
      {"simulate", "--points", (dir / "missing.json").string()},
      {"simulate", "--points", file.string(), "--point", "b1=2"},
      {"simulate", "--points", file.string(), "--out", keep.string()},
      {"simulate", "--points", file.string(), "--series", "nope"},
      {"simulate", "--points", file.string(), "--threads", "-1"},
  };
  expect_bad_input(bad, [&] { CHECK(read(keep) == "precious\n"); });
  CHECK(cli({"simulate", "--points", (dir / "d.json").string()}).err.find("entry 0: unknown variable 'b9' (allowed: w11") !=
        std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("compare: Wilcoxon and Mann-Whitney as scipy, Holm within families, one-line errors", "[cli][compare]") {
  const auto dir = temp_dir("gaintune_cli_compare");
  const auto file = dir / "samples.json";
  {
    std::ofstream(file) << R"({"comparisons": [
      {"name": "paired", "a": [0.3, 1.2, 2.9, 4.1, 5.0, 6.6, 7.7, 8.05], "b": [1, 2, 3, 4, 6, 7, 9, 10], "paired": true},
      {"name": "unpaired", "a": [1, 2, 3, null], "b": [5, 6, 7, 8, 9], "family": "f"},
      {"name": "same", "a": [1, 2, 3], "b": [1, 2, 3], "paired": true, "family": "f"}]})";
  }
  const auto r = cli({"compare", file.string()});
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  const auto& c = j.at("comparisons");
  REQUIRE(c.size() == 3);
  // scipy 1.10: wilcoxon(d) -> statistic 1.0, p 0.015625 (exact); mannwhitneyu -> 5.0, 0.2857142857142857.
  CHECK(c[0].at("test") == "wilcoxon");
  CHECK(c[0].at("statistic").get<double>() == 1.0);
  CHECK(c[0].at("p").get<double>() == Approx(0.015625).epsilon(1e-12));
  CHECK(c[0].at("p_holm").get<double>() == Approx(0.015625).epsilon(1e-12));  // alone in its family
  CHECK(c[0].at("significant") == true);
  CHECK(c[1].at("test") == "mann-whitney");
  CHECK(c[1].at("statistic").get<double>() == 5.0);
  CHECK(c[1].at("p").get<double>() == Approx(0.2857142857142857).epsilon(1e-12));
  CHECK(c[1].at("p_a_better").get<double>() == Approx(0.75));  // 15 of 20 pairs a < b (inf loses 5)
  CHECK(c[1].at("median_a").get<double>() == 2.5);
  CHECK(c[2].at("p").get<double>() == 1.0);
  CHECK(c[1].at("p_holm").get<double>() == Approx(std::min(1.0, 2 * 0.2857142857142857)));  // Holm over family f
  CHECK(c[2].at("p_holm").get<double>() == 1.0);

  auto write = [&](const char* name, const char* text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  expect_bad_input({{"compare", write("a.json", "[]")},
                    {"compare", write("b.json", "{\"comparisons\": [{\"name\": \"x\", \"a\": [1]}]}")},
                    {"compare", write("c.json", "{\"comparisons\": [{\"name\": \"x\", \"a\": [], \"b\": [1]}]}")},
                    {"compare", write("d.json", "{\"comparisons\": [{\"name\": \"x\", \"a\": [\"q\"], \"b\": [1]}]}")},
                    {"compare", write("e.json", "{\"comparisons\": [{\"name\": \"x\", \"a\": [1, 2], \"b\": [1], \"paired\": true}]}")},
                    {"compare", write("f.json", "{\"comparisons\": [{\"name\": \"x\", \"a\": [1], \"b\": [1], \"tail\": 1}]}")},
                    {"compare", write("g.json", "{\"comparisons\": [], \"alpha\": 1}")},
                    {"compare", file.string(), "--alpha", "2"},
                    {"compare"}},
                   [] {});
  CHECK(cli({"compare", (dir / "b.json").string()}).err.find("key 'b' is missing") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("bad input: one line on stderr, exit status 2, nothing written", "[cli][errors]") {
  const auto dir = temp_dir("gaintune_cli_err");
  const auto csv = dir / "keep.csv";
  { std::ofstream(csv) << "precious\n"; }
  const std::vector<std::vector<std::string>> bad = {
      {"simulate", "--problem", "pvtol:controller=pid", "--out", csv.string()},
      {"simulate", "--problem", "pvtol:trajectory=square", "--out", csv.string()},
      {"simulate", "--point", "b9=1", "--out", csv.string()},
      {"simulate", "--point", "b1=abc", "--out", csv.string()},
      {"simulate", "--point", "b1", "--out", csv.string()},
      {"simulate", "--problem", "pvtol:wf=-3", "--out", csv.string()},
      {"simulate", "--problem", "pvtol:b1=3", "--out", csv.string()},
      {"simulate", "--problem", "pvtol:w_x=1", "--out", csv.string()},
      {"simulate", "--problem", "pvtol:horizon=-1", "--out", csv.string()},
      {"simulate", "--problem", "pvtol:horizon=abc", "--out", csv.string()},
      {"simulate", "--problem", "sphere", "--out", csv.string()},
      {"simulate", "--reference", "table9", "--out", csv.string()},
      {"simulate", "--series", "nope", "--out", csv.string()},
      {"simulate", "--every", "0", "--out", csv.string()},
      {"simulate", "--bogus"},
      {"simulate", "--out", (dir / "keep.csv" / "under_a_file.csv").string()},
      {"frobnicate"},
      {},
  };
  expect_bad_input(bad, [&] { CHECK(read(csv) == "precious\n"); });
  // Messages name the item and the allowed values.
  CHECK(cli({"simulate", "--problem", "pvtol:controller=pid"}).err.find("(allowed: hob | smc | ismc)") != std::string::npos);
  CHECK(cli({"simulate", "--point", "b9=1"}).err.find("allowed: w11, w12") != std::string::npos);
  CHECK(cli({"simulate", "--reference", "x"}).err.find("(allowed: table1)") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("list names a problem's parameters, variables with bounds and reference points", "[cli][list]") {
  const auto r = cli({"list"});
  REQUIRE(r.status == 0);
  for (const char* s : {"hob | smc | ismc", "spiral_eight", "spiral_circle", "w11", "b3", "eps", "wf", "kappa", "table1"}) {
    INFO(s);
    CHECK(r.out.find(s) != std::string::npos);
  }
  const auto j = nlohmann::json::parse(cli({"list", "--json"}).out);
  CHECK(j.at("variables").size() == 12);
  CHECK(j.at("variables")[0].at("name") == "w11");
  CHECK(j.at("variables")[0].at("upper") == 20.0);
  CHECK(j.at("reference_points")[0].at("name") == "table1");
  CHECK(j.at("reference_points")[0].at("x")[0] == 6.5);
  CHECK(j.at("point_report") == true);
  // The spec's parameters and the catalogue are one description: every constant is a key.
  std::vector<std::string> keys;
  for (const auto& p : j.at("parameters")) keys.push_back(p.at("name"));
  for (const char* k : {"controller", "w_e", "settle_band", "tau", "u2_max", "wf", "disturbance"}) {
    INFO(k);
    CHECK(std::find(keys.begin(), keys.end(), k) != keys.end());
  }
  const auto g = nlohmann::json::parse(cli({"list", "--problem", "g06", "--json"}).out);
  CHECK(g.at("constraints").size() == 2);
  CHECK(g.at("point_report") == false);
  CHECK(cli({"list", "--problem", "nope"}).status == 2);
}

TEST_CASE("help exits 0", "[cli]") {
  CHECK(cli({"--help"}).status == 0);
  const auto r = cli({"simulate", "--help"});
  CHECK(r.status == 0);
  CHECK(r.out.find("--point") != std::string::npos);
}

TEST_CASE("tune writes result.json and trace.csv, results are identical with 1 and 2 threads", "[cli][tune]") {
  const auto dir = temp_dir("gaintune_cli_tune");
  const std::string problem = "pvtol:controller=hob,trajectory=spiral_eight,gains=paper,horizon=3";
  auto tune = [&](const std::string& out, const std::string& threads) {
    return cli({"tune", "--problem", problem, "--optimizer", "fofa", "--opt", "population=8", "--budget", "40", "--seed",
                "3", "--threads", threads, "--out", (dir / out).string(), "--quiet"});
  };
  const auto one = tune("one", "1"), two = tune("two", "2");
  REQUIRE(one.status == 0);
  REQUIRE(two.status == 0);
  CHECK(one.out.find("table1") != std::string::npos);  // tuned gains next to the paper's
  CHECK(one.out.find("b2") != std::string::npos);
  CHECK(read(dir / "one" / "result.json") == read(dir / "two" / "result.json"));  // byte for byte
  CHECK(read(dir / "one" / "trace.csv") == read(dir / "two" / "trace.csv"));
  // Every SIMD path of the lockstep batches (the run above used the widest) writes the same files.
  for (const auto* path : {"scalar", "sse2", "auto"}) {
    INFO("--simd " << path);
    const auto r = cli({"--simd", path, "tune", "--problem", problem, "--optimizer", "fofa", "--opt", "population=8", "--budget",
                        "40", "--seed", "3", "--threads", "2", "--out", (dir / path).string(), "--quiet"});
    REQUIRE(r.status == 0);
    CHECK(read(dir / "one" / "result.json") == read(dir / path / "result.json"));
    CHECK(nlohmann::json::parse(read(dir / path / "manifest.json")).at("simd").get<std::string>() ==
          (std::string(path) == "auto" ? nlohmann::json::parse(read(dir / "one" / "manifest.json")).at("simd").get<std::string>()
                                       : std::string(path)));
  }
  const auto j = nlohmann::json::parse(read(dir / "one" / "result.json"));
  CHECK(j.at("format") == "gaintune-run/1");
  CHECK(j.at("evaluations") == 40);
  CHECK(j.at("variables") == std::vector<std::string>{"b1", "b2", "b3"});
  CHECK(j.at("closed_loop").at("references").at("table1").at("variables").at("b1") == 9.0);
  CHECK(j.at("closed_loop").at("references").at("table1").at("parameters").at("w11") == 6.5);
  CHECK(j.at("best_f").get<double>() == j.at("closed_loop").at("best").at("metrics").at("cost").get<double>());
  CHECK_FALSE(j.contains("seconds"));  // timings go to the manifest only
  CHECK(nlohmann::json::parse(read(dir / "one" / "manifest.json")).contains("seconds"));
  const std::string trace = read(dir / "one" / "trace.csv");
  CHECK(trace.rfind("evaluations,best_f\n", 0) == 0);
  // A benchmark function reports f - f*.
  const auto b = cli({"tune", "--problem", "bbob:f=1,dim=4", "--optimizer", "cmaes", "--budget", "800", "--out",
                      (dir / "bbob").string(), "--quiet"});
  REQUIRE(b.status == 0);
  CHECK(b.out.find("f - f* = ") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("optimizers and problems list the registries with their options", "[cli][registry]") {
  const auto o = cli({"optimizers"});
  REQUIRE(o.status == 0);
  for (const char* s : {"fa —", "fofa —", "cmaes —", "random —", "ceres —", "nlopt:GN_CRS2_LM", "<name>+ceres", "omega",
                        "memory", "ipop"}) {
    INFO(s);
    CHECK(o.out.find(s) != std::string::npos);
  }
  const auto oj = nlohmann::json::parse(cli({"optimizers", "--json"}).out);
  CHECK(oj.size() > 10);
  const auto p = cli({"problems"});
  REQUIRE(p.status == 0);
  for (const char* s : {"pvtol —", "bbob —", "sphere —", "rastrigin —", "ackley —", "griewank —", "controller", "gains"}) {
    INFO(s);
    CHECK(p.out.find(s) != std::string::npos);
  }
  CHECK(nlohmann::json::parse(cli({"problems", "--json"}).out).size() == 23);
}

TEST_CASE("tune --opt-file reads optimizer options from TOML, --opt overrides it", "[cli][tune][toml]") {
  const auto dir = temp_dir("gaintune_cli_toml");
  { std::ofstream(dir / "fofa.toml") << "# FOFA variant\npopulation = 10\nmemory = \"anchored\"\nomega = 0.8\n"; }
  { std::ofstream(dir / "bad.toml") << "population = [1, 2]\n"; }
  const auto r = cli({"tune", "--problem", "sphere:dim=3", "--optimizer", "fofa", "--opt-file", (dir / "fofa.toml").string(),
                      "--opt", "omega=0.9", "--budget", "100", "--out", (dir / "r").string(), "--quiet"});
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(read(dir / "r" / "result.json"));
  CHECK(j.at("options").at("population") == "10");
  CHECK(j.at("options").at("memory") == "anchored");
  CHECK(j.at("options").at("omega") == "0.9");
  const auto bad = cli({"tune", "--problem", "sphere:dim=3", "--optimizer", "fofa", "--opt-file", (dir / "bad.toml").string(),
                        "--out", (dir / "b").string()});
  CHECK(bad.status == 2);
  CHECK(one_line(bad.err));
  CHECK(bad.err.find("bad.toml:1: key 'population'") != std::string::npos);
  const auto wrong = cli({"tune", "--problem", "sphere:dim=3", "--optimizer", "fofa", "--opt-file", (dir / "fofa.toml").string(),
                          "--opt", "memory=sideways", "--out", (dir / "w").string()});
  CHECK(wrong.status == 2);
  CHECK(wrong.err == "gaintune: error: optimizer fofa: option 'memory': 'sideways' not allowed (allowed: positions | "
                     "displacements | anchored)\n");
  std::filesystem::remove_all(dir);
}

namespace {

/// A directory of things no bad command may damage: a regular file, a complete run, a device
/// node, a FIFO and a symlink (the device is made with mknod here, never /dev/null itself).
struct Precious {
  std::filesystem::path dir = temp_dir("gaintune_cli_precious");
  std::filesystem::path file = dir / "keep.csv", run = dir / "run", dev = dir / "dev", fifo = dir / "fifo",
                        link = dir / "link", target = dir / "target";
  std::map<std::string, std::string> run_files;
  bool have_dev = false;
  Precious() {
    { std::ofstream(file) << "precious\n"; }
    { std::ofstream(target) << "target\n"; }
    REQUIRE(cli({"tune", "--problem", "sphere:dim=3", "--optimizer", "random", "--budget", "20", "--out", run.string(),
                 "--quiet"}).status == 0);
    for (const auto& e : std::filesystem::directory_iterator(run)) run_files[e.path().filename()] = read(e.path());
    have_dev = ::mknod(dev.c_str(), S_IFCHR | 0600, makedev(1, 3)) == 0;  // as root (CI): a copy of /dev/null
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    std::filesystem::create_symlink(target, link);
  }
  ~Precious() { std::filesystem::remove_all(dir); }
  void check_untouched() const {
    CHECK(read(file) == "precious\n");
    CHECK(read(target) == "target\n");
    for (const auto& [name, content] : run_files) CHECK(read(run / name) == content);
    CHECK(gaintune::is_complete_run(run));
    if (have_dev) CHECK(std::filesystem::is_character_file(std::filesystem::symlink_status(dev)));
    CHECK(std::filesystem::is_fifo(std::filesystem::symlink_status(fifo)));
    CHECK(std::filesystem::is_symlink(std::filesystem::symlink_status(link)));
  }
};

struct BadInput {
  std::vector<std::string> args;
  std::string message;  // a part of the one-line message
};

}  // namespace

TEST_CASE("bad input, table-driven: exit 2, one line naming the item, nothing already written damaged", "[cli][errors]") {
  const Precious p;
  const std::string f = p.file.string(), r = p.run.string(), d = p.dir.string();
  const std::string fresh = (p.dir / "fresh").string();  // a new output path for tune
  const std::string long_name(100000, 'x');
  const std::vector<BadInput> table = {
      // simulate: names, values, duplicates, ranges
      {{"simulate", "--problem", "pvtol:controller=pid", "--out", f}, "problem pvtol: option 'controller': 'pid' not allowed (allowed: hob | smc | ismc)"},
      {{"simulate", "--problem", "pvtol:trajectory=square", "--out", f}, "option 'trajectory': 'square' not allowed"},
      {{"simulate", "--point", "b9=1", "--out", f}, "--point: unknown variable 'b9' (allowed: w11, w12"},
      {{"simulate", "--point", "b1=abc", "--out", f}, "--point b1: 'abc' is not a finite number"},
      {{"simulate", "--point", "b1", "--out", f}, "'b1' is not of the form key=value"},
      {{"simulate", "--point", "a1=2", "a1=3", "--out", f}, "--point: 'a1' given twice"},
      {{"simulate", "--problem", "pvtol:gains=paper", "--point", "a1=2", "--out", f}, "unknown variable 'a1' (allowed: b1, b2, b3)"},
      {{"simulate", "--problem", "pvtol:wf=-3", "--out", f}, "option 'wf': -3 not allowed (allowed: [0, inf])"},
      {{"simulate", "--problem", "pvtol:b1=3", "--out", f}, "unknown parameter 'b1'"},
      {{"simulate", "--problem", "pvtol:wf=1,wf=2", "--out", f}, "'wf' given twice"},
      {{"simulate", "--problem", "pvtol:fy_min=0", "--out", f}, "option 'fy_min': 0 not allowed (allowed: [1e-06, inf])"},
      {{"simulate", "--problem", "pvtol:w_x=1", "--out", f}, "unknown parameter 'w_x'"},
      {{"simulate", "--problem", "pvtol:w_e=1e308", "--out", f}, "option 'w_e': 1e+308 not allowed (allowed: [0, 1e+12])"},
      {{"simulate", "--problem", "pvtol:w_u=-1", "--out", f}, "option 'w_u': -1 not allowed (allowed: [0, 1e+12])"},
      {{"simulate", "--problem", "pvtol:horizon=-1", "--out", f}, "option 'horizon': -1 not allowed (allowed: [0.001, 10000])"},
      {{"simulate", "--problem", "pvtol:horizon=abc", "--out", f}, "option 'horizon': 'abc' is not a finite number"},
      {{"simulate", "--problem", "pvtol:dt=1e-320", "--out", f}, "option 'dt': 1e-320 not allowed (allowed: [1e-05, 0.1])"},
      {{"simulate", "--problem", "pvtol:dt=1e-400", "--out", f}, "option 'dt': '1e-400' is not a finite number"},
      {{"simulate", "--every", "0", "--out", f}, "--every: 0 outside [1, 1000000000]"},
      {{"simulate", "--every", "-1", "--out", f}, "--every: '-1' is not an integer in [1, 1000000000]"},
      {{"simulate", "--every", "99999999999999999999", "--out", f}, "--every: '99999999999999999999' outside"},
      {{"simulate", "--problem", "pvtol:horizon=0.0015", "--out", f}, "is not a whole number of steps"},
      {{"simulate", "--problem", "sphere", "--out", f}, "has no time series or figures (--points, --out, --series, --figures need a closed loop"},
      {{"simulate", "--reference", "table9", "--out", f}, "--reference: unknown 'table9' (allowed: table1)"},
      // pid: plant parameters out of range, a delay that is not whole steps, Ms_max <= 1, a short horizon
      {{"simulate", "--problem", "pid:plant=fotd,T=0", "--out", f}, "problem pid: option 'T': 0 not allowed (allowed: [0.001, 10000])"},
      {{"simulate", "--problem", "pid:plant=fotd,L=1,dt=0.3", "--out", f}, "L (the delay) with dt: 1 is not a whole number of steps"},
      {{"simulate", "--problem", "pid:ms_max=1", "--out", f}, "problem pid: ms_max: 1 must lie in (1, 10]"},
      {{"simulate", "--problem", "pid:horizon=3", "--out", f}, "problem pid: horizon: 3 is too short for the load response"},
      {{"simulate", "--problem", "pid:plant=rhpzero,alpha=0", "--out", f}, "problem pid: alpha: 0 outside (0, 10]"},
      {{"simulate", "--problem", "pid", "--point", "kp=x", "--out", f}, "--point kp: 'x' is not a finite number"},
      {{"simulate", "--problem", "pid:controller=pi", "--point", "kd=1", "--out", f}, "unknown variable 'kd' (allowed: kp, ki)"},
      {{"tune", "--problem", "g06", "--optimizer", "nlopt:LN_BOBYQA", "--out", f + "_dir"}, "does not handle constraints"},
      {{"tune", "--problem", "pid", "--optimizer", "reference", "--opt", "point=x", "--out", f + "_dir"}, "has no reference point 'x'"},
      {{"simulate", "--bogus"}, "--bogus"},
      {{"--simd", "avx3", "simulate", "--out", f}, "--simd: unknown SIMD path 'avx3' (allowed: auto, scalar, sse2"},
      {{"simulate", "--out", f, "--simd", "AVX2"}, "--simd: unknown SIMD path 'AVX2'"},
      {{"--capping", "maybe", "simulate", "--out", f}, "--capping: 'maybe' not allowed (allowed: on, off)"},
      // simulate --out: only a regular file or a new path
      {{"simulate", "--problem", "pvtol:horizon=1", "--out", (p.file / "under_a_file.csv").string()}, "--out"},
      {{"simulate", "--problem", "pvtol:horizon=1", "--out", p.fifo.string()}, "is a FIFO; gaintune writes only regular files"},
      {{"simulate", "--problem", "pvtol:horizon=1", "--out", p.link.string()}, "is a symbolic link"},
      {{"simulate", "--problem", "pvtol:horizon=1", "--out", d}, "is a directory"},
      // commands
      {{"frobnicate"}, "unknown command 'frobnicate' (allowed: simulate, list, tune, optimizers, problems"},
      {{}, "a command is required (allowed: simulate, list, tune"},
      {{"--plugin", "x.so"}, "a command is required"},
      // tune: unsigned flags never wrap
      {{"tune", "--problem", "sphere", "--seed", "-1", "--out", fresh}, "--seed: '-1' is not an integer in [0, 18446744073709551615]"},
      {{"tune", "--problem", "sphere", "--seed", "99999999999999999999", "--out", fresh}, "--seed: '99999999999999999999' outside"},
      {{"tune", "--problem", "sphere", "--seed", "18446744073709551616", "--out", fresh}, "outside [0, 18446744073709551615]"},
      {{"tune", "--problem", "sphere", "--seed", "1.5", "--out", fresh}, "--seed: '1.5' is not an integer"},
      {{"tune", "--problem", "sphere", "--run", "-1", "--out", fresh}, "--run: '-1' is not an integer"},
      {{"tune", "--problem", "sphere", "--budget", "0", "--out", fresh}, "--budget: 0 outside [1, 1000000000000]"},
      {{"tune", "--problem", "sphere", "--budget", "abc", "--out", fresh}, "--budget: 'abc' is not an integer"},
      {{"tune", "--problem", "sphere", "--threads", "-1", "--out", fresh}, "--threads: '-1' is not an integer in [0, 1024]"},
      {{"tune", "--problem", "sphere", "--threads", "5000", "--out", fresh}, "--threads: 5000 outside [0, 1024]"},
      {{"tune", "--problem", "sphere", "--max-seconds", "0", "--out", fresh}, "--max-seconds: 0 outside"},
      {{"tune", "--problem", "sphere", "--target", "nan", "--out", fresh}, "--target: 'nan' is not a number"},
      // tune: registries, options, duplicates
      {{"tune", "--problem", "nope", "--out", fresh}, "problem: unknown 'nope' (allowed: ackley, bbob"},
      {{"tune", "--problem", "sphere:dim=x", "--out", fresh}, "problem sphere: option 'dim': 'x' is not an integer (allowed: [1, 10000])"},
      {{"tune", "--problem", "sphere:dim=5,dim=6", "--out", fresh}, "problem sphere: 'dim' given twice"},
      {{"tune", "--problem", "sphere", "--optimizer", "nope", "--out", fresh}, "optimizer: unknown 'nope'"},
      {{"tune", "--problem", "sphere", "--optimizer", long_name, "--out", fresh}, "...' (100000 characters)"},
      {{"tune", "--problem", "sphere", "--optimizer", "fa", "--opt", "gamma=-1", "--out", fresh},
       "optimizer fa: option 'gamma': -1 not allowed (allowed: [0, 1e+06])"},
      {{"tune", "--problem", "sphere", "--optimizer", "fa", "--opt", "gamma", "--out", fresh}, "not of the form key=value"},
      {{"tune", "--problem", "sphere", "--optimizer", "fa", "--opt", "speed=1", "--out", fresh}, "unknown option 'speed'"},
      {{"tune", "--problem", "sphere", "--opt", "population=5", "--opt", "population=6", "--out", fresh},
       "--opt: 'population' given twice"},
      {{"tune", "--problem", "sphere", "--opt-file", d, "--out", fresh}, "is a directory, not a regular file"},
      {{"tune", "--problem", "sphere", "--opt-file", "", "--out", fresh}, "--opt-file: an empty value"},
      {{"tune", "--problem", "sphere", "--opt-file", "/proc/self/mem", "--out", fresh}, "cannot read the file"},
      {{"tune", "--problem", "sphere", "--opt-file", (p.dir / "missing.toml").string(), "--out", fresh}, "does not exist"},
      {{"tune", "--problem", "sphere"}, "--out"},
      // tune: runs that cannot work are refused before they start
      {{"tune", "--problem", "rastrigin", "--optimizer", "ceres", "--out", fresh}, "offers no residual vector"},
      {{"tune", "--problem", "rastrigin", "--optimizer", "fa+ceres", "--out", fresh}, "offers no residual vector"},
      {{"tune", "--problem", "pvtol", "--optimizer", "ceres", "--budget", "10", "--out", fresh},
       "optimizer ceres: needs a budget of at least 27 evaluations on this 12-dimensional problem (given 10)"},
      {{"tune", "--problem", "sphere:dim=1", "--optimizer", "nlopt:LN_NEWUOA", "--out", fresh}, "needs a problem of dimension >= 2"},
      {{"tune", "--problem", "sphere:dim=2", "--optimizer", "nlopt:GN_AGS", "--out", fresh}, "optimizer: unknown 'nlopt:GN_AGS'"},
      {{"tune", "--problem", "sphere:dim=10000", "--optimizer", "cmaes", "--budget", "300", "--out", fresh},
       "optimizer cmaes: needs about"},
      {{"tune", "--problem", "sphere:dim=10000", "--optimizer", "nlopt:LN_BOBYQA", "--budget", "300", "--out", fresh},
       "over the limit of 4096 MiB"},
      {{"tune", "--problem", "sphere:dim=1000", "--optimizer", "fa", "--opt", "population=100000", "--out", fresh},
       "optimizer fa: needs about"},
      {{"tune", "--problem", "sphere:dim=400", "--optimizer", "cmaes", "--max-memory", "1", "--out", fresh}, "over the limit of 1 MiB"},
      // tune --out: never over a non-directory
      {{"tune", "--problem", "sphere", "--budget", "5", "--out", f}, "--out"},
      {{"tune", "--problem", "sphere", "--budget", "5", "--out", p.fifo.string()}, "--out"},
      // pvtol weights: the range that keeps J finite and ordered
      {{"tune", "--problem", "pvtol:w_e=1e13", "--out", fresh}, "option 'w_e': 1e+13 not allowed (allowed: [0, 1e+12])"},
  };
  for (const auto& row : table) {
    std::string joined;
    for (const auto& a : row.args) joined += (a.size() > 60 ? a.substr(0, 60) + "..." : a) + " ";
    INFO(joined);
    const auto res = cli(row.args);
    INFO(res.err);
    CHECK(res.status == 2);
    CHECK(one_line(res.err));
    CHECK(res.err.rfind("gaintune: error: ", 0) == 0);
    CHECK(res.err.size() < 600);  // a 100 KB argument is cut
    CHECK(res.err.find(row.message) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(fresh));  // refused before anything was created
    p.check_untouched();
  }
  if (p.have_dev) {  // the device node: refused, and still a device afterwards
    const auto res = cli({"simulate", "--problem", "pvtol:horizon=1", "--out", p.dev.string()});
    CHECK(res.status == 2);
    CHECK(res.err.find("is a character device") != std::string::npos);
    p.check_untouched();
  } else {
    WARN("not root: mknod failed, the device-node case was skipped");
  }
}

TEST_CASE("inputs at the edge of their range are accepted", "[cli]") {
  // `list` shows u2_max = inf as the default: it must be settable back to inf.
  CHECK(cli({"simulate", "--problem", "pvtol:horizon=1,u2_max=inf", "--json"}).status == 0);
  CHECK(cli({"simulate", "--problem", "pvtol:horizon=1,u2_max=50,w_e=1e12", "--json"}).status == 0);
  const auto dir = temp_dir("gaintune_cli_edges");
  CHECK(cli({"tune", "--problem", "sphere:dim=2", "--optimizer", "random", "--budget", "1", "--seed", "18446744073709551615",
             "--run", "18446744073709551615", "--out", (dir / "a").string(), "--quiet"}).status == 0);
  // --opt-file is a base layer, --opt overrides it (a key twice within one layer is refused above).
  { std::ofstream(dir / "o.toml") << "population = 10\n"; }
  CHECK(cli({"tune", "--problem", "sphere:dim=2", "--optimizer", "fa", "--opt-file", (dir / "o.toml").string(), "--opt",
             "population=12", "--budget", "24", "--out", (dir / "b").string(), "--quiet"}).status == 0);
  CHECK(nlohmann::json::parse(read(dir / "b" / "result.json")).at("options").at("population") == "12");
  std::filesystem::remove_all(dir);
}

TEST_CASE("a second run into a locked --out directory is refused, the first run's files stay whole", "[cli][io]") {
  const auto dir = temp_dir("gaintune_cli_lock");
  const auto out = dir / "r";
  REQUIRE(cli({"tune", "--problem", "sphere:dim=3", "--budget", "30", "--seed", "1", "--out", out.string(), "--quiet"}).status == 0);
  const std::string before = read(out / "result.json");
  // A finished run is never replaced ...
  const auto again = cli({"tune", "--problem", "sphere:dim=3", "--budget", "30", "--seed", "2", "--out", out.string(), "--quiet"});
  CHECK(again.status == 2);
  CHECK(again.err.find("holds a finished run") != std::string::npos);
  CHECK(read(out / "result.json") == before);
  // ... a unit without its marker (a killed run's) may be taken over, but not while another
  // writer holds its lock ...
  std::filesystem::remove(out / gaintune::kCompleteMarker);
  {
    gaintune::RunDirectory held(out, "test");  // another writer holds the lock
    const auto r = cli({"tune", "--problem", "sphere:dim=3", "--budget", "30", "--seed", "2", "--out", out.string(), "--quiet"});
    CHECK(r.status == 2);
    CHECK(one_line(r.err));
    CHECK(r.err.find("another gaintune run is writing into this directory") != std::string::npos);
    CHECK(read(out / "result.json") == before);
  }
  // ... and once released, it is, leaving no temporary behind.
  { std::ofstream(out / ".trace.csv.tmp.99999.0") << "stale"; }
  REQUIRE(cli({"tune", "--problem", "sphere:dim=3", "--budget", "30", "--seed", "2", "--out", out.string(), "--quiet"}).status == 0);
  CHECK(read(out / "result.json") != before);
  CHECK(gaintune::is_complete_run(out));
  CHECK_FALSE(std::filesystem::exists(out / ".trace.csv.tmp.99999.0"));
  // A unit whose marker does not match its files is not complete.
  { std::ofstream(out / "trace.csv", std::ios::app) << "1,2\n"; }
  CHECK_FALSE(gaintune::is_complete_run(out));
  std::filesystem::remove_all(dir);
}

#include "core/registry.hpp"

TEST_CASE("spec strings name every parameter and option, the registries rebuild the same objects", "[cli][spec]") {
  auto& problems = gaintune::ProblemRegistry::global();
  const std::string pv = problems.canonical("pvtol:horizon=10.0,gains=paper");
  CHECK(pv == "pvtol:controller=hob,trajectory=spiral_eight,gains=paper,horizon=10,dt=0.001,w_e=1,w_u=0.001,w_tv=1e-04,"
              "settle_band=0.05,tau=0.01,u1_max=1e+09,u2_max=inf,L=2,om_c1=2,om_c2=2.12,om_c3=1.1,e0=0.05,e_exit=2,"
              "sigma1=1,kappa=4,wf=50,fy_min=0.1,disturbance=1,scenarios=0,scenario_seed=1,robust=mean");
  CHECK(problems.canonical(pv) == pv);  // a fixed point
  CHECK(problems.make("pvtol:horizon=10,gains=paper")->spec() == pv);
  // A constant the controller ignores is left out of its canonical spec and refused when set.
  const std::string smc = problems.canonical("pvtol:controller=smc,gains=a1");
  CHECK(smc.find(",K1=0.6,K2=0.35,") != std::string::npos);
  for (const char* k : {",e0=", ",e_exit=", ",sigma1=", ",c="}) CHECK(smc.find(k) == std::string::npos);
  CHECK(problems.canonical("pvtol:controller=ismc,gains=a1").find(",c=0.5,") != std::string::npos);
  CHECK(problems.canonical("pvtol:controller=smc,gains=a1,e0=0.05") == smc);  // the default: earlier canonical specs
  CHECK_THROWS_WITH(problems.canonical("pvtol:controller=smc,e0=0.1"),
                    Catch::Contains("parameter 'e0' does not apply here (it applies to controller=hob)"));
  CHECK_THROWS_WITH(problems.canonical("pvtol:K1=1"), Catch::Contains("parameter 'K1' does not apply here (it applies to controller=smc, ismc)"));
  CHECK(problems.canonical("sphere:dim=3,shift=yes") == problems.canonical("sphere:shift=true,dim=3.0"));
  CHECK(problems.canonical("sphere:dim=3") != problems.canonical("sphere:dim=4"));
  auto& opts = gaintune::OptimizerRegistry::global();
  std::vector<std::string> names;
  for (const auto* e : opts.entries()) names.push_back(e->name);
  for (const char* c : {"fofa+ceres", "cmaes+ceres", "nlopt:LN_BOBYQA+ceres"}) names.push_back(c);
  for (const auto& name : names) {
    INFO(name);
    const auto spec = opts.make(name)->spec();
    CHECK(opts.make_spec(spec)->spec() == spec);
    CHECK(opts.make_spec(spec)->options() == opts.make(name)->options());
  }
}

TEST_CASE("rerun repeats every algorithm's run byte for byte from its result.json", "[cli][rerun]") {
  const auto dir = temp_dir("gaintune_cli_rerun");
  std::vector<std::string> names;
  for (const auto* e : gaintune::OptimizerRegistry::global().entries())
    if (e->name != "reference") names.push_back(e->name);  // the ellipsoid has no reference point: below, on pid
  for (const char* c : {"fofa+ceres", "cmaes+ceres", "random+ceres"}) names.push_back(c);
  int k = 0;
  for (const auto& name : names) {
    INFO(name);
    const auto a = dir / ("a" + std::to_string(k)), b = dir / ("b" + std::to_string(k));
    ++k;
    // Front builders on a front problem; pagmo's algorithms with a population that fits 60 evaluations.
    const bool fronts = gaintune::OptimizerRegistry::global().make(name)->supports_multiobjective();
    std::vector<std::string> args{"tune", "--problem", fronts ? "zdt3:dim=4" : "ellipsoid:dim=3,shift=1,seed=4", "--optimizer", name,
                                  "--budget", "60", "--seed", "5", "--run", "2", "--out", a.string(), "--quiet"};
    if (name.rfind("pagmo:", 0) == 0 || name == "nsga2" || name == "moead") args.insert(args.end(), {"--opt", "population=12"});
    if (name == "pagmo:moead") args.push_back("neighbours=4");
    const auto t = cli(args);
    REQUIRE(t.status == 0);
    const auto r = cli({"rerun", (a / "result.json").string(), "--out", b.string(), "--threads", "2", "--quiet"});
    REQUIRE(r.status == 0);
    CHECK(read(a / "result.json") == read(b / "result.json"));
    CHECK(read(a / "trace.csv") == read(b / "trace.csv"));
  }
  // PVTOL: the closed-loop report in result.json is repeated too; a target is part of the budget.
  const auto pa = dir / "pa", pb = dir / "pb";
  REQUIRE(cli({"tune", "--problem", "pvtol:horizon=2,gains=paper,w_u=0.002", "--optimizer", "cmaes", "--budget", "30",
               "--target", "1.5", "--out", pa.string(), "--quiet"}).status == 0);
  REQUIRE(cli({"rerun", (pa / "result.json").string(), "--out", pb.string(), "--quiet"}).status == 0);
  CHECK(read(pa / "result.json") == read(pb / "result.json"));
  // A constrained closed loop (violations in the trace) and a reference point, with 2 threads.
  for (const auto& [opt, extra] : std::vector<std::pair<std::string, std::string>>{{"nlopt:LN_COBYLA", ""}, {"fa", ""},
                                                                                {"reference", "point=simc"}}) {
    INFO(opt);
    const auto ca = dir / ("c" + opt.substr(0, 3)), cb = dir / ("d" + opt.substr(0, 3));
    std::vector<std::string> args{"tune", "--problem", "pid:plant=lag,n=3,controller=pi", "--optimizer", opt, "--budget", "200",
                                  "--threads", "2", "--out", ca.string(), "--quiet"};
    if (!extra.empty()) args.insert(args.end(), {"--opt", extra});
    REQUIRE(cli(args).status == 0);
    REQUIRE(cli({"rerun", (ca / "result.json").string(), "--out", cb.string(), "--threads", "1", "--quiet"}).status == 0);
    CHECK(read(ca / "result.json") == read(cb / "result.json"));
    CHECK(read(ca / "trace.csv") == read(cb / "trace.csv"));
    const auto j = nlohmann::json::parse(read(ca / "result.json"));
    CHECK(j.contains("best_violation"));
    CHECK(j.at("trace")[0].size() == 3);  // [evaluations, best f, violation]
    CHECK(read(ca / "trace.csv").rfind("evaluations,best_f,violation\n", 0) == 0);
    CHECK(j.at("closed_loop").at("references").contains("amigo"));
  }
  // Bad result files: one line, exit 2, nothing written.
  { std::ofstream(dir / "bad.json") << "{\"format\": \"something-else\"}"; }
  { std::ofstream(dir / "notjson.json") << "not json"; }
  { std::ofstream(dir / "missing.json") << "{\"format\": \"gaintune-run/1\", \"problem\": \"sphere\"}"; }
  for (const auto& [file, message] : std::vector<std::pair<std::string, std::string>>{
           {"bad.json", "not a gaintune result file"}, {"notjson.json", "not JSON"},
           {"missing.json", "key 'algorithm' is missing"}, {"nope.json", "does not exist"}}) {
    const auto r = cli({"rerun", (dir / file).string(), "--out", (dir / "never").string()});
    INFO(file << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(one_line(r.err));
    CHECK(r.err.find(message) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "never"));
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("suite files: every error names the file, the line and the key, before any run", "[cli][suite]") {
  const auto dir = temp_dir("gaintune_cli_suite");
  const std::string head = "name = \"t\"\nbudget = 20\nseeds = 2\n";
  const std::string prob = "[[problems]]\nlabel = \"sph\"\nspec = \"sphere:dim=2\"\n";
  const std::string opt = "[[optimizers]]\nlabel = \"A\"\nname = \"random\"\n";
  const std::string pid = "[[problems]]\nlabel = \"pid\"\nspec = \"pid:plant=fotd,controller=pi\"\n";
  struct Case {
    std::string text, message;
  };
  const std::vector<Case> cases = {
      {head + "colour = 3\n" + prob + opt, ":4: key 'colour': unknown key (allowed: name, output, budget"},
      {head + prob + opt + "colour = 3\n", ":10: key 'optimizers[0].colour': unknown key (allowed: label, name"},
      {"name = \"t\"\nseeds = 2\n" + prob + opt, "key 'budget': missing"},
      {head + prob, "key 'optimizers': expected one or more [[optimizers]] tables"},
      {head + opt, "key 'problems': expected one or more [[problems]] tables"},
      {"name = \"t\"\nbudget = 0\nseeds = 2\n" + prob + opt, ":2: key 'budget': 0 outside [1,"},
      {"name = \"t\"\nbudget = 20\nseeds = []\n" + prob + opt, ":3: key 'seeds': the seed list is empty"},
      {"name = \"t\"\nbudget = 20\nseeds = [1, 1]\n" + prob + opt, ":3: key 'seeds': a seed is listed twice"},
      {head + prob + opt + opt, ":11: key 'optimizers[1].label': duplicate label 'A'"},
      {head + prob + "[[optimizers]]\nname = \"nope\"\n", ":8: key 'optimizers[0].name': optimizer: unknown 'nope'"},
      {head + prob + "[[optimizers]]\nname = \"fa\"\noptions = { gamma = -1 }\n",
       ":9: key 'optimizers[0].options': optimizer fa: option 'gamma': -1 not allowed (allowed: [0, 1e+06])"},
      {head + prob + "[[optimizers]]\nname = \"fa\"\nspeed = 3\n", ":9: key 'optimizers[0].speed': unknown key"},
      {head + prob + "[[optimizers]]\nname = \"de\"\nplugin = \"missing.so\"\n",
       ":9: key 'optimizers[0].plugin': no such file 'missing.so'"},
      {head + "[[problems]]\nspec = \"sphere:dim=x\"\n" + opt, ":5: key 'problems[0].spec': problem sphere: option 'dim'"},
      {head + "[[problems]]\nspec = \"rastrigin\"\n[[optimizers]]\nname = \"ceres\"\n",
       ":5: key 'problems[0].spec': with optimizer 'ceres' and budget 20: optimizer ceres: problem"},
      {head + "[[problems]]\nlabel = \"a/b\"\nspec = \"sphere\"\n" + opt, ":5: key 'problems[0].label': 'a/b' is not a valid label"},
      {head + "[targets]\nrule = \"linear\"\n" + prob + opt, ":5: key 'targets.rule': 'linear' not allowed (allowed: log)"},
      {head + "budget = 3\n" + prob + opt, "parse"},  // TOML itself: a key defined twice
      // [[studies]] (docs/experiments.md, "Studies")
      {head + prob + opt + "[[studies]]\nlabel = \"s\"\nkind = \"sweep\"\n",
       ":12: key 'studies[0].kind': 'sweep' not allowed (allowed: simulate, tune)"},
      {head + prob + opt + "[[studies]]\nkind = \"tune\"\n", "key 'studies[0].label': missing"},
      {head + prob + opt + "[[studies]]\nlabel = \"s\"\nkind = \"tune\"\ncolour = 1\n",
       ":13: key 'studies[0].colour': unknown key (allowed: label, kind, problems"},
      {head + prob + opt + "[[studies]]\nlabel = \"s\"\nkind = \"simulate\"\nproblems = [\"nope\"]\n",
       ":13: key 'studies[0].problems': unknown problem label 'nope'"},
      {head + prob + opt + "[[studies]]\nlabel = \"s\"\nkind = \"tune\"\noptimizers = [\"B\"]\n",
       ":13: key 'studies[0].optimizers': unknown optimizer label 'B'"},
      {head + prob + opt + "[[studies]]\nlabel = \"s\"\nkind = \"simulate\"\nbudget = 10\n",
       ":13: key 'studies[0].budget': only for kind = \"tune\""},
      {head + prob + opt + "[[studies]]\nlabel = \"s\"\nkind = \"simulate\"\nvary.colour = [1]\n",
       ":13: key 'studies[0].vary.colour': neither a parameter nor a decision variable of problem 'sph' (variables: x0, x1)"},
      {head + prob + opt + "[[studies]]\nlabel = \"s\"\nkind = \"simulate\"\nvary.dim = [3, 3]\n",
       ":13: key 'studies[0].vary.dim': the value '3' is listed twice"},
      {head + prob + opt + "[[studies]]\nlabel = \"s\"\nkind = \"simulate\"\nvary.dim = [0]\n",
       ":13: key 'studies[0].vary.dim': on problem 'sph': problem sphere: option 'dim'"},
      {head + prob + opt + "[[studies]]\nlabel = \"s\"\nkind = \"tune\"\nvary.x0 = [1]\n",
       ":13: key 'studies[0].vary.x0': not a parameter of problem 'sph' (a tune study varies problem parameters)"},
      {head + prob + opt + "[[studies]]\nlabel = \"s\"\nkind = \"simulate\"\nvary.x0 = [\"a\"]\n",
       ":13: key 'studies[0].vary.x0': 'a' is not a number"},
      {head + prob + opt + "[[studies]]\nlabel = \"s\"\nkind = \"tune\"\nvary.dim = [{ metric = \"ms\", of = \"B\" }]\n",
       "key 'studies[0].vary.dim.of': unknown optimizer label 'B'"},
      {"name = \"t\"\nbudget = 60\nseeds = 2\n" + prob + opt + "[[studies]]\nlabel = \"s\"\nkind = \"tune\"\nbudget = 30\n[[optimizers]]\nlabel = \"C\"\nname = \"pso\"\n",
       "key 'studies[0].budget': optimizer 'C' on problem 'sph': optimizer pso: needs a budget of at least 50"},
      {head + prob + opt + "[[studies]]\nlabel = \"s\"\nkind = \"tune\"\n[[studies]]\nlabel = \"s\"\nkind = \"tune\"\n",
       ":14: key 'studies[1].label': duplicate label 's'"},
      // a study's series (simulate only, checked against the problem's point report)
      {head + prob + opt + "[[studies]]\nlabel = \"s\"\nkind = \"tune\"\nseries = \"run\"\n",
       ":13: key 'studies[0].series': only for kind = \"simulate\""},
      {head + prob + opt + "[[studies]]\nlabel = \"s\"\nkind = \"simulate\"\nevery = 10\n",
       ":13: key 'studies[0].every': only with a series (series = \"NAME\")"},
      {head + prob + opt + "[[studies]]\nlabel = \"s\"\nkind = \"simulate\"\noptimizers = []\n",
       ":13: key 'studies[0].optimizers': an empty list simulates no run: set references = true"},
      {head + prob + opt + "[[studies]]\nlabel = \"s\"\nkind = \"tune\"\noptimizers = []\n",
       ":13: key 'studies[0].optimizers': an empty list only for kind = \"simulate\""},
      {head + prob + opt + "[[studies]]\nlabel = \"s\"\nkind = \"simulate\"\nseries = \"run\"\n",
       ":13: key 'studies[0].series': problem 'sph' has no point report (no series)"},
      {head + pid + opt + "[[studies]]\nlabel = \"s\"\nkind = \"simulate\"\nseries = \"bode\"\n",
       ":13: key 'studies[0].series': 'bode' is not a series of problem 'pid' (allowed: load, setpoint, frequency, nyquist)"},
      {head + pid + opt + "[[studies]]\nlabel = \"s\"\nkind = \"simulate\"\nseries = \"load\"\nchannels = [\"t\", \"q\"]\n",
       ":14: key 'studies[0].channels': 'q' is not a channel of series 'load' (allowed: t, r, d, y, u, e)"},
      {head + pid + opt + "[[studies]]\nlabel = \"s\"\nkind = \"simulate\"\nseries = \"load\"\nchannels = [\"t\", \"t\"]\n",
       ":14: key 'studies[0].channels': the channel 't' is listed twice"},
      {head + pid + opt + "[[studies]]\nlabel = \"s\"\nkind = \"simulate\"\nseries = \"load\"\nevery = 0\n",
       ":14: key 'studies[0].every': 0 outside [1,"},
  };
  int i = 0;
  for (const auto& c : cases) {
    const auto file = dir / ("s" + std::to_string(i++) + ".toml");
    { std::ofstream(file) << c.text; }
    const auto out = dir / "out";
    const auto r = cli({"run", file.string(), "--out", out.string(), "--quiet"});
    INFO(c.text << "\n=> " << r.err);
    CHECK(r.status == 2);
    CHECK(one_line(r.err));
    CHECK(r.err.find(file.string()) != std::string::npos);
    if (c.message != "parse") CHECK(r.err.find(c.message) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));  // nothing started
  }
  std::filesystem::remove_all(dir);
}

#include "suites/suite.hpp"

TEST_CASE("suite expansion: problems x optimizers x budgets x seeds, an optimizer's problem list restricts it", "[cli][suite]") {
  const auto dir = temp_dir("gaintune_cli_expand");
  const auto file = dir / "s.toml";
  {
    std::ofstream(file) << "budgets = [30, 60]\nseeds = [4, 9, 2]\n"
                           "[[problems]]\nlabel = \"sph\"\nspec = \"sphere:dim=2\"\n"
                           "[[problems]]\nlabel = \"ras\"\nspec = \"rastrigin:dim=2\"\n"
                           "[[optimizers]]\nname = \"random\"\n"
                           "[[optimizers]]\nname = \"ceres\"\nproblems = [\"sph\"]\n"
                           "[[optimizers]]\nname = \"nlopt:LN_BOBYQA\"\n";
  }
  const auto suite = gaintune::suites::load_suite(file.string());
  CHECK(suite.name == "s");  // the file's stem
  CHECK(suite.optimizers[2].label == "nlopt-LN_BOBYQA");  // ':' is not allowed in a directory label
  const auto runs = gaintune::suites::expand(suite);
  CHECK(runs.size() == (2 + 1 + 2) * 2 * 3u);  // ceres only on sph
  CHECK(runs.front().dir == std::filesystem::path("runs/sph/random/b30/s4"));
  CHECK(runs.back().dir == std::filesystem::path("runs/ras/nlopt-LN_BOBYQA/b60/s2"));
  for (const auto& r : runs) CHECK((r.optimizer->name != "ceres" || r.problem->label == "sph"));
  // An unknown label in the list is an error naming the key.
  { std::ofstream(dir / "bad.toml") << "budget = 30\nseeds = 2\n[[problems]]\nspec = \"sphere\"\n[[optimizers]]\nname = \"random\"\nproblems = [\"nope\"]\n"; }
  const auto r = cli({"run", (dir / "bad.toml").string(), "--out", (dir / "o").string()});
  CHECK(r.status == 2);
  CHECK(r.err.find(":7: key 'optimizers[0].problems': unknown problem label 'nope'") != std::string::npos);
  // --pool: 1 (each run alone) to 256 runs per thread; nothing is written for a refused value.
  for (const auto& [value, message] : std::vector<std::pair<std::string, std::string>>{
           {"0", "--pool: 0 outside [1, 256]"}, {"300", "--pool: 300 outside [1, 256]"},
           {"-2", "--pool: '-2' is not an integer in [1, 256]"}, {"x", "--pool: 'x' is not an integer"}}) {
    INFO("--pool " << value);
    const auto p = cli({"run", file.string(), "--out", (dir / "pool").string(), "--pool", value});
    CHECK(p.status == 2);
    CHECK(p.err.find(message) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "pool"));
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("simulate --front picks the front point that meets --pick with the least of --least", "[cli][front]") {
  const auto dir = temp_dir("gaintune_cli_front");
  const auto run = dir / "run";
  REQUIRE(cli({"tune", "--problem", "pid:plant=fotd,controller=pi,objectives=iae_load+ms", "--optimizer", "nsga2", "--opt",
               "population=20", "--budget", "600", "--out", run.string(), "--quiet"}).status == 0);
  const auto j = nlohmann::json::parse(read(run / "result.json"));
  // The expected pick, by hand: feasible, ms <= 1.2, least iae_load.
  double best = HUGE_VAL, ms = 0.0;
  for (const auto& e : j.at("archive"))
    if (e.at("f").at(1).get<double>() <= 1.2 && e.at("f").at(0).get<double>() < best)
      best = e.at("f").at(0).get<double>(), ms = e.at("f").at(1).get<double>();
  REQUIRE(best < HUGE_VAL);
  const auto r = cli({"simulate", "--front", run.string(), "--pick", "ms<1.2", "--least", "iae_load", "--json"});
  REQUIRE(r.status == 0);
  const auto s = nlohmann::json::parse(r.out);
  const auto& metrics = s.at("metrics");
  CHECK(metrics.at("iae_load").get<double>() == best);  // the simulation repeats the archived objectives
  CHECK(metrics.at("ms").get<double>() == ms);
  expect_bad_input({{"simulate", "--front", run.string(), "--pick", "ms<0.5"},
                    {"simulate", "--front", run.string(), "--pick", "foo<1"},
                    {"simulate", "--front", run.string(), "--least", "bar"},
                    {"simulate", "--front", run.string(), "--problem", "pid"},
                    {"simulate", "--pick", "ms<1"},
                    {"simulate", "--front", (dir / "missing").string()}},
                   [] {});
}

TEST_CASE("report: the decision view picks each optimizer's front point that meets the suite's pick with the least of least",
          "[cli][front][report]") {
  const auto dir = temp_dir("gaintune_cli_decision");
  const auto file = dir / "s.toml", out = dir / "out";
  const std::string head = "budget = 400\nseeds = 2\n[[problems]]\nlabel = \"pi\"\n"
                           "spec = \"pid:plant=fotd,controller=pi,ms_max=2,objectives=iae_load+ms\"\n";
  const std::string opts = "[[optimizers]]\nname = \"nsga2\"\noptions = { population = 20 }\n"
                           "[[optimizers]]\nname = \"moead\"\noptions = { population = 20 }\n";
  { std::ofstream(file) << head << "pick = \"ms<1.4\"\nleast = \"iae_load\"\n" << opts; }
  REQUIRE(cli({"run", file.string(), "--out", out.string(), "--quiet"}).status == 0);
  REQUIRE(cli({"report", out.string(), "--quiet"}).status == 0);
  const auto rep = nlohmann::json::parse(read(out / "report" / "report.json"));
  const auto& p = rep.at("problems").at(0);
  CHECK(p.at("decision") == nlohmann::json({{"pick", "ms<1.4"}, {"least", "iae_load"}}));
  for (const auto& o : p.at("optimizers")) {
    // By hand over the runs' archives (seed order, arrival order): feasible, ms < 1.4, least IAE.
    double best = HUGE_VAL;
    std::size_t meeting = 0;
    nlohmann::json x;
    for (const char* seed : {"s1", "s2"}) {
      const auto j = nlohmann::json::parse(read(out / "runs" / "pi" / o.at("label").get<std::string>() / "b400" / seed / "result.json"));
      bool any = false;
      for (const auto& e : j.at("archive")) {
        if (e.contains("violation") && e.at("violation").get<double>() > 0.0) continue;
        if (!(e.at("f").at(1).get<double>() < 1.4)) continue;
        any = true;
        if (e.at("f").at(0).get<double>() < best) best = e.at("f").at(0).get<double>(), x = e.at("x");
      }
      meeting += any;
    }
    const auto& d = o.at("decision");
    REQUIRE(best < HUGE_VAL);
    CHECK(d.at("runs_meeting").get<std::size_t>() == meeting);
    CHECK(d.at("point").at("f").at(0).get<double>() == best);
    CHECK(d.at("point").at("x") == x);
  }
  const std::string md = read(out / "report" / "report.md");
  CHECK(md.find("## pi: decision view") != std::string::npos);
  CHECK(md.find("closed-loop metrics of the decision points") != std::string::npos);
  CHECK(std::filesystem::exists(out / "report" / "decision_p0" / "load.png"));
  // A pick on an unknown objective, a decision on a one-objective problem: one line naming the key.
  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {head + "pick = \"foo<1\"\n" + opts, "key 'problems[0].pick'"},
           {head + "least = \"ms2\"\n" + opts, "key 'problems[0].least': decision: least: unknown objective 'ms2' (allowed: iae_load, ms)"},
           {"budget = 400\nseeds = 2\n[[problems]]\nspec = \"pid\"\npick = \"ms<1.4\"\n[[optimizers]]\nname = \"cmaes\"\n",
            "a decision needs a problem with objectives="}}) {
    { std::ofstream(dir / "bad.toml") << text; }
    const auto r = cli({"run", (dir / "bad.toml").string(), "--out", (dir / "o2").string(), "--quiet"});
    INFO(text << "\n=> " << r.err);
    CHECK(r.status == 2);
    CHECK(one_line(r.err));
    CHECK(r.err.find(message) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "o2"));
  }
  std::filesystem::remove_all(dir);
}
