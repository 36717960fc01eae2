/* A damped oscillator x'' + 2 zeta omega x' + omega^2 x = 0 from x(0) = x0, x'(0) = 0, with a
 * time event: at t_kick the velocity jumps by `kick`. Value references: 0 x (output), 1 v
 * (local), 2 omega, 3 zeta (tunable parameters), 4 x0, 5 t_kick, 6 kick (fixed parameters). */
#define MODEL_IDENTIFIER oscillator
#define MODEL_GUID "{1d2b8e55-6a0c-4c65-9a5f-0c3f7b1f0002}"
#define NUMBER_OF_REALS 7
#define NUMBER_OF_STATES 2
#define STATE_VR {0, 1}
#define COSIM_SUBSTEPS 4
#include <math.h>
static void model_defaults(double* r) {
  r[0] = 1.0, r[1] = 0.0, r[2] = 1.0, r[3] = 0.1, r[4] = 1.0, r[5] = 1e9, r[6] = 0.0;
}
static void model_initialize(const double* r, double* x) { x[0] = r[4], x[1] = 0.0; }
static void model_derivatives(const double* r, const double* x, double t, double* dx) {
  (void)t;
  dx[0] = x[1];
  dx[1] = -2.0 * r[3] * r[2] * x[1] - r[2] * r[2] * x[0];
}
static void model_outputs(double* r, const double* x, double t) { (void)r, (void)x, (void)t; }
static double model_next_event(const double* r, double t) { return r[5] > t ? r[5] : INFINITY; }
static void model_event(double* r, double* x, double t) {
  if (fabs(t - r[5]) <= 1e-9 * fmax(1.0, fabs(t))) x[1] += r[6];
}
