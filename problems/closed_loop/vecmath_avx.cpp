// The 4-lane functions of vecmath.hpp: this file is compiled with -mavx (problems/CMakeLists.txt)
// and holds nothing else, so no code of it runs on a CPU without AVX unless the AVX2 path does.
#include "problems/closed_loop/vecmath.hpp"

namespace gaintune::closed_loop::vecmath {

void sincos4(const double* x, double* s, double* c) {
  const Sleef___m256d_2 r = Sleef_cinz_sincosd4_u35avx(_mm256_loadu_pd(x));
  _mm256_storeu_pd(s, r.x), _mm256_storeu_pd(c, r.y);
}
void atan4(const double* x, double* r) { _mm256_storeu_pd(r, Sleef_cinz_atand4_u35avx(_mm256_loadu_pd(x))); }

}  // namespace gaintune::closed_loop::vecmath
