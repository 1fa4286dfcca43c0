/* OpenSim 4.6's wrapping of one straight path segment over a wrap object, reproduced step by step
 * (WrapCylinder::wrapLine with its spiral path, WrapSphere::wrapLine), for body/src/paths.c.
 *
 * Everything is in the wrap object's own frame: the cylinder's axis is z, centred on z = 0; the
 * sphere is centred on the origin. The caller moves P1, P2 into that frame (OpenSim's
 * WrapObject::wrapPathSegment) and the tangent points back out.
 *
 * These are not geodesics: they are OpenSim's heuristics, kept bit for bit where it matters
 *  - cylinder: tangent points from the two end points' own planes normal to the axis, slid along
 *    the axis to a plane through P1, P2 and an "apex"; the arc is the helix between them;
 *  - sphere: a wrap only when the straight segment cuts the sphere, whatever the quadrant; a far
 *    side wrap has a negative arc, -radius (2 pi - angle).
 *
 * OpenSim keeps the previous wrap's result in the PathWrap, but neither object depends on it: the
 * copy (WrapResult's operator=) resets its `factor` to NaN, so the previous r1, r2 arrive as NaN.
 * The cylinder always overwrites them; the sphere uses them only when the segment's line runs
 * through its centre (|unit(P1 - P2) x unit(P2)| < 1e-5): it then returns OSIM_WRAPPED with NaN
 * tangent points (and, their normals zeroed, an arc of radius pi / 2), a wrap OpenSim's
 * GeometryPath never picks (its NaN length change is not below the minimum): the segment stays
 * straight. No call here depends on an earlier one.
 *
 * Outputs r1, r2, arc mean something only when the result is OSIM_WRAPPED or OSIM_MANDATORY_WRAP.
 * Lengths are in metres (the spiral's 2 mm segments, like OpenSim's). C99 and libm; all static.
 */
#ifndef OSIM_WRAP_H
#define OSIM_WRAP_H

#include <float.h>
#include <math.h>

/* OpenSim's WrapAction */
enum { OSIM_NO_WRAP = 0, OSIM_INSIDE_RADIUS = 1, OSIM_WRAPPED = 2, OSIM_MANDATORY_WRAP = 3 };

#define OW_PI_L 3.141592653589793238462643383279502884L        /* SimTK_PI is a long double */
#define OW_DEG_L 1.745329251994329576923690768488612713e-2L    /* SimTK_DEGREE_TO_RADIAN */
#define OW_MAX_ITERATIONS 100                                  /* the cylinder's tangency passes */
#define OW_LINE_EPSILON 0.00001                                /* WrapMath's segment-plane test */

static inline double ow_dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline double ow_norm(const double *a) { return sqrt(ow_dot(a, a)); }
static inline int ow_sign(double x) { return x >= 0.0 ? 1 : -1; }  /* OpenSim's DSIGN */
static inline void ow_set(double *c, const double *a) { c[0] = a[0]; c[1] = a[1]; c[2] = a[2]; }
static inline void ow_sub(const double *a, const double *b, double *c) {
    c[0] = a[0] - b[0]; c[1] = a[1] - b[1]; c[2] = a[2] - b[2];
}
static inline void ow_axpy(const double *a, double s, const double *v, double *c) {  /* c = a + s v */
    c[0] = a[0] + s * v[0]; c[1] = a[1] + s * v[1]; c[2] = a[2] + s * v[2];
}
static inline void ow_cross(const double *a, const double *b, double *c) {
    double c0 = a[1] * b[2] - a[2] * b[1], c1 = a[2] * b[0] - a[0] * b[2], c2 = a[0] * b[1] - a[1] * b[0];
    c[0] = c0; c[1] = c1; c[2] = c2;
}
static inline double ow_dist2(const double *a, const double *b) {
    double d[3];
    ow_sub(a, b, d);
    return ow_dot(d, d);
}
static inline void ow_nan(double *c) { c[0] = c[1] = c[2] = NAN; }

/* u = v / |v|, or zero below machine epsilon; returns |v| (WrapMath::NormalizeOrZero) */
static inline double ow_unit_or_zero(const double *v, double *u) {
    double mag = ow_norm(v);
    if (mag >= DBL_EPSILON) {
        double k = 1.0 / mag;
        u[0] = v[0] * k; u[1] = v[1] * k; u[2] = v[2] * k;
    } else {
        u[0] = u[1] = u[2] = 0.0;
    }
    return mag;
}

/* u = v / |v| with no guard, NaN for a zero v (SimTK's UnitVec3 from a Vec3) */
static inline void ow_unitvec(const double *v, double *u) {
    double mag = ow_norm(v);
    u[0] = v[0] / mag; u[1] = v[1] / mag; u[2] = v[2] / mag;
}

static inline double ow_det3(const double m[3][3]) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
         + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

/* Closest points of line p1p2 (at p1 + s (p2 - p1)) and line p3p4 (at p3 + t (p4 - p3)); 0 and
 * s = t = NaN when parallel (then OpenSim leaves the points unset: here they are NaN). */
static int ow_intersect_lines(const double *p1, const double *p2, const double *p3, const double *p4,
                              double *q1, double *s, double *q2, double *t) {
    double v1[3], v2[3], c[3], m[3][3];
    ow_sub(p2, p1, v1);
    ow_sub(p4, p3, v2);
    double mag1 = ow_unit_or_zero(v1, v1), mag2 = ow_unit_or_zero(v2, v2);
    ow_cross(v1, v2, c);
    double den = ow_dot(c, c);
    if (fabs(den) <= 0.0000000000002) {  /* SimmMacros' ROUNDOFF_ERROR */
        *s = *t = NAN;
        ow_nan(q1);
        ow_nan(q2);
        return 0;
    }
    ow_sub(p3, p1, m[0]);
    ow_set(m[1], v1);
    ow_set(m[2], c);
    *t = ow_det3((const double(*)[3])m) / den;
    ow_axpy(p3, *t, v2, q2);
    ow_set(m[1], v2);
    *s = ow_det3((const double(*)[3])m) / den;
    ow_axpy(p1, *s, v1, q1);
    *s /= mag1;
    *t /= mag2;
    return 1;
}

/* Where segment a->b meets the plane n.x + d = 0 (a little beyond its ends counts); 0 if not */
static int ow_segment_plane(const double *a, const double *b, const double *n, double d, double *x) {
    double v[3];
    ow_sub(b, a, v);
    double dp = ow_dot(v, n);
    if (fabs(dp) < OW_LINE_EPSILON) return 0;
    double t = (-d - n[0] * a[0] - n[1] * a[1] - n[2] * a[2]) / dp;
    if (t < -OW_LINE_EPSILON || t > 1.0 + OW_LINE_EPSILON) return 0;
    ow_axpy(a, t, v, x);
    return 1;
}

/* Closest point to p on the line through a along dir (any length; zero gives a); t along unit(dir) / |dir| */
static void ow_closest_on_line(const double *p, const double *a, const double *dir, double *x, double *t) {
    double v1[3], v2[3];
    ow_sub(p, a, v1);
    double mag = ow_unit_or_zero(v1, v1), mag2 = ow_unit_or_zero(dir, v2);
    double s = ow_dot(v1, v2) * mag;
    ow_axpy(a, s, v2, x);
    *t = s / mag2;
}

/* Squared distance of p from the line through a along dir */
static inline double ow_dist2_to_line(const double *p, const double *a, const double *dir) {
    double w[3], n[3], x[3];
    ow_sub(a, p, w);
    ow_unitvec(dir, n);
    double s = ow_dot(w, n);
    x[0] = w[0] - s * n[0]; x[1] = w[1] - s * n[1]; x[2] = w[2] - s * n[2];
    return ow_dot(x, x);
}

/* ------------------------------------------------------------------------------------------ */
/* Cylinder: axis z, radius, length centred on z = 0                                          */

static const double ow_z0[3] = {0.0, 0.0, -1.0}, ow_dn[3] = {0.0, 0.0, 1.0};

/* Tangent point candidates ra, rb of the lines from p in its plane normal to the axis; pax the
 * axis point nearest p; returns p's distance from the axis. */
static double ow_cyl_candidates(const double *p, const double *pax, double radius, double *ra, double *rb) {
    double v[3], pp[3], u[3];
    ow_sub(p, pax, v);
    double dist_p = ow_unit_or_zero(v, v);
    double h = radius * (radius / dist_p);  /* from the axis to the chord of tangency */
    ow_axpy(pax, h, v, pp);
    double w = sqrt(radius * radius - h * h);
    ow_cross(ow_dn, v, u);
    ow_axpy(pp, w, u, ra);
    ow_axpy(pp, -w, u, rb);
    return dist_p;
}

/* The constrained pick of (r1a, r2b) or (r1b, r2a) by which candidates lie on the quadrant's
 * side; *far: take the apex away from the segment. */
static void ow_cyl_pick_quadrant(const double *r1a, const double *r1b, const double *r2a, const double *r2b,
                                 const double *p11, const double *p22, int axis, int sign,
                                 double *r1, double *r2, int *far) {
    double u1a[3], u1b[3], u2a[3], u2b[3];
    ow_sub(r1a, p11, u1a);
    ow_sub(r1b, p11, u1b);
    ow_sub(r2a, p22, u2a);
    ow_sub(r2b, p22, u2b);
    double alpha = acos(ow_dot(u1a, u2b) / (ow_norm(u1a) * ow_norm(u2b)));
    double beta = acos(ow_dot(u1b, u2a) / (ow_norm(u1b) * ow_norm(u2a)));
    int on1a = ow_sign(r1a[axis]) == sign, on1b = ow_sign(r1b[axis]) == sign;
    int on2a = ow_sign(r2a[axis]) == sign, on2b = ow_sign(r2b[axis]) == sign;
    int take_a;  /* 1: (r1a, r2b), 0: (r1b, r2a) */
    if (on1a != on1b) take_a = on1a;
    else if (on2a) take_a = 0;
    else if (on1a || on2b) take_a = 1;
    else take_a = alpha > beta;  /* no candidate on the side: the far side either way */
    ow_set(r1, take_a ? r1a : r1b);
    ow_set(r2, take_a ? r2b : r2a);
    *far = take_a ? alpha > beta : !(alpha > beta);
}

/* The unconstrained pick: the pair whose radial directions are closest */
static void ow_cyl_pick_all(const double *r1a, const double *r1b, const double *r2a, const double *r2b,
                            const double *p11, const double *p22, double *r1, double *r2) {
    double u1a[3], u1b[3], u2a[3], u2b[3];
    ow_sub(r1a, p11, u1a); ow_unit_or_zero(u1a, u1a);
    ow_sub(r1b, p11, u1b); ow_unit_or_zero(u1b, u1b);
    ow_sub(r2a, p22, u2a); ow_unit_or_zero(u2a, u2a);
    ow_sub(r2b, p22, u2b); ow_unit_or_zero(u2b, u2b);
    double d1 = ow_dot(u1a, u2a), d2 = ow_dot(u1a, u2b), d3 = ow_dot(u1b, u2a), d4 = ow_dot(u1b, u2b);
    int first = d1 > d2 && d1 > d3 && d1 > d4 ? 1 : d2 > d3 && d2 > d4 ? 2 : d3 > d4 ? 3 : 4;
    ow_set(r1, first <= 2 ? r1a : r1b);
    ow_set(r2, first == 1 || first == 3 ? r2a : r2b);
}

/* The apex: the point of the cylinder's surface on the plane through P1, P2 and the axis point
 * below the segment (split in the ratio of the end points' axis distances), facing the segment
 * or (far) away from it. */
static void ow_cyl_apex(const double *p1, const double *p2, double radius, double d1, double d2, int far,
                        double *apex) {
    double mpt[3], ax[3], l1[3], l2[3], c[3], pn[3], v1[3], v2[3], a1[3], a2[3], t, d12[3];
    ow_sub(p2, p1, d12);
    ow_axpy(p1, d1 / (d1 + d2), d12, mpt);
    ow_closest_on_line(mpt, ow_z0, ow_dn, ax, &t);
    ow_sub(p1, ax, l1); ow_unit_or_zero(l1, l1);
    ow_sub(p2, ax, l2); ow_unit_or_zero(l2, l2);
    ow_cross(l1, l2, c);
    ow_unitvec(c, pn);
    ow_unit_or_zero(pn, pn);
    ow_cross(ow_dn, pn, v1); ow_unit_or_zero(v1, v1);
    ow_cross(pn, ow_dn, v2); ow_unit_or_zero(v2, v2);
    ow_axpy(ax, radius, v1, a1);
    ow_axpy(ax, radius, v2, a2);
    int first_nearer = ow_dist2(mpt, a1) < ow_dist2(mpt, a2);
    ow_set(apex, first_nearer != far ? a1 : a2);
}

/* Slide a tangent point r along the axis onto the plane n.x + d = 0 if the plane is within 10 m
 * and r's new height lies nearer `to` than `from` does (OpenSim measures that height on the line
 * through p11 along p22 taken as a vector: the axis unless p22 is the origin). */
static void ow_cyl_slide(double *r, const double *n, double d, const double *p11, const double *p22,
                         const double *from, const double *to) {
    double lo[3], hi[3], x[3], q[3], t;
    ow_axpy(r, -10.0, ow_dn, lo);
    ow_axpy(r, 10.0, ow_dn, hi);
    if (!ow_segment_plane(lo, hi, n, d, x)) return;
    ow_closest_on_line(x, p11, p22, q, &t);
    if (ow_dist2(q, to) < ow_dist2(from, to)) ow_set(r, x);
}

/* The point at t in [0, 1] of the helix from r1 turning by sense * theta and rising by rise */
static void ow_spiral_point(const double *r1, double sense, double theta, double rise, double t, double *w) {
    double a = sense * t * theta, c = cos(a), s = sin(a);
    w[0] = c * r1[0] - s * r1[1];
    w[1] = s * r1[0] + c * r1[1];
    w[2] = r1[2] + t * rise;
}

/* Move r towards tangency with the helix (its next point w) seen from p, if the line p->r and
 * r->w make angles with the axis more than 0.1 degree apart; 1 if it moved. */
static int ow_cyl_adjust(const double *p, double *r, const double *w) {
    double pr[3], rw[3], pa[3], wa[3], x1[3], x2[3], s, t;
    ow_sub(r, p, pr); ow_unit_or_zero(pr, pr);
    ow_sub(w, r, rw); ow_unit_or_zero(rw, rw);
    double alpha = acos(ow_dot(pr, ow_dn)), omega = acos(ow_dot(rw, ow_dn));
    if (!(fabs(alpha - omega) > 0.1L * OW_DEG_L)) return 0;
    ow_closest_on_line(p, r, ow_dn, pa, &t);
    ow_closest_on_line(w, r, ow_dn, wa, &t);
    ow_intersect_lines(p, w, pa, wa, x1, &s, x2, &t);
    for (int i = 0; i < 3; i++) r[i] += 1.5 * (x2[i] - r[i]);
    return 1;
}

/* The helix r1 -> r2 about the axis (long: the other way round) and its length; unless single,
 * OpenSim's passes moving r1, r2 towards tangency (they sample it every 2 mm). */
static double ow_cyl_spiral(const double *p1, const double *p2, int long_wrap, int single, double radius,
                            double *r1, double *r2) {
    double sense = long_wrap ? -1.0 : 1.0, arc;
    for (int iterations = 0;; iterations++) {
        double a1[3], a2[3], u[3], v[3], c[3], t;
        ow_closest_on_line(r1, ow_z0, ow_dn, a1, &t);
        ow_closest_on_line(r2, ow_z0, ow_dn, a2, &t);
        ow_sub(a2, a1, c);
        double rise = ow_dot(c, ow_dn);
        ow_sub(r1, a1, u);
        ow_sub(r2, a2, v);
        ow_cross(u, v, c);
        double theta = atan2(ow_dot(c, ow_dn), ow_dot(u, v));
        if (long_wrap) theta = (double)(2.0L * OW_PI_L - theta);
        double x = radius * theta;
        arc = sqrt(x * x + rise * rise);
        int segments = (int)(arc / 0.002);
        if (single || segments < 2 || iterations >= OW_MAX_ITERATIONS) break;
        double w[3], dt = 1.0 / segments;
        ow_spiral_point(r1, sense, theta, rise, dt, w);
        int moved1 = ow_cyl_adjust(p1, r1, w);
        ow_spiral_point(r1, sense, theta, rise, 1.0 - dt, w);  /* from the moved r1, as OpenSim */
        int moved2 = ow_cyl_adjust(p2, r2, w);
        if (!moved1 && !moved2) break;
    }
    return arc;
}

/* OpenSim's WrapCylinder::wrapLine for the segment p1 -> p2 (wrap frame). axis 0/1/2 and sign
 * -1/+1 name the quadrant, sign 0 "all". single: the path has one PathWrap (WrapResult::singleWrap,
 * with visualization off), so the tangent points are not adjusted to the helix; otherwise up to
 * OW_MAX_ITERATIONS adjustments as OpenSim's _make_spiral_path. Returns an OSIM_* code; on a wrap,
 * r1, r2 the tangent points and *arc the helix's length. */
static inline int osim_wrap_cylinder(const double p1[3], const double p2[3], double radius, double length,
                                     int axis, int sign, int single, double r1[3], double r2[3], double *arc) {
    double r_sq = radius * radius, half = length / 2.0;
    double lo[3] = {0.0, 0.0, -0.5 * length}, hi[3] = {0.0, 0.0, 0.5 * length};
    double n12[3], n00[3], t12, t00, p11[3], p22[3], t;
    double r1a[3], r1b[3], r2a[3], r2b[3], apex[3];
    int code = OSIM_WRAPPED, far = 0, long_wrap = 0;
    ow_nan(r1);
    ow_nan(r2);
    *arc = 0.0;
    if (ow_dist2_to_line(p1, ow_z0, ow_dn) < r_sq || ow_dist2_to_line(p2, ow_z0, ow_dn) < r_sq)
        return OSIM_INSIDE_RADIUS;
    ow_intersect_lines(p1, p2, lo, hi, n12, &t12, n00, &t00);
    int cuts = ow_dist2(n12, n00) < r_sq && t12 > 0.0 && t12 < 1.0;  /* the segment enters the cylinder */
    if (sign == 0) {
        if (!cuts) return OSIM_NO_WRAP;
        code = OSIM_MANDATORY_WRAP;
    }
    ow_closest_on_line(p1, ow_z0, ow_dn, p11, &t);
    ow_closest_on_line(p2, ow_z0, ow_dn, p22, &t);
    double d1 = ow_cyl_candidates(p1, p11, radius, r1a, r1b);
    double d2 = ow_cyl_candidates(p2, p22, radius, r2a, r2b);
    if (sign != 0) {
        int s1 = ow_sign(p1[axis]), s2 = ow_sign(p2[axis]);
        if (s1 == sign || s2 == sign) {  /* an end on the quadrant's side (else: always wrapped) */
            if (cuts) code = OSIM_MANDATORY_WRAP;
            else if (s1 != s2 && ow_sign(n12[axis]) != sign) code = OSIM_WRAPPED;
            else return OSIM_NO_WRAP;
        }
        ow_cyl_pick_quadrant(r1a, r1b, r2a, r2b, p11, p22, axis, sign, r1, r2, &far);
        double m[3], r[3];  /* a long wrap: the tangent lines' sum points against the radii's */
        for (int i = 0; i < 3; i++) {
            m[i] = (r1[i] - p1[i]) + (r2[i] - p2[i]);
            r[i] = (r1[i] - p11[i]) + (r2[i] - p22[i]);
        }
        long_wrap = ow_dot(r, m) < 0.0;
    } else {
        ow_cyl_pick_all(r1a, r1b, r2a, r2b, p11, p22, r1, r2);
    }
    ow_cyl_apex(p1, p2, radius, d1, d2, far, apex);
    double u[3], v[3], c[3], n[3];  /* the plane through P1, P2 and the apex */
    ow_sub(p1, apex, u); ow_unit_or_zero(u, u);
    ow_sub(p2, apex, v); ow_unit_or_zero(v, v);
    ow_cross(u, v, c);
    ow_unitvec(c, n);
    double d = -p1[0] * n[0] - p1[1] * n[1] - p1[2] * n[2];
    ow_cyl_slide(r1, n, d, p11, p22, p11, p22);
    ow_cyl_slide(r2, n, d, p11, p22, p22, p11);
    if ((r1[2] < -half || r1[2] > half) && (r2[2] < -half || r2[2] > half))
        return OSIM_NO_WRAP;  /* both tangent points beyond the cylinder's ends */
    *arc = ow_cyl_spiral(p1, p2, long_wrap, single, radius, r1, r2);
    return code;
}

/* ------------------------------------------------------------------------------------------ */
/* Sphere: centred on the origin                                                              */

/* Tangent point candidates of the lines from p in the plane of normal n through the centre */
static void ow_sph_candidates(const double *p, const double *n, double radius, double *ra, double *rb) {
    double y[3] = {-p[0], -p[1], -p[2]}, z[3];
    ow_unit_or_zero(y, y);
    ow_cross(n, y, z);
    double dist_p = ow_norm(p), a = asin(radius / dist_p), ca = cos(a), sa = sin(a), sb = sin(-a);
    for (int i = 0; i < 3; i++) {
        double ka = y[i] * ca + z[i] * -sa, kb = y[i] * ca + z[i] * -sb;  /* columns of R(n, y, z) Rx(-+a) */
        ra[i] = p[i] + ka * dist_p * ca;
        rb[i] = p[i] + kb * dist_p * ca;
    }
}

/* OpenSim's WrapSphere::wrapLine for the segment p1 -> p2 (wrap frame); axis, sign as for the
 * cylinder. Returns an OSIM_* code; on a wrap r1, r2 and *arc, negative for a far side wrap. */
static inline int osim_wrap_sphere(const double p1[3], const double p2[3], double radius, int axis, int sign,
                                   double r1[3], double r2[3], double *arc) {
    double ri[3], u12[3], np2[3], h[3], n[3], r1a[3], r1b[3], r2a[3], r2b[3], u1a[3], u1b[3], u2a[3], u2b[3];
    const double *o1, *o2;  /* the candidates not taken */
    int code = OSIM_WRAPPED, far = 0;
    ow_nan(r1);  /* the previous wrap's points times its NaN factor */
    ow_nan(r2);
    *arc = 0.0;
    if (ow_norm(p1) < radius || ow_norm(p2) < radius) return OSIM_INSIDE_RADIUS;
    ow_sub(p1, p2, ri);
    double a = ow_dot(ri, ri), b = -2.0 * -ow_dot(p2, ri), c = ow_dot(p2, p2) - radius * radius;
    double disc = b * b - 4.0 * a * c;
    if (disc < 0.0) return OSIM_NO_WRAP;
    double l1 = (-b + sqrt(disc)) / (2.0 * a), l2 = (-b - sqrt(disc)) / (2.0 * a);
    if (!(0.0 < l1 && l1 < 1.0) || !(0.0 < l2 && l2 < 1.0)) return OSIM_NO_WRAP;
    if (l1 < l2) return OSIM_NO_WRAP;
    ow_unit_or_zero(ri, u12);
    ow_unit_or_zero(p2, np2);
    ow_cross(u12, np2, h);
    if (ow_norm(h) < 0.00001) goto arc_length;  /* through the centre: the previous points, NaN */
    ow_unit_or_zero(h, n);
    ow_sph_candidates(p1, n, radius, r1a, r1b);
    ow_sph_candidates(p2, n, radius, r2a, r2b);
    ow_unit_or_zero(r1a, u1a);
    ow_unit_or_zero(r1b, u1b);
    ow_unit_or_zero(r2a, u2a);
    ow_unit_or_zero(r2b, u2b);
    double j1 = ow_dot(u1a, u2a), j2 = ow_dot(u1a, u2b), j3 = ow_dot(u1b, u2a), j4 = ow_dot(u1b, u2b);
    int first = j1 > j2 && j1 > j3 && j1 > j4 ? 1 : j2 > j3 && j2 > j4 ? 2 : j3 > j4 ? 3 : 4;
    ow_set(r1, first <= 2 ? r1a : r1b);
    o1 = first <= 2 ? r1b : r1a;
    ow_set(r2, first == 1 || first == 3 ? r2a : r2b);
    o2 = first == 1 || first == 3 ? r2b : r2a;
    if (sign != 0) {
        int s1 = ow_sign(p1[axis]), s2 = ow_sign(p2[axis]);
        if (s1 == sign || s2 == sign) {
            double mm[3], tt, zero[3] = {0.0, 0.0, 0.0};
            ow_closest_on_line(zero, p1, u12, mm, &tt);
            tt = -tt;  /* metres from P1 towards P2 (OpenSim compares it with 0 and 1) */
            if (ow_dot(mm, mm) < radius * radius && tt > 0.0 && tt < 1.0) code = OSIM_MANDATORY_WRAP;
            else if (s1 != s2 && ow_sign(mm[axis]) != sign) code = OSIM_WRAPPED;
            else return OSIM_NO_WRAP;
        }
        if (s1 != sign || s2 != sign) {
            double m[3], r[3];
            for (int i = 0; i < 3; i++) m[i] = (0.0 - p1[i]) + (0.0 - p2[i]);
            ow_unit_or_zero(m, m);
            int t1 = ow_dot(u1a, m) > ow_dot(u1b, m), t2 = ow_dot(u2a, m) > ow_dot(u2b, m);
            ow_set(r1, t1 ? r1a : r1b);
            o1 = t1 ? r1b : r1a;
            ow_set(r2, t2 ? r2a : r2b);
            o2 = t2 ? r2b : r2a;
            for (int i = 0; i < 3; i++) m[i] = (r1[i] - p1[i]) + (r2[i] - p2[i]);
            ow_unit_or_zero(m, m);
            if (m[axis] * (double)sign < 0.0) {  /* the tangent lines head away from the side: flip */
                ow_set(r1, o1);
                ow_set(r2, o2);
            }
            for (int i = 0; i < 3; i++) {
                m[i] = (r1[i] - p1[i]) + (r2[i] - p2[i]);
                r[i] = r1[i] + r2[i];
            }
            far = ow_dot(r, m) < 0.0;
        }
    }
arc_length:;
    double n1[3], n2[3];
    ow_unit_or_zero(r1, n1);
    ow_unit_or_zero(r2, n2);
    double angle = acos(ow_dot(n1, n2));
    if (far) angle = -(double)(2.0L * OW_PI_L - angle);
    *arc = radius * angle;
    return code;
}

#endif
