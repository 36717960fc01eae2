// Probe of a candidate vector libm for the lockstep lanes (docs/performance.md, "Where the
// paper suite's time goes"): SLEEF 3.5.1's deterministic non-FMA functions ("cinz") — are the
// scalar (purec), SSE2, AVX and AVX-512 (no FMA) versions bit-identical, and how fast are they
// against glibc? (The closed loop now uses them: problems/closed_loop/vecmath.hpp.) Not part of
// the build (it needs AVX-512 throughout); to run it:
//   apt-get install libsleef-dev
//   g++ -O2 -std=c++20 -mavx512f bench/probe_sleef.cpp -I/usr/include/x86_64-linux-gnu -lsleef -o /tmp/probe_sleef
//   taskset -c 0 /tmp/probe_sleef
#include <sleef.h>
#include <immintrin.h>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>
#include <chrono>
static volatile double sink = 0;

int main() {
  std::mt19937_64 g(1);
  std::uniform_real_distribution<double> u(-50, 50);
  const int N = 1 << 20;
  std::vector<double> x(N);
  for (auto& v : x) v = u(g);
  double sp[] = {0.0, -0.0, 1e-310, -1e-310, 1e300, -1e300, INFINITY, -INFINITY, NAN, 3.141592653589793, 1e22, 6e9};
  for (int i = 0; i < 12; ++i) x[i] = sp[i];
  long mism[4] = {0, 0, 0, 0};
  auto same = [](double a, double b) { return std::memcmp(&a, &b, 8) == 0 || (std::isnan(a) && std::isnan(b)); };
  for (int i = 0; i < N; i += 8) {
    double s1[8], c1[8], a1[8], s2[8], c2[8], a2[8], s4[8], c4[8], a4[8], s8[8], c8[8], a8[8];
    for (int k = 0; k < 8; ++k) {
      auto r = Sleef_cinz_sincosd1_u10purec(x[i + k]);
      s1[k] = r.x, c1[k] = r.y, a1[k] = Sleef_cinz_atand1_u10purec(x[i + k]);
    }
    for (int k = 0; k < 8; k += 2) {
      Sleef___m128d_2 r = Sleef_cinz_sincosd2_u10sse2(_mm_loadu_pd(&x[i + k]));
      _mm_storeu_pd(&s2[k], r.x), _mm_storeu_pd(&c2[k], r.y);
      _mm_storeu_pd(&a2[k], Sleef_cinz_atand2_u10sse2(_mm_loadu_pd(&x[i + k])));
    }
    for (int k = 0; k < 8; k += 4) {
      Sleef___m256d_2 r = Sleef_cinz_sincosd4_u10avx(_mm256_loadu_pd(&x[i + k]));
      _mm256_storeu_pd(&s4[k], r.x), _mm256_storeu_pd(&c4[k], r.y);
      _mm256_storeu_pd(&a4[k], Sleef_cinz_atand4_u10avx(_mm256_loadu_pd(&x[i + k])));
    }
    Sleef___m512d_2 r = Sleef_cinz_sincosd8_u10avx512fnofma(_mm512_loadu_pd(&x[i]));
    _mm512_storeu_pd(s8, r.x), _mm512_storeu_pd(c8, r.y);
    _mm512_storeu_pd(a8, Sleef_cinz_atand8_u10avx512fnofma(_mm512_loadu_pd(&x[i])));
    for (int k = 0; k < 8; ++k) {
      mism[1] += !same(s1[k], s2[k]) || !same(c1[k], c2[k]) || !same(a1[k], a2[k]);
      mism[2] += !same(s1[k], s4[k]) || !same(c1[k], c4[k]) || !same(a1[k], a4[k]);
      mism[3] += !same(s1[k], s8[k]) || !same(c1[k], c8[k]) || !same(a1[k], a8[k]);
      double gs, gc; sincos(x[i + k], &gs, &gc);
      mism[0] += !same(s1[k], gs) || !same(c1[k], gc) || !same(a1[k], std::atan(x[i + k]));
    }
  }
  std::printf("mismatches vs purec: glibc %ld sse2 %ld avx %ld avx512nofma %ld of %d\n", mism[0], mism[1], mism[2], mism[3], N);
  // throughput
  auto T = [&](auto f) { auto t0 = std::chrono::steady_clock::now(); double acc = 0; for (int rep = 0; rep < 5; ++rep) acc += f(); auto t1 = std::chrono::steady_clock::now(); sink = sink + acc; return std::chrono::duration<double, std::nano>(t1 - t0).count() / (5.0 * N); };
  double tg = T([&] { double a = 0; for (int i = 0; i < N; ++i) { double s, c; sincos(x[i] * 0.1, &s, &c); a += s + c + std::atan(x[i]); } return a; });
  double tp = T([&] { double a = 0; for (int i = 0; i < N; ++i) { auto r = Sleef_cinz_sincosd1_u10purec(x[i] * 0.1); a += r.x + r.y + Sleef_cinz_atand1_u10purec(x[i]); } return a; });
  double t8 = T([&] { __m512d a = _mm512_setzero_pd(); for (int i = 0; i < N; i += 8) { __m512d v = _mm512_loadu_pd(&x[i]); auto r = Sleef_cinz_sincosd8_u10avx512fnofma(_mm512_mul_pd(v, _mm512_set1_pd(0.1))); a = _mm512_add_pd(a, _mm512_add_pd(_mm512_add_pd(r.x, r.y), Sleef_cinz_atand8_u10avx512fnofma(v))); } double o[8]; _mm512_storeu_pd(o, a); double t = 0; for (double v : o) t += v; return t; });
  double t4 = T([&] { __m256d a = _mm256_setzero_pd(); for (int i = 0; i < N; i += 4) { __m256d v = _mm256_loadu_pd(&x[i]); auto r = Sleef_cinz_sincosd4_u10avx(_mm256_mul_pd(v, _mm256_set1_pd(0.1))); a = _mm256_add_pd(a, _mm256_add_pd(_mm256_add_pd(r.x, r.y), Sleef_cinz_atand4_u10avx(v))); } double o[4]; _mm256_storeu_pd(o, a); return o[0]+o[1]+o[2]+o[3]; });
  std::printf("\nns per element (sincos + atan): glibc %.1f, sleef purec %.1f, avx %.1f, avx512nofma %.1f\n", tg, tp, t4, t8);
}
