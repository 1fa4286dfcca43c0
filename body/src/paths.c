/* Muscle path geometry in one call (the C twin of body/paths.py, which stays the reference).
 *
 * cp_fk:        bone rotations, origins, origin velocities, spins from generalized q, qd along the
 *               joint tree (weld / revolute / ball / prismatic with DART's conventions: a ball joint's
 *               position is a rotation vector, its velocity the spin in the child frame).
 * cp_evaluate:  nodes, tangent nodes, segment directions, lengths, speeds, wrap frames.
 * cp_wrench:    per-bone world force and torque about the bone origin from tensions.
 * cp_joint_forces: the generalized forces J^T of those per-bone wrenches.
 * cp_draw:      drawing polyline points (wrap arcs sampled).
 *
 * The evaluate output is one float64 buffer, laid out as (see body/cpaths.py, which owns the
 * layout): x (N,3) | r (N,3) | u (S,3) | length (M) | speed (M) | active (W, 0/1) |
 * C, e1, e2, n (W,3 each) | th1, phi, h1, h2 (W each) | arc_len (W) | host (N) | dP/dq (V,3).
 *
 * Imported (OpenSim) paths add conditional points, in the path only while a coordinate is in a
 * range (an absent one sits on its host, the active point before it, and passes it its velocity and
 * force), and OpenSim's wraps: each PathWrap has a candidate wrap in every segment of its range; of
 * the valid ones OpenSim's rule picks one (the first the straight line cuts, else the one that
 * lengthens the path least), computed by OpenSim's algorithms (osim_wrap.h); the others lie idle.
 * A moving point's location in its bone is a curve of a coordinate (cubic pieces, as OpenSim's
 * functions); its pull along the coordinate is a generalized force, from the neighbours on other
 * bones only, as OpenSim's GeometryPath produces it.
 */
#include <math.h>
#include <string.h>

#include "osim_wrap.h"

#define EXPORT __attribute__((visibility("default")))

typedef struct {
    int n_bones, n_nodes, n_fixed, n_seg, n_wraps, n_muscles, arc_samples, n_draw;
    const int *node_bone, *fixed, *seg_a, *seg_muscle;
    const int *w_t1, *w_bone, *w_cyl, *w_muscle, *draw_index;
    const double *local, *w_center, *w_axis, *w_radius;
    /* joint tree (for cp_fk and cp_joint_forces) */
    const int *parent, *jtype, *dof;  /* jtype: 0 weld, 1 revolute, 2 ball, 3 prismatic, 4 universal */
    const double *R0, *o, *axis;      /* joint frame in the parent: rotation (B,3,3), origin (B,3); axis (B,3) */
    double *work;                     /* (N,3) scratch for node velocities / forces */
    /* conditional points: node, DOF, joint position per coordinate unit, range; per node the point
     * nodes before and after it in its path (-1: none) */
    int n_cond;
    const int *pt_prev, *pt_next;
    const int *c_node, *c_dof;
    const double *c_scale, *c_lo, *c_hi;
    /* OpenSim wraps, per wrap: kind (0 the platform's, 1 cylinder, 2 sphere, 3 ellipsoid), its PathWrap's number,
     * the segment's point nodes, the range's first and last point nodes, single (one PathWrap in the
     * path), quadrant axis and sign (0: all); the surface's rotation in its bone (W,3,3) and length */
    const int *w_osim, *w_group, *w_pa, *w_pb, *w_first, *w_last, *w_single, *w_qaxis, *w_qsign;
    const double *w_rot, *w_length;
    const double *w_dims;  /* an ellipsoid's semi-axes (W,3) */
    const int *w_method;   /* an ellipsoid's method: 0 hybrid, 1 midpoint, 2 axial */
    const double *axis2;   /* a universal joint's second axis (B,3), after its first turn */
    const int *w_off;      /* an inactive OpenSim wrap: it never wraps (but counts as OpenSim counts it) */
    /* moving points: node, DOF, joint position per coordinate unit, the clamp range, the curves of
     * x, y, z (3 each) and their frame in the bone (R 9, origin 3 each), the muscle's first and
     * last node; curves: first knot, knot count, knots, coefficients (4 a piece), end slopes; per
     * node its wrap (-1: a point) */
    int n_move;
    const int *mv_node, *mv_dof, *mv_curve, *mv_first, *mv_last, *mv_muscle, *mv_iter;
    const double *mv_scale, *mv_lo, *mv_hi, *mv_R, *mv_o;
    const int *cv_start, *cv_n;
    const double *cv_knots, *cv_coef, *cv_before, *cv_after;
    const int *node_wrap;
    /* muscles whose PathWraps share segments (iterated as OpenSim does): first node, point count,
     * first wrap, wrap count, muscle, the start of its path in the buffer's ipath */
    int n_iter, n_ipath;
    const int *im_first, *im_npts, *im_wrap0, *im_nwraps, *im_muscle, *im_path0;
    /* CoordinateLimitForces: DOF; scale, lower, upper, k_lower, k_upper, damping, transition (7 each) */
    int n_lim;
    const int *lim_dof;
    const double *lim_par;
} Plan;

static inline double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline void cross3(const double *a, const double *b, double *c) {
    double c0 = a[1] * b[2] - a[2] * b[1], c1 = a[2] * b[0] - a[0] * b[2], c2 = a[0] * b[1] - a[1] * b[0];
    c[0] = c0; c[1] = c1; c[2] = c2;
}
static inline void matvec(const double *R, const double *v, double *out) {
    double o0 = R[0] * v[0] + R[1] * v[1] + R[2] * v[2];
    double o1 = R[3] * v[0] + R[4] * v[1] + R[5] * v[2];
    double o2 = R[6] * v[0] + R[7] * v[1] + R[8] * v[2];
    out[0] = o0; out[1] = o1; out[2] = o2;
}
static inline void matTvec(const double *R, const double *v, double *out) {
    double o0 = R[0] * v[0] + R[3] * v[1] + R[6] * v[2];
    double o1 = R[1] * v[0] + R[4] * v[1] + R[7] * v[2];
    double o2 = R[2] * v[0] + R[5] * v[1] + R[8] * v[2];
    out[0] = o0; out[1] = o1; out[2] = o2;
}
static inline void matmul(const double *A, const double *B, double *C) {
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}
static inline double dist3(const double *a, const double *b) {
    double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
    return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}
static inline double unit3(const double *v, double *u) {
    double n = sqrt(dot3(v, v)), d = n > 1e-15 ? n : 1e-15;
    u[0] = v[0] / d; u[1] = v[1] / d; u[2] = v[2] / d;
    return n;
}

/* Rotation of |v| about v (Rodrigues; identity below 1e-12 like body.model.axis_angle_matrix). */
static void expmap(const double *v, double *R) {
    double th = sqrt(dot3(v, v));
    if (th < 1e-12) {
        memset(R, 0, 9 * sizeof(double));
        R[0] = R[4] = R[8] = 1.0;
        return;
    }
    double k[3] = {v[0] / th, v[1] / th, v[2] / th}, s = sin(th), c = 1.0 - cos(th);
    R[0] = 1.0 + c * (k[0] * k[0] - 1.0); R[1] = -s * k[2] + c * k[0] * k[1]; R[2] = s * k[1] + c * k[0] * k[2];
    R[3] = s * k[2] + c * k[0] * k[1]; R[4] = 1.0 + c * (k[1] * k[1] - 1.0); R[5] = -s * k[0] + c * k[1] * k[2];
    R[6] = -s * k[1] + c * k[0] * k[2]; R[7] = s * k[0] + c * k[1] * k[2]; R[8] = 1.0 + c * (k[2] * k[2] - 1.0);
}

EXPORT void cp_fk(const Plan *P, const double *q, const double *qd, double *R, double *p, double *v, double *w) {
    for (int i = 0; i < P->n_bones; i++) {
        double *Ri = R + 9 * i, *pi = p + 3 * i, *vi = v + 3 * i, *wi = w + 3 * i;
        const double *R0 = P->R0 + 9 * i, *o = P->o + 3 * i;
        int k = P->parent[i], d = P->dof[i];
        double Rpj[9], Rj[9], s[3] = {0, 0, 0};
        if (k < 0) {
            memcpy(Rpj, R0, sizeof Rpj);
            memcpy(pi, o, 3 * sizeof(double));
            vi[0] = vi[1] = vi[2] = 0.0;
            wi[0] = wi[1] = wi[2] = 0.0;
        } else {
            const double *Rk = R + 9 * k, *wk = w + 3 * k;
            double ro[3];
            matmul(Rk, R0, Rpj);
            matvec(Rk, o, ro);
            pi[0] = p[3 * k] + ro[0]; pi[1] = p[3 * k + 1] + ro[1]; pi[2] = p[3 * k + 2] + ro[2];
            double c[3];
            cross3(wk, ro, c);
            vi[0] = v[3 * k] + c[0]; vi[1] = v[3 * k + 1] + c[1]; vi[2] = v[3 * k + 2] + c[2];
            memcpy(wi, wk, 3 * sizeof(double));
        }
        if (P->jtype[i] == 1) {
            const double *a = P->axis + 3 * i;
            double av[3] = {a[0] * q[d], a[1] * q[d], a[2] * q[d]};
            expmap(av, Rj);
            s[0] = a[0] * qd[d]; s[1] = a[1] * qd[d]; s[2] = a[2] * qd[d];
        } else if (P->jtype[i] == 2) {
            expmap(q + d, Rj);
            s[0] = qd[d]; s[1] = qd[d + 1]; s[2] = qd[d + 2];
        } else if (P->jtype[i] == 4) {  /* R(a1, q0) R(a2, q1); its spin in the child frame */
            const double *a1 = P->axis + 3 * i, *a2 = P->axis2 + 3 * i;
            double v1[3] = {a1[0] * q[d], a1[1] * q[d], a1[2] * q[d]};
            double v2[3] = {a2[0] * q[d + 1], a2[1] * q[d + 1], a2[2] * q[d + 1]};
            double R1[9], R2[9], b[3];
            expmap(v1, R1);
            expmap(v2, R2);
            matmul(R1, R2, Rj);
            matTvec(R2, a1, b);  /* the first axis in the child frame */
            for (int j = 0; j < 3; j++) s[j] = b[j] * qd[d] + a2[j] * qd[d + 1];
        }
        if (P->jtype[i] == 3) {  /* slides along the axis of the joint frame */
            double a[3];
            matvec(Rpj, P->axis + 3 * i, a);
            for (int j = 0; j < 3; j++) {
                pi[j] += a[j] * q[d];
                vi[j] += a[j] * qd[d];
            }
            if (k >= 0) {
                double c[3], ra[3] = {a[0] * q[d], a[1] * q[d], a[2] * q[d]};
                cross3(w + 3 * k, ra, c);
                vi[0] += c[0]; vi[1] += c[1]; vi[2] += c[2];
            }
        }
        if (P->jtype[i] == 0 || P->jtype[i] == 3) {
            memcpy(Ri, Rpj, 9 * sizeof(double));
        } else {
            double ws[3];
            matmul(Rpj, Rj, Ri);
            matvec(Ri, s, ws);  /* the joint's spin, from the child frame to the world */
            wi[0] += ws[0]; wi[1] += ws[1]; wi[2] += ws[2];
        }
    }
}

/* output buffer offsets */
typedef struct { double *x, *r, *u, *length, *speed, *active, *C, *e1, *e2, *n, *th1, *phi, *h1, *h2, *arc_len, *host, *dpdq, *ipath, *xg; } Out;

static Out layout(const Plan *P, double *buf) {
    int N = P->n_nodes, S = P->n_seg, M = P->n_muscles, W = P->n_wraps;
    Out o;
    o.x = buf; o.r = o.x + 3 * N; o.u = o.r + 3 * N; o.length = o.u + 3 * S; o.speed = o.length + M;
    o.active = o.speed + M; o.C = o.active + W; o.e1 = o.C + 3 * W; o.e2 = o.e1 + 3 * W; o.n = o.e2 + 3 * W;
    o.th1 = o.n + 3 * W; o.phi = o.th1 + W; o.h1 = o.phi + W; o.h2 = o.h1 + W; o.arc_len = o.h2 + W;
    o.host = o.arc_len + W; o.dpdq = o.host + N; o.ipath = o.dpdq + 3 * P->n_move; o.xg = o.ipath + P->n_ipath;
    return o;
}

EXPORT int cp_buffer_size(const Plan *P) {
    return 7 * P->n_nodes + 3 * P->n_seg + 2 * P->n_muscles + 18 * P->n_wraps + 3 * P->n_move + 4 * P->n_ipath;
}

/* A curve's value (slope = 0) or slope (slope = 1) at x: its cubic piece, or straight beyond its knots. */
static double curve_at(const Plan *P, int c, double x, int slope) {
    const double *k = P->cv_knots + P->cv_start[c];
    const double *a = P->cv_coef + 4 * (P->cv_start[c] - c);  /* n - 1 pieces per curve */
    int n = P->cv_n[c];
    if (x < k[0]) return slope ? P->cv_before[c] : a[0] + (x - k[0]) * P->cv_before[c];
    if (x > k[n - 1]) {
        const double *e = a + 4 * (n - 2);
        double t = k[n - 1] - k[n - 2], y = e[0] + t * (e[1] + t * (e[2] + t * e[3]));
        return slope ? P->cv_after[c] : y + (x - k[n - 1]) * P->cv_after[c];
    }
    int lo = 0, hi = n - 2;  /* the piece x lies in */
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (k[mid] <= x) lo = mid; else hi = mid - 1;
    }
    const double *e = a + 4 * lo;
    double t = x - k[lo];
    return slope ? e[1] + t * (2.0 * e[2] + 3.0 * t * e[3]) : e[0] + t * (e[1] + t * (e[2] + t * e[3]));
}

/* Moving points: their positions, and dP/dq (world) into the buffer. */
static void place_moving(const Plan *P, const double *q, const double *R, const double *p, Out *o) {
    for (int m = 0; m < P->n_move; m++) {
        int i = P->mv_node[m], b = P->node_bone[i];
        double value = q[P->mv_dof[m]] / P->mv_scale[m], f[3], df[3], loc[3], dloc[3];
        double clamped = value < P->mv_lo[m] ? P->mv_lo[m] : value > P->mv_hi[m] ? P->mv_hi[m] : value;
        for (int j = 0; j < 3; j++) {
            f[j] = curve_at(P, P->mv_curve[3 * m + j], clamped, 0);
            df[j] = curve_at(P, P->mv_curve[3 * m + j], value, 1);  /* as OpenSim: the slope unclamped */
        }
        matvec(P->mv_R + 9 * m, f, loc);
        matvec(P->mv_R + 9 * m, df, dloc);
        for (int j = 0; j < 3; j++) loc[j] += P->mv_o[3 * m + j];
        double *x = o->x + 3 * i;
        matvec(R + 9 * b, loc, x);
        for (int j = 0; j < 3; j++) x[j] += p[3 * b + j];
        matvec(R + 9 * b, dloc, o->dpdq + 3 * m);
    }
}

/* Conditional points: every node its own host, then each absent point on the nearest present
 * point before it in its path (else after it); q NULL: every point present. */
static void place_hosts(const Plan *P, const double *q, Out *o) {
    for (int i = 0; i < P->n_nodes; i++) o->host[i] = i;
    if (!q) return;
    for (int c = 0; c < P->n_cond; c++) {
        double value = q[P->c_dof[c]] / P->c_scale[c];
        if (!(value >= P->c_lo[c] - 1e-5 && value <= P->c_hi[c] + 1e-5)) o->host[P->c_node[c]] = -1;
    }
    for (int c = 0; c < P->n_cond; c++) {
        int i = P->c_node[c], h = -1;
        if (o->host[i] >= 0) continue;
        for (int j = P->pt_prev[i]; j >= 0 && h < 0; j = P->pt_prev[j])
            if (o->host[j] == j) h = j;
        for (int j = P->pt_next[i]; j >= 0 && h < 0; j = P->pt_next[j])
            if (o->host[j] == j) h = j;
        o->host[i] = h < 0 ? i : h;  /* no point present at all: leave it (its path is then nil) */
    }
}

static void wrap_one(const Plan *P, int k, const double *R, const double *p, Out *o) {
    int t1 = P->w_t1[k], ia = t1 - 1, ib = t1 + 2, wb = P->w_bone[k];
    const double *Rw = R + 9 * wb, *A = o->x + 3 * ia, *B = o->x + 3 * ib;
    double *C = o->C + 3 * k, *e1 = o->e1 + 3 * k, *e2 = o->e2 + 3 * k, *n = o->n + 3 * k;
    double rad = P->w_radius[k];
    matvec(Rw, P->w_center + 3 * k, C);
    C[0] += p[3 * wb]; C[1] += p[3 * wb + 1]; C[2] += p[3 * wb + 2];
    double a[3] = {A[0] - C[0], A[1] - C[1], A[2] - C[2]}, b[3] = {B[0] - C[0], B[1] - C[1], B[2] - C[2]};
    if (P->w_cyl[k]) {
        matvec(Rw, P->w_axis + 3 * k, n);
    } else {
        double cr[3];
        cross3(a, b, cr);
        double s_norm = unit3(cr, n);
        if (!(s_norm > 1e-12)) {
            double ref[3] = {0, 0, 0};
            ref[fabs(a[0]) < 0.9 ? 0 : 1] = 1.0;
            cross3(a, ref, cr);
            unit3(cr, n);
        }
    }
    double ha = dot3(a, n), hb = dot3(b, n);
    double a2[3] = {a[0] - ha * n[0], a[1] - ha * n[1], a[2] - ha * n[2]};
    double b2[3] = {b[0] - hb * n[0], b[1] - hb * n[1], b[2] - hb * n[2]};
    double cr[3];
    cross3(a2, b2, cr);
    double z = dot3(cr, n);
    if (z < 0) {
        n[0] = -n[0]; n[1] = -n[1]; n[2] = -n[2];
        ha = -ha; hb = -hb;
    }
    double da = unit3(a2, e1);
    cross3(n, e1, e2);
    double db = sqrt(dot3(b2, b2));
    double delta = atan2(fabs(z), dot3(a2, b2));
    int outside = da > rad && db > rad;
    double ca = rad / (da > 1e-15 ? da : 1e-15), cb = rad / (db > 1e-15 ? db : 1e-15);
    ca = ca < -1 ? -1 : ca > 1 ? 1 : ca;
    cb = cb < -1 ? -1 : cb > 1 ? 1 : cb;
    double al = acos(ca), bl = acos(cb);
    double phi = delta - al - bl;
    int active = outside && phi > 0;
    if (!active) phi = 0.0;
    double la2 = da * da - rad * rad, lb2 = db * db - rad * rad;
    double la = sqrt(la2 > 0 ? la2 : 0), lb = sqrt(lb2 > 0 ? lb2 : 0);
    double L2 = la + rad * phi + lb;
    if (!(L2 > 1e-15)) L2 = 1e-15;
    double dh = hb - ha;
    double h1 = ha + dh * la / L2, h2 = ha + dh * (la + rad * phi) / L2;
    double th1 = al, th2 = al + phi;
    double *T1 = o->x + 3 * t1, *T2 = T1 + 3;
    if (active) {
        double c1 = cos(th1), s1 = sin(th1), c2 = cos(th2), s2 = sin(th2);
        for (int j = 0; j < 3; j++) {
            T1[j] = C[j] + rad * (c1 * e1[j] + s1 * e2[j]) + h1 * n[j];
            T2[j] = C[j] + rad * (c2 * e1[j] + s2 * e2[j]) + h2 * n[j];
        }
        o->arc_len[k] = hypot(rad * phi, h2 - h1);
    } else {
        memcpy(T1, A, 3 * sizeof(double));
        memcpy(T2, A, 3 * sizeof(double));
        o->arc_len[k] = 0.0;
    }
    o->active[k] = active ? 1.0 : 0.0;
    o->th1[k] = th1; o->phi[k] = phi; o->h1[k] = h1; o->h2[k] = h2;
}

/* One candidate of an OpenSim PathWrap: whether it is valid now (its segment is one of the path's
 * and in the range), and if so OpenSim's verdict, the tangent points into T1, T2 and its arc. */
/* OpenSim's wrap k of the segment from node a to node b: its verdict, and (when it wraps) its
 * tangent points into T1, T2 (world), its arc and its centre. */
static int osim_wrap(const Plan *P, int k, int a, int b, const double *R, const double *p, Out *o, double *c1) {
    int wb = P->w_bone[k], t1 = P->w_t1[k];
    const double *Rb = R + 9 * wb;
    double Rw[9], C[3], d[3], y1[3], y2[3], r1[3], r2[3], arc = 0.0;
    matmul(Rb, P->w_rot + 9 * k, Rw);
    matvec(Rb, P->w_center + 3 * k, C);
    for (int j = 0; j < 3; j++) C[j] += p[3 * wb + j];
    for (int j = 0; j < 3; j++) d[j] = o->x[3 * a + j] - C[j];
    matTvec(Rw, d, y1);
    for (int j = 0; j < 3; j++) d[j] = o->x[3 * b + j] - C[j];
    matTvec(Rw, d, y2);
    int code, kind = P->w_osim[k];
    if (kind == 1) {
        code = osim_wrap_cylinder(y1, y2, P->w_radius[k], P->w_length[k], P->w_qaxis[k], P->w_qsign[k],
                                  P->w_single[k], r1, r2, &arc);
    } else if (kind == 2) {
        code = osim_wrap_sphere(y1, y2, P->w_radius[k], P->w_qaxis[k], P->w_qsign[k], r1, r2, &arc);
    } else {
        double none[3] = {NAN, NAN, NAN};  /* no previous wrap: OpenSim's reaches it as NaN (osim_wrap.h) */
        code = osim_wrap_ellipsoid(y1, y2, P->w_dims + 3 * k, P->w_qaxis[k], P->w_qsign[k], P->w_method[k],
                                   c1 ? c1 : none, r1, r2, &arc);
    }
    if (code != OSIM_WRAPPED && code != OSIM_MANDATORY_WRAP) return code;
    double *T1 = o->x + 3 * t1, *T2 = T1 + 3;
    matvec(Rw, r1, T1);
    matvec(Rw, r2, T2);
    for (int j = 0; j < 3; j++) {
        T1[j] += C[j];
        T2[j] += C[j];
    }
    o->arc_len[k] = arc;
    memcpy(o->C + 3 * k, C, 3 * sizeof(double));  /* the rest of the drawing frame: osim_draw_frame */
    return code;
}

/* One candidate of an OpenSim PathWrap: whether it is valid now (its segment is one of the path's
 * and in the range), and if so OpenSim's verdict (osim_wrap). */
static int osim_candidate(const Plan *P, int k, const double *R, const double *p, Out *o) {
    int a = P->w_pa[k], b = P->w_pb[k], ha = (int)o->host[a];
    if ((int)o->host[b] != b || ha > a || ha < P->w_first[k] || b > P->w_last[k]) return -1;
    return osim_wrap(P, k, a, b, R, p, o, NULL);
}

static void osim_draw_frame(const Plan *P, int k, const double *R, Out *o);

/* The node's wrap if it is a tangent point (-1: a point). */
static int wrap_of(const Plan *P, int node) { return P->node_wrap[node]; }

/* The length of an iterated path: its straight segments and the arcs between a wrap's tangent points. */
/* A node's location as OpenSim's Point::getLocationInGround returns it: a tangent point's is
 * cached at its first reading in the evaluation, and stays so when the wrap moves it (OpenSim's
 * setLocation keeps that cache); a point's is its own. g (3 per node of the muscle), gv its flags. */
static const double *ground(const Plan *P, int node, int first, double *g, int *gv, const Out *o) {
    if (wrap_of(P, node) < 0) return o->x + 3 * node;
    int k = node - first;
    if (!gv[k]) {
        memcpy(g + 3 * k, o->x + 3 * node, 3 * sizeof(double));
        gv[k] = 1;
    }
    return g + 3 * k;
}

/* The length of an iterated path as OpenSim's calcLengthAfterPathComputation: straight segments
 * between the points' ground locations (`ground`), arcs between a wrap's tangent points. */
static double path_length(const Plan *P, const int *path, int n, int first, double *g, int *gv, const Out *o) {
    double L = 0.0;
    for (int k = 0; k + 1 < n; k++) {
        int a = path[k], b = path[k + 1], w = wrap_of(P, a);
        L += (w >= 0 && w == wrap_of(P, b)) ? o->arc_len[w]
                                             : dist3(ground(P, a, first, g, gv, o), ground(P, b, first, g, gv, o));
    }
    return L;
}

/* The muscles whose PathWraps share segments, as OpenSim's GeometryPath applies its wraps: each in
 * turn over the segments of its range in the present path (points and the others' tangent points),
 * the first it must wrap or the one it lengthens least, up to 8 passes until the length settles
 * within 0.5 mm; the path's order into the buffer. */
static void osim_iterated(const Plan *P, const double *R, const double *p, Out *o) {
    for (int m = 0; m < P->n_iter; m++) {
        int first = P->im_first[m], np = P->im_npts[m], w0 = P->im_wrap0[m], nw = P->im_nwraps[m];
        int cap = np + 2 * nw, path[cap], n = 0, order[nw], result[nw], gv[cap];
        double g[3 * cap];
        memset(gv, 0, sizeof gv);
        for (int i = 0; i < np; i++)
            if ((int)o->host[first + i] == first + i) path[n++] = first + i;
        for (int w = 0; w < nw; w++) {
            order[w] = w;
            result[w] = OSIM_NO_WRAP;
            o->active[w0 + w] = 0.0;
            o->arc_len[w0 + w] = 0.0;
        }
        double last = INFINITY, prev[3 * nw];  /* each wrap's last chosen c1 (ellipsoids'), as OpenSim keeps */
        for (int j = 0; j < 3 * nw; j++) prev[j] = NAN;
        int passes = nw < 2 ? 1 : 8, done = 0;
        for (int kk = 0; kk < passes && !done; kk++) {
            for (int i = 0; i < nw && !done; i++) {
                int k = w0 + order[i], t1 = P->w_t1[k];
                for (int j = 0; j < n; j++)  /* this wrap's tangent points out of the path */
                    if (path[j] == t1) {
                        memmove(path + j, path + j + 2, (n - j - 2) * sizeof(int));
                        n -= 2;
                        break;
                    }
                o->active[k] = 0.0;
                o->arc_len[k] = 0.0;
                result[i] = OSIM_NO_WRAP;
                if (P->w_off[k]) continue;
                int s = -1, e = -1;  /* the range's first and last present points, in the path */
                for (int j = 0; j < n; j++) {
                    if (path[j] >= P->w_first[k] && path[j] <= P->w_last[k] && wrap_of(P, path[j]) < 0) {
                        if (s < 0) s = j;
                        e = j;
                    }
                }
                if (s < 0) { done = 1; break; }  /* OpenSim stops wrapping this path */
                int best = -1;
                double least = INFINITY, T[6], arc = 0.0, C[3], c1[3], c1_best[3];
                for (int j = s; j < e; j++) {
                    int a = path[j], b = path[j + 1];
                    if (wrap_of(P, a) >= 0 && wrap_of(P, a) == wrap_of(P, b)) continue;
                    memcpy(c1, prev + 3 * order[i], sizeof c1);
                    int code = osim_wrap(P, k, a, b, R, p, o, c1);
                    result[i] = code;
                    if (code != OSIM_WRAPPED && code != OSIM_MANDATORY_WRAP) continue;
                    double change = 0.0;
                    if (code == OSIM_WRAPPED) {  /* OpenSim's calcPathLengthChange, by ground locations */
                        const double *A = ground(P, a, first, g, gv, o), *B = ground(P, b, first, g, gv, o);
                        const double *T1 = o->x + 3 * t1, *T2 = T1 + 3;
                        change = dist3(A, T1) + o->arc_len[k] + dist3(T2, B) - dist3(A, B);
                    }
                    if (code == OSIM_MANDATORY_WRAP || change < least) {
                        least = change;
                        best = j;
                        memcpy(T, o->x + 3 * t1, 6 * sizeof(double));
                        memcpy(C, o->C + 3 * k, 3 * sizeof(double));
                        memcpy(c1_best, c1, sizeof c1);
                        arc = o->arc_len[k];
                    }
                    if (code == OSIM_MANDATORY_WRAP) break;
                }
                if (best < 0) {
                    o->arc_len[k] = 0.0;
                    for (int j = 0; j < 3; j++) prev[3 * order[i] + j] = NAN;
                    continue;
                }
                memcpy(prev + 3 * order[i], c1_best, sizeof c1_best);
                memcpy(o->x + 3 * t1, T, 6 * sizeof(double));
                memcpy(o->C + 3 * k, C, 3 * sizeof(double));
                o->arc_len[k] = arc;
                o->active[k] = 1.0;
                memmove(path + best + 3, path + best + 1, (n - best - 1) * sizeof(int));
                path[best + 1] = t1;
                path[best + 2] = t1 + 1;
                n += 2;
            }
            double L = path_length(P, path, n, first, g, gv, o);
            if (fabs(L - last) < 0.0005) break;
            last = L;
            if (kk == 0 && nw > 1 && result[0] == OSIM_NO_WRAP && result[1] == OSIM_INSIDE_RADIUS) {
                order[0] = 1;  /* as OpenSim: the first two swapped, the first's tangent points out */
                order[1] = 0;
                for (int j = 0; j < n; j++)
                    if (path[j] == P->w_t1[w0]) {
                        memmove(path + j, path + j + 2, (n - j - 2) * sizeof(int));
                        n -= 2;
                        o->active[w0] = 0.0;
                        o->arc_len[w0] = 0.0;
                        break;
                    }
            }
        }
        double *out = o->ipath + P->im_path0[m];
        for (int j = 0; j < cap; j++) out[j] = j < n ? path[j] : -1.0;
        path_length(P, path, n, first, g, gv, o);  /* computePath reads every point once more */
        for (int k = 0; k < cap; k++)  /* the ground locations its length and pull go by */
            memcpy(o->xg + 3 * (P->im_path0[m] + k), gv[k] ? g + 3 * k : o->x + 3 * (first + k), 3 * sizeof(double));
        for (int w = 0; w < nw; w++) {
            int k = w0 + w;
            if (o->active[k] != 0.0) {
                osim_draw_frame(P, k, R, o);
            } else {  /* out of the path: on its first point, finite */
                memcpy(o->x + 3 * P->w_t1[k], o->x + 3 * first, 3 * sizeof(double));
                memcpy(o->x + 3 * P->w_t1[k] + 3, o->x + 3 * first, 3 * sizeof(double));
            }
        }
    }
}

/* The wrap's drawing frame (C, e1, e2, n, th1, phi, h1, h2) for cp_draw's arc: about the cylinder's
 * axis or in the plane through the sphere's centre and the tangent points. */
static void osim_draw_frame(const Plan *P, int k, const double *R, Out *o) {
    const double *T1 = o->x + 3 * P->w_t1[k], *T2 = T1 + 3, *C = o->C + 3 * k;
    double *e1 = o->e1 + 3 * k, *e2 = o->e2 + 3 * k, *n = o->n + 3 * k, rad = P->w_radius[k];
    double a[3] = {T1[0] - C[0], T1[1] - C[1], T1[2] - C[2]}, b[3] = {T2[0] - C[0], T2[1] - C[1], T2[2] - C[2]};
    double axis[3], Rw[9];
    matmul(R + 9 * P->w_bone[k], P->w_rot + 9 * k, Rw);
    if (P->w_osim[k] == 1) {
        axis[0] = Rw[2]; axis[1] = Rw[5]; axis[2] = Rw[8];
    } else {
        cross3(a, b, axis);
        if (!(unit3(axis, axis) > 1e-12)) { axis[0] = Rw[2]; axis[1] = Rw[5]; axis[2] = Rw[8]; }
    }
    double ha = dot3(a, axis), hb = dot3(b, axis);
    double a2[3] = {a[0] - ha * axis[0], a[1] - ha * axis[1], a[2] - ha * axis[2]};
    double b2[3] = {b[0] - hb * axis[0], b[1] - hb * axis[1], b[2] - hb * axis[2]};
    unit3(a2, e1);
    double along = dot3(b2, e1), perp[3] = {b2[0] - along * e1[0], b2[1] - along * e1[1], b2[2] - along * e1[2]};
    if (!(unit3(perp, e2) > 1e-12)) cross3(axis, e1, e2);
    double turn = o->arc_len[k] * o->arc_len[k] - (hb - ha) * (hb - ha);
    double phi = sqrt(turn > 0 ? turn : 0) / rad;
    if (phi > acos(-1.0)) for (int j = 0; j < 3; j++) e2[j] = -e2[j];  /* the long way round */
    cross3(e1, e2, n);
    o->th1[k] = 0.0; o->phi[k] = phi; o->h1[k] = dot3(a, n); o->h2[k] = dot3(b, n);
}

/* Each OpenSim PathWrap (its candidates are consecutive wraps) on the segment OpenSim picks. */
static void osim_wraps(const Plan *P, const double *R, const double *p, Out *o) {
    for (int k0 = 0; k0 < P->n_wraps;) {
        int k1 = k0 + 1;
        if (!P->w_osim[k0] || P->w_group[k0] < 0) { k0 = k1; continue; }  /* platform's, or iterated */
        while (k1 < P->n_wraps && P->w_osim[k1] && P->w_group[k1] == P->w_group[k0]) k1++;
        int best = -1;
        double least = INFINITY;
        for (int k = k0; k < k1; k++) o->active[k] = 0.0;
        for (int k = k0; k < k1; k++) {
            int code = osim_candidate(P, k, R, p, o);
            if (code != OSIM_WRAPPED && code != OSIM_MANDATORY_WRAP) continue;
            const double *A = o->x + 3 * P->w_pa[k], *B = o->x + 3 * P->w_pb[k], *T1 = o->x + 3 * P->w_t1[k], *T2 = T1 + 3;
            double change = dist3(A, T1) + o->arc_len[k] + dist3(T2, B) - dist3(A, B);
            if (code == OSIM_MANDATORY_WRAP) { best = k; break; }
            if (change < least) { least = change; best = k; }
        }
        for (int k = k0; k < k1; k++) {
            double *T1 = o->x + 3 * P->w_t1[k], *A = o->x + 3 * P->w_pa[k];
            if (k == best) {
                o->active[k] = 1.0;
                osim_draw_frame(P, k, R, o);
                continue;
            }
            memcpy(T1, A, 3 * sizeof(double));
            memcpy(T1 + 3, A, 3 * sizeof(double));
            o->arc_len[k] = 0.0;
        }
        k0 = k1;
    }
}

static void evaluate(const Plan *P, const double *q, const double *qd, const double *R, const double *p,
                     const double *v, const double *w, double *buf);

EXPORT void cp_evaluate(const Plan *P, const double *R, const double *p, const double *v, const double *w, double *buf) {
    evaluate(P, NULL, NULL, R, p, v, w, buf);
}

/* cp_evaluate at joint positions q and velocities qd, for the conditional and moving points. */
EXPORT void cp_evaluate_q(const Plan *P, const double *q, const double *qd, const double *R, const double *p,
                          const double *v, const double *w, double *buf) {
    evaluate(P, q, qd, R, p, v, w, buf);
}

/* q, qd: the joint positions and velocities (NULL: no conditional or moving points to place). */
static void evaluate(const Plan *P, const double *q, const double *qd, const double *R, const double *p,
                     const double *v, const double *w, double *buf) {
    Out o = layout(P, buf);
    const int *nb = P->node_bone;
    for (int f = 0; f < P->n_fixed; f++) {
        int i = P->fixed[f], b = nb[i];
        double *x = o.x + 3 * i;
        matvec(R + 9 * b, P->local + 3 * f, x);
        x[0] += p[3 * b]; x[1] += p[3 * b + 1]; x[2] += p[3 * b + 2];
    }
    if (q) place_moving(P, q, R, p, &o);
    place_hosts(P, q, &o);
    for (int c = 0; c < P->n_cond; c++) {
        int i = P->c_node[c], h = (int)o.host[i];
        if (h != i) memcpy(o.x + 3 * i, o.x + 3 * h, 3 * sizeof(double));
    }
    for (int k = 0; k < P->n_wraps; k++)
        if (!P->w_osim[k]) wrap_one(P, k, R, p, &o);
    osim_wraps(P, R, p, &o);
    osim_iterated(P, R, p, &o);
    double *xd = P->work;
    for (int i = 0; i < P->n_nodes; i++) {
        int b = nb[i];
        double *r = o.r + 3 * i, c[3];
        for (int j = 0; j < 3; j++) r[j] = o.x[3 * i + j] - p[3 * b + j];
        cross3(w + 3 * b, r, c);
        for (int j = 0; j < 3; j++) xd[3 * i + j] = v[3 * b + j] + c[j];
    }
    for (int m = 0; qd && m < P->n_move; m++) {  /* a moving point moves in its bone too */
        double rate = qd[P->mv_dof[m]] / P->mv_scale[m];
        for (int j = 0; j < 3; j++) xd[3 * P->mv_node[m] + j] += o.dpdq[3 * m + j] * rate;
    }
    for (int c = 0; c < P->n_cond; c++) {  /* an absent point rides on its host */
        int i = P->c_node[c], h = (int)o.host[i];
        if (h != i) memcpy(xd + 3 * i, xd + 3 * h, 3 * sizeof(double));
    }
    for (int k = 0; k < P->n_wraps; k++) {
        if (o.active[k] != 0.0) continue;  /* inactive: tangent nodes ride on A */
        int t1 = P->w_t1[k];
        memcpy(xd + 3 * t1, xd + 3 * (t1 - 1), 3 * sizeof(double));
        memcpy(xd + 3 * (t1 + 1), xd + 3 * (t1 - 1), 3 * sizeof(double));
    }
    for (int m = 0; m < P->n_muscles; m++) o.length[m] = o.speed[m] = 0.0;
    for (int s = 0; s < P->n_seg; s++) {
        int a = P->seg_a[s], b = a + 1, m = P->seg_muscle[s];
        double d[3] = {o.x[3 * b] - o.x[3 * a], o.x[3 * b + 1] - o.x[3 * a + 1], o.x[3 * b + 2] - o.x[3 * a + 2]};
        double *u = o.u + 3 * s;
        double len = unit3(d, u);
        double dv[3] = {xd[3 * b] - xd[3 * a], xd[3 * b + 1] - xd[3 * a + 1], xd[3 * b + 2] - xd[3 * a + 2]};
        o.length[m] += len;
        o.speed[m] += dot3(dv, u);
    }
    for (int k = 0; k < P->n_wraps; k++) o.length[P->w_muscle[k]] += o.arc_len[k];
    for (int m = 0; m < P->n_iter; m++) {  /* an iterated path's straight segments */
        const double *path = o.ipath + P->im_path0[m];
        int cap = P->im_npts[m] + 2 * P->im_nwraps[m], mu = P->im_muscle[m];
        for (int j = 0; j + 1 < cap && path[j + 1] >= 0; j++) {
            int a = (int)path[j], b = (int)path[j + 1], w = wrap_of(P, a);
            if (w >= 0 && w == wrap_of(P, b)) continue;
            double d[3], u[3], dv[3];
            const double *ga = o.xg + 3 * (P->im_path0[m] + a - P->im_first[m]);
            const double *gb = o.xg + 3 * (P->im_path0[m] + b - P->im_first[m]);
            for (int i = 0; i < 3; i++) {
                d[i] = gb[i] - ga[i];  /* OpenSim's ground locations (ground()) */
                dv[i] = xd[3 * b + i] - xd[3 * a + i];
            }
            o.length[mu] += unit3(d, u);
            o.speed[mu] += dot3(dv, u);
        }
    }
}

EXPORT void cp_wrench(const Plan *P, const double *tension, const double *buf, double *force, double *torque) {
    Out o = layout((const Plan *)P, (double *)buf);
    double *fp = P->work;
    memset(fp, 0, 3 * P->n_nodes * sizeof(double));
    for (int s = 0; s < P->n_seg; s++) {
        int a = P->seg_a[s], b = a + 1;
        double T = tension[P->seg_muscle[s]];
        if (T < 0) T = 0;  /* cables only pull (a NaN goes through, as in numpy) */
        if (T == 0) continue;
        const double *u = o.u + 3 * s;
        for (int j = 0; j < 3; j++) {
            double f = T * u[j];
            fp[3 * a + j] += f;
            fp[3 * b + j] -= f;
        }
    }
    for (int k = 0; k < P->n_wraps; k++) {
        if (o.active[k] != 0.0) continue;  /* an inactive wrap's tangent nodes carry A's force */
        int t1 = P->w_t1[k], a = t1 - 1;
        for (int j = 0; j < 3; j++) {
            fp[3 * a + j] += fp[3 * t1 + j] + fp[3 * (t1 + 1) + j];
            fp[3 * t1 + j] = fp[3 * (t1 + 1) + j] = 0.0;
        }
    }
    for (int m = 0; m < P->n_iter; m++) {  /* an iterated path's segments pull their ends together */
        const double *path = o.ipath + P->im_path0[m];
        int cap = P->im_npts[m] + 2 * P->im_nwraps[m];
        double T = tension[P->im_muscle[m]];
        if (T < 0) T = 0;
        if (T == 0) continue;
        for (int j = 0; j + 1 < cap && path[j + 1] >= 0; j++) {
            int a = (int)path[j], b = (int)path[j + 1];
            /* OpenSim's pull: none between two points of one body (by stale locations it would not cancel) */
            if (P->node_bone[a] == P->node_bone[b]) continue;
            double d[3], u[3];
            const double *ga = o.xg + 3 * (P->im_path0[m] + a - P->im_first[m]);
            const double *gb = o.xg + 3 * (P->im_path0[m] + b - P->im_first[m]);
            for (int i = 0; i < 3; i++) d[i] = gb[i] - ga[i];
            unit3(d, u);
            for (int i = 0; i < 3; i++) {
                fp[3 * a + i] += T * u[i];
                fp[3 * b + i] -= T * u[i];
            }
        }
    }
    for (int c = P->n_cond - 1; c >= 0; c--) {  /* an absent point's force is its host's */
        int i = P->c_node[c], h = (int)o.host[i];
        if (h == i) continue;
        for (int j = 0; j < 3; j++) {
            fp[3 * h + j] += fp[3 * i + j];
            fp[3 * i + j] = 0.0;
        }
    }
    memset(force, 0, 3 * P->n_bones * sizeof(double));
    memset(torque, 0, 3 * P->n_bones * sizeof(double));
    for (int i = 0; i < P->n_nodes; i++) {
        int b = P->node_bone[i];
        double c[3];
        cross3(o.r + 3 * i, fp + 3 * i, c);
        for (int j = 0; j < 3; j++) {
            force[3 * b + j] += fp[3 * i + j];
            torque[3 * b + j] += c[j];
        }
    }
}

/* tau = J^T of per-bone world forces (at the origins) and torques; force/torque are used as scratch
 * (they end up holding each subtree's resultant about its root bone's origin). */
EXPORT void cp_joint_forces(const Plan *P, const double *R, const double *p, double *force, double *torque, double *tau) {
    for (int i = P->n_bones - 1; i >= 0; i--) {
        double *F = force + 3 * i, *N = torque + 3 * i;
        int d = P->dof[i];
        if (P->jtype[i] == 1) {
            double a[3];
            matvec(R + 9 * i, P->axis + 3 * i, a);
            tau[d] = dot3(a, N);
        } else if (P->jtype[i] == 2) {
            matTvec(R + 9 * i, N, tau + d);
        } else if (P->jtype[i] == 3) {
            double a[3];
            matvec(R + 9 * i, P->axis + 3 * i, a);
            tau[d] = dot3(a, F);
        } else if (P->jtype[i] == 4) {  /* the first axis in the joint frame, the second in the child's */
            double a[3], Rpj[9];
            int k = P->parent[i];
            if (k < 0) memcpy(Rpj, P->R0 + 9 * i, sizeof Rpj);
            else matmul(R + 9 * k, P->R0 + 9 * i, Rpj);
            matvec(Rpj, P->axis + 3 * i, a);
            tau[d] = dot3(a, N);
            matvec(R + 9 * i, P->axis2 + 3 * i, a);
            tau[d + 1] = dot3(a, N);
        }
        int k = P->parent[i];
        if (k < 0) continue;
        double rr[3] = {p[3 * i] - p[3 * k], p[3 * i + 1] - p[3 * k + 1], p[3 * i + 2] - p[3 * k + 2]}, c[3];
        cross3(rr, F, c);
        for (int j = 0; j < 3; j++) {
            force[3 * k + j] += F[j];
            torque[3 * k + j] += N[j] + c[j];
        }
    }
}

EXPORT void cp_draw(const Plan *P, const double *buf, double *out) {
    Out o = layout((const Plan *)P, (double *)buf);
    for (int i = 0; i < P->n_nodes; i++) memcpy(out + 3 * P->draw_index[i], o.x + 3 * i, 3 * sizeof(double));
    int S = P->arc_samples;
    for (int k = 0; k < P->n_wraps; k++) {
        double *dst = out + 3 * P->draw_index[P->w_t1[k]];
        const double *A = o.x + 3 * (P->w_t1[k] - 1);
        const double *C = o.C + 3 * k, *e1 = o.e1 + 3 * k, *e2 = o.e2 + 3 * k, *n = o.n + 3 * k;
        double rad = P->w_radius[k];
        for (int s = 0; s < S; s++) {
            if (o.active[k] == 0.0) {
                memcpy(dst + 3 * s, A, 3 * sizeof(double));
                continue;
            }
            double f = S > 1 ? (double)s / (S - 1) : 0.0;
            double th = o.th1[k] + o.phi[k] * f, h = o.h1[k] + (o.h2[k] - o.h1[k]) * f, c = cos(th), sn = sin(th);
            for (int j = 0; j < 3; j++) dst[3 * s + j] = C[j] + rad * (c * e1[j] + sn * e2[j]) + h * n[j];
        }
    }
    for (int m = 0; m < P->n_iter; m++) {  /* an iterated path: its points and arcs in its order */
        const double *path = o.ipath + P->im_path0[m];
        int cap = P->im_npts[m] + 2 * P->im_nwraps[m], slot = P->draw_index[P->im_first[m]];
        int end = slot + P->im_npts[m] + P->im_nwraps[m] * S;
        for (int j = 0; j < cap && path[j] >= 0; j++) {
            int a = (int)path[j], w = P->node_wrap[a];
            if (w >= 0 && j + 1 < cap && P->node_wrap[(int)path[j + 1]] == w) {
                const double *C = o.C + 3 * w, *e1 = o.e1 + 3 * w, *e2 = o.e2 + 3 * w, *n = o.n + 3 * w;
                for (int s = 0; s < S; s++, slot++) {
                    double f = S > 1 ? (double)s / (S - 1) : 0.0, th = o.th1[w] + o.phi[w] * f;
                    double h = o.h1[w] + (o.h2[w] - o.h1[w]) * f, c = cos(th), sn = sin(th);
                    for (int i = 0; i < 3; i++) out[3 * slot + i] = C[i] + P->w_radius[w] * (c * e1[i] + sn * e2[i]) + h * n[i];
                }
                j++;
                continue;
            }
            memcpy(out + 3 * slot, o.x + 3 * a, 3 * sizeof(double));
            slot++;
        }
        for (; slot < end; slot++) memcpy(out + 3 * slot, out + 3 * (slot - 1), 3 * sizeof(double));
    }
}

/* cp_fk then cp_evaluate in one call: the bones' R, p, v, w into kin (18 B: R 9 B, then p, v, w
 * 3 B each) and the path state into buf, from the skeleton's q, qd (n each). Returns 1 if every
 * entry of q and qd is finite, else 0 (the outputs are then meaningless). */
EXPORT int cp_state(const Plan *P, int n, const double *q, const double *qd, double *kin, double *buf) {
    int B = P->n_bones, finite = 1;
    for (int i = 0; i < n; i++) finite &= isfinite(q[i]) && isfinite(qd[i]);
    double *R = kin, *p = kin + 9 * B, *v = kin + 12 * B, *w = kin + 15 * B;
    cp_fk(P, q, qd, R, p, v, w);
    evaluate(P, q, qd, R, p, v, w, buf);
    return finite;
}

/* Whether node i is in the path now: a present point, or a tangent point of a wrap that wraps. */
static int present(const Plan *P, const Out *o, int i) {
    int k = P->node_wrap[i];
    return k >= 0 ? o->active[k] != 0.0 : (int)o->host[i] == i;
}

/* Each moving point's pull along its coordinate, dP/dq . f, f from its path neighbours on other
 * bones (as OpenSim's GeometryPath produces it), added to tau. */
static void moving_forces(const Plan *P, const double *tension, const double *buf, double *tau) {
    Out o = layout((const Plan *)P, (double *)buf);
    for (int m = 0; m < P->n_move; m++) {
        int i = P->mv_node[m], b = P->node_bone[i];
        double T = tension[P->mv_muscle[m]], f[3] = {0, 0, 0}, u[3];
        if (!(T > 0)) continue;
        int it = P->mv_iter[m], at = -1;  /* an iterated muscle: the neighbours in its path's order */
        const double *path = it >= 0 ? o.ipath + P->im_path0[it] : NULL;
        int cap = it >= 0 ? P->im_npts[it] + 2 * P->im_nwraps[it] : 0;
        for (int j = 0; j < cap && path[j] >= 0; j++)
            if ((int)path[j] == i) at = j;
        for (int side = -1; side <= 1; side += 2) {
            int j;
            const double *xj;
            if (it >= 0) {
                if (at + side < 0 || at + side >= cap || path[at + side] < 0) continue;
                j = (int)path[at + side];
                xj = o.xg + 3 * (P->im_path0[it] + j - P->im_first[it]);  /* OpenSim's ground reading */
            } else {
                j = i + side;
                while (j >= P->mv_first[m] && j <= P->mv_last[m] && !present(P, &o, j)) j += side;
                if (j < P->mv_first[m] || j > P->mv_last[m]) continue;
                xj = o.x + 3 * j;
            }
            if (P->node_bone[j] == b) continue;
            double d[3] = {xj[0] - o.x[3 * i], xj[1] - o.x[3 * i + 1], xj[2] - o.x[3 * i + 2]};
            unit3(d, u);
            for (int k = 0; k < 3; k++) f[k] += T * u[k];  /* towards either neighbour */
        }
        tau[P->mv_dof[m]] += dot3(o.dpdq + 3 * m, f) / P->mv_scale[m];
    }
}

/* Simbody's step: 0 below 0, 1 above 1, 10 t^3 - 15 t^4 + 6 t^5 between. */
static inline double smooth_step(double t) {
    t = t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
    return t * t * t * (10.0 + t * (6.0 * t - 15.0));
}

/* The coordinates' limit springs and dampers at joint positions q and velocities qd, added to tau
 * (OpenSim's CoordinateLimitForce; body/limits.py gives the formula). */
EXPORT void cp_limit_forces(const Plan *P, const double *q, const double *qd, double *tau) {
    for (int l = 0; l < P->n_lim; l++) {
        const double *c = P->lim_par + 7 * l;
        double scale = c[0], lower = c[1], upper = c[2], k_lower = c[3], k_upper = c[4], damping = c[5], tr = c[6];
        int d = P->lim_dof[l];
        double x = q[d] / scale;
        if (lower < x && x < upper) continue;  /* no stiffness, no damping */
        double xd = qd[d] / scale;
        double k_up = k_upper * smooth_step((x - upper) / tr);
        double k_low = k_lower * (1.0 - smooth_step((x - lower + tr) / tr));
        double f = -k_up * (x - upper) + k_low * (lower - x);
        f -= damping * (k_up / k_upper + k_low / k_lower) * xd;
        tau[d] += f / scale;
    }
}

/* cp_wrench then cp_joint_forces in one call: tau (n_dofs) from tensions; force/torque are scratch (B,3);
 * q, qd (NULL: none) add the limit forces at that state. */
EXPORT void cp_generalized(const Plan *P, const double *tension, const double *buf, const double *R, const double *p,
                           const double *q, const double *qd, double *force, double *torque, double *tau) {
    cp_wrench(P, tension, buf, force, torque);
    cp_joint_forces(P, R, p, force, torque, tau);
    moving_forces(P, tension, buf, tau);
    if (q != NULL) cp_limit_forces(P, q, qd, tau);
}
