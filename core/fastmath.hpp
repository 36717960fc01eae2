#pragma once
// Small numeric kernels for hot loops, each benchmarked against the libm function it replaces
// (docs/performance.md) and tested for accuracy (tests/test_core.cpp).
#include <bit>
#include <cmath>
#include <cstdint>

namespace gaintune {

/// Real cube root, within 4 ulp of std::cbrt (tested), about twice as fast as glibc's,
/// which goes through frexp/ldexp. A bit-level seed (exponent / 3, ~3.5 % error), two Halley
/// steps (cubic convergence: ~1e-5, then ~1e-15) and one Newton step on the residual.
/// Zero, subnormal, huge and non-finite arguments go to std::cbrt.
inline double cbrt_fast(double x) {
  const double ax = std::fabs(x);
  if (!(ax > 0x1p-1000 && ax < 0x1p1000)) return std::cbrt(x);
  double t = std::bit_cast<double>(std::bit_cast<std::uint64_t>(ax) / 3 + 0x2A9F7893782DA1CEull);
  double t3 = t * t * t;
  t *= (t3 + 2.0 * ax) / (2.0 * t3 + ax);
  t3 = t * t * t;
  t *= (t3 + 2.0 * ax) / (2.0 * t3 + ax);
  t += (ax / (t * t) - t) * (1.0 / 3.0);
  return std::copysign(t, x);
}

}  // namespace gaintune
