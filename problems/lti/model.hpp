#pragma once
// A linear plant given as data (docs/lti.md): a transfer function num(s) / den(s) e^(-s L),
// coefficients highest power first, checked when parsed; its frequency response, poles, a
// state-space realisation for the exact zero-order-hold simulation, and polynomial arithmetic
// for the closed-loop characteristic polynomial.
#include <complex>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "problems/closed_loop/time_grid.hpp"

namespace gaintune::lti {

using Polynomial = std::vector<double>;  // highest power first
using cplx = std::complex<double>;

/// The spec's list "1+4+6+4+1" (or "-1+1") as a polynomial: InputError naming `what` for an
/// empty list, a value that is not a finite number, or a leading zero coefficient.
Polynomial parse_polynomial(const std::string& text, const std::string& what);
/// InputError naming `what` for an empty polynomial or a leading zero coefficient.
void check_leading(const Polynomial& p, const std::string& what);
Polynomial multiply(const Polynomial& a, const Polynomial& b);
Polynomial add(const Polynomial& a, const Polynomial& b);
cplx evaluate(const Polynomial& p, cplx s);
/// The roots (the companion matrix's eigenvalues); zeros at s = 0 are exact (trailing zeros).
std::vector<cplx> roots(const Polynomial& p);
/// "(s + 1)"-free text of a polynomial in s, e.g. "s^4 + 4 s^3 + 6 s^2 + 4 s + 1".
std::string to_text(const Polynomial& p);

/// A proper transfer function (deg num <= deg den) with an input delay.
struct TransferFunction {
  Polynomial num, den;
  double delay = 0.0;
  /// P(j w), the delay exact.
  cplx response(double w) const;
  /// P(0) without its integrators: the gain of s^m P(s) at 0 (m = integrators()).
  double static_gain() const;
  /// Poles at s = 0 less zeros at s = 0 (the integrators), counted exactly.
  int integrators() const;
  /// Poles with a positive real part (open-loop unstable poles).
  int unstable_poles() const;
  std::vector<cplx> poles() const { return roots(den); }
  /// P(inf): the direct feedthrough of a biproper plant (deg num = deg den), 0 when strictly proper.
  double feedthrough() const { return num.size() == den.size() ? num[0] / den[0] : 0.0; }
  std::string description() const;
};

/// InputError naming `what` and the key: an improper function (deg num > deg den), a static gain
/// (deg den = 0), a biproper one (deg num = deg den: direct feedthrough) with a delay, a leading
/// zero coefficient, a non-finite value, a negative or non-finite delay.
TransferFunction make_transfer_function(const std::string& num, const std::string& den, double delay, const std::string& what);
/// The same from coefficients (finite numbers; a plant file's).
TransferFunction make_transfer_function(Polynomial num, Polynomial den, double delay, const std::string& what);

/// Nonzero poles and zeros lie in [kMinRootMagnitude, kMaxRootMagnitude] rad/s: a plant outside
/// is badly scaled (its frequency grid, time grid and pole count could not agree) and refused.
inline constexpr double kMinRootMagnitude = 1e-8, kMaxRootMagnitude = 1e8;
/// InputError naming `what` and `kind` ("pole", "zero", "eigenvalue of A") for a root that is not
/// finite or whose nonzero magnitude lies outside that range.
void check_roots_scaling(const std::vector<cplx>& roots, const std::string& what, const char* kind);
/// The plant's poles and zeros as above, and num[0] / den[0] within [1e-40, 1e40]
/// (make_transfer_function calls it).
void check_scaling(const TransferFunction& tf, const std::string& what);

/// A two-input two-output state space x' = A x + B u, y = C x (D = 0), u delayed by `delay`
/// (both inputs): a MIMO plant file's (docs/lti.md, "Two-by-two plants").
struct MimoStateSpace {
  Eigen::MatrixXd A, B, C;  // n x n, n x 2, 2 x n
  double delay = 0.0;
  std::string description;
};

/// What a plant file holds: a single-loop plant (tf, and its own state space when the file gives
/// one) or a 2 x 2 state space (mimo set, tf empty).
struct PlantFile {
  TransferFunction tf;
  Eigen::MatrixXd A;  // a SISO state-space file's own A, B, C (empty otherwise)
  Eigen::VectorXd B;
  Eigen::RowVectorXd C;
  double D = 0.0;
  bool is_mimo = false;
  MimoStateSpace mimo;
};
/// The plant file at `path`: InputError "FILE:LINE: key 'K': ..." as read_plant_file, which it
/// is, but accepting a 2 x 2 state space too.
PlantFile load_plant_file(const std::string& path, const std::string& what);

/// A plant from a TOML file (docs/lti.md, "Plant files"): `num`/`den`, or `zeros`/`poles`/`gain`
/// ([re, im] pairs, a complex one standing for its conjugate pair), or a SISO state space
/// `A`/`B`/`C` (`D` = 0), each with an optional `delay`. InputError "FILE:LINE: key 'K': ..."
/// for anything else (unknown keys, mixed forms, mismatched dimensions, MIMO, non-finite values).
/// With `state_space`: the file's own A, B, C when it gives a state space (left empty otherwise),
/// for blocks that feed back the state (sf).
struct StateSpace;
TransferFunction read_plant_file(const std::string& path, const std::string& what, StateSpace* state_space = nullptr);

/// The controllable canonical realisation x' = A x + B u, y = C x + D u of num / den (D the
/// feedthrough of a biproper function, else 0).
struct StateSpace {
  Eigen::MatrixXd A;
  Eigen::VectorXd B;
  Eigen::RowVectorXd C;
  double D = 0.0;
};
StateSpace realise(const TransferFunction& tf);

/// The ultimate point of a stable plant P(jw) (given by its frequency response): the first phase
/// crossover (arg P = -180 deg) on a log grid w_lo..w_hi, Ku = 1 / |P(j wu)|, Tu = 2 pi / wu;
/// none when the phase never reaches -180 deg there.
struct Ultimate {
  bool found = false;
  double ku = 0.0, tu = 0.0;
};
Ultimate ultimate_point(const std::function<cplx(double)>& response, double w_lo, double w_hi);

/// Theta: the slowest pole's time constant (1 s when every pole is at 0) plus the delay; the grid
/// and the frequency range are in units of it (docs/lti.md, "The grid").
double time_scale(const std::vector<cplx>& poles, double delay);
/// The grid: the horizon 20 Theta and dt the horizon / 2000, shortened so the delay is whole
/// steps, unless given (dt, horizon > 0). InputError naming `what`'s dt or horizon.
closed_loop::TimeGrid loop_grid(double dt, double horizon, double theta, double delay, const std::string& what);

/// The Padé approximant of e^(-s L) of the given order: (numerator, denominator).
std::pair<Polynomial, Polynomial> pade(double delay, int order);

}  // namespace gaintune::lti
