#include <Eigen/Core>
#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "analysis/summary.hpp"
#include "analysis/table.hpp"
#include "util/files.hpp"
#include "core/error.hpp"
#include "core/fastmath.hpp"
#include "core/parse.hpp"
#include "core/rk4.hpp"

using namespace gaintune;

TEST_CASE("parse_double accepts finite numbers and rejects the rest", "[core][parse]") {
  CHECK(parse_double("1.5", "x") == 1.5);
  CHECK(parse_double("-2e-3", "x") == -2e-3);
  CHECK(parse_double("+4", "x") == 4.0);
  for (const char* bad : {"", "1.5x", "abc", "nan", "inf", "1,5", " 1"}) {
    INFO(bad);
    CHECK_THROWS_AS(parse_double(bad, "--gains b1"), InputError);
  }
  try {
    parse_double("oops", "--gains b1");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) == "--gains b1: 'oops' is not a finite number");
  }
}

TEST_CASE("key=value parsing names the item and rejects malformed pairs", "[core][parse]") {
  const auto kv = parse_key_value("b1=9", "--gains");
  CHECK(kv.key == "b1");
  CHECK(kv.value == "9");
  CHECK_THROWS_AS(parse_key_value("b1", "--gains"), InputError);
  CHECK_THROWS_AS(parse_key_value("=3", "--gains"), InputError);
  CHECK_THROWS_AS(parse_key_value("a=b=c", "--gains"), InputError);
  const auto list = parse_key_value_list("a=1,b=2", "problem");
  REQUIRE(list.size() == 2);
  CHECK(list[1].key == "b");
  CHECK(parse_key_value_list("", "problem").empty());
  CHECK(parse_uint("42", "n") == 42u);
  CHECK_THROWS_AS(parse_uint("-1", "n"), InputError);
  CHECK(parse_bool("on", "b"));
  CHECK_THROWS_AS(parse_bool("maybe", "b"), InputError);
}

TEST_CASE("format_exact round-trips doubles", "[core][parse]") {
  for (double v : {0.1, 1.0 / 3.0, 2.0450036583813590, -1e-300, 6.02e23}) CHECK(std::stod(format_exact(v)) == v);
}

TEST_CASE("write_file_atomic replaces the file and leaves no temporary", "[core][io]") {
  const auto dir = std::filesystem::temp_directory_path() / "gaintune_test_atomic";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto path = dir / "result.json";
  write_file_atomic(path, std::string_view("first"));
  write_file_atomic(path, std::string_view("second"));
  std::ifstream in(path);
  std::string content((std::istreambuf_iterator<char>(in)), {});
  CHECK(content == "second");
  // A writer that fails part-way leaves the previous file intact and no temporary behind.
  CHECK_THROWS(write_file_atomic(path, [](std::ostream& os) {
    os << "partial";
    throw std::runtime_error("boom");
  }));
  std::ifstream again(path);
  std::string kept((std::istreambuf_iterator<char>(again)), {});
  CHECK(kept == "second");
  CHECK(std::distance(std::filesystem::directory_iterator(dir), {}) == 1);
  CHECK_THROWS(write_file_atomic(dir / "missing" / "x.json", std::string_view("x")));
  std::filesystem::remove_all(dir);
}

TEST_CASE("cbrt_fast is within 4 ulp of std::cbrt", "[core][fastmath]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mant(0.5, 1.0);
  std::uniform_int_distribution<int> expo(-1100, 1100);
  auto ulp_distance = [](double a, double b) {
    return std::abs(std::bit_cast<std::int64_t>(a) - std::bit_cast<std::int64_t>(b));
  };
  std::int64_t worst = 0;
  for (int i = 0; i < 200000; ++i) {
    double x = std::ldexp(mant(rng), expo(rng));
    if (i % 2) x = -x;
    worst = std::max(worst, ulp_distance(cbrt_fast(x), std::cbrt(x)));
  }
  CHECK(worst <= 4);
  CHECK(cbrt_fast(0.0) == 0.0);
  CHECK(cbrt_fast(-27.0) == Approx(-3.0).epsilon(1e-15));
  CHECK(std::isnan(cbrt_fast(std::nan(""))));
  CHECK(cbrt_fast(5e-324) == std::cbrt(5e-324));
}

TEST_CASE("rk4_step has order 4 on the harmonic oscillator", "[core][rk4]") {
  using V = Eigen::Vector2d;
  auto solve = [](double h) {
    V x(1.0, 0.0);  // x = cos t, v = -sin t
    const int n = static_cast<int>(std::lround(10.0 / h));
    for (int k = 0; k < n; ++k) x = rk4_step(x, h, [](int, const V& s) { return V(s[1], -s[0]); });
    return std::hypot(x[0] - std::cos(10.0), x[1] + std::sin(10.0));
  };
  const double e1 = solve(0.1), e2 = solve(0.05), e3 = solve(0.025);
  CHECK(std::log2(e1 / e2) == Approx(4.0).margin(0.1));
  CHECK(std::log2(e2 / e3) == Approx(4.0).margin(0.1));
  // The stage index tells the caller where the stage is: t, t + h/2, t + h/2, t + h.
  std::vector<int> stages;
  rk4_step(V(0, 0), 0.1, [&](int s, const V&) {
    stages.push_back(s);
    return V(0, 0);
  });
  CHECK(stages == std::vector<int>{0, 1, 2, 3});
}

TEST_CASE("table formats text and markdown and rejects ragged rows", "[analysis][table]") {
  analysis::Table t({"name", "value"}, {false, true});
  t.add_row({"a", "1"});
  t.add_row({"long", "22"});
  CHECK(t.text() == "name  value\n----  -----\na         1\nlong     22\n");
  CHECK(t.markdown() == "| name | value |\n|---|---:|\n| a | 1 |\n| long | 22 |\n");
  CHECK_THROWS_AS(t.add_row({"x"}), std::invalid_argument);
  CHECK(analysis::format_number(std::numeric_limits<double>::infinity()) == "inf");
  CHECK(analysis::format_number(0.000123456789, 3) == "0.000123");
}

TEST_CASE("quantiles follow the numpy default (type 7)", "[analysis][summary]") {
  const std::vector<double> v{7, 1, 3, 5};
  CHECK(analysis::median(v) == 4.0);
  CHECK(analysis::quantile(v, 0.25) == 2.5);
  CHECK(analysis::quantile(v, 0.0) == 1.0);
  CHECK(analysis::quantile(v, 1.0) == 7.0);
  CHECK(analysis::mean(v) == 4.0);
  CHECK(analysis::stddev(v) == Approx(std::sqrt(20.0 / 3.0)));
  const auto s = analysis::summarize(v);
  CHECK(s.q3 == 5.5);
  CHECK_THROWS_AS(analysis::quantile(std::vector<double>{}, 0.5), std::invalid_argument);
  CHECK_THROWS_AS(analysis::quantile(v, 1.5), std::invalid_argument);
}

#include "core/rng.hpp"

TEST_CASE("Rng::shuffle is Fisher-Yates from the back with below(), a permutation, reproducible", "[core][rng]") {
  std::vector<int> v(50);
  std::iota(v.begin(), v.end(), 0);
  gaintune::Rng a(9), b(9);
  auto w = v;
  a.shuffle(w);
  // The same draws by hand.
  auto h = v;
  for (std::size_t i = h.size(); i > 1; --i) std::swap(h[i - 1], h[b.below(i)]);
  CHECK(w == h);
  CHECK(w != v);
  std::sort(w.begin(), w.end());
  CHECK(w == v);
}
