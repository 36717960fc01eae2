// The 4-lane functions of vecmath.hpp: this file is compiled with -mavx (problems/CMakeLists.txt)
// and holds nothing else, so no code of it runs on a CPU without AVX unless the AVX2 path does.
#include "problems/closed_loop/vecmath.hpp"

namespace gaintune::closed_loop::vecmath {

GAINTUNE_VECMATH_WRAPPERS(4, avx, Sleef___m256d_2, _mm256_loadu_pd, _mm256_storeu_pd)

}  // namespace gaintune::closed_loop::vecmath
