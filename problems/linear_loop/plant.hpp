#pragma once
// The processes of the Åström–Hägglund PID benchmark batch ("Benchmark systems for PID
// control", IFAC PID'00; the AMIGO papers, 2004), as stable, strictly proper, unit-gain
// transfer functions P(s) = (1 + z s) e^(-sL) / prod_i (1 + tau_i s):
//   fotd      e^(-sL) / (1 + sT)
//   sotd      e^(-sL) / (1 + sT)^2
//   lag       1 / (1 + s)^n                               n = 1..8
//   fourpole  1 / ((1 + s)(1 + a s)(1 + a^2 s)(1 + a^3 s))  0 < a <= 1
//   rhpzero   (1 - a s) / (1 + s)^3                       0 < a <= 10 (a right-half-plane zero)
// The simulation realises P as a cascade of first-order lags (no ill-conditioned polynomial
// coefficients), discretised exactly for a zero-order hold (matrix exponential) with the delay
// a whole number of samples.
#include <complex>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace gaintune::linear_loop {

enum class Family { fotd, sotd, lag, fourpole, rhpzero };
std::string to_string(Family f);
/// Every family's name, in the enum's order (the spec parameters' allowed values).
const std::vector<std::string>& family_names();
/// The family named `name` (one of family_names(); std::invalid_argument otherwise).
Family family_of(const std::string& name);

struct PlantSpec {
  Family family = Family::lag;
  double T = 1.0;      // fotd, sotd: lag time constant
  double L = 1.0;      // fotd, sotd: delay
  int n = 4;           // lag: order
  double alpha = 0.5;  // fourpole: ratio; rhpzero: zero time constant
};

/// FOTD approximation K e^(-sL) / (1 + sT) of a process.
struct Fotd {
  double K, L, T;
  double tau() const { return L / (L + T); }  // normalised dead time
};

class Plant {
 public:
  /// InputError naming the key unless the parameters describe a supported (stable, proper) plant.
  explicit Plant(const PlantSpec& spec);
  const PlantSpec& spec() const { return spec_; }
  const std::vector<double>& lags() const { return lags_; }  // tau_i, largest first
  double zero() const { return zero_; }                      // z of (1 + z s)
  double delay() const { return delay_; }
  double gain() const { return 1.0; }  // P(0): every process of the batch has unit gain
  /// P(j w).
  std::complex<double> response(double w) const;
  /// Average residence time T_ar = L + sum tau_i - z (the step response's centre of mass).
  double residence_time() const { return delay_ + lag_sum_ - zero_; }
  /// The human-readable transfer function, e.g. "e^(-1 s) / (1 + 10 s)".
  std::string description() const;

  /// Continuous state space of the lag cascade: x1' = (u - x1)/tau1, xi' = (x(i-1) - xi)/taui,
  /// y = xn + z xn' (delay excluded).
  void state_space(Eigen::MatrixXd& A, Eigen::VectorXd& B, Eigen::RowVectorXd& C, double& D) const;

  /// FOTD model from the unit step response (Åström–Hägglund's tangent construction): L from
  /// the tangent at the steepest point, T from the 63 % point; exact for fotd.
  Fotd fotd_tangent() const;
  /// Skogestad's half rule: FOTD (order 1) or SOTD (order 2: tau2 > 0) approximation.
  struct HalfRule {
    double K, theta, tau1, tau2;
  };
  HalfRule half_rule(int order) const;

 private:
  PlantSpec spec_;
  std::vector<double> lags_;
  double zero_ = 0.0, delay_ = 0.0, lag_sum_ = 0.0;
};

/// Exact zero-order-hold discretisation of a plant's lag cascade with step h:
/// x(k+1) = Phi x(k) + Gamma v(k - d), y(k) = C x(k) + D v(k - d), d = L / h.
struct DiscretePlant {
  Eigen::MatrixXd Phi;
  Eigen::VectorXd Gamma;
  Eigen::RowVectorXd C;
  double D = 0.0;
  std::size_t delay_steps = 0;
};
DiscretePlant discretise(const Plant& plant, double h, std::size_t delay_steps);
/// The same for any single-input single-output state space x' = A x + B u, y = C x + D u
/// (the linear loops of docs/lti.md).
DiscretePlant discretise(const Eigen::MatrixXd& A, const Eigen::VectorXd& B, const Eigen::RowVectorXd& C, double D, double h,
                         std::size_t delay_steps);

}  // namespace gaintune::linear_loop
