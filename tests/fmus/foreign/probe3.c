/* Probe (FMI 3.0 co-simulation): the FMI 2.0 probe's model (probe2.c) with FMI 3.0's types and
 * arrays. y' = k x while `on`; z = g y; count (UInt64) = steps taken; one input of every other
 * scalar type (Float32, Int8 ... UInt64, Binary) that reads back what was set; A[3] = (1, 2, 3) y, a
 * fixed-size output array; B[n] an input array sized by the structural parameter n (settable in
 * configuration mode only), sumB = its sum. `mode` at t_end: 1 terminateSimulation (a clean end),
 * 2 Discard, 3 Error. Every get/set checks nValues against the sizes it declares. */
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi3Instance;
typedef uint32_t fmi3ValueReference;
typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef void (*fmi3LogMessageCallback)(void *env, fmi3Status status, const char *category, const char *message);

#define EXPORT __attribute__((visibility("default")))
#ifndef PROBE_MODE
#define PROBE_MODE 0 /* the start of `mode`: probes.py builds an ending probe (1) for the runs' tests */
#endif
enum { VR_TIME, VR_X, VR_Y, VR_K, VR_G, VR_Z, VR_COUNT, VR_ON, VR_LABEL, VR_MODE, VR_TEND,
       VR_F32, VR_I8, VR_U8, VR_I16, VR_U16, VR_I32, VR_U32, VR_I64, VR_U64, VR_BLOB, VR_N, VR_A, VR_B, VR_SUMB };

typedef struct {
    void *env;
    fmi3LogMessageCallback log;
    double x, y, k, g, t, t_end, stop;
    uint64_t count, n;
    bool on, initialized, configuring, stop_defined;
    int32_t mode;
    char label[256];
    float f32; int8_t i8; uint8_t u8; int16_t i16; uint16_t u16; int32_t i32; uint32_t u32; int64_t i64; uint64_t u64;
    uint8_t blob[256]; size_t blob_size;
    double *B;
} Probe;

static void say(Probe *p, fmi3Status st, const char *category, const char *msg) {
    if (p->log) p->log(p->env, st, category, msg);
}

static void defaults(Probe *p) {
    p->x = 1.0; p->y = 0.0; p->k = 2.0; p->g = 0.5; p->t = 0.0; p->t_end = 1.0; p->count = 0; p->on = true;
    p->mode = PROBE_MODE; p->initialized = p->configuring = p->stop_defined = false;
    strcpy(p->label, "probe");
    p->f32 = 0; p->i8 = 0; p->u8 = 0; p->i16 = 0; p->u16 = 0; p->i32 = 0; p->u32 = 0; p->i64 = 0; p->u64 = 0;
    p->blob_size = 0;
    free(p->B);
    p->n = 3;
    p->B = calloc(p->n, sizeof(double));
}

static fmi3Status refuse(Probe *p, const char *fn, fmi3ValueReference vr, const char *why) {
    char msg[256];
    snprintf(msg, sizeof msg, "%s: value reference %u: %s", fn, vr, why);
    say(p, fmi3Error, "logStatusError", msg);
    return fmi3Error;
}

EXPORT const char *fmi3GetVersion(void) { return "3.0"; }
EXPORT fmi3Status fmi3SetDebugLogging(fmi3Instance c, bool on, size_t n, const char *const cats[]) { return fmi3OK; }
EXPORT fmi3Instance fmi3InstantiateCoSimulation(const char *name, const char *token, const char *res, bool visible,
                                                bool logging, bool eventMode, bool earlyReturn, const fmi3ValueReference r[],
                                                size_t nr, void *env, fmi3LogMessageCallback log, void *intermediate) {
    if (strcmp(token, "{probe-fmi3}") != 0) return NULL;
    Probe *p = calloc(1, sizeof *p);
    p->env = env;
    p->log = log;
    defaults(p);
    return p;
}
EXPORT void fmi3FreeInstance(fmi3Instance c) {
    Probe *p = c;
    free(p->B);
    free(p);
}
EXPORT fmi3Status fmi3EnterConfigurationMode(fmi3Instance c) { ((Probe *)c)->configuring = true; return fmi3OK; }
EXPORT fmi3Status fmi3ExitConfigurationMode(fmi3Instance c) {
    Probe *p = c;
    p->configuring = false;
    free(p->B);
    p->B = calloc(p->n, sizeof(double));
    return fmi3OK;
}
EXPORT fmi3Status fmi3EnterInitializationMode(fmi3Instance c, bool tolDefined, double tol, double start, bool stopDefined,
                                              double stop) {
    Probe *p = c;
    p->t = start;
    p->stop_defined = stopDefined;
    p->stop = stop;
    return fmi3OK;
}
EXPORT fmi3Status fmi3ExitInitializationMode(fmi3Instance c) {
    Probe *p = c;
    char msg[320];
    p->initialized = true;
    snprintf(msg, sizeof msg, "initialized at t=%g with label '%s'", p->t, p->label);
    say(p, fmi3Warning, "logStatusWarning", msg);
    return fmi3OK;
}
EXPORT fmi3Status fmi3Terminate(fmi3Instance c) { return fmi3OK; }
EXPORT fmi3Status fmi3Reset(fmi3Instance c) { defaults(c); return fmi3OK; }

/* the number of values a variable holds: 1, 3 for A, n for B */
static size_t size_of(Probe *p, fmi3ValueReference vr) { return vr == VR_A ? 3 : vr == VR_B ? (size_t)p->n : 1; }
static fmi3Status count_ok(Probe *p, const char *fn, const fmi3ValueReference vr[], size_t nvr, size_t nValues) {
    size_t want = 0;
    for (size_t j = 0; j < nvr; j++) want += size_of(p, vr[j]);
    if (want != nValues) return refuse(p, fn, vr[0], "nValues does not match the declared sizes");
    return fmi3OK;
}

EXPORT fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, double v[], size_t nv) {
    Probe *p = c;
    if (count_ok(p, "fmi3GetFloat64", vr, nvr, nv)) return fmi3Error;
    for (size_t j = 0, o = 0; j < nvr; j++) switch (vr[j]) {
        case VR_TIME: v[o++] = p->t; break;
        case VR_X: v[o++] = p->x; break;
        case VR_Y: v[o++] = p->y; break;
        case VR_K: v[o++] = p->k; break;
        case VR_G: v[o++] = p->g; break;
        case VR_Z: v[o++] = p->g * p->y; break;
        case VR_TEND: v[o++] = p->t_end; break;
        case VR_A: for (int i = 0; i < 3; i++) v[o++] = (i + 1) * p->y; break;
        case VR_B: for (uint64_t i = 0; i < p->n; i++) v[o++] = p->B[i]; break;
        case VR_SUMB: { double s = 0; for (uint64_t i = 0; i < p->n; i++) s += p->B[i]; v[o++] = s; } break;
        default: return refuse(p, "fmi3GetFloat64", vr[j], "not a Float64");
    }
    return fmi3OK;
}
EXPORT fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const double v[], size_t nv) {
    Probe *p = c;
    if (count_ok(p, "fmi3SetFloat64", vr, nvr, nv)) return fmi3Error;
    for (size_t j = 0, o = 0; j < nvr; j++) switch (vr[j]) {
        case VR_X: p->x = v[o++]; break;
        case VR_K: if (p->initialized) return refuse(p, "fmi3SetFloat64", vr[j], "k is fixed"); p->k = v[o++]; break;
        case VR_G: p->g = v[o++]; break;
        case VR_TEND: p->t_end = v[o++]; break;
        case VR_B: for (uint64_t i = 0; i < p->n; i++) p->B[i] = v[o++]; break;
        default: return refuse(p, "fmi3SetFloat64", vr[j], "not a settable Float64");
    }
    return fmi3OK;
}

/* one scalar variable of each other numeric type: get and set read and write its field */
#define SCALAR(T, Name, VR, field)                                                                              \
    EXPORT fmi3Status fmi3Get##Name(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, T v[], size_t nv) { \
        Probe *p = c;                                                                                           \
        if (count_ok(p, "fmi3Get" #Name, vr, nvr, nv)) return fmi3Error;                                       \
        for (size_t j = 0; j < nvr; j++) {                                                                      \
            if (vr[j] == VR) v[j] = p->field;                                                                   \
            else if (VR == VR_I32 && vr[j] == VR_MODE) v[j] = (T)p->mode;                                       \
            else if (VR == VR_U64 && vr[j] == VR_COUNT) v[j] = (T)p->count;                                     \
            else if (VR == VR_U64 && vr[j] == VR_N) v[j] = (T)p->n;                                             \
            else return refuse(p, "fmi3Get" #Name, vr[j], "not a " #Name);                                      \
        }                                                                                                       \
        return fmi3OK;                                                                                          \
    }                                                                                                           \
    EXPORT fmi3Status fmi3Set##Name(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const T v[], size_t nv) { \
        Probe *p = c;                                                                                           \
        if (count_ok(p, "fmi3Set" #Name, vr, nvr, nv)) return fmi3Error;                                       \
        for (size_t j = 0; j < nvr; j++) {                                                                      \
            if (vr[j] == VR) p->field = v[j];                                                                   \
            else if (VR == VR_I32 && vr[j] == VR_MODE) p->mode = (int32_t)v[j];                                 \
            else if (VR == VR_U64 && vr[j] == VR_N) {                                                           \
                if (!p->configuring) return refuse(p, "fmi3SetUInt64", vr[j], "n is structural: configuration mode only"); \
                p->n = (uint64_t)v[j];                                                                          \
            } else return refuse(p, "fmi3Set" #Name, vr[j], "not a settable " #Name);                           \
        }                                                                                                       \
        return fmi3OK;                                                                                          \
    }
SCALAR(float, Float32, VR_F32, f32)
SCALAR(int8_t, Int8, VR_I8, i8)
SCALAR(uint8_t, UInt8, VR_U8, u8)
SCALAR(int16_t, Int16, VR_I16, i16)
SCALAR(uint16_t, UInt16, VR_U16, u16)
SCALAR(int32_t, Int32, VR_I32, i32)
SCALAR(uint32_t, UInt32, VR_U32, u32)
SCALAR(int64_t, Int64, VR_I64, i64)
SCALAR(uint64_t, UInt64, VR_U64, u64)

EXPORT fmi3Status fmi3GetBoolean(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, bool v[], size_t nv) {
    Probe *p = c;
    if (nvr != 1 || nv != 1 || vr[0] != VR_ON) return refuse(p, "fmi3GetBoolean", vr[0], "not the Boolean");
    v[0] = p->on;
    return fmi3OK;
}
EXPORT fmi3Status fmi3SetBoolean(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const bool v[], size_t nv) {
    Probe *p = c;
    if (nvr != 1 || nv != 1 || vr[0] != VR_ON) return refuse(p, "fmi3SetBoolean", vr[0], "not the Boolean");
    p->on = v[0];
    return fmi3OK;
}
EXPORT fmi3Status fmi3GetString(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const char *v[], size_t nv) {
    Probe *p = c;
    if (nvr != 1 || nv != 1 || vr[0] != VR_LABEL) return refuse(p, "fmi3GetString", vr[0], "not the String");
    v[0] = p->label;
    return fmi3OK;
}
EXPORT fmi3Status fmi3SetString(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const char *const v[], size_t nv) {
    Probe *p = c;
    if (nvr != 1 || nv != 1 || vr[0] != VR_LABEL) return refuse(p, "fmi3SetString", vr[0], "not the String");
    snprintf(p->label, sizeof p->label, "%s", v[0]);
    return fmi3OK;
}
EXPORT fmi3Status fmi3GetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, size_t sizes[],
                                const uint8_t *v[], size_t nv) {
    Probe *p = c;
    if (nvr != 1 || nv != 1 || vr[0] != VR_BLOB) return refuse(p, "fmi3GetBinary", vr[0], "not the Binary");
    sizes[0] = p->blob_size;
    v[0] = p->blob;
    return fmi3OK;
}
EXPORT fmi3Status fmi3SetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const size_t sizes[],
                                const uint8_t *const v[], size_t nv) {
    Probe *p = c;
    if (nvr != 1 || nv != 1 || vr[0] != VR_BLOB || sizes[0] > sizeof p->blob) return refuse(p, "fmi3SetBinary", vr[0], "not the Binary");
    memcpy(p->blob, v[0], sizes[0]);
    p->blob_size = sizes[0];
    return fmi3OK;
}

EXPORT fmi3Status fmi3DoStep(fmi3Instance c, double t, double h, bool noSetPrior, bool *event, bool *terminate,
                             bool *early, double *last) {
    Probe *p = c;
    char msg[256];
    *event = *terminate = *early = false;
    *last = t;
    if (t < p->t - 1e-12 || t > p->t + 1e-12) {
        snprintf(msg, sizeof msg, "doStep at t=%g, but the probe is at t=%g", t, p->t);
        say(p, fmi3Error, "logStatusError", msg);
        return fmi3Error;
    }
    if (p->stop_defined && t + h > p->stop + 1e-12) {
        snprintf(msg, sizeof msg, "doStep to t=%g, past the stop time %g", t + h, p->stop);
        say(p, fmi3Error, "logStatusError", msg);
        return fmi3Error;
    }
    if (p->mode == 2 && t + h > p->t_end + 1e-12) return fmi3Discard;
    if (p->mode == 3 && t + h > p->t_end + 1e-12) {
        snprintf(msg, sizeof msg, "error requested at t=%g", t);
        say(p, fmi3Error, "logStatusError", msg);
        return fmi3Error;
    }
    if (p->on) p->y += p->k * p->x * h;
    p->count++;
    p->t = *last = t + h;
    if (p->mode == 1 && p->t > p->t_end - 1e-12) {
        snprintf(msg, sizeof msg, "the probe ends the simulation at t=%g", p->t);
        say(p, fmi3OK, "logEvents", msg);
        *terminate = true;
    }
    return fmi3OK;
}
