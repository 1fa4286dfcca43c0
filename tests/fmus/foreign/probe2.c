/* Probe (FMI 2.0 co-simulation): an FMU written for the importer's tests, not by the project's
 * FMI layer. y' = k x while `on` (x Real input, k fixed parameter), z = g y (g tunable), count =
 * the steps taken, label a String parameter. The Integer parameter `mode` chooses how it ends at
 * t_end: 0 never, 1 Discard with fmi2Terminated (a clean end), 2 Discard, 3 Error (with a log).
 * It refuses a doStep at another time than its own, past a defined stop time, or a get/set of a
 * value reference it does not have. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi2Component;
typedef unsigned int fmi2ValueReference;
typedef int fmi2Boolean;
typedef const char *fmi2String;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated } fmi2StatusKind;
typedef struct {
    void (*logger)(void *, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void *stepFinished;
    void *componentEnvironment;
} fmi2CallbackFunctions;

#define EXPORT __attribute__((visibility("default")))
#ifndef PROBE_MODE
#define PROBE_MODE 0 /* the start of `mode`: probes.py builds an ending probe (1) for the runs' tests */
#endif
enum { VR_X = 1, VR_Y, VR_K, VR_G, VR_Z, VR_COUNT, VR_ON, VR_LABEL, VR_MODE, VR_TEND };

typedef struct {
    char name[128];
    const fmi2CallbackFunctions *cb;
    double x, y, k, g, t, t_end, stop, last_ok;
    int count, on, mode, initialized, stop_defined, terminated;
    char label[256];
} Probe;

static void say(Probe *p, fmi2Status st, const char *category, const char *fmt, ...) {
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (p->cb && p->cb->logger) p->cb->logger(p->cb->componentEnvironment, p->name, st, category, msg);  /* preformatted: no % left in it */
}

static void defaults(Probe *p) {
    p->x = 1.0; p->y = 0.0; p->k = 2.0; p->g = 0.5; p->t = 0.0; p->t_end = 1.0; p->count = 0; p->on = 1;
    p->mode = PROBE_MODE; p->initialized = 0; p->stop_defined = 0; p->terminated = 0; p->last_ok = 0.0;
    strcpy(p->label, "probe");
}

EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }
EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) { return fmi2OK; }

EXPORT fmi2Component fmi2Instantiate(fmi2String name, int type, fmi2String guid, fmi2String res,
                                     const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    if (type != 1 || strcmp(guid, "{probe-fmi2}") != 0) return NULL;
    Probe *p = calloc(1, sizeof *p);
    snprintf(p->name, sizeof p->name, "%s", name);
    p->cb = cb;
    defaults(p);
    return p;
}
EXPORT void fmi2FreeInstance(fmi2Component c) { free(c); }
EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDefined, double tol, double start,
                                      fmi2Boolean stopDefined, double stop) {
    Probe *p = c;
    p->t = p->last_ok = start;
    p->stop_defined = stopDefined;
    p->stop = stop;
    return fmi2OK;
}
EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return fmi2OK; }
EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Probe *p = c;
    p->initialized = 1;
    say(p, fmi2Warning, "logStatusWarning", "initialized at t=%g with label '%s'", p->t, p->label);
    return fmi2OK;
}
EXPORT fmi2Status fmi2Terminate(fmi2Component c) { return fmi2OK; }
EXPORT fmi2Status fmi2Reset(fmi2Component c) {
    Probe *p = c;
    defaults(p);
    return fmi2OK;
}

static fmi2Status bad_vr(Probe *p, const char *what, fmi2ValueReference vr) {
    say(p, fmi2Error, "logStatusError", "%s: no variable with value reference %u", what, vr);
    return fmi2Error;
}

EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, double v[]) {
    Probe *p = c;
    for (size_t j = 0; j < n; j++) switch (vr[j]) {
        case VR_X: v[j] = p->x; break;
        case VR_Y: v[j] = p->y; break;
        case VR_K: v[j] = p->k; break;
        case VR_G: v[j] = p->g; break;
        case VR_Z: v[j] = p->g * p->y; break;
        case VR_TEND: v[j] = p->t_end; break;
        default: return bad_vr(p, "fmi2GetReal", vr[j]);
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const double v[]) {
    Probe *p = c;
    for (size_t j = 0; j < n; j++) switch (vr[j]) {
        case VR_X: p->x = v[j]; break;
        case VR_K: if (p->initialized) { say(p, fmi2Error, "logStatusError", "k is fixed"); return fmi2Error; } p->k = v[j]; break;
        case VR_G: p->g = v[j]; break;
        case VR_TEND: p->t_end = v[j]; break;
        default: return bad_vr(p, "fmi2SetReal", vr[j]);
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, int v[]) {
    Probe *p = c;
    for (size_t j = 0; j < n; j++) switch (vr[j]) {
        case VR_COUNT: v[j] = p->count; break;
        case VR_MODE: v[j] = p->mode; break;
        default: return bad_vr(p, "fmi2GetInteger", vr[j]);
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int v[]) {
    Probe *p = c;
    for (size_t j = 0; j < n; j++) {
        if (vr[j] != VR_MODE) return bad_vr(p, "fmi2SetInteger", vr[j]);
        p->mode = v[j];
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    Probe *p = c;
    for (size_t j = 0; j < n; j++) {
        if (vr[j] != VR_ON) return bad_vr(p, "fmi2GetBoolean", vr[j]);
        v[j] = p->on;
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    Probe *p = c;
    for (size_t j = 0; j < n; j++) {
        if (vr[j] != VR_ON) return bad_vr(p, "fmi2SetBoolean", vr[j]);
        p->on = v[j] != 0;
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    Probe *p = c;
    for (size_t j = 0; j < n; j++) {
        if (vr[j] != VR_LABEL) return bad_vr(p, "fmi2GetString", vr[j]);
        v[j] = p->label;
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    Probe *p = c;
    for (size_t j = 0; j < n; j++) {
        if (vr[j] != VR_LABEL) return bad_vr(p, "fmi2SetString", vr[j]);
        snprintf(p->label, sizeof p->label, "%s", v[j]);
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2DoStep(fmi2Component c, double t, double h, fmi2Boolean noSetPrior) {
    Probe *p = c;
    if (t < p->t - 1e-12 || t > p->t + 1e-12) {
        say(p, fmi2Error, "logStatusError", "doStep at t=%g, but the probe is at t=%g", t, p->t);
        return fmi2Error;
    }
    if (p->stop_defined && t + h > p->stop + 1e-12) {
        say(p, fmi2Error, "logStatusError", "doStep to t=%g, past the stop time %g", t + h, p->stop);
        return fmi2Error;
    }
    if (p->mode && t + h > p->t_end + 1e-12) {
        if (p->mode == 1) {
            p->terminated = 1;
            say(p, fmi2Discard, "logStatusDiscard", "the probe ends the simulation at t=%g", t);
            return fmi2Discard;
        }
        if (p->mode == 2) return fmi2Discard;
        say(p, fmi2Error, "logStatusError", "error requested at t=%g", t);
        return fmi2Error;
    }
    if (p->on) p->y += p->k * p->x * h;
    p->count++;
    p->t = p->last_ok = t + h;
    return fmi2OK;
}
EXPORT fmi2Status fmi2CancelStep(fmi2Component c) { return fmi2OK; }
EXPORT fmi2Status fmi2GetStatus(fmi2Component c, fmi2StatusKind s, fmi2Status *v) { return fmi2Discard; }
EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, fmi2StatusKind s, double *v) {
    if (s != fmi2LastSuccessfulTime) return fmi2Discard;
    *v = ((Probe *)c)->last_ok;
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, fmi2StatusKind s, int *v) { return fmi2Discard; }
EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, fmi2StatusKind s, fmi2Boolean *v) {
    if (s != fmi2Terminated) return fmi2Discard;
    *v = ((Probe *)c)->terminated;
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, fmi2StatusKind s, fmi2String *v) { return fmi2Discard; }
