// The `gaintune` command line, run in-process: outputs, exit codes, one-line errors.
#include <catch2/catch.hpp>
#include <filesystem>
#include <functional>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "experiments/cli.hpp"

namespace {

struct Result {
  int status;
  std::string out, err;
};

Result cli(std::vector<std::string> args) {
  std::ostringstream out, err;
  const int status = gaintune::cli::run(args, out, err);
  return {status, out.str(), err.str()};
}

bool one_line(const std::string& s) { return !s.empty() && s.find('\n') == s.size() - 1; }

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

std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

TEST_CASE("simulate --json prints one object with the documented keys", "[cli][simulate]") {
  const auto r = cli({"simulate", "--controller", "hob", "--trajectory", "spiral_eight", "--json"});
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j.at("controller") == "hob");
  CHECK(j.at("trajectory") == "spiral_eight");
  CHECK(j.at("gains").at("b1") == 9.0);
  const auto& m = j.at("metrics");
  for (const char* key : {"cost", "rms_error", "max_error", "settling_time", "itae", "effort", "effort_dev", "tv_u1",
                          "tv_u2", "tv_u1_half", "tv_u2_half", "max_u2_half", "mode2_fraction", "t_fail", "penalty",
                          "failed", "infeasible", "samples"}) {
    INFO(key);
    CHECK(m.contains(key));
  }
  CHECK(m.at("cost").get<double>() == Approx(2.045).margin(0.005));
}

TEST_CASE("simulate writes the time series and applies gains, horizon and disturbance flags", "[cli][simulate]") {
  const auto dir = temp_dir("gaintune_cli_sim");
  const auto csv = dir / "run.csv";
  const auto r = cli({"simulate", "--controller", "smc", "--trajectory", "circle", "--gains", "a1=2.5", "w11=7",
                      "--horizon", "2", "--no-disturbance", "--out", csv.string(), "--every", "10"});
  REQUIRE(r.status == 0);
  CHECK(r.out.find("controller smc") != std::string::npos);
  CHECK(r.out.find("disturbance off") != std::string::npos);
  const std::string text = read(csv);
  std::istringstream lines(text);
  std::string header, row;
  std::getline(lines, header);
  CHECK(header.rfind("t,x,vx,y,vy,th,om,z1x", 0) == 0);
  CHECK(header.find("psi1,psi2,u1,u2,s1,s2,th_d,ep,mode") != std::string::npos);
  int rows = 0;
  while (std::getline(lines, row)) ++rows;
  CHECK(rows == 201);  // samples 0, 10, ..., 2000
  const auto j = nlohmann::json::parse(cli({"simulate", "--controller", "smc", "--gains", "a1=2.5", "--json"}).out);
  CHECK(j.at("gains").at("a1") == 2.5);
  std::filesystem::remove_all(dir);
}

TEST_CASE("bad input: one line on stderr, exit status 2, nothing written", "[cli][errors]") {
  const auto dir = temp_dir("gaintune_cli_err");
  const auto csv = dir / "keep.csv";
  { std::ofstream(csv) << "precious\n"; }
  const std::vector<std::vector<std::string>> bad = {
      {"simulate", "--controller", "pid", "--out", csv.string()},
      {"simulate", "--trajectory", "square", "--out", csv.string()},
      {"simulate", "--gains", "b9=1", "--out", csv.string()},
      {"simulate", "--gains", "b1=abc", "--out", csv.string()},
      {"simulate", "--gains", "b1", "--out", csv.string()},
      {"simulate", "--param", "wf=-3", "--out", csv.string()},
      {"simulate", "--param", "b1=3", "--out", csv.string()},
      {"simulate", "--weight", "w_x=1", "--out", csv.string()},
      {"simulate", "--horizon", "-1", "--out", csv.string()},
      {"simulate", "--horizon", "abc", "--out", csv.string()},
      {"simulate", "--every", "0", "--out", csv.string()},
      {"simulate", "--bogus"},
      {"simulate", "--out", (dir / "keep.csv" / "under_a_file.csv").string()},
      {"frobnicate"},
      {},
  };
  expect_bad_input(bad, [&] { CHECK(read(csv) == "precious\n"); });
  // Messages name the item and the allowed values.
  CHECK(cli({"simulate", "--controller", "pid"}).err.find("allowed: hob, smc, ismc") != std::string::npos);
  CHECK(cli({"simulate", "--gains", "b9=1"}).err.find("allowed: w11, w12") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("list names controllers, trajectories and parameters with defaults and bounds", "[cli][list]") {
  const auto r = cli({"list"});
  REQUIRE(r.status == 0);
  for (const char* s : {"hob", "smc", "ismc", "spiral_eight", "spiral_circle", "w11", "b3", "eps", "wf", "kappa"}) {
    INFO(s);
    CHECK(r.out.find(s) != std::string::npos);
  }
  const auto j = nlohmann::json::parse(cli({"list", "--json"}).out);
  CHECK(j.at("gains").size() == 12);
  CHECK(j.at("gains")[0].at("name") == "w11");
  CHECK(j.at("gains")[0].at("upper") == "20");
  CHECK(j.at("controllers").size() == 3);
}

TEST_CASE("help exits 0", "[cli]") {
  CHECK(cli({"--help"}).status == 0);
  const auto r = cli({"simulate", "--help"});
  CHECK(r.status == 0);
  CHECK(r.out.find("--controller") != std::string::npos);
}

TEST_CASE("tune writes result.json and trace.csv; results are identical with 1 and 2 threads", "[cli][tune]") {
  const auto dir = temp_dir("gaintune_cli_tune");
  const std::string problem = "pvtol:controller=hob,trajectory=spiral_eight,gains=paper,horizon=3";
  auto tune = [&](const std::string& out, const std::string& threads) {
    return cli({"tune", "--problem", problem, "--optimizer", "fofa", "--opt", "population=8", "--budget", "40", "--seed",
                "3", "--threads", threads, "--out", (dir / out).string(), "--quiet"});
  };
  const auto one = tune("one", "1"), two = tune("two", "2");
  REQUIRE(one.status == 0);
  REQUIRE(two.status == 0);
  CHECK(one.out.find("Table 1") != std::string::npos);  // tuned gains next to the paper's
  CHECK(one.out.find("b2") != std::string::npos);
  CHECK(read(dir / "one" / "result.json") == read(dir / "two" / "result.json"));  // byte for byte
  CHECK(read(dir / "one" / "trace.csv") == read(dir / "two" / "trace.csv"));
  const auto j = nlohmann::json::parse(read(dir / "one" / "result.json"));
  CHECK(j.at("format") == "gaintune-run/1");
  CHECK(j.at("evaluations") == 40);
  CHECK(j.at("variables") == std::vector<std::string>{"b1", "b2", "b3"});
  CHECK(j.at("pvtol").at("table1").at("gains").at("b1") == 9.0);
  CHECK(j.at("best_f").get<double>() == j.at("pvtol").at("tuned").at("metrics").at("cost").get<double>());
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

TEST_CASE("tune: bad input gives one line and exit status 2", "[cli][tune][errors]") {
  const auto dir = temp_dir("gaintune_cli_tune_err");
  const std::string out = (dir / "r").string();
  const std::vector<std::vector<std::string>> bad = {
      {"tune", "--problem", "nope", "--out", out},
      {"tune", "--problem", "sphere:dim=x", "--out", out},
      {"tune", "--problem", "sphere", "--optimizer", "nope", "--out", out},
      {"tune", "--problem", "sphere", "--optimizer", "fa", "--opt", "gamma=-1", "--out", out},
      {"tune", "--problem", "sphere", "--optimizer", "fa", "--opt", "gamma", "--out", out},
      {"tune", "--problem", "sphere", "--optimizer", "fa", "--opt", "speed=1", "--out", out},
      {"tune", "--problem", "sphere", "--budget", "0", "--out", out},
      {"tune", "--problem", "sphere", "--threads", "-1", "--out", out},
      {"tune", "--problem", "sphere"},
      {"tune", "--problem", "rastrigin", "--optimizer", "ceres", "--out", out},  // no residuals
  };
  expect_bad_input(bad, [&] { CHECK_FALSE(std::filesystem::exists(dir / "r" / "result.json")); });
  CHECK(cli({"tune", "--optimizer", "fa", "--opt", "gamma=-1", "--out", out}).err ==
        "gaintune: error: optimizer fa: option 'gamma': -1 not allowed (allowed: [0, 1e+06])\n");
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
  CHECK(nlohmann::json::parse(cli({"problems", "--json"}).out).size() == 8);
}

TEST_CASE("tune --opt-file reads optimizer options from TOML; --opt overrides it", "[cli][tune][toml]") {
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
