/* Batch stepper: one communication step of cosim.fmu_host.FmuHost in C.
 *
 * Not part of any FMU.  fmus/batch.py compiles it on its own (cached like the FMUs) and hands it,
 * once, a plan: for each FMU instance its component and the addresses of its SetReal / GetReal /
 * DoStep functions (FMI 2.0 or FMI 3.0 Float64 flavours, taken from the loaded libraries), and the
 * visits as value references + slot rows.  batch_step() then does what FmuHost.step() does in
 * Python after the inputs are copied in:
 *
 *   evaluate (every visit: set inputs from slots, get outputs into slots, for every column),
 *   for every element and column: set the state inputs, doStep(t, h), get every output,
 *   evaluate again.
 *
 * values is the host's slot table, row-major S x M (M = columns = muscles): slot r of muscle k is
 * values[r * M + k].  Instances are element-major: instance e * M + k is element e of muscle k.
 * The order of calls is exactly the Python loop's, so the results are bit-identical.
 *
 * Any status > Warning stops the step: batch_step returns it and fills *err with the instance,
 * the function (BATCH_SET / BATCH_GET / BATCH_STEP) and the communication point the instance was
 * at, so Python raises the same FMUError as the Python loop (or FMUTerminated, for an FMI 2.0
 * Discard with fmi2Terminated). An FMI 3.0 instance that sets terminateSimulation lets the step
 * finish for every instance; then batch_step returns BATCH_ENDED with that instance in *err.
 */

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#if defined(_WIN32)
#define BATCH_EXPORT __declspec(dllexport)
#else
#define BATCH_EXPORT __attribute__((visibility("default")))
#endif

#define BATCH_MAX_VARS 256
#define BATCH_ABI 3
#define BATCH_ENDED 16 /* not an FMI status: an FMI 3 instance set terminateSimulation (the step is complete) */

enum { BATCH_SET = 0, BATCH_GET = 1, BATCH_STEP = 2 };

typedef int (*set2_t)(void *, const uint32_t *, size_t, const double *);
typedef int (*get2_t)(void *, const uint32_t *, size_t, double *);
typedef int (*step2_t)(void *, double, double, int);
typedef int (*set3_t)(void *, const uint32_t *, size_t, const double *, size_t);
typedef int (*get3_t)(void *, const uint32_t *, size_t, double *, size_t);
typedef int (*step3_t)(void *, double, double, bool, bool *, bool *, bool *, double *);

typedef struct {
    int32_t n_cols;   /* M: muscles */
    int32_t n_elem;   /* elements of the chain; instances = n_elem * n_cols */
    int32_t n_visits; /* feed-through visits of one evaluation */
    int32_t pad;
    void **comp;      /* [n_inst] component handles */
    void **f_set;     /* [n_inst] fmi2SetReal / fmi3SetFloat64 */
    void **f_get;     /* [n_inst] fmi2GetReal / fmi3GetFloat64 */
    void **f_step;    /* [n_inst] fmi2DoStep / fmi3DoStep */
    int32_t *version; /* [n_inst] 2 or 3 */
    int32_t *v_elem;  /* [n_visits] element of each visit */
    int32_t *v_in;    /* [n_visits][2] offset, count into vr/row: inputs to set */
    int32_t *v_out;   /* [n_visits][2] outputs to get */
    int32_t *s_in;    /* [n_elem][2] state inputs set before doStep */
    int32_t *s_out;   /* [n_elem][2] outputs read after doStep */
    uint32_t *vr;     /* value-reference pool: instance i's block starts at vr_base[i] */
    int32_t *row;     /* slot-row pool, shared by every instance (offsets as in each vr block) */
    int32_t *vr_base; /* [n_inst] a muscle's element may be another FMU, with other value references */
} batch_plan;

typedef struct {
    int32_t instance; /* index (element-major) of the instance that failed */
    int32_t function; /* BATCH_SET / BATCH_GET / BATCH_STEP */
    int32_t status;   /* the FMI status it returned */
    int32_t pad;
    double time;      /* the communication point of that instance when it failed */
} batch_error;

static int set_real(const batch_plan *p, int i, const uint32_t *vr, size_t n, const double *v) {
    if (p->version[i] == 2) return ((set2_t)p->f_set[i])(p->comp[i], vr, n, v);
    return ((set3_t)p->f_set[i])(p->comp[i], vr, n, v, n);
}

static int get_real(const batch_plan *p, int i, const uint32_t *vr, size_t n, double *v) {
    if (p->version[i] == 2) return ((get2_t)p->f_get[i])(p->comp[i], vr, n, v);
    return ((get3_t)p->f_get[i])(p->comp[i], vr, n, v, n);
}

static int do_step(const batch_plan *p, int i, double t, double h, bool *ended) {
    if (p->version[i] == 2) return ((step2_t)p->f_step[i])(p->comp[i], t, h, 1);
    bool evt = false, term = false, early = false;
    double last = 0.0;
    int st = ((step3_t)p->f_step[i])(p->comp[i], t, h, true, &evt, &term, &early, &last);
    if (term) *ended = true;
    return st;
}

static int fail(batch_error *err, int i, int function, int status, double time) {
    if (err) {
        err->instance = i;
        err->function = function;
        err->status = status;
        err->time = time;
    }
    return status;
}

/* set `n` variables of column k from their slot rows, or get them into their rows */
static int put(const batch_plan *p, int i, int k, const int32_t *ref, double *values) {
    const int32_t off = ref[0], n = ref[1], M = p->n_cols;
    double buf[BATCH_MAX_VARS];
    for (int j = 0; j < n; j++) buf[j] = values[(size_t)p->row[off + j] * M + k];
    return set_real(p, i, p->vr + p->vr_base[i] + off, (size_t)n, buf);
}

static int take(const batch_plan *p, int i, int k, const int32_t *ref, double *values) {
    const int32_t off = ref[0], n = ref[1], M = p->n_cols;
    double buf[BATCH_MAX_VARS];
    int st = get_real(p, i, p->vr + p->vr_base[i] + off, (size_t)n, buf);
    if (st > 1) return st;
    for (int j = 0; j < n; j++) values[(size_t)p->row[off + j] * M + k] = buf[j];
    return st;
}

BATCH_EXPORT int batch_abi(void) { return BATCH_ABI; }

BATCH_EXPORT int batch_max_vars(void) { return BATCH_MAX_VARS; }

/* One evaluation of the feed-through plan at communication point `time`. */
BATCH_EXPORT int batch_evaluate(const batch_plan *p, double *values, double time, batch_error *err) {
    const int M = p->n_cols;
    for (int v = 0; v < p->n_visits; v++) {
        const int base = p->v_elem[v] * M;
        const int32_t *in = p->v_in + 2 * v, *out = p->v_out + 2 * v;
        for (int k = 0; k < M; k++) {
            const int i = base + k;
            int st;
            if (in[1] > 0 && (st = put(p, i, k, in, values)) > 1) return fail(err, i, BATCH_SET, st, time);
            if ((st = take(p, i, k, out, values)) > 1) return fail(err, i, BATCH_GET, st, time);
        }
    }
    return 0;
}

/* The whole step from t to t + h (the inputs already in their slots). */
BATCH_EXPORT int batch_step(const batch_plan *p, double *values, double t, double h, batch_error *err) {
    const int M = p->n_cols;
    int st = batch_evaluate(p, values, t, err), ended_by = -1;
    if (st > 1) return st;
    for (int e = 0; e < p->n_elem; e++) {
        const int32_t *in = p->s_in + 2 * e, *out = p->s_out + 2 * e;
        for (int k = 0; k < M; k++) {
            const int i = e * M + k;
            bool ended = false;
            /* Slave.set_real is called even with no inputs in the Python loop */
            if ((st = put(p, i, k, in, values)) > 1) return fail(err, i, BATCH_SET, st, t);
            if ((st = do_step(p, i, t, h, &ended)) > 1) return fail(err, i, BATCH_STEP, st, t);
            if (ended && ended_by < 0) ended_by = i;
            if ((st = take(p, i, k, out, values)) > 1) return fail(err, i, BATCH_GET, st, t + h);
        }
    }
    if ((st = batch_evaluate(p, values, t + h, err)) > 1) return st;
    return ended_by >= 0 ? fail(err, ended_by, BATCH_STEP, BATCH_ENDED, t + h) : st;
}
