#pragma once
// SIMD lanes for lockstep simulation: Lanes<W> holds W doubles, one per closed loop, and the
// closed-loop code is written once as a template on its number type T, either double (one
// loop) or Lanes<W> (W loops in lockstep). Every operation below gives, lane by lane, the bits
// of the double operation it stands for:
//   - + - * / and comparisons are IEEE operations on each lane (and the build forbids FMA
//     contraction, -ffp-contract=off);
//   - select, abs, max_of, min_of, clamp_of, sgn, copysign are exact (bit operations or choices
//     between already computed values, with std::max/min/clamp's treatment of NaN);
//   - sin/cos and atan are vecmath.hpp's deterministic SLEEF functions, whose scalar, 2-, 4- and
//     8-lane versions give the same bits (lane_sincos, lane_atan); the cube root's fallback
//     (std::cbrt) is called per lane on the active lanes, as the scalar code calls it;
//   - the cube root is core's cbrt_fast algorithm (the same seed and cbrt_refine) on all lanes.
// The vector type is GCC's vector extension: it compiles to SSE2, AVX2 or AVX-512 instructions
// depending on the target of the function the code is inlined into (lockstep.hpp).
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "../../core/fastmath.hpp"
#include "vecmath.hpp"

namespace gaintune::closed_loop {

/// Bit set of the lanes a step works on (lane i = bit i).
using LaneBits = unsigned;

/// GCC's vector types of W doubles (a vector size must be a constant, not a template argument).
template <int W>
struct LaneVector;
#define GAINTUNE_LANE_VECTOR(w)                                               \
  template <>                                                                 \
  struct LaneVector<w> {                                                      \
    typedef double V __attribute__((vector_size(8 * w)));                     \
    typedef std::int64_t M __attribute__((vector_size(8 * w))); /* 0 or -1 */ \
    typedef std::uint64_t U __attribute__((vector_size(8 * w))); /* bits */   \
  };
GAINTUNE_LANE_VECTOR(2)
GAINTUNE_LANE_VECTOR(4)
GAINTUNE_LANE_VECTOR(8)
#undef GAINTUNE_LANE_VECTOR

template <int W>
struct Lanes {
  static_assert(W == 2 || W == 4 || W == 8, "lane widths are 2, 4 and 8");
  static constexpr int width = W;
  using V = typename LaneVector<W>::V;
  using M = typename LaneVector<W>::M;
  using U = typename LaneVector<W>::U;
  V v;

  Lanes() = default;
  // Implicit from double (every lane the same) so that the templated code reads like the
  // scalar code: `x + 1.0`, `T u = 0.0`.
  Lanes(double s) : v(V{} + s) {}  // NOLINT(google-explicit-constructor)
  explicit Lanes(V x) : v(x) {}
  double operator[](int i) const { return v[i]; }
  void set(int i, double x) { v[i] = x; }
};

/// Lane i holds 1 << i: the bit of lane i in a LaneBits set, as a vector (mask <-> bits).
template <int W>
inline typename LaneVector<W>::M lane_bit_values() {
  typename LaneVector<W>::M bit;
  for (int i = 0; i < W; ++i) bit[i] = std::int64_t{1} << i;
  return bit;
}

/// Comparison result of Lanes<W>: a lane is true when all its bits are set.
template <int W>
struct LaneMask {
  typename Lanes<W>::M m;
  /// The lanes that are true, as bits.
  LaneBits bits() const {
    const typename Lanes<W>::M on = m & lane_bit_values<W>();  // lane i: bit i where true, then an OR over the lanes
    std::int64_t b = 0;
    for (int i = 0; i < W; ++i) b |= on[i];
    return static_cast<LaneBits>(b);
  }
  bool lane(int i) const { return m[i] != 0; }
  void set(int i, bool on) { m[i] = on ? -1 : 0; }
};

// ---- arithmetic (lane by lane; a double operand is the same in every lane) -------------------
#define GAINTUNE_LANES_BINARY(op)                                                                          \
  template <int W>                                                                                        \
  inline Lanes<W> operator op(const Lanes<W>& a, const Lanes<W>& b) { return Lanes<W>(a.v op b.v); }       \
  template <int W>                                                                                        \
  inline Lanes<W> operator op(const Lanes<W>& a, double b) { return Lanes<W>(a.v op b); }                  \
  template <int W>                                                                                        \
  inline Lanes<W> operator op(double a, const Lanes<W>& b) { return Lanes<W>(a op b.v); }
GAINTUNE_LANES_BINARY(+)
GAINTUNE_LANES_BINARY(-)
GAINTUNE_LANES_BINARY(*)
GAINTUNE_LANES_BINARY(/)
#undef GAINTUNE_LANES_BINARY
template <int W>
inline Lanes<W> operator-(const Lanes<W>& a) { return Lanes<W>(-a.v); }

#define GAINTUNE_LANES_COMPARE(op)                                                                         \
  template <int W>                                                                                        \
  inline LaneMask<W> operator op(const Lanes<W>& a, const Lanes<W>& b) { return {a.v op b.v}; }           \
  template <int W>                                                                                        \
  inline LaneMask<W> operator op(const Lanes<W>& a, double b) { return {a.v op b}; }                      \
  template <int W>                                                                                        \
  inline LaneMask<W> operator op(double a, const Lanes<W>& b) { return {a op b.v}; }
GAINTUNE_LANES_COMPARE(<)
GAINTUNE_LANES_COMPARE(>)
GAINTUNE_LANES_COMPARE(<=)
GAINTUNE_LANES_COMPARE(>=)
#undef GAINTUNE_LANES_COMPARE

template <int W>
inline LaneMask<W> operator&&(const LaneMask<W>& a, const LaneMask<W>& b) { return {a.m & b.m}; }
template <int W>
inline LaneMask<W> operator||(const LaneMask<W>& a, const LaneMask<W>& b) { return {a.m | b.m}; }
template <int W>
inline LaneMask<W> operator!(const LaneMask<W>& a) { return {~a.m}; }

// ---- the number type's traits: T is double or Lanes<W> --------------------------------------
template <class T>
struct LaneTraits {  // double: one loop
  using Mask = bool;
  static constexpr int width = 1;
};
template <int W>
struct LaneTraits<Lanes<W>> {
  using Mask = LaneMask<W>;
  static constexpr int width = W;
};
template <class T>
using MaskOf = typename LaneTraits<T>::Mask;
/// The number type of W lanes: double for one (the one-loop instance of a lane kernel), else Lanes<W>.
template <int W>
using LaneNumber = std::conditional_t<W == 1, double, Lanes<W>>;
/// A mask of T with every lane `on` (or none).
template <class T>
inline MaskOf<T> uniform_mask(bool on) { return T(on ? 1.0 : 0.0) > 0.0; }

/// Lane i of a value (double: the value itself).
inline double lane(double x, int) { return x; }
template <int W>
inline double lane(const Lanes<W>& x, int i) { return x[i]; }
inline void set_lane(double& x, int, double v) { x = v; }
template <int W>
inline void set_lane(Lanes<W>& x, int i, double v) { x.set(i, v); }
inline bool lane(bool m, int) { return m; }
template <int W>
inline bool lane(const LaneMask<W>& m, int i) { return m.lane(i); }
inline void set_lane(bool& m, int, bool v) { m = v; }
template <int W>
inline void set_lane(LaneMask<W>& m, int i, bool v) { m.set(i, v); }
/// The true lanes of a mask as bits (bool: bit 0).
inline LaneBits bits(bool m) { return m ? 1u : 0u; }
template <int W>
inline LaneBits bits(const LaneMask<W>& m) { return m.bits(); }

// ---- exact functions, written once for double and lanes ----------------------------------------
/// m ? a : b, lane by lane.
inline double select(bool m, double a, double b) { return m ? a : b; }
template <int W>
inline Lanes<W> select(const LaneMask<W>& m, const Lanes<W>& a, const Lanes<W>& b) { return Lanes<W>(m.m ? a.v : b.v); }
template <int W>
inline Lanes<W> select(const LaneMask<W>& m, double a, const Lanes<W>& b) { return select(m, Lanes<W>(a), b); }
template <int W>
inline Lanes<W> select(const LaneMask<W>& m, const Lanes<W>& a, double b) { return select(m, a, Lanes<W>(b)); }
template <int W>
inline Lanes<W> select(const LaneMask<W>& m, double a, double b) { return select(m, Lanes<W>(a), Lanes<W>(b)); }
inline bool select(bool m, bool a, bool b) { return m ? a : b; }
template <int W>
inline LaneMask<W> select(const LaneMask<W>& m, const LaneMask<W>& a, const LaneMask<W>& b) { return {(m.m & a.m) | (~m.m & b.m)}; }

/// |x| (clears the sign bit, as std::fabs).
inline double abs_of(double x) { return std::fabs(x); }
template <int W>
inline Lanes<W> abs_of(const Lanes<W>& x) {
  using U = typename Lanes<W>::U;
  return Lanes<W>(std::bit_cast<typename Lanes<W>::V>(std::bit_cast<U>(x.v) & ~(U{} + (std::uint64_t{1} << 63))));
}
/// |a| with the sign of b (std::copysign).
inline double copysign_of(double a, double b) { return std::copysign(a, b); }
template <int W>
inline Lanes<W> copysign_of(const Lanes<W>& a, const Lanes<W>& b) {
  using U = typename Lanes<W>::U;
  const U sign = U{} + (std::uint64_t{1} << 63);
  const U bits = (std::bit_cast<U>(a.v) & ~sign) | (std::bit_cast<U>(b.v) & sign);
  return Lanes<W>(std::bit_cast<typename Lanes<W>::V>(bits));
}
/// std::max(a, b) = (a < b) ? b : a; std::min(a, b) = (b < a) ? b : a (NaN handling included).
template <class T, class U>
inline T max_of(const T& a, const U& b) { return select(a < b, T(b), a); }
template <class T, class U>
inline T min_of(const T& a, const U& b) { return select(b < a, T(b), a); }
/// std::clamp(v, lo, hi) = v < lo ? lo : (hi < v ? hi : v).
template <class T, class U, class V>
inline T clamp_of(const T& v, const U& lo, const V& hi) { return select(v < lo, T(lo), select(hi < v, T(hi), v)); }
/// sgn(v): 1, -1, or 0 for 0 (and NaN).
template <class T>
inline T sgn(const T& v) { return select(v > 0.0, T(1.0), select(v < 0.0, T(-1.0), T(0.0))); }
/// sat(v) = v clamped to [-1, 1].
template <class T>
inline T sat(const T& v) { return select(v > 1.0, T(1.0), select(v < -1.0, T(-1.0), v)); }
/// sqrt(x), correctly rounded (IEEE), lane by lane. (The lane kernels are compiled with
/// -fno-math-errno, which changes no result, so the compiler may use vector square roots.)
inline double sqrt_of(double x) { return std::sqrt(x); }
template <int W>
inline Lanes<W> sqrt_of(const Lanes<W>& x) {
  Lanes<W> r;
  for (int i = 0; i < W; ++i) r.v[i] = std::sqrt(x.v[i]);
  return r;
}
/// True where x is finite (|x| <= DBL_MAX: false for inf and NaN).
template <class T>
inline MaskOf<T> finite(const T& x) { return abs_of(x) <= std::numeric_limits<double>::max(); }

// ---- the transcendental functions: vecmath.hpp's on every lane (inactive lanes get 0) ---------
/// The lanes of `active` as a mask: lane i tests bit i (one vector AND and compare).
template <int W>
inline LaneMask<W> mask_of_bits(LaneBits active) {
  return {(lane_bit_values<W>() & static_cast<std::int64_t>(active)) != 0};
}
/// r where `active`, 0 elsewhere (the transcendental functions' inactive lanes).
template <int W>
inline Lanes<W> keep_active(const Lanes<W>& r, LaneBits active) {
  return Lanes<W>(mask_of_bits<W>(active).m ? r.v : typename Lanes<W>::V{});
}
inline void lane_sincos(double x, double& s, double& c, LaneBits) { vecmath::sincos(x, s, c); }
// The vector functions read and write the lanes in place (GCC's vector types alias their
// element type, so a double* into one is valid).
template <int W>
inline const double* lane_data(const Lanes<W>& x) { return reinterpret_cast<const double*>(&x.v); }
template <int W>
inline double* lane_data(Lanes<W>& x) { return reinterpret_cast<double*>(&x.v); }
template <int W>
inline void lane_sincos(const Lanes<W>& x, Lanes<W>& s, Lanes<W>& c, LaneBits active) {
  Lanes<W> so, co;
  if constexpr (W == 2) vecmath::sincos2(lane_data(x), lane_data(so), lane_data(co));
  else if constexpr (W == 4) vecmath::sincos4(lane_data(x), lane_data(so), lane_data(co));
  else vecmath::sincos8(lane_data(x), lane_data(so), lane_data(co));
  s = keep_active(so, active), c = keep_active(co, active);
}
inline double lane_atan(double x, LaneBits) { return vecmath::atan(x); }
template <int W>
inline Lanes<W> lane_atan(const Lanes<W>& x, LaneBits active) {
  Lanes<W> r;
  if constexpr (W == 2) vecmath::atan2_lanes(lane_data(x), lane_data(r));
  else if constexpr (W == 4) vecmath::atan4(lane_data(x), lane_data(r));
  else vecmath::atan8(lane_data(x), lane_data(r));
  return keep_active(r, active);
}
/// u / 3 (rounded down) for every lane with u < 2^63, with 32-bit multiplies only (x86 has no
/// vector 64-bit division; GCC would divide lane by lane in scalar registers). With
/// 2^32 = 3 M + 1 (M = 0x55555555) and u = hi 2^32 + lo:  u = 3 hi M + (hi + lo), so
/// u / 3 = hi M + s / 3 with s = hi + lo < 1.5 2^32; the same split of s = shi 2^32 + slo gives
/// s / 3 = shi M + t / 3 with t = shi + slo < 2^32, and t / 3 = (t 0xAAAAAAAB) >> 33 exactly.
template <class U>
inline U div3_below_2p63(const U& u) {
  const U lo32 = U{} + 0xFFFFFFFFull;
  const U hi = u >> 32, s = hi + (u & lo32);
  const U shi = s >> 32, t = shi + (s & lo32);
  return (hi + shi) * 0x55555555ull + ((t * 0xAAAAAAABull) >> 33);
}

/// cbrt_fast on every lane: the seed and refinement of core/fastmath.hpp as vector operations,
/// and std::cbrt for the active lanes outside its range (like the scalar function).
inline double lane_cbrt(double x, LaneBits) { return cbrt_fast(x); }
template <int W>
inline Lanes<W> lane_cbrt(const Lanes<W>& x, LaneBits active) {
  using U = typename Lanes<W>::U;
  using V = typename Lanes<W>::V;
  const Lanes<W> ax = abs_of(x);  // sign bit clear: bits < 2^63
  const Lanes<W> seed(std::bit_cast<V>(div3_below_2p63(std::bit_cast<U>(ax.v)) + kCbrtSeedBias));
  Lanes<W> r = copysign_of(cbrt_refine(seed, ax), x);
  const LaneBits outside = bits(!(ax > kCbrtFastMin && ax < kCbrtFastMax)) & active;
  if (outside)
    for (int i = 0; i < W; ++i)
      if (outside >> i & 1u) r.v[i] = std::cbrt(x.v[i]);
  return r;
}

}  // namespace gaintune::closed_loop
