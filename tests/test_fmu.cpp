// FMUs as problems (docs/fmu.md) in the C++ tests, so the sanitizer run covers the archive, the
// XML, the loader and the instance pool: the oscillator by co-simulation and model exchange
// against its closed form, a batch on several threads against one point at a time, the error
// status penalty, and bad archives. The test FMUs are built with the tree (tests/fmu/).
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/registry.hpp"

using namespace gaintune;

namespace {

const std::string kFmus = GAINTUNE_FMU_DIR;

/// x(t) of x'' + 2 zeta omega x' + omega^2 x = 0 from x(0) = 1, x'(0) = 0 (underdamped).
double oscillator(double t, double omega, double zeta) {
  const double wd = omega * std::sqrt(1.0 - zeta * zeta);
  return std::exp(-zeta * omega * t) * (std::cos(wd * t) + zeta * omega / wd * std::sin(wd * t));
}

}  // namespace

TEST_CASE("fmu: the oscillator by co-simulation and model exchange is its closed form") {
  for (const char* interface : {"cs", "me"}) {
    INFO(interface);
    const auto p = ProblemRegistry::global().make("fmu:path=" + kFmus + "/oscillator.fmu,interface=" + interface + ",cost=final_x,tune=omega+zeta");
    const std::vector<double> x{2.0, 0.3};
    CHECK(p->evaluate(x) == Approx(oscillator(10.0, 2.0, 0.3)).margin(1e-8));
    const auto rep = p->reporter()->report(x, 1, true);
    REQUIRE(rep.series.size() == 1);
    const TimeSeries& s = rep.series[0];
    REQUIRE(s.rows() == 1001);
    double worst = 0.0;
    for (std::size_t r = 0; r < s.rows(); ++r) worst = std::max(worst, std::abs(s.at(r, 1) - oscillator(s.at(r, 0), 2.0, 0.3)));
    CHECK(worst < 1e-7);
  }
}

TEST_CASE("fmu: a batch on several threads has the values of one point at a time") {
  const auto p = ProblemRegistry::global().make("fmu:path=" + kFmus + "/dc_motor.fmu,controller=pi,input=u,output=theta,kp_max=200,ki_max=50");
  Eigen::MatrixXd X(2, 12);
  for (long j = 0; j < 12; ++j) X(0, j) = 5.0 + 15.0 * static_cast<double>(j), X(1, j) = 0.5 * static_cast<double>(j);
  std::vector<double> ref(12);
  for (long j = 0; j < 12; ++j) ref[static_cast<std::size_t>(j)] = p->evaluate(std::vector<double>{X(0, j), X(1, j)});
  for (const int threads : {1, 2, 4}) {
    std::vector<double> f(12);
    std::vector<unsigned char> done(12);
    p->evaluate_batch(BatchRequest{.X = X, .f = f, .done = done, .control = BatchControl{.threads = threads}});
    CHECK(std::memcmp(f.data(), ref.data(), sizeof(double) * 12) == 0);
  }
}

TEST_CASE("fmu: an fmi2Error is the failure penalty at its time, fmi2Fatal and bad archives are InputErrors") {
  const auto p = ProblemRegistry::global().make("fmu:path=" + kFmus + "/oscillator_error.fmu,cost=final_x");
  const auto rep = p->reporter()->report(std::vector<double>{}, 1, false);
  CHECK(rep.status.rfind("fmu error: fmi2DoStep at t = 5", 0) == 0);
  CHECK(rep.metrics[0].value == Approx(1e6 + 1e4 * 0.5));
  CHECK(p->evaluate(std::vector<double>{}) == rep.metrics[0].value);  // again, on a fresh instance
  const auto fatal = ProblemRegistry::global().make("fmu:path=" + kFmus + "/oscillator_fatal.fmu,cost=final_x");
  CHECK_THROWS_AS(fatal->evaluate(std::vector<double>{}), InputError);
  const std::string bad = (std::filesystem::temp_directory_path() / "gaintune-test-bad.fmu").string();
  {
    std::ofstream(bad) << "PK\x03\x04 not really a zip";
  }
  CHECK_THROWS_AS(ProblemRegistry::global().make("fmu:path=" + bad + ",cost=final_x"), InputError);
  std::filesystem::remove(bad);
  CHECK_THROWS_AS(ProblemRegistry::global().make("fmu:path=" + kFmus + "/oscillator_no_instance.fmu,cost=final_x"), InputError);
  CHECK_THROWS_AS(ProblemRegistry::global().make("fmu:path=" + kFmus + "/dc_motor_no_dostep.fmu,interface=cs,cost=final_theta"), InputError);
}
