/* A DC motor with a voltage input (the CTMS motor: J = 0.01, b = 0.1, K = 0.01, R = 1, L = 0.5;
 * Messner & Tilbury, Control Tutorials for MATLAB and Simulink): J w' = K i - b w,
 * L i' = u - R i - K w, theta' = w. Value references: 0 u (input), 1 theta, 2 omega (outputs),
 * 3 current (local), 4..8 J, b, K, R, L (fixed parameters). */
#define MODEL_IDENTIFIER dc_motor
#define MODEL_GUID "{8c4e810f-3df3-4a00-8276-176fa3c9f001}"
#define NUMBER_OF_REALS 9
#define NUMBER_OF_STATES 3
#define STATE_VR {1, 2, 3}
#define COSIM_SUBSTEPS 4
#include <math.h>
static void model_defaults(double* r) {
  r[0] = 0.0, r[1] = 0.0, r[2] = 0.0, r[3] = 0.0;
  r[4] = 0.01, r[5] = 0.1, r[6] = 0.01, r[7] = 1.0, r[8] = 0.5;
}
static void model_initialize(const double* r, double* x) { x[0] = r[1], x[1] = r[2], x[2] = r[3]; }
static void model_derivatives(const double* r, const double* x, double t, double* dx) {
  (void)t;
  dx[0] = x[1];
  dx[1] = (r[6] * x[2] - r[5] * x[1]) / r[4];
  dx[2] = (r[0] - r[7] * x[2] - r[6] * x[1]) / r[8];
}
static void model_outputs(double* r, const double* x, double t) { (void)r, (void)x, (void)t; }
static double model_next_event(const double* r, double t) { (void)r, (void)t; return INFINITY; }
static void model_event(double* r, double* x, double t) { (void)r, (void)x, (void)t; }
