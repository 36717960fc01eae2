#include "problems/benchmarks/constrained.hpp"

#include <cmath>
#include <numbers>

namespace gaintune::benchmarks {

Cec2006Problem::Cec2006Problem(Cec2006 kind) : kind_(kind) {
  switch (kind) {
    case Cec2006::g06: bounds_ = {{13.0, 0.0}, {100.0, 100.0}}; break;
    case Cec2006::g08: bounds_ = {{0.0, 0.0}, {10.0, 10.0}}; break;
    case Cec2006::g24: bounds_ = {{0.0, 0.0}, {3.0, 4.0}}; break;
  }
  Capabilities caps;
  caps.constraints = 2;
  caps.known_optimum = optimum();
  caps.known_minimizer = minimizer();
  declare(std::move(caps));
}

std::string Cec2006Problem::name() const {
  switch (kind_) {
    case Cec2006::g06: return "g06";
    case Cec2006::g08: return "g08";
    case Cec2006::g24: return "g24";
  }
  return "?";
}

void Cec2006Problem::evaluate_point(std::span<const double> x, const PointRequest& request) const {
  refuse_unoffered(request);
  double own[2];
  const double f = constrained_cost(x, request.c.empty() ? std::span<double>(own) : request.c);
  if (!request.f.empty()) request.f[0] = f;
}

double Cec2006Problem::constrained_cost(std::span<const double> x, std::span<double> c) const {
  const double x1 = x[0], x2 = x[1];
  switch (kind_) {
    case Cec2006::g06:
      c[0] = -(x1 - 5.0) * (x1 - 5.0) - (x2 - 5.0) * (x2 - 5.0) + 100.0;
      c[1] = (x1 - 6.0) * (x1 - 6.0) + (x2 - 5.0) * (x2 - 5.0) - 82.81;
      return (x1 - 10.0) * (x1 - 10.0) * (x1 - 10.0) + (x2 - 20.0) * (x2 - 20.0) * (x2 - 20.0);
    case Cec2006::g08: {
      c[0] = x1 * x1 - x2 + 1.0;
      c[1] = 1.0 - x1 + (x2 - 4.0) * (x2 - 4.0);
      const double s = std::sin(2.0 * std::numbers::pi * x1);
      // At x1 = 0 the quotient is 0/0; its limit along any ray is 0 (sin^3 ~ x1^3, x1 + x2 > 0) or
      // undefined at the origin: 0 there keeps f finite.
      const double den = x1 * x1 * x1 * (x1 + x2);
      return den == 0.0 ? 0.0 : -(s * s * s) * std::sin(2.0 * std::numbers::pi * x2) / den;
    }
    case Cec2006::g24:
      c[0] = -2.0 * std::pow(x1, 4) + 8.0 * std::pow(x1, 3) - 8.0 * x1 * x1 + x2 - 2.0;
      c[1] = -4.0 * std::pow(x1, 4) + 32.0 * std::pow(x1, 3) - 88.0 * x1 * x1 + 96.0 * x1 + x2 - 36.0;
      return -x1 - x2;
  }
  return 0.0;
}

std::optional<double> Cec2006Problem::optimum() const {
  switch (kind_) {
    case Cec2006::g06: return -6961.81387558015;
    case Cec2006::g08: return -0.0958250414180359;
    case Cec2006::g24: return -5.50801327159536;
  }
  return std::nullopt;
}

std::optional<std::vector<double>> Cec2006Problem::minimizer() const {
  switch (kind_) {
    case Cec2006::g06: return std::vector<double>{14.09500000000000064, 0.8429607892154795668};
    case Cec2006::g08: return std::vector<double>{1.22797135260752599, 4.24537336612274885};
    case Cec2006::g24: return std::vector<double>{2.32952019747762, 3.17849307411774};
  }
  return std::nullopt;
}

}  // namespace gaintune::benchmarks
