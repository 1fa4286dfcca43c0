/* OpenSim 4.6's wrapping of one straight path segment over a wrap object, reproduced step by step
 * (WrapCylinder::wrapLine with its spiral path, WrapSphere::wrapLine, WrapEllipsoid::wrapLine),
 * for body/src/paths.c.
 *
 * Everything is in the wrap object's own frame: the cylinder's axis is z, centred on z = 0; the
 * sphere and the ellipsoid are centred on the origin. The caller moves P1, P2 into that frame
 * (OpenSim's WrapObject::wrapPathSegment) and the tangent points back out.
 *
 * These are not geodesics: they are OpenSim's heuristics, kept bit for bit where it matters
 *  - cylinder: tangent points from the two end points' own planes normal to the axis, slid along
 *    the axis to a plane through P1, P2 and an "apex"; the arc is the helix between them; with a
 *    quadrant and both ends off its side it wraps round that side even if the segment misses the
 *    cylinder (unless both tangent points lie beyond its ends). With more than one PathWrap on
 *    the path OpenSim then moves the tangent points towards tangency with the helix, 100 passes
 *    at most: this often stops at the cap and can run far off (metres);
 *  - sphere: a wrap only when the straight segment cuts the sphere, whatever the quadrant; a far
 *    side wrap has a negative arc, -radius (2 pi - angle);
 *  - ellipsoid: a wrap only when the segment cuts it; the plane through P1, P2 and a point c1 on
 *    the surface (by the PathWrap's method) cuts the ellipsoid along the path, sampled every 1 mm
 *    by rays from the plane's point on one coordinate axis; when that point lies outside the
 *    ellipsoid some rays miss and the arc is NaN (OpenSim's path length too).
 *
 * OpenSim keeps the previous wrap's result in the PathWrap, but no object depends on it: the copy
 * (WrapResult's operator=) resets its `factor` to NaN, so the previous r1, r2 arrive as NaN. The
 * cylinder and the ellipsoid always overwrite them; the sphere uses them only when the segment's
 * line runs through its centre (|unit(P1 - P2) x unit(P2)| < 1e-5): it then returns OSIM_WRAPPED
 * with NaN tangent points (and, their normals zeroed, an arc of radius pi / 2), a wrap OpenSim's
 * GeometryPath never picks (its NaN length change is not below the minimum): the segment stays
 * straight. The ellipsoid's previous c1 would stand only where a closest-point Newton search
 * fails (an in/out argument here).
 *
 * Outputs r1, r2, arc mean something only when the result is OSIM_WRAPPED or OSIM_MANDATORY_WRAP.
 * Lengths are in metres (the spiral's 2 mm and the ellipsoid's 1 mm pieces, like OpenSim's).
 * C99 and libm; all static.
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
#define OW_ROUNDOFF 0.0000000000002                            /* SimmMacros' ROUNDOFF_ERROR */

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
    if (fabs(den) <= OW_ROUNDOFF) {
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

/* ------------------------------------------------------------------------------------------ */
/* Ellipsoid: semi-axes dims along x, y, z, centred on the origin. OpenSim works in coordinates
 * scaled by 3 / (sum of dims) ("normalized" below), as here.                                  */

#define OW_ELL_TINY 0.00000001   /* the tangent point fit's squared residual */
#define OW_MU_BLEND_MIN 0.7073   /* hybrid: all fan below this axis alignment */
#define OW_MU_BLEND_MAX 0.9      /* hybrid: all "Frans" (axis plane) above it */
#define OW_FAN_SAMPLES 300
#define OW_SV_BOUNDARY_BLEND 0.3

/* Closest point (x, y) to (u, v) on the ellipse (x/a)^2 + (y/b)^2 = 1 (Eberly, Graphics Gems IV:
 * Newton on the Lagrange parameter, up to 64 steps; points on an axis apart) */
static void ow_ellipse_closest(double a, double b, double u, double v, double *x, double *y) {
    double a2 = a * a, b2 = b * b, a2u2 = a2 * (u * u), b2v2 = b2 * (v * v);
    int on_y = fabs(0.0 - u) <= OW_ROUNDOFF, on_x = fabs(0.0 - v) <= OW_ROUNDOFF;
    if (on_y && on_x) {
        if (a < b) { *x = u < 0.0 ? -a : a; *y = v; }
        else { *x = u; *y = v < 0.0 ? -b : b; }
        return;
    }
    if (on_y) {
        if (a >= b || fabs(v) >= b - a2 / b) { *x = u; *y = v >= 0 ? b : -b; }
        else { *y = b2 * v / (b2 - a2); double yb = *y / b; *x = a * sqrt(fabs(1 - yb * yb)); }
        return;
    }
    if (on_x) {
        if (b >= a || fabs(u) >= a - b2 / a) { *x = u >= 0 ? a : -a; *y = v; }
        else { *x = a2 * u / (a2 - b2); double xa = *x / a; *y = b * sqrt(fabs(1 - xa * xa)); }
        return;
    }
    double t = (u / a) * (u / a) + (v / b) * (v / b) < 1.0 ? 0.0 : (b > a ? b : a) * sqrt(u * u + v * v);
    double P = 0.0, Q = 0.0;
    for (int i = 0; i < 64; i++) {
        P = t + a2; Q = t + b2;
        double P2 = P * P, Q2 = Q * Q, f = P2 * Q2 - a2u2 * Q2 - b2v2 * P2;
        if (fabs(f) < 1e-09) break;
        t -= f / (2.0 * (P * Q * (P + Q) - a2u2 * Q - b2v2 * P));
    }
    *x = a2 * u / P;
    *y = b2 * v / Q;
}

/* Closest point x to p on the ellipsoid of semi-axes a (normalized; dims the true ones, which
 * pick the narrowest section for a point on several coordinate planes). axis 0/1/2: solve in
 * that coordinate plane, -1: decide. Returns 0, x untouched, if Newton fails in 64 steps. */
static int ow_ell_closest(const double *dims, const double *a, const double *p, double *x, int axis) {
    if (axis < 0) {
        double least = INFINITY;
        for (int i = 0; i < 3; i++) {
            if (!(fabs(0.0 - p[i]) <= OW_ROUNDOFF)) continue;
            double sum = 0.0;
            for (int j = 0; j < 3; j++)
                if (j != i) sum += dims[j];
            if (least > sum) { axis = i; least = sum; }
        }
    }
    if (axis == 0) { x[0] = p[0]; ow_ellipse_closest(a[1], a[2], p[1], p[2], &x[1], &x[2]); return 1; }
    if (axis == 1) { x[1] = p[1]; ow_ellipse_closest(a[2], a[0], p[2], p[0], &x[2], &x[0]); return 1; }
    if (axis == 2) { x[2] = p[2]; ow_ellipse_closest(a[0], a[1], p[0], p[1], &x[0], &x[1]); return 1; }
    double a2 = a[0] * a[0], b2 = a[1] * a[1], c2 = a[2] * a[2];
    double a2u2 = a2 * (p[0] * p[0]), b2v2 = b2 * (p[1] * p[1]), c2w2 = c2 * (p[2] * p[2]), t;
    if ((p[0] / a[0]) * (p[0] / a[0]) + (p[1] / a[1]) * (p[1] / a[1]) + (p[2] / a[2]) * (p[2] / a[2]) < 1.0) {
        t = 0.0;
    } else {
        double big = a[0];
        if (a[1] > big) big = a[1];
        if (a[2] > big) big = a[2];
        t = big * sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    }
    for (int i = 0; i < 64; i++) {
        double P = t + a2, Q = t + b2, R = t + c2, P2 = P * P, Q2 = Q * Q, R2 = R * R;
        double f = P2 * Q2 * R2 - a2u2 * Q2 * R2 - b2v2 * P2 * R2 - c2w2 * P2 * Q2;
        if (fabs(f) < 1e-09) {
            x[0] = a2 * p[0] / P; x[1] = b2 * p[1] / Q; x[2] = c2 * p[2] / R;
            return 1;
        }
        double PQ = P * Q, PR = P * R, QR = Q * R, PQR = P * Q * R;
        t -= f / (2.0 * (PQR * (QR + PR + PQ) - a2u2 * QR * (Q + R) - b2v2 * PR * (P + R) - c2w2 * PQ * (P + Q)));
    }
    return 0;
}

/* B = A^-1 (Gauss-Jordan, partial pivoting; SimTK asks LAPACK) */
static void ow_inv4(const double A[4][4], double B[4][4]) {
    double M[4][8];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) { M[i][j] = A[i][j]; M[i][4 + j] = i == j; }
    for (int c = 0; c < 4; c++) {
        int piv = c;
        for (int i = c + 1; i < 4; i++)
            if (fabs(M[i][c]) > fabs(M[piv][c])) piv = i;
        for (int j = 0; j < 8; j++) { double t = M[c][j]; M[c][j] = M[piv][j]; M[piv][j] = t; }
        double d = M[c][c];
        for (int j = 0; j < 8; j++) M[c][j] /= d;
        for (int i = 0; i < 4; i++) {
            if (i == c) continue;
            double f = M[i][c];
            for (int j = 0; j < 8; j++) M[i][j] -= f * M[c][j];
        }
    }
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) B[i][j] = M[i][4 + j];
}

/* Residuals of the tangent point r (with plane offset d1) seen from p: in the plane vs.x + vs4 = 0,
 * on the ellipsoid, on its own tangent plane, and p on that plane; returns their sum of squares */
static double ow_ell_residual(const double *r, double d1, const double *p, const double *a, const double *vs,
                              double vs4, double *e) {
    double nr[3];
    for (int i = 0; i < 3; i++) nr[i] = 2.0 * r[i] / (a[i] * a[i]);
    e[0] = ow_dot(vs, r) + vs4;
    e[1] = -1.0;
    for (int i = 0; i < 3; i++) e[1] += (r[i] / a[i]) * (r[i] / a[i]);
    e[2] = ow_dot(nr, r) + d1;
    e[3] = ow_dot(nr, p) + d1;
    return e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3];
}

/* Move r (normalized) to the tangent point from p in the plane vs.x + vs4 = 0: OpenSim's damped
 * Gauss-Newton (up to 50 steps, each with up to 1000 damping and 1000 doubling tries), from r;
 * pe: p's (x/a)^2 + ... - 1 (on the surface, r = p). */
static void ow_ell_tangent(double pe, double *r, const double *p, const double *a, const double *vs, double vs4) {
    if (fabs(pe) < 0.0001) {
        ow_set(r, p);
        return;
    }
    double e[4], J[4][4], JJ[4][4], Ji[4][4], v[4], vt[4] = {0, 0, 0, 0}, diag[4], nr[3], alpha = 0.01;
    for (int i = 0; i < 3; i++) nr[i] = 2.0 * r[i] / (a[i] * a[i]);
    double d1 = -ow_dot(nr, r), ssq = ow_ell_residual(r, d1, p, a, vs, vs4, e), ssqo = ssq;
    for (int nit = 0; ssq > OW_ELL_TINY && nit < 50; nit++) {
        for (int i = 0; i < 3; i++) {
            double a2 = a[i] * a[i];
            J[i][0] = vs[i];
            J[i][1] = 2.0 * r[i] / a2;
            J[i][2] = 2.0 * (2.0 * r[i]) / a2;
            J[i][3] = 2.0 * p[i] / a2;
        }
        J[3][0] = 0.0; J[3][1] = 0.0; J[3][2] = 1.0; J[3][3] = 1.0;
        double pr[3], pm[3];
        ow_sub(p, r, pr); ow_unit_or_zero(pr, pr);
        ow_unit_or_zero(p, pm);
        double pcos = ow_dot(pr, pm), dd = pcos > 0.1 ? 1.0 - pow(pcos, 100) : 1.0;
        for (int i = 0; i < 4; i++) {
            v[i] = 0.0;
            for (int j = 0; j < 4; j++) v[i] -= J[i][j] * e[j];
        }
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                JJ[i][j] = 0.0;
                for (int k = 0; k < 4; k++) JJ[i][j] += J[i][k] * J[j][k];
            }
        for (int i = 0; i < 4; i++) diag[i] = JJ[i][i];
        for (int nit2 = 0; ssq >= ssqo && nit2 < 1000; nit2++) {  /* damp until it improves (steps add up) */
            for (int i = 0; i < 4; i++) JJ[i][i] = diag[i] * (1.0 + alpha);
            ow_inv4((const double(*)[4])JJ, Ji);
            for (int i = 0; i < 4; i++) {
                vt[i] = 0.0;
                for (int j = 0; j < 4; j++) vt[i] += dd * Ji[i][j] * v[j] / 16.0;
            }
            for (int i = 0; i < 3; i++) r[i] += vt[i];
            d1 += vt[3];
            ssqo = ssq;
            ssq = ow_ell_residual(r, d1, p, a, vs, vs4, e);
            alpha *= 4.0;
        }
        alpha /= 8.0;
        double fakt = 0.5;
        for (int nit2 = 0; ssq <= ssqo && nit2 < 1000; nit2++) {  /* then double the step while it helps */
            fakt *= 2.0;
            for (int i = 0; i < 3; i++) r[i] += vt[i] * fakt;
            d1 += vt[3] * fakt;
            ssqo = ssq;
            ssq = ow_ell_residual(r, d1, p, a, vs, vs4, e);
        }
        for (int i = 0; i < 3; i++) r[i] -= vt[i] * fakt;
        d1 -= vt[3] * fakt;
        ssq = ow_ell_residual(r, d1, p, a, vs, vs4, e);
        ssqo = ssq;
    }
}

/* Length (normalized) of OpenSim's path over the ellipsoid from r1 to r2: the section by the
 * plane vs.x + vs4 = 0 sampled every 1 mm (at most 499 pieces) by rays from the plane's point on
 * its main axis, the short way or (far) the long way round; the chord below 1 mm. w1, wn: the
 * first and last interior points when there are any; returns the number of points. */
static int ow_ell_arc(const double *r1, const double *r2, const double *a, const double *vs, double vs4, int far,
                      double factor, double *len, double *w1, double *wn) {
    double dr[3];
    ow_sub(r1, r2, dr);
    double chord = ow_norm(dr) / factor;
    if (chord < 0.001) {
        *len = chord * factor;
        return 2;
    }
    int n = (int)(chord / 0.001);
    if (n <= 0) {  /* NaN points */
        *len = chord;
        return 0;
    }
    if (n > 499) n = 499;
    int imax = 0;
    for (int i = 1; i < 3; i++)
        if (fabs(vs[i]) > fabs(vs[imax])) imax = i;
    double a0[3] = {0.0, 0.0, 0.0}, ar1[3], ar2[3], z[3], y[3];
    a0[imax] = (-0.0 - vs4) / vs[imax];
    ow_sub(r1, a0, ar1); ow_unit_or_zero(ar1, ar1);
    ow_sub(r2, a0, ar2); ow_unit_or_zero(ar2, ar2);
    double phi0 = acos(ow_dot(ar1, ar2));
    double dphi = far ? (double)(-(2.0L * OW_PI_L - phi0) / (double)n) : phi0 / (double)n;
    ow_cross(ar1, ar2, z); ow_unit_or_zero(z, z);
    ow_cross(z, ar1, y);
    double prev[3], f2[3];
    ow_set(prev, r1);
    for (int j = 0; j < 3; j++) f2[j] = a0[j] / a[j];
    *len = 0.0;
    for (int i = 0; i < n - 1; i++) {
        double phi = (i + 1) * dphi, c = cos(phi), s = sin(phi), ray[3], f1[3], q[3], d[3];
        for (int j = 0; j < 3; j++) {
            ray[j] = ar1[j] * c + y[j] * s;
            f1[j] = ray[j] / a[j];
        }
        double aa = ow_dot(f1, f1), bb = 2.0 * ow_dot(f1, f2), cc = ow_dot(f2, f2) - 1.0;
        double mu = (-bb + sqrt(bb * bb - 4.0 * aa * cc)) / (2.0 * aa);
        ow_axpy(a0, mu, ray, q);
        if (i == 0) ow_set(w1, q);
        if (i == n - 2) ow_set(wn, q);
        ow_sub(q, prev, d);
        *len += ow_norm(d);
        ow_set(prev, q);
    }
    ow_sub(r2, prev, dr);
    *len += ow_norm(dr);
    return n + 1;
}

/* The point c1 (normalized) that, with P1 and P2, sets OpenSim's wrapping plane, by the PathWrap's
 * method (0 hybrid, 1 midpoint, 2 axial) from the segment's entry and exit points q1, q2; t_best:
 * where the segment crosses the plane of the axis it is most aligned with; returns the fan's
 * weight (-inf without a fan). c1 holds the previous wrap's c1 on entry: OpenSim keeps it where a
 * closest-point search fails. */
static double ow_ell_plane(const double *dims, const double *a, const double *p1p2, const double *q1,
                           const double *q2, int method, double *c1, double *t_best) {
    double d[3], mu[3], t[3], sv[3][3], cp[3][3], w = -INFINITY;
    ow_sub(q2, q1, d);
    ow_unit_or_zero(p1p2, mu);
    for (int i = 0; i < 3; i++) {  /* "Frans": the crossing of each coordinate plane */
        mu[i] = fabs(mu[i]);
        t[i] = (0.0 - q1[i]) / d[i];
        for (int j = 0; j < 3; j++) sv[i][j] = q1[j] + t[i] * d[j];
        ow_ell_closest(dims, a, sv[i], cp[i], i);
    }
    int best = 0;
    for (int i = 1; i < 3; i++)
        if (mu[i] > mu[best]) best = i;
    *t_best = t[best];
    double m = mu[best];
    if (method == 1) {  /* midpoint */
        double mid[3];
        for (int i = 0; i < 3; i++) mid[i] = q1[i] + 0.5 * (q2[i] - q1[i]);
        ow_ell_closest(dims, a, mid, c1, -1);
        return w;
    }
    if (method == 0 && m > OW_MU_BLEND_MIN) {  /* fade the crossing out near the segment's ends */
        double tb = t[best], s = 1.0;
        if (tb < 0.0 || tb > 1.0) s = 0.0;
        else if (tb < OW_SV_BOUNDARY_BLEND) s = tb / OW_SV_BOUNDARY_BLEND;
        else if (tb > 1.0 - OW_SV_BOUNDARY_BLEND) s = (1.0 - tb) / OW_SV_BOUNDARY_BLEND;
        if (s < 1.0) m = OW_MU_BLEND_MIN + s * (m - OW_MU_BLEND_MIN);
    }
    if (method == 2 || m > OW_MU_BLEND_MIN) ow_set(c1, cp[best]);
    if (method == 0 && m < OW_MU_BLEND_MAX) {  /* the fan: mean direction to the surface along the chord */
        double sum[3] = {0.0, 0.0, 0.0}, v[3];
        for (int i = 0; i < 3; i++) sv[2][i] = q1[i] + 0.5 * d[i];
        for (int i = 1; i < OW_FAN_SAMPLES - 1; i++) {
            double tt = (double)i / OW_FAN_SAMPLES;
            for (int j = 0; j < 3; j++) sv[0][j] = q1[j] + tt * d[j];
            ow_ell_closest(dims, a, sv[0], cp[0], -1);
            ow_sub(cp[0], sv[0], v);
            ow_unit_or_zero(v, v);
            for (int j = 0; j < 3; j++) sum[j] += v[j];
        }
        ow_unit_or_zero(sum, sum);
        for (int i = 0; i < 3; i++) cp[0][i] = sv[2][i] + sum[i];
        if (m <= OW_MU_BLEND_MIN) {
            ow_ell_closest(dims, a, cp[0], c1, -1);
            w = 1.0;
        } else {
            double tt = (m - OW_MU_BLEND_MIN) / (OW_MU_BLEND_MAX - OW_MU_BLEND_MIN), rest = 1.0 - tt;
            ow_ell_closest(dims, a, cp[0], cp[1], -1);
            for (int i = 0; i < 3; i++) cp[2][i] = tt * c1[i] + rest * cp[1][i];
            ow_ell_closest(dims, a, cp[2], c1, -1);
            w = rest;
        }
    }
    return w;
}

/* OpenSim's WrapEllipsoid::wrapLine for the segment p1 -> p2 (wrap frame); dims the semi-axes;
 * axis, sign as for the cylinder; method the PathWrap's (0 hybrid, 1 midpoint, 2 axial).
 * c1: in, the previous wrap's c1 (NaN will do: OpenSim uses it only if a closest-point Newton
 * search fails); out, this wrap's (normalized). Returns OSIM_MANDATORY_WRAP on any wrap (the
 * segment must cut the ellipsoid), with r1, r2 and *arc. */
static inline int osim_wrap_ellipsoid(const double p1w[3], const double p2w[3], const double dims[3], int axis,
                                      int sign, int method, double c1[3], double r1[3], double r2[3], double *arc) {
    double factor = 3.0 / (dims[0] + dims[1] + dims[2]), p1[3], p2[3], a[3], p1p2[3], u1[3], u2[3];
    ow_nan(r1);
    ow_nan(r2);
    *arc = 0.0;
    for (int i = 0; i < 3; i++) {
        p1[i] = p1w[i] * factor;
        p2[i] = p2w[i] * factor;
        a[i] = dims[i] * factor;
    }
    double p1e = -1.0, p2e = -1.0;
    for (int i = 0; i < 3; i++) {
        p1e += (p1[i] / a[i]) * (p1[i] / a[i]);
        p2e += (p2[i] / a[i]) * (p2[i] / a[i]);
    }
    if (p1e < -0.0001 || p2e < -0.0001) return OSIM_INSIDE_RADIUS;
    ow_sub(p1, p2, p1p2);
    ow_unit_or_zero(p1, u1);
    ow_unit_or_zero(p2, u2);
    if (fabs(ow_dot(u1, u2) - 1.0) < 0.0001) return OSIM_NO_WRAP;  /* both ends in one direction */
    double f1[3], f2[3];
    for (int i = 0; i < 3; i++) {
        f1[i] = p1p2[i] / a[i];
        f2[i] = p2[i] / a[i];
    }
    double aa = ow_dot(f1, f1), bb = 2.0 * ow_dot(f1, f2), cc = ow_dot(f2, f2) - 1.0, disc = bb * bb - 4.0 * aa * cc;
    if (disc < 0.0) return OSIM_NO_WRAP;
    double l1 = (-bb + sqrt(disc)) / (2.0 * aa), l2 = (-bb - sqrt(disc)) / (2.0 * aa);
    if (!(0.0 < l1 && l1 < 1.0) || !(0.0 < l2 && l2 < 1.0)) return OSIM_NO_WRAP;
    double q1[3], q2[3], t_best;  /* where the segment enters and leaves */
    ow_axpy(p2, l1, p1p2, q1);
    ow_axpy(p2, l2, p1p2, q2);
    double fan = ow_ell_plane(dims, a, p1p2, q1, q2, method, c1, &t_best);
    ow_set(r1, q1);
    ow_set(r2, q2);
    if (method != 2 || (t_best > 0.0 && t_best < 1.0)) {  /* start the tangent points from c1 */
        ow_set(r1, c1);
        ow_set(r2, c1);
    }
    if (sign != 0 && ow_sign(c1[axis] - 0.0) != sign) {  /* c1 to the quadrant's side */
        double was = c1[axis];
        c1[axis] = -c1[axis];
        ow_set(r1, c1);
        ow_set(r2, c1);
        /* (OpenSim's fallback weight for "no fan" never applies: -inf - -inf is NaN) */
        if (fan > 1.0) fan = 1.0;
        if (fan > 0.0) {
            double half = (was + c1[axis]) / 2.0, tc[3];
            c1[axis] = c1[axis] + fan * (half - c1[axis]);
            ow_set(tc, c1);
            ow_ell_closest(dims, a, tc, c1, -1);
        }
    }
    double pc[3], vs[3];  /* the wrapping plane through P1, P2 and c1 */
    ow_sub(p1, c1, pc);
    ow_cross(p1p2, pc, vs);
    ow_unit_or_zero(vs, vs);
    double vs4 = -ow_dot(vs, c1);
    ow_ell_tangent(p1e, r1, p1, a, vs, vs4);
    ow_ell_tangent(p2e, r2, p2, a, vs, vs4);
    double len, w1[3], wn[3];
    int pts = ow_ell_arc(r1, r2, a, vs, vs4, 0, factor, &len, w1, wn);
    if (sign != 0 && pts > 2) {  /* a path leaving back towards P1 or P2: go the long way round */
        double e1[3], e2[3], g1[3], g2[3];
        ow_sub(p1, r1, e1); ow_unit_or_zero(e1, e1);
        ow_sub(w1, r1, g1); ow_unit_or_zero(g1, g1);
        ow_sub(p2, r2, e2); ow_unit_or_zero(e2, e2);
        ow_sub(wn, r2, g2); ow_unit_or_zero(g2, g2);
        if (ow_dot(e1, g1) > 0.0 || ow_dot(e2, g2) > 0.0) ow_ell_arc(r1, r2, a, vs, vs4, 1, factor, &len, w1, wn);
    }
    *arc = len / factor;
    for (int i = 0; i < 3; i++) {
        r1[i] /= factor;
        r2[i] /= factor;
    }
    return OSIM_MANDATORY_WRAP;
}

#endif
