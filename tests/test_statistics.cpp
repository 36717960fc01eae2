// The statistics of analysis/statistics.hpp against scipy 1.10.1's outputs
// (tests/data/stats_reference_values.json), every entry to 1e-12 relative.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "analysis/statistics.hpp"

using namespace gaintune::analysis;

namespace {

const nlohmann::json& reference() {
  static const nlohmann::json j = [] {
    std::ifstream in(std::string(GAINTUNE_TEST_DATA_DIR) + "/stats_reference_values.json");
    return nlohmann::json::parse(in);
  }();
  return j;
}
std::vector<double> input(const std::string& name) { return reference().at("inputs").at(name).get<std::vector<double>>(); }
const nlohmann::json& result(const std::string& name) { return reference().at("results").at(name); }
double rel(double expected) { return std::abs(expected) * 1e-12; }

void check(const TestResult& got, const std::string& name) {
  INFO(name);
  const auto& r = result(name);
  CHECK(got.statistic == Approx(r.at("statistic").get<double>()).margin(rel(r.at("statistic").get<double>())));
  CHECK(got.pvalue == Approx(r.at("pvalue").get<double>()).epsilon(1e-12));
}

std::vector<double> minus(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  return d;
}

}  // namespace

TEST_CASE("Mann-Whitney U: exact and asymptotic, with ties and continuity correction", "[statistics][mwu]") {
  const auto males = input("males"), females = input("females"), X = input("X"), Y = input("Y");
  const auto exact = mann_whitney_u(males, females, Alternative::two_sided, PMethod::exact);
  check(exact, "MWU doc: mannwhitneyu(males,females,two-sided,exact)");
  CHECK(exact.exact);
  CHECK(mann_whitney_u(males, females).exact);  // auto: small, no ties
  check(mann_whitney_u(males, females, Alternative::two_sided, PMethod::asymptotic, true),
        "MWU doc: mannwhitneyu(males,females,two-sided,asymptotic,cc)");
  check(mann_whitney_u(X, Y, Alternative::two_sided, PMethod::asymptotic, true), "MWU ties: mannwhitneyu(X,Y,two-sided,asymptotic,cc)");
  check(mann_whitney_u(X, Y, Alternative::two_sided, PMethod::asymptotic, false),
        "MWU ties: mannwhitneyu(X,Y,two-sided,asymptotic,nocc)");
  check(mann_whitney_u(X, Y, Alternative::less, PMethod::asymptotic, true), "MWU ties: mannwhitneyu(X,Y,less,asymptotic,cc)");
  CHECK_FALSE(mann_whitney_u(X, Y).exact);  // auto: ties
  CHECK_THROWS(mann_whitney_u(X, Y, Alternative::two_sided, PMethod::exact));
}

TEST_CASE("Wilcoxon signed-rank: exact, approximate, zero methods", "[statistics][wilcoxon]") {
  const auto darwin = input("darwin");
  check(wilcoxon_signed_rank(darwin, Alternative::two_sided, PMethod::exact), "SR doc: wilcoxon(darwin,two-sided,exact)");
  check(wilcoxon_signed_rank(darwin, Alternative::greater, PMethod::exact), "SR doc: wilcoxon(darwin,greater,exact)");
  check(wilcoxon_signed_rank(darwin, Alternative::two_sided, PMethod::asymptotic, ZeroMethod::wilcox, false),
        "SR doc: wilcoxon(darwin,two-sided,approx,nocc)");
  check(wilcoxon_signed_rank(darwin, Alternative::two_sided, PMethod::asymptotic, ZeroMethod::wilcox, true),
        "SR doc: wilcoxon(darwin,two-sided,approx,cc)");
  const auto d = minus(input("X"), input("Y"));
  check(wilcoxon_signed_rank(d, Alternative::two_sided, PMethod::asymptotic, ZeroMethod::wilcox, false),
        "SR ties+zero: wilcoxon(X,Y,wilcox,approx,nocc)");
  check(wilcoxon_signed_rank(d, Alternative::two_sided, PMethod::asymptotic, ZeroMethod::wilcox, true),
        "SR ties+zero: wilcoxon(X,Y,wilcox,approx,cc)");
  check(wilcoxon_signed_rank(d, Alternative::two_sided, PMethod::asymptotic, ZeroMethod::pratt, false),
        "SR ties+zero: wilcoxon(X,Y,pratt,approx,nocc)");
  check(wilcoxon_signed_rank(d, Alternative::two_sided, PMethod::asymptotic, ZeroMethod::zsplit, false),
        "SR ties+zero: wilcoxon(X,Y,zsplit,approx,nocc)");
  CHECK(wilcoxon_signed_rank(darwin).exact);
  CHECK_FALSE(wilcoxon_signed_rank(d).exact);
}

TEST_CASE("Friedman, Iman-Davenport, Nemenyi critical difference, Holm post-hoc", "[statistics][friedman]") {
  const auto X = input("X"), Y = input("Y"), Z = input("Z");
  std::vector<std::vector<double>> table;
  for (std::size_t i = 0; i < X.size(); ++i) table.push_back({X[i], Y[i], Z[i]});
  const auto f = friedman(table);
  const auto& ref = result("Friedman: friedmanchisquare(X,Y,Z)");
  CHECK(f.chi2 == Approx(ref.at("statistic").get<double>()).epsilon(1e-12));
  CHECK(f.pvalue == Approx(ref.at("pvalue").get<double>()).epsilon(1e-12));
  const auto& man = result("friedman_manual");
  const auto ranks = man.at("mean_ranks").get<std::vector<double>>();
  for (std::size_t j = 0; j < 3; ++j) CHECK(f.mean_ranks[j] == Approx(ranks[j]).epsilon(1e-12));
  CHECK(f.chi2_uncorrected == Approx(man.at("chi2_no_tie_correction").get<double>()).epsilon(1e-12));
  CHECK(f.iman_davenport_f == Approx(man.at("iman_davenport_F").get<double>()).epsilon(1e-12));
  CHECK(f.df1 == man.at("df")[0].get<double>());
  CHECK(f.df2 == man.at("df")[1].get<double>());
  CHECK(f.f_pvalue == Approx(man.at("p_F").get<double>()).epsilon(1e-12));

  const auto& nem = result("nemenyi");
  for (const auto& [alpha, row] : nem.at("q_alpha").items()) {
    for (const auto& [k, q] : row.items()) {
      INFO("alpha " << alpha << " k " << k);
      CHECK(nemenyi_q(std::stod(alpha), std::stoi(k)) == Approx(q.get<double>()).epsilon(1e-12));
    }
  }
  CHECK(nemenyi_cd(0.05, 3, 10) == Approx(nem.at("CD_k3_N10_a05").get<double>()).epsilon(1e-12));

  std::vector<double> p;
  const auto& pairs = result("posthoc_pairs");
  const std::map<char, std::size_t> col{{'X', 0}, {'Y', 1}, {'Z', 2}};
  for (const auto& pr : pairs) {
    const std::string name = pr.at("pair");
    const auto t = friedman_posthoc(f.mean_ranks[col.at(name[0])], f.mean_ranks[col.at(name[1])], 3, table.size());
    INFO(name);
    CHECK(t.statistic == Approx(pr.at("z").get<double>()).epsilon(1e-12));
    CHECK(t.pvalue == Approx(pr.at("p").get<double>()).epsilon(1e-12));
    p.push_back(t.pvalue);
  }
  const auto adj = holm_adjust(p);
  for (std::size_t i = 0; i < pairs.size(); ++i) CHECK(adj[i] == Approx(pairs[i].at("holm_adjusted").get<double>()).epsilon(1e-12));
}

TEST_CASE("Vargha-Delaney A12, Cliff's delta and magnitudes", "[statistics][a12]") {
  const auto& a = result("A12");
  const auto X = input("X"), Y = input("Y");
  CHECK(vargha_delaney_a12(X, Y) == Approx(a.at("A12_XY").get<double>()).epsilon(1e-12));
  CHECK(vargha_delaney_a12(Y, X) == Approx(a.at("A12_YX").get<double>()).epsilon(1e-12));
  CHECK(2.0 * vargha_delaney_a12(X, Y) - 1.0 == Approx(a.at("cliffs_delta_XY").get<double>()).epsilon(1e-12));
  CHECK(vargha_delaney_a12(input("males"), input("females")) == Approx(a.at("A12_males_females").get<double>()).epsilon(1e-12));
  CHECK(a12_magnitude(0.53) == "negligible");
  CHECK(a12_magnitude(0.415) == "small");
  CHECK(a12_magnitude(0.33) == "medium");
  CHECK(a12_magnitude(0.2) == "large");
}

TEST_CASE("Holm adjustment and the seeded bootstrap interval of the median", "[statistics]") {
  // Holm by hand: p = (0.01, 0.04, 0.03), m = 3: sorted 0.01*3, max(0.03*2, 0.03), max(0.04, 0.06).
  const auto adj = holm_adjust(std::vector<double>{0.01, 0.04, 0.03});
  CHECK(adj[0] == Approx(0.03));
  CHECK(adj[2] == Approx(0.06));
  CHECK(adj[1] == Approx(0.06));
  std::vector<double> v;
  for (int i = 1; i <= 31; ++i) v.push_back(i);
  const auto a = bootstrap_median_interval(v, 7), b = bootstrap_median_interval(v, 7);
  CHECK(a.low == b.low);  // seeded
  CHECK(a.high == b.high);
  CHECK(a.low < 16.0);
  CHECK(a.high > 16.0);
  CHECK(a.low >= 9.0);  // the median of 31 values rarely strays beyond ranks 10-22
  CHECK(a.high <= 23.0);
}

#include "analysis/convergence.hpp"

TEST_CASE("convergence: best-so-far on a grid, runtimes, ERT by hand, ECDF", "[statistics][convergence]") {
  using gaintune::TracePoint;
  // Three runs of budget 500: A reaches 1e-3 at 100, B at 300, C never (best 0.5).
  const RunTrace a{{{1, 10.0}, {50, 1.0}, {100, 1e-3}}, 500};
  const RunTrace b{{{1, 20.0}, {300, 1e-4}}, 500};
  const RunTrace c{{{1, 5.0}, {200, 0.5}}, 500};
  const std::vector<RunTrace> runs{a, b, c};
  CHECK(best_at(a, 49) == 10.0);
  CHECK(best_at(a, 50) == 1.0);
  CHECK(std::isinf(best_at(RunTrace{{{5, 1.0}}, 10}, 4)));
  CHECK(runtime_to(a, 1e-3) == 100u);
  CHECK_FALSE(runtime_to(c, 1e-3).has_value());
  // ERT = (100 + 300 + 500) / 2 successes.
  const auto e = expected_runtime(runs, 1e-3, 1);
  CHECK(e.ert == 450.0);
  CHECK(e.successes == 2u);
  CHECK(e.runs == 3u);
  // Simulated restarts: a third of the samples are A's 100 at the first draw, none is shorter.
  CHECK(e.low == 100.0);
  CHECK(e.high >= e.ert);
  CHECK(e.high <= 2000.0);
  CHECK(std::isinf(expected_runtime(runs, 1e-9, 1).ert));
  CHECK(std::isinf(expected_runtime(runs, 1e-9, 1).high));
  // ECDF over targets {1, 1e-3}: pairs solved by budget 50: A@1 (50); by 100: + A@1e-3; by 300:
  // + B@1, B@1e-3; C never reaches 1 (best 0.5 at 200 does): C@1 at 200.
  const auto ecdf = runtime_ecdf(runs, {1.0, 1e-3}, {49, 50, 100, 200, 300, 500});
  CHECK(ecdf == std::vector<double>{0.0, 1.0 / 6, 2.0 / 6, 3.0 / 6, 5.0 / 6, 5.0 / 6});
  // The band at evaluation 200: values (1e-3, 20, 0.5): median 0.5, mean by hand.
  const auto band = convergence_band(runs, {1, 200});
  CHECK(band.median[1] == 0.5);
  CHECK(band.mean[1] == Approx((1e-3 + 20.0 + 0.5) / 3.0));
  CHECK(band.median[0] == 10.0);
  const auto grid = log_grid(1000, 4);
  CHECK(grid.front() == 1u);
  CHECK(grid.back() == 1000u);
  CHECK(std::is_sorted(grid.begin(), grid.end()));
  CHECK(std::adjacent_find(grid.begin(), grid.end()) == grid.end());
  const auto t = log_targets(100.0, 1e-8, 51);  // COCO's 51 targets 10^2 .. 10^-8
  CHECK(t.size() == 51u);
  CHECK(t[5] == Approx(10.0));
  CHECK(t.back() == 1e-8);
}

TEST_CASE("convergence: an infeasible or infinite best-so-far reaches no target, not even +inf", "[statistics][convergence]") {
  // A front whose archive never held a feasible point: values +inf (or 0 with a violation).
  const RunTrace never{{{100, std::numeric_limits<double>::infinity()}, {300, std::numeric_limits<double>::infinity()}}, 400};
  const RunTrace infeasible{{{100, 0.0, 1.26}, {300, 0.0, 1.16}}, 400};
  CHECK_FALSE(runtime_to(never, std::numeric_limits<double>::infinity()).has_value());
  CHECK_FALSE(runtime_to(infeasible, 1.0).has_value());
  const auto e = expected_runtime({never, never, infeasible}, std::numeric_limits<double>::infinity(), 1);
  CHECK(e.successes == 0u);
  CHECK(std::isinf(e.ert));
  const RunTrace later{{{100, 0.0, 1.0}, {300, 0.5, 0.0}}, 400};  // feasible from 300 on
  CHECK(runtime_to(later, 1.0) == 300u);
}

TEST_CASE("ranks: +inf (no feasible point) ranks last and ties, NaN is refused, never an endless loop", "[statistics]") {
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(rank_average(std::vector<double>{3.0, inf, 1.0, inf}) == std::vector<double>{2.0, 3.5, 1.0, 3.5});
  CHECK_THROWS_AS(rank_average(std::vector<double>{1.0, std::nan("")}), std::invalid_argument);
  const auto t = mann_whitney_u(std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10},
                                std::vector<double>{inf, inf, inf, inf, inf, inf, inf, inf, inf, inf});
  CHECK(t.pvalue < 1e-3);
}

#include "analysis/report.hpp"

TEST_CASE("Wilcoxon with zero differences: dropped first, then exact or approximate as documented (vs scipy)",
          "[statistics][wilcoxon]") {
  std::ifstream in(std::string(GAINTUNE_TEST_DATA_DIR) + "/wilcoxon_zeros_scipy.json");
  const auto data = nlohmann::json::parse(in);
  for (const auto& [name, c] : data.at("cases").items()) {
    INFO(name);
    std::vector<double> d = c.at("x").get<std::vector<double>>();
    const bool paired = !c.at("y").is_null();
    if (paired) {
      const auto y = c.at("y").get<std::vector<double>>();
      for (std::size_t k = 0; k < d.size(); ++k) d[k] -= y[k];
    }
    const auto r = wilcoxon_signed_rank(d);
    CHECK(r.statistic == Approx(c.at("statistic").get<double>()).epsilon(1e-12));
    CHECK(r.pvalue == Approx(c.at("pvalue").get<double>()).epsilon(1e-12));
    CHECK(r.exact == (c.at("method") == "exact"));
    if (paired) {  // the report's pairwise comparison of costs: the same test
      const auto j = gaintune::analysis::compare_samples(c.at("x").get<std::vector<double>>(), c.at("y").get<std::vector<double>>(), true);
      CHECK(j.at("test") == "wilcoxon");
      CHECK(j.at("p").get<double>() == Approx(c.at("pvalue").get<double>()).epsilon(1e-12));
    }
  }
  // The documented difference from scipy's default call: with zeros and no ties it switches to
  // the normal approximation, gaintune counts exactly on the non-zero differences.
  const auto& z = data.at("cases").at("zeros, n=12");
  CHECK(z.at("pvalue").get<double>() == Approx(0.009765625).epsilon(1e-12));
  CHECK(z.at("scipy_default_pvalue").get<double>() == Approx(0.012515318690073973).epsilon(1e-12));
}

TEST_CASE("Friedman: a table whose every block ties all algorithms is refused, not NaN", "[statistics][friedman]") {
  CHECK_THROWS_AS(friedman({{1.0, 1.0, 1.0}, {2.0, 2.0, 2.0}}), std::invalid_argument);
  const auto f = friedman({{1.0, 1.0, 1.0}, {2.0, 1.0, 3.0}});  // one informative block is enough
  CHECK(std::isfinite(f.chi2));
  CHECK(f.pvalue <= 1.0);
}

#include "analysis/coco.hpp"

TEST_CASE("COCO's bbob logger rows: the first and last evaluation, new targets, evaluation triggers", "[coco]") {
  // f - f_opt = 10^(1 - k/5): every evaluation crosses 4 of COCO's 20-per-decade targets, so each
  // is a .dat row; a constant f gives the first and the last only.
  gaintune::analysis::CocoRun falling{1, 3, 10, 2.0, 1, {}, {}};
  for (int k = 0; k < 40; ++k) falling.f.push_back(2.0 + std::pow(10.0, 1.0 - k / 5.0));
  const auto t = gaintune::analysis::coco_run_text(falling);
  auto lines = [](const std::string& s) { return std::count(s.begin(), s.end(), '\n'); };
  CHECK(lines(t.dat) == 1 + 40);  // the header and a row per evaluation
  CHECK(t.dat.find("\n1 0 +1.000000000e+01 +1.200000000e+01 +1.200000000e+01\n") != std::string::npos);
  CHECK(t.info_entry == ", 3:40|1.6e-07");
  // .tdat: the floors of 10^(k/20) (1-8, 10, 11, 12, 14, 15, 17, 19, 22, 25, 28, 31, 35, 39: no 9),
  // D {1, 2, 5} 10^i (10, 20) and the last, 40: 23 rows.
  CHECK(lines(t.tdat) == 1 + 23);
  gaintune::analysis::CocoRun flat{5, 1, 2, -3.0, 1, std::vector<double>(30, 1.0), std::vector<double>(60, 0.5)};
  const auto u = gaintune::analysis::coco_run_text(flat);
  CHECK(lines(u.dat) == 1 + 2);
  CHECK(u.dat.find("\n30 0 +4.000000000e+00 +1.000000000e+00 +1.000000000e+00 +5.0000e-01 +5.0000e-01\n") != std::string::npos);
}

#include "analysis/coco_compare.hpp"

TEST_CASE("COCO's reference algorithms: best 2009 and best 2016 ERTs as cocopp's refalgs hold them", "[coco]") {
  // bbob-bestalg_f01_d10.dat: "23 1e-08 ... BFGS 15 15", "22 2.51 ..."; f15 10-D reaches 1e-1 at
  // 73643 evaluations in 12 of 15 trials, and a target between two rows takes the next row.
  auto r = reference_ert("bbob", 1, 10, 1e-8);
  CHECK((r.available && r.ert == 23 && r.successes == 15 && r.trials == 15));
  CHECK(reference_ert("bbob", 1, 10, 2.6).ert == 22);
  CHECK(reference_ert("bbob", 1, 10, 1e3).ert == 1);
  r = reference_ert("bbob", 15, 10, 0.15);
  CHECK((r.ert == 73643 && r.successes == 12 && r.trials == 15));
  CHECK(reference_ert("bbob", 24, 20, 1e-8).ert == 52059210);
  CHECK(std::isinf(reference_ert("bbob", 1, 10, 1e-9).ert));  // below COCO's final target
  CHECK(!reference_ert("bbob", 1, 7, 1.0).available);           // COCO has 2, 3, 5, 10, 20, 40
  CHECK(reference_ert("bbob-biobj", 1, 10, 1.0).ert == 1);
  CHECK(reference_ert("bbob-biobj", 1, 10, 0.1).ert == 93);
  CHECK(std::isinf(reference_ert("bbob-biobj", 1, 10, 0.0).ert));
  CHECK(reference_name("bbob") == "best 2009");
  CHECK_THROWS(reference_ert("bbob-noisy", 1, 10, 1.0));
}

TEST_CASE("The comparison with the field: ERT ratios per function, geometric means per group, ECDFs", "[coco]") {
  // Two separable functions in 2-D, two runs each of one optimizer; f_opt = 5.
  auto run = [](int f, int instance, std::vector<gaintune::TracePoint> trace, std::size_t evals) {
    RunRecord r;
    r.optimizer_label = "opt";
    r.fopt = 5.0;
    for (auto& p : trace) p.best_f += 5.0;
    r.trace = {trace, evals};
    r.coco = CocoProblem{"bbob", f, 2, instance};
    return r;
  };
  std::vector<RunRecord> runs{run(1, 1, {{1, 100.0}, {12, 5.0}, {40, 0.0}}, 100), run(1, 2, {{1, 100.0}, {20, 0.5}}, 100),
                              run(2, 1, {{3, 1.0}}, 50), run(2, 2, {{1, 1e3}}, 50)};
  runs.push_back(runs.front());
  runs.back().coco.reset();  // not a COCO run: ignored
  const auto c = coco_comparison(runs, {"opt"});
  REQUIRE(c.at("suites").size() == 1);
  const auto& d = c.at("suites")[0].at("dimensions")[0];
  CHECK(d.at("dimension") == 2);
  const auto& f1 = d.at("functions")[0];
  CHECK(f1.at("instances") == nlohmann::json({1, 2}));
  const auto& o = f1.at("optimizers")[0];
  // Target 10: both runs reach it (12, 20): ERT 16. Target 1: at 40 and 20: 30. Target 1e-1:
  // the first at 40, the second fails after 100: 140.
  CHECK(o.at("ert")[0] == 16.0);
  CHECK(o.at("ert")[1] == 30.0);
  CHECK(o.at("ert")[2] == 140.0);
  CHECK(o.at("successes")[2] == 1);
  const double ref10 = reference_ert("bbob", 1, 2, 10).ert, ref1 = reference_ert("bbob", 1, 2, 1).ert;
  CHECK(o.at("ratio")[0].get<double>() == Approx(16.0 / ref10));
  CHECK(o.at("ratio")[1].get<double>() == Approx(30.0 / ref1));
  CHECK(o.at("ert")[6] == 140.0);  // 1e-7: the first run at 40, the second fails after 100
  // f2: target 10 at 3 and a failure after 50.
  const auto& o2 = d.at("functions")[1].at("optimizers")[0];
  CHECK(o2.at("ert")[0] == 53.0);
  CHECK(o2.at("ert")[2].is_null());
  const double ref2 = reference_ert("bbob", 2, 2, 10).ert;
  const auto& groups = d.at("groups");
  REQUIRE(groups.size() == 1);  // one group: no "all"
  const auto& g = groups[0];
  CHECK(g.at("name") == "separ");
  const auto& ratios = g.at("ratios")[0];
  CHECK(ratios.at("geomean")[0].get<double>() == Approx(std::sqrt(16.0 / ref10 * 53.0 / ref2)));
  CHECK(ratios.at("solved")[2] == 1);
  CHECK(ratios.at("compared")[2] == 1);
  // The ECDF, 51 targets 10^2 .. 10^-8: after 1 evaluation / D (2 evaluations) each f1 run has
  // reached 10^2 and f2's none; at the end f1's runs 51 + 12 targets, f2's 11 + 0, each function
  // weighing the same.
  const auto& e = g.at("ecdf");
  const auto& values = e.at("optimizers")[0].at("values");
  CHECK(values[0].get<double>() == Approx((1.0 / 51) / 2));
  CHECK(values.back().get<double>() == Approx((63.0 / 102 + 11.0 / 102) / 2));
  CHECK(e.at("reference_functions") == 2);
  CHECK(e.at("reference").back().get<double>() == Approx(1.0));  // best 2009 solves f1 and f2 in 2-D
  const auto budgets = d.at("ecdf_budgets").get<std::vector<double>>();
  CHECK(budgets.front() == 1.0);
  CHECK(budgets.back() >= 50.0);
}

TEST_CASE("COCO's bbob-biobj logger rows: the indicator, the distance to the region of interest, the final archive", "[coco]") {
  // Ideal (0, 0), nadir (1, 1), reference hypervolume 0.5, in 2-D: (2, 2) lies outside the
  // region of interest at distance sqrt 2; (0.5, 0.5) brings the hypervolume to 0.25; (0.25,
  // 0.75) adds 0.25 x 0.25; a repeat changes nothing; (0.1, 0.1) dominates every point: 0.81.
  gaintune::analysis::CocoBiobjRun run;
  run.function = 1;
  run.instance = 2;
  run.first = run.second = 1;
  run.first_instance = 3;
  run.second_instance = 5;
  run.dimension = 2;
  run.ideal[0] = run.ideal[1] = 0.0;
  run.nadir[0] = run.nadir[1] = 1.0;
  run.reference_hv = 0.5;
  run.y = {2, 2, 0.5, 0.5, 0.25, 0.75, 0.5, 0.5, 0.1, 0.1};
  run.x = {1, 1, 2, 2, 3, 3, 4, 4, 5, 5};
  const auto t = gaintune::analysis::coco_biobj_run_text(run);
  CHECK(t.dat.rfind("%\n% index = 1, name = bbob_f001_i03_d02__bbob_f001_i05_d02\n% instance = 2, reference value = 5.000000000000000e-01\n"
                    "% function evaluation | indicator value | target hit\n", 0) == 0);
  CHECK(t.dat.find("\n1\t1.914213562373095e+00\t") != std::string::npos);
  CHECK(t.dat.find("\n2\t2.500000000000000e-01\t") != std::string::npos);
  CHECK(t.dat.find("\n3\t1.875000000000000e-01\t") != std::string::npos);
  CHECK(t.dat.find("\n4\t") == std::string::npos);  // no update, no row
  CHECK(t.dat.find("\n5\t-3.100000000000001e-01\t") != std::string::npos);
  CHECK(t.info_entry == ", 2:5|-3.1e-01");
  CHECK(t.adat == "% instance = 2, name = bbob_f001_i03_d02__bbob_f001_i05_d02\n% function evaluation | 2 objectives | 2 variables\n"
                  "5\t1.000000000000000e-01\t1.000000000000000e-01\t5.00000000e+00\t5.00000000e+00\t\n% evaluations = 5\n");
  const auto trace = gaintune::analysis::coco_biobj_indicator_trace(run);
  REQUIRE(trace.trace.size() == 4);
  CHECK(trace.trace[2].evals == 3);
  CHECK(trace.trace[2].best_f == Approx(0.1875));
  CHECK(gaintune::analysis::coco_biobj_folder(2, 13) == "1-separable_3-ill-conditioned");
}
