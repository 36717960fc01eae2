#pragma once
// Classical fixed-step Runge-Kutta 4, written once and used by every simulation so that one
// test of its order covers them all. The right-hand side is called with a stage index instead
// of a time so that callers can look up precomputed signals: stage 0 at t, stages 1 and 2 at
// t + h/2, stage 3 at t + h.
// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
#include <array>
#include <cstddef>

namespace gaintune {

/// x + (h/6)(k1 + 2 k2 + 2 k3 + k4), the operation order of the PVTOL spec (§15).
/// `f(stage, x)` returns dx/dt; V is a fixed-size Eigen vector (no allocation).
template <class V, class F>
inline V rk4_step(const V& x, double h, F&& f) {
  const V k1 = f(0, x);
  const V k2 = f(1, V(x + (0.5 * h) * k1));
  const V k3 = f(2, V(x + (0.5 * h) * k2));
  const V k4 = f(3, V(x + h * k3));
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// The same step on a state of N values of type T (double, or a SIMD lane vector that advances
/// several systems at once), element by element in the operation order above, so that it gives
/// the bits of the Eigen version. `f(stage, x, dx)` writes dx/dt into dx. (`omp simd`: the
/// element-wise loops may use vector registers even when N is odd; no reordering of sums.)
template <class T, std::size_t N, class F>
inline void rk4_step(const std::array<T, N>& x, double h, F&& f, std::array<T, N>& out) {
  std::array<T, N> k1, k2, k3, k4, xs;
  f(0, x, k1);
#pragma omp simd
  for (std::size_t i = 0; i < N; ++i) xs[i] = x[i] + (0.5 * h) * k1[i];
  f(1, xs, k2);
#pragma omp simd
  for (std::size_t i = 0; i < N; ++i) xs[i] = x[i] + (0.5 * h) * k2[i];
  f(2, xs, k3);
#pragma omp simd
  for (std::size_t i = 0; i < N; ++i) xs[i] = x[i] + h * k3[i];
  f(3, xs, k4);
#pragma omp simd
  for (std::size_t i = 0; i < N; ++i) out[i] = x[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

}  // namespace gaintune
