// The 8-lane functions of vecmath.hpp: this file is compiled with -mavx512f
// (problems/CMakeLists.txt) and holds nothing else; only the AVX-512 path calls it.
#include "problems/closed_loop/vecmath.hpp"

namespace gaintune::closed_loop::vecmath {

void sincos8(const double* x, double* s, double* c) {
  const Sleef___m512d_2 r = Sleef_cinz_sincosd8_u35avx512fnofma(_mm512_loadu_pd(x));
  _mm512_storeu_pd(s, r.x), _mm512_storeu_pd(c, r.y);
}
void atan8(const double* x, double* r) { _mm512_storeu_pd(r, Sleef_cinz_atand8_u35avx512fnofma(_mm512_loadu_pd(x))); }

}  // namespace gaintune::closed_loop::vecmath
