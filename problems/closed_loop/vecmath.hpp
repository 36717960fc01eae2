#pragma once
// The closed loop's transcendental functions: SLEEF's deterministic ("cinz": no FMA, the same
// algorithm in every build) functions, so the scalar path and the SSE2, AVX2 and AVX-512 lanes
// get the same bits (docs/performance.md, "A deterministic vector libm in every path"). glibc's functions are
// faster per call than SLEEF's scalar build but have no vector versions with the same results;
// the lanes therefore called them lane by lane, and that was the lanes' floor.
//   sincos, atan: 3.5 ULP (u35; the u10 versions are 1.5x slower here, and an error of a few ULP
//   is far below the RK4 step's truncation error: docs/performance.md).
// The 1- and 2-lane functions are declared by <sleef.h> in the default (SSE2) build and called
// directly; SLEEF declares the 4- and 8-lane ones only for AVX / AVX-512 builds, so they are
// called through the wrappers below, compiled in their own files for those instruction sets
// (vecmath_avx.cpp, vecmath_avx512.cpp) and taking pointers (no vector type crosses a call
// between code of different targets). Call the 4-lane ones only where the CPU has AVX, the
// 8-lane ones only where it has AVX-512F (simd.hpp: the lane width of a path).
#include <sleef.h>

namespace gaintune::closed_loop::vecmath {

// One value: the 2-lane SSE2 function on (x, x), lane 0 (the same bits as SLEEF's scalar build,
// which is 1.5-5x slower here: docs/performance.md).
inline void sincos(double x, double& s, double& c) {
  const Sleef___m128d_2 r = Sleef_cinz_sincosd2_u35sse2(_mm_set1_pd(x));
  s = _mm_cvtsd_f64(r.x), c = _mm_cvtsd_f64(r.y);
}
inline double atan(double x) { return _mm_cvtsd_f64(Sleef_cinz_atand2_u35sse2(_mm_set1_pd(x))); }

inline void sincos2(const double* x, double* s, double* c) {
  const Sleef___m128d_2 r = Sleef_cinz_sincosd2_u35sse2(_mm_loadu_pd(x));
  _mm_storeu_pd(s, r.x), _mm_storeu_pd(c, r.y);
}
inline void atan2_lanes(const double* x, double* r) { _mm_storeu_pd(r, Sleef_cinz_atand2_u35sse2(_mm_loadu_pd(x))); }

// The wrappers' one definition, expanded once per width in vecmath_avx.cpp / vecmath_avx512.cpp.
#define GAINTUNE_VECMATH_WRAPPERS(W, ISA, PAIR, LOAD, STORE)                           \
  void sincos##W(const double* x, double* s, double* c) {                              \
    const PAIR r = Sleef_cinz_sincosd##W##_u35##ISA(LOAD(x));                          \
    STORE(s, r.x), STORE(c, r.y);                                                      \
  }                                                                                    \
  void atan##W(const double* x, double* r) { STORE(r, Sleef_cinz_atand##W##_u35##ISA(LOAD(x))); }

void sincos4(const double* x, double* s, double* c);  // AVX
void atan4(const double* x, double* r);
void sincos8(const double* x, double* s, double* c);  // AVX-512F
void atan8(const double* x, double* r);

}  // namespace gaintune::closed_loop::vecmath
