/* Exported wrappers of body/src/osim_wrap.h, for tests/body/test_osim_wrap.py (ctypes). */
#include "../../body/src/osim_wrap.h"

#define EXPORT __attribute__((visibility("default")))

EXPORT int shim_wrap_cylinder(const double *p1, const double *p2, double radius, double length, int axis,
                              int sign, int single, double *r1, double *r2, double *arc) {
    return osim_wrap_cylinder(p1, p2, radius, length, axis, sign, single, r1, r2, arc);
}

EXPORT int shim_wrap_sphere(const double *p1, const double *p2, double radius, int axis, int sign, double *r1,
                            double *r2, double *arc) {
    return osim_wrap_sphere(p1, p2, radius, axis, sign, r1, r2, arc);
}

EXPORT int shim_wrap_ellipsoid(const double *p1, const double *p2, const double *dims, int axis, int sign,
                               int method, double *c1, double *r1, double *r2, double *arc) {
    return osim_wrap_ellipsoid(p1, p2, dims, axis, sign, method, c1, r1, r2, arc);
}
