/* A closed loop inside one FMU: a PID (gains kp, ki, kd tunable; derivative of the error through
 * a first-order filter of time Tf) on the plant 1/(s+1)^2 after a unit set-point step at t = 0,
 * and the integral of |r - y|. States: the plant's p1, p2, the integral I, the filter xd, iae.
 * Value references: 0 y, 1 u, 2 iae (outputs), 3 kp, 4 ki, 5 kd (tunable parameters), 6 Tf,
 * 7 r (fixed parameters), 8 p1, 9 I, 10 xd (locals). */
#define MODEL_IDENTIFIER pid_loop
#define MODEL_GUID "{52f1f0aa-9b7d-4c1a-8f63-3a1de2b40003}"
#define NUMBER_OF_REALS 11
#define NUMBER_OF_STATES 5
#define STATE_VR {8, 0, 9, 10, 2}
#define COSIM_SUBSTEPS 4
#include <math.h>
static void model_defaults(double* r) {
  for (int i = 0; i < 11; ++i) r[i] = 0.0;
  r[3] = 1.0, r[4] = 0.5, r[5] = 0.2, r[6] = 0.1, r[7] = 1.0;
}
static void model_initialize(const double* r, double* x) { (void)r; for (int i = 0; i < 5; ++i) x[i] = 0.0; }
static double control(const double* r, const double* x) {
  const double e = r[7] - x[1];
  return r[3] * e + r[4] * x[2] + r[5] * (e - x[3]) / r[6];
}
static void model_derivatives(const double* r, const double* x, double t, double* dx) {
  (void)t;
  const double e = r[7] - x[1], u = control(r, x);
  dx[0] = -x[0] + u;
  dx[1] = -x[1] + x[0];
  dx[2] = e;
  dx[3] = (e - x[3]) / r[6];
  dx[4] = fabs(e);
}
static void model_outputs(double* r, const double* x, double t) { (void)t; r[1] = control(r, x); }
static double model_next_event(const double* r, double t) { (void)r, (void)t; return INFINITY; }
static void model_event(double* r, double* x, double t) { (void)r, (void)x, (void)t; }
