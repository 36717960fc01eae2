// The 8-lane functions of vecmath.hpp: this file is compiled with -mavx512f
// (problems/CMakeLists.txt) and holds nothing else; only the AVX-512 path calls it.
#include "problems/closed_loop/vecmath.hpp"

namespace gaintune::closed_loop::vecmath {

GAINTUNE_VECMATH_WRAPPERS(8, avx512fnofma, Sleef___m512d_2, _mm512_loadu_pd, _mm512_storeu_pd)

}  // namespace gaintune::closed_loop::vecmath
