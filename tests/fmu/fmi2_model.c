/* The FMI 2.0 functions of the test FMUs (tests/fmu/, docs/fmu.md), written here from the FMI 2.0
 * specification for gaintune's tests: one implementation of co-simulation and model exchange
 * around a model header (MODEL_HEADER) that defines
 *   MODEL_IDENTIFIER, MODEL_GUID, NUMBER_OF_REALS, NUMBER_OF_STATES, STATE_VR (the value
 *   references of the states, in order), and
 *   model_defaults(r)              the start values of every Real (by value reference)
 *   model_initialize(r, x)         the states at the end of initialisation
 *   model_derivatives(r, x, t, dx) the state derivatives
 *   model_outputs(r, x, t)         the dependent variables (r[STATE_VR[i]] = x[i] is done here)
 *   model_next_event(r, t)         the next time event after t (INFINITY for none)
 *   model_event(r, x, t)           the time event at t (may change x)
 * Co-simulation integrates with RK4 at COSIM_SUBSTEPS substeps per communication step, hitting
 * time events exactly. Test switches: OMIT_DOSTEP (no fmi2DoStep symbol), FAIL_INSTANTIATE
 * (fmi2Instantiate logs and returns NULL), FAIL_AT (fmi2Error from fmi2DoStep and
 * fmi2GetDerivatives from that time on), FATAL_AT (fmi2Fatal likewise), EXIT_AT (exit(0)),
 * CRASH_AT (a SIGSEGV), HANG_AT (an endless loop): the misbehaving models of tests/fmu_misbehave.sh. */
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include MODEL_HEADER

#define EXPORT __attribute__((visibility("default")))

typedef void* fmi2Component;
typedef void* fmi2ComponentEnvironment;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char* fmi2String;
typedef char fmi2Byte;
typedef void* fmi2FMUstate;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef struct {
  void (*logger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
  void* (*allocateMemory)(size_t, size_t);
  void (*freeMemory)(void*);
  void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
  fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;
typedef struct {
  fmi2Boolean newDiscreteStatesNeeded, terminateSimulation, nominalsOfContinuousStatesChanged, valuesOfContinuousStatesChanged,
      nextEventTimeDefined;
  fmi2Real nextEventTime;
} fmi2EventInfo;

/* The Reals by value reference: the model's, then the derivatives der(x_i) at NUMBER_OF_REALS + i. */
#define ALL_REALS (NUMBER_OF_REALS + NUMBER_OF_STATES)
typedef struct {
  double r[ALL_REALS];
  double x[NUMBER_OF_STATES > 0 ? NUMBER_OF_STATES : 1];
  double t;
  fmi2Type type;
  fmi2CallbackFunctions cb;
  int initialised;
} Instance;

static const fmi2ValueReference state_vr[] = STATE_VR;

static void sync_outputs(Instance* m) {
  for (int i = 0; i < NUMBER_OF_STATES; ++i) m->r[state_vr[i]] = m->x[i];
  model_outputs(m->r, m->x, m->t);
  model_derivatives(m->r, m->x, m->t, m->r + NUMBER_OF_REALS);
}

static fmi2Status failing(Instance* m, double t) {
#ifdef EXIT_AT
  if (t >= EXIT_AT) exit(0); /* a model that ends the process: gaintune must not exit 0 */
#endif
#ifdef CRASH_AT
  if (t >= CRASH_AT) {
    volatile int* volatile nowhere = NULL;
    *nowhere = 1; /* SIGSEGV */
  }
#endif
#ifdef HANG_AT
  if (t >= HANG_AT)
    for (volatile unsigned long spin = 0;; ++spin) {
    }
#endif
#ifdef FATAL_AT
  if (t >= FATAL_AT) {
    if (m->cb.logger) m->cb.logger(m->cb.componentEnvironment, "model", fmi2Fatal, "error", "fatal failure at t = %g", t);
    return fmi2Fatal;
  }
#endif
#ifdef FAIL_AT
  if (t >= FAIL_AT) {
    if (m->cb.logger) m->cb.logger(m->cb.componentEnvironment, "model", fmi2Error, "error", "model failure at t = %g", t);
    return fmi2Error;
  }
#endif
  (void)m, (void)t;
  return fmi2OK;
}

EXPORT const char* fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char* fmi2GetVersion(void) { return "2.0"; }

EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                                     const fmi2CallbackFunctions* cb, fmi2Boolean visible, fmi2Boolean logging) {
  (void)name, (void)resources, (void)visible, (void)logging;
#ifdef FAIL_INSTANTIATE
  if (cb && cb->logger) cb->logger(cb->componentEnvironment, name, fmi2Error, "error", "this FMU refuses to be instantiated (a test)");
  return NULL;
#endif
  if (!guid || strcmp(guid, MODEL_GUID) != 0) {
    if (cb && cb->logger) cb->logger(cb->componentEnvironment, name, fmi2Error, "error", "wrong guid");
    return NULL;
  }
  Instance* m = (Instance*)calloc(1, sizeof(Instance));
  if (!m) return NULL;
  m->type = type;
  if (cb) m->cb = *cb;
  model_defaults(m->r);
  return m;
}

EXPORT void fmi2FreeInstance(fmi2Component c) { free(c); }

EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tol_defined, fmi2Real tol, fmi2Real start, fmi2Boolean stop_defined,
                                      fmi2Real stop) {
  (void)tol_defined, (void)tol, (void)stop_defined, (void)stop;
  ((Instance*)c)->t = start;
  return fmi2OK;
}

EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }

EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  Instance* m = (Instance*)c;
  model_initialize(m->r, m->x);
  m->initialised = 1;
  sync_outputs(m);
  return fmi2OK;
}

EXPORT fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }

EXPORT fmi2Status fmi2Reset(fmi2Component c) {
  Instance* m = (Instance*)c;
  memset(m->r, 0, sizeof m->r);
  memset(m->x, 0, sizeof m->x);
  m->t = 0.0;
  m->initialised = 0;
  model_defaults(m->r);
  return fmi2OK;
}

EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
  Instance* m = (Instance*)c;
  for (size_t i = 0; i < n; ++i) {
    if (vr[i] >= ALL_REALS) return fmi2Error;
    v[i] = m->r[vr[i]];
  }
  return fmi2OK;
}

EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
  Instance* m = (Instance*)c;
  for (size_t i = 0; i < n; ++i) {
    if (vr[i] >= NUMBER_OF_REALS) return fmi2Error;  /* derivatives are not set */
    m->r[vr[i]] = v[i];
  }
  if (m->initialised) sync_outputs(m);
  return fmi2OK;
}

/* ---- co-simulation ---- */

#ifndef OMIT_DOSTEP
static void rk4(Instance* m, double h) {
  enum { N = NUMBER_OF_STATES > 0 ? NUMBER_OF_STATES : 1 };
  double k1[N], k2[N], k3[N], k4[N], y[N];
  const int n = NUMBER_OF_STATES;
  model_derivatives(m->r, m->x, m->t, k1);
  for (int i = 0; i < n; ++i) y[i] = m->x[i] + 0.5 * h * k1[i];
  model_derivatives(m->r, y, m->t + 0.5 * h, k2);
  for (int i = 0; i < n; ++i) y[i] = m->x[i] + 0.5 * h * k2[i];
  model_derivatives(m->r, y, m->t + 0.5 * h, k3);
  for (int i = 0; i < n; ++i) y[i] = m->x[i] + h * k3[i];
  model_derivatives(m->r, y, m->t + h, k4);
  for (int i = 0; i < n; ++i) m->x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  m->t += h;
}

EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior) {
  (void)no_prior;
  Instance* m = (Instance*)c;
  const fmi2Status f = failing(m, t);
  if (f != fmi2OK) return f;
  const double end = t + h, sub = h / COSIM_SUBSTEPS;
  m->t = t;
  while (m->t < end - 1e-12 * sub) {
    double next = fmin(m->t + sub, end);
    const double ev = model_next_event(m->r, m->t);
    const int event = ev <= next;
    if (event) next = ev;
    rk4(m, next - m->t);
    m->t = next;
    if (event) model_event(m->r, m->x, m->t);
  }
  m->t = end;
  sync_outputs(m);
  return fmi2OK;
}
#endif

/* ---- model exchange ---- */

EXPORT fmi2Status fmi2EnterEventMode(fmi2Component c) { (void)c; return fmi2OK; }

EXPORT fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo* e) {
  Instance* m = (Instance*)c;
  const double ev = model_next_event(m->r, m->t - 1e-12 * fmax(1.0, fabs(m->t)));
  int changed = 0;
  if (fabs(ev - m->t) <= 1e-12 * fmax(1.0, fabs(m->t))) {  /* the time event is now */
    model_event(m->r, m->x, m->t);
    changed = 1;
    sync_outputs(m);
  }
  const double next = model_next_event(m->r, m->t);
  e->newDiscreteStatesNeeded = 0;
  e->terminateSimulation = 0;
  e->nominalsOfContinuousStatesChanged = 0;
  e->valuesOfContinuousStatesChanged = changed;
  e->nextEventTimeDefined = isfinite(next);
  e->nextEventTime = isfinite(next) ? next : 0.0;
  return fmi2OK;
}

EXPORT fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { (void)c; return fmi2OK; }

EXPORT fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean no_prior, fmi2Boolean* enter_event, fmi2Boolean* terminate) {
  (void)c, (void)no_prior;
  *enter_event = 0;
  *terminate = 0;
  return fmi2OK;
}

EXPORT fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) {
  ((Instance*)c)->t = t;
  return fmi2OK;
}

EXPORT fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t n) {
  Instance* m = (Instance*)c;
  if (n != NUMBER_OF_STATES) return fmi2Error;
  for (size_t i = 0; i < n; ++i) m->x[i] = x[i];
  sync_outputs(m);
  return fmi2OK;
}

EXPORT fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t n) {
  Instance* m = (Instance*)c;
  if (n != NUMBER_OF_STATES) return fmi2Error;
  for (size_t i = 0; i < n; ++i) x[i] = m->x[i];
  return fmi2OK;
}

EXPORT fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t n) {
  Instance* m = (Instance*)c;
  if (n != NUMBER_OF_STATES) return fmi2Error;
  const fmi2Status f = failing(m, m->t);
  if (f != fmi2OK) return f;
  model_derivatives(m->r, m->x, m->t, dx);
  return fmi2OK;
}
