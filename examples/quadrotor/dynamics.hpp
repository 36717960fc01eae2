#pragma once
// A quadrotor on SE(3) under the geometric tracking controller of T. Lee, M. Leok and
// N. H. McClamroch, "Geometric tracking control of a quadrotor UAV on SE(3)", IEEE CDC 2010
// (the paper's equations are cited as (n)). Frames as in the paper: e3 points down, gravity is
// +g e3, the thrust f acts along -R e3.
//   x' = v,  m v' = m g e3 - f R e3,  R' = R hat(W),  J W' + W x J W = M                    (2)-(5)
//   f = -A . R e3,  A = -kx ex - kv ev - m g e3 + m xd''                                    (15)
//   M = -kR eR - kW eW + W x J W - J (hat(W) R^T Rc Wc - R^T Rc Wc')                         (16)
// with b3c = -A / |A|, b2c = b3c x b1d / |b3c x b1d|, b1c = b2c x b3c, Rc = [b1c b2c b3c],
// eR = vee(Rc^T R - R^T Rc) / 2, eW = W - R^T Rc Wc, hat(Wc) = Rc^T Rc' and
// hat(Wc') = Rc^T Rc'' (+ Rc'^T Rc', which is symmetric). Rc' and Rc'' come from the analytic
// derivatives of A — A' and A'' need ev' = v' - xd'' and ev'' = v'' - xd''' from the dynamics,
// so f' and the reference up to its fourth derivative — through the unit-vector and cross
// product rules. (Setting Wc and Wc' to zero makes the loop diverge: tested.)
//
// Everything is written once on a number type T: double (one loop) or gaintune's
// closed_loop::Lanes<W> (W loops in lockstep), with IEEE operations and square roots only, so a
// lane gives the bits of the one-loop run.
#include <array>
#include <cstddef>

#include <gaintune/problems/closed_loop/lanes.hpp>

namespace quadrotor {

template <class T>
using Vec3 = std::array<T, 3>;

template <class T>
inline Vec3<T> operator+(const Vec3<T>& a, const Vec3<T>& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
template <class T>
inline Vec3<T> operator-(const Vec3<T>& a, const Vec3<T>& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
template <class T, class S>
inline Vec3<T> scale(const S& s, const Vec3<T>& a) { return {s * a[0], s * a[1], s * a[2]}; }
template <class T>
inline T dot(const Vec3<T>& a, const Vec3<T>& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
template <class T>
inline Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
template <class T>
inline T norm(const Vec3<T>& a) { return gaintune::closed_loop::sqrt_of(dot(a, a)); }
template <class T>
inline Vec3<T> broadcast(const Vec3<double>& a) { return {T(a[0]), T(a[1]), T(a[2])}; }

/// A rotation matrix by its columns: R = [c0 c1 c2].
template <class T>
struct Mat3 {
  std::array<Vec3<T>, 3> c;
  /// R a.
  Vec3<T> operator*(const Vec3<T>& a) const { return scale(a[0], c[0]) + scale(a[1], c[1]) + scale(a[2], c[2]); }
  /// R^T a.
  Vec3<T> transposed_times(const Vec3<T>& a) const { return {dot(c[0], a), dot(c[1], a), dot(c[2], a)}; }
};
/// vee of the skew part of A^T B: ((A^T B)_21 - (A^T B)_12, ...) / 2, (A^T B)_ij = a_i . b_j.
template <class T>
inline Vec3<T> vee_skew_of_product(const Mat3<T>& a, const Mat3<T>& b) {
  return {0.5 * (dot(a.c[2], b.c[1]) - dot(a.c[1], b.c[2])), 0.5 * (dot(a.c[0], b.c[2]) - dot(a.c[2], b.c[0])),
          0.5 * (dot(a.c[1], b.c[0]) - dot(a.c[0], b.c[1]))};
}

/// u = a / |a| and its first two time derivatives from those of a.
template <class T>
struct Unit {
  Vec3<T> u, du, ddu;
};
template <class T>
inline Unit<T> unit(const Vec3<T>& a, const Vec3<T>& da, const Vec3<T>& dda) {
  const T n = norm(a);
  const T inv = 1.0 / n;
  const Vec3<T> u = scale(inv, a);
  const T s = dot(u, da);  // d|a|/dt
  const Vec3<T> du = scale(inv, da - scale(s, u));
  // d/dt of (da - s u) / n:  (dda - s' u - s du) / n - (da - s u) s / n^2, s' = du . da + u . dda
  const T ds = dot(du, da) + dot(u, dda);
  const Vec3<T> ddu = scale(inv, dda - scale(ds, u) - scale(s, du)) - scale(s * inv, du);
  return {u, du, ddu};
}

/// The plant's and the controller's constants (the paper's section V).
struct Params {
  double m = 4.34;                          // kg
  std::array<double, 3> J{0.0820, 0.0845, 0.1377};  // kg m^2 (principal axes)
  double g = 9.81;                          // m / s^2
  double d = 0.315;                         // m, rotor arm
  double ctf = 8.004e-4;                    // m, yaw moment per thrust
};

/// The reference at one time: xd and its derivatives 1..4, b1d and its derivatives 1..2.
struct Reference {
  std::array<Vec3<double>, 5> x;
  std::array<Vec3<double>, 3> b1;
};
template <class T>
struct ReferenceOf {
  std::array<Vec3<T>, 5> x;
  std::array<Vec3<T>, 3> b1;
};
template <class T>
inline ReferenceOf<T> broadcast(const Reference& r) {
  ReferenceOf<T> o;
  for (int i = 0; i < 5; ++i) o.x[i] = broadcast<T>(r.x[i]);
  for (int i = 0; i < 3; ++i) o.b1[i] = broadcast<T>(r.b1[i]);
  return o;
}
template <class T>
inline void set_lane(ReferenceOf<T>& o, int lane, const Reference& r) {
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 3; ++j) gaintune::closed_loop::set_lane(o.x[i][j], lane, r.x[i][j]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) gaintune::closed_loop::set_lane(o.b1[i][j], lane, r.b1[i][j]);
}

/// The gains (kx, kv absolute, not per unit mass).
template <class T>
struct Gains {
  T kx, kv, kR, kW;
};

/// The state: position, velocity, attitude (columns), angular velocity (body frame).
inline constexpr std::size_t kStateSize = 18;
template <class T>
using State = std::array<T, kStateSize>;
template <class T>
inline Vec3<T> pos(const State<T>& s) { return {s[0], s[1], s[2]}; }
template <class T>
inline Vec3<T> vel(const State<T>& s) { return {s[3], s[4], s[5]}; }
template <class T>
inline Mat3<T> att(const State<T>& s) { return {{Vec3<T>{s[6], s[7], s[8]}, Vec3<T>{s[9], s[10], s[11]}, Vec3<T>{s[12], s[13], s[14]}}}; }
template <class T>
inline Vec3<T> rate(const State<T>& s) { return {s[15], s[16], s[17]}; }

/// What the controller computes at one state: the thrust and moment, and the errors.
template <class T>
struct Control {
  T f;
  Vec3<T> M, ex, eR;
};

/// The commanded attitude Rc of a state and its rates: A of (15) and its first two time
/// derivatives, the thrust f, Rc, Wc and Wc' (Rates = false: Wc = Wc' = 0). `p` is the model the
/// controller uses (the nominal one, for the derivatives of ev too: it does not know the plant's).
template <class T>
struct Command {
  Vec3<T> A, dA, ddA;
  T f;
  Mat3<T> Rc;
  Vec3<T> Wc, dWc;
};
template <class T, bool Rates = true>
inline Command<T> command(const Params& p, const Gains<T>& k, const ReferenceOf<T>& r, const State<T>& X) {
  const Vec3<T> x = pos(X), v = vel(X), W = rate(X);
  const Mat3<T> R = att(X);
  const Vec3<T> ex = x - r.x[0], ev = v - r.x[1];
  const double m = p.m, g = p.g;
  const Vec3<T> ge3{T(0.0), T(0.0), T(g)};
  // A (15) and f.
  const Vec3<T> A = scale(-k.kx, ex) - scale(k.kv, ev) - scale(m, ge3) + scale(m, r.x[2]);
  const Vec3<T> Re3 = R.c[2];
  const T f = -dot(A, Re3);
  // A' and A'': ev' = g e3 - f/m R e3 - xd'', f' = -(A' . R e3 + A . R hat(W) e3),
  // ev'' = -(f' R e3 + f R hat(W) e3) / m - xd'''.
  const Vec3<T> Re3_dot = R * Vec3<T>{W[1], -W[0], T(0.0)};  // R hat(W) e3 = R (W x e3)
  const Vec3<T> ev_dot = ge3 - scale(f / m, Re3) - r.x[2];
  const Vec3<T> A_dot = scale(-k.kx, ev) - scale(k.kv, ev_dot) + scale(m, r.x[3]);
  const T f_dot = -(dot(A_dot, Re3) + dot(A, Re3_dot));
  const Vec3<T> ev_ddot = scale(-1.0 / m, scale(f_dot, Re3) + scale(f, Re3_dot)) - r.x[3];
  const Vec3<T> A_ddot = scale(-k.kx, ev_dot) - scale(k.kv, ev_ddot) + scale(m, r.x[4]);
  // The commanded attitude and its derivatives.
  const Unit<T> b3 = unit(scale(-1.0, A), scale(-1.0, A_dot), scale(-1.0, A_ddot));
  const Vec3<T>& b1d = r.b1[0];
  const Vec3<T>& b1d_dot = r.b1[1];
  const Vec3<T>& b1d_ddot = r.b1[2];
  const Vec3<T> C = cross(b3.u, b1d);
  const Vec3<T> C_dot = cross(b3.du, b1d) + cross(b3.u, b1d_dot);
  const Vec3<T> C_ddot = cross(b3.ddu, b1d) + scale(2.0, cross(b3.du, b1d_dot)) + cross(b3.u, b1d_ddot);
  const Unit<T> b2 = unit(C, C_dot, C_ddot);
  const Vec3<T> b1 = cross(b2.u, b3.u);
  const Vec3<T> b1_dot = cross(b2.du, b3.u) + cross(b2.u, b3.du);
  const Vec3<T> b1_ddot = cross(b2.ddu, b3.u) + scale(2.0, cross(b2.du, b3.du)) + cross(b2.u, b3.ddu);
  const Mat3<T> Rc{{b1, b2.u, b3.u}}, Rc_dot{{b1_dot, b2.du, b3.du}}, Rc_ddot{{b1_ddot, b2.ddu, b3.ddu}};
  Vec3<T> Wc{T(0.0), T(0.0), T(0.0)}, Wc_dot = Wc;  // Rates = false: the check that they matter
  if constexpr (Rates) Wc = vee_skew_of_product(Rc, Rc_dot), Wc_dot = vee_skew_of_product(Rc, Rc_ddot);
  return {A, A_dot, A_ddot, f, Rc, Wc, Wc_dot};
}

/// The controller (15), (16): thrust f = -A . R e3 and the moment M.
template <class T, bool Rates = true>
inline Control<T> control(const Params& p, const Gains<T>& k, const ReferenceOf<T>& r, const State<T>& X) {
  const Command<T> cmd = command<T, Rates>(p, k, r, X);
  const Vec3<T> W = rate(X);
  const Mat3<T> R = att(X);
  const Vec3<T> eR = vee_skew_of_product(cmd.Rc, R);  // vee(Rc^T R - R^T Rc) / 2
  const Vec3<T> RtRcWc = R.transposed_times(cmd.Rc * cmd.Wc), RtRcWc_dot = R.transposed_times(cmd.Rc * cmd.dWc);
  const Vec3<T> eW = W - RtRcWc;
  const Vec3<T> JW{p.J[0] * W[0], p.J[1] * W[1], p.J[2] * W[2]};
  const Vec3<T> inner = cross(W, RtRcWc) - RtRcWc_dot;  // hat(W) R^T Rc Wc - R^T Rc Wc'
  const Vec3<T> Jinner{p.J[0] * inner[0], p.J[1] * inner[1], p.J[2] * inner[2]};
  const Vec3<T> M = scale(-k.kR, eR) - scale(k.kW, eW) + cross(W, JW) - Jinner;
  return {cmd.f, M, pos(X) - r.x[0], eR};
}

/// dX/dt of the plant (2)-(5) under thrust f and moment M; `plant` holds the true m and J.
template <class T>
inline void plant_rates(const Params& plant, const State<T>& X, const T& f, const Vec3<T>& M, State<T>& dX) {
  const Vec3<T> v = vel(X), W = rate(X);
  const Mat3<T> R = att(X);
  const Vec3<T> acc = Vec3<T>{T(0.0), T(0.0), T(plant.g)} - scale(f / plant.m, R.c[2]);
  // R' = R hat(W): column j of R hat(W) is R (W x e_j).
  const Vec3<T> dc0 = R * Vec3<T>{T(0.0), W[2], -W[1]};
  const Vec3<T> dc1 = R * Vec3<T>{-W[2], T(0.0), W[0]};
  const Vec3<T> dc2 = R * Vec3<T>{W[1], -W[0], T(0.0)};
  const Vec3<T> JW{plant.J[0] * W[0], plant.J[1] * W[1], plant.J[2] * W[2]};
  const Vec3<T> tau = M - cross(W, JW);
  for (int i = 0; i < 3; ++i) {
    dX[i] = v[i];
    dX[3 + i] = acc[i];
    dX[6 + i] = dc0[i], dX[9 + i] = dc1[i], dX[12 + i] = dc2[i];
    dX[15 + i] = tau[i] / plant.J[i];
  }
}

/// R kept orthonormal after each step: Gram-Schmidt on the columns, the third their cross product.
template <class T>
inline void orthonormalise(State<T>& X) {
  Mat3<T> R = att(X);
  const Vec3<T> c0 = scale(1.0 / norm(R.c[0]), R.c[0]);
  const Vec3<T> c1r = R.c[1] - scale(dot(c0, R.c[1]), c0);
  const Vec3<T> c1 = scale(1.0 / norm(c1r), c1r);
  const Vec3<T> c2 = cross(c0, c1);
  for (int i = 0; i < 3; ++i) X[6 + i] = c0[i], X[9 + i] = c1[i], X[12 + i] = c2[i];
}

/// The four rotor thrusts of (f, M) through the paper's allocation (1):
/// [f M1 M2 M3] = [[1 1 1 1] [0 -d 0 d] [d 0 -d 0] [-c c -c c]] [f1 f2 f3 f4].
template <class T>
inline std::array<T, 4> rotor_thrusts(const Params& p, const T& f, const Vec3<T>& M) {
  const T s24 = 0.5 * (f + M[2] / p.ctf), s13 = 0.5 * (f - M[2] / p.ctf);
  return {0.5 * (s13 + M[1] / p.d), 0.5 * (s24 - M[0] / p.d), 0.5 * (s13 - M[1] / p.d), 0.5 * (s24 + M[0] / p.d)};
}

}  // namespace quadrotor
