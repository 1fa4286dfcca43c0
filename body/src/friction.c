/* Joint Coulomb friction as one exact box-constrained solve per step (the C side of
 * body/joint_friction.py).
 *
 * DART's joint friction is an impulse per DOF, lambda_i in [-h F_i, h F_i], that stops the DOF if it
 * can: with v* the velocities after the unconstrained step and Mh = M + h D + h^2 K the skeleton's
 * augmented mass matrix (DART's implicit springs and dampers), the velocities after friction are
 *
 *     u = v* + Mh^-1 lambda,   and for each DOF: u_i = 0 with |lambda_i| <= h F_i (stuck),
 *                              or lambda_i = -h F_i sign(u_i) (sliding),
 *
 * i.e. the u that minimises 1/2 (u - v*)^T Mh (u - v*) + sum_i h F_i |u_i| (maximal dissipation).
 * DART builds it as a boxed LCP in lambda (one unit-impulse pass per row, then Dantzig: most of a
 * torso step). Here Mh comes from the joint tree in world coordinates (composite rigid bodies: the
 * composite inertias of a subtree simply add up in one frame), and the solve works in u with a
 * block principal pivoting over the stuck / sliding sets, warm-started from the previous step's
 * sets: a body at rest (all stuck) costs one matrix-vector product, and each pivot one Cholesky
 * of the sliding block. Pivoting is safeguarded (Judice & Pires: after 3 full swaps without fewer
 * infeasible DOFs, swap one at a time); should it still not finish, coordinate descent on the
 * same convex objective (soft thresholding) converges, and is counted.
 */
#include <math.h>
#include <string.h>

#define EXPORT __attribute__((visibility("default")))

enum { STUCK = 0, SLIDE_POS = 1, SLIDE_NEG = -1, FREE = 2 };

typedef struct {
    int n_bones, n_dofs;
    const int *parent, *jtype, *dof;  /* the joint tree (as body/src/paths.c): 0 weld, 1 revolute, 2 ball */
    const double *axis;               /* (B,3) revolute axes in the child frame */
    const double *mass, *com, *moments;  /* (B), (B,3) in the bone frame, (B,3) principal, bone axes */
    const double *damping, *stiffness, *friction;  /* per DOF */
    int *state;                       /* per DOF, kept between steps: STUCK, SLIDE_POS/NEG, FREE */
    double *work;                     /* n*n + 4n + 13B + 6n scratch */
    int fallbacks;                    /* solves that needed coordinate descent */
} Tree;

static inline double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline void cross3(const double *a, const double *b, double *c) {
    double c0 = a[1] * b[2] - a[2] * b[1], c1 = a[2] * b[0] - a[0] * b[2], c2 = a[0] * b[1] - a[1] * b[0];
    c[0] = c0; c[1] = c1; c[2] = c2;
}

static int dofs_of(const Tree *T, int i) { return T->jtype[i] == 2 ? 3 : T->jtype[i] == 1 ? 1 : 0; }

/* World axis a and moment p x a of DOF k of joint i: the joint's motion (w, v at the world origin). */
static void motion(const Tree *T, const double *R, const double *p, int i, int k, double *a, double *v) {
    const double *Ri = R + 9 * i;
    if (T->jtype[i] == 1) {
        const double *ax = T->axis + 3 * i;
        for (int r = 0; r < 3; r++) a[r] = Ri[3 * r] * ax[0] + Ri[3 * r + 1] * ax[1] + Ri[3 * r + 2] * ax[2];
    } else {  /* ball: the spin is in the child frame, so its axes are the columns of R_i */
        for (int r = 0; r < 3; r++) a[r] = Ri[3 * r + k];
    }
    cross3(p + 3 * i, a, v);
}

/* Mh = M + h D + h^2 K (n x n, row-major) from bone rotations R (B,3,3) and origins p (B,3). */
EXPORT void jf_mass_matrix(Tree *T, const double *R, const double *p, double h, double *M) {
    int B = T->n_bones, n = T->n_dofs;
    double *c = T->work + n * n + 4 * n;  /* per bone composite: m, h (3), I about the origin (9) */
    double *S = c + 13 * B;               /* per DOF motion (a, v) (6n) */
    memset(M, 0, (size_t)n * n * sizeof(double));
    memset(c, 0, 13 * (size_t)B * sizeof(double));
    for (int i = B - 1; i >= 0; i--) {
        double *ci = c + 13 * i, m = T->mass[i], x[3], Rc[9];
        const double *Ri = R + 9 * i, *s = T->com + 3 * i, *J = T->moments + 3 * i;
        for (int r = 0; r < 3; r++) x[r] = p[3 * i + r] + Ri[3 * r] * s[0] + Ri[3 * r + 1] * s[1] + Ri[3 * r + 2] * s[2];
        for (int r = 0; r < 3; r++)
            for (int q = 0; q < 3; q++)
                Rc[3 * r + q] = Ri[3 * r] * J[0] * Ri[3 * q] + Ri[3 * r + 1] * J[1] * Ri[3 * q + 1] + Ri[3 * r + 2] * J[2] * Ri[3 * q + 2]
                                + m * ((r == q ? dot3(x, x) : 0.0) - x[r] * x[q]);
        ci[0] += m;
        for (int r = 0; r < 3; r++) ci[1 + r] += m * x[r];
        for (int r = 0; r < 9; r++) ci[4 + r] += Rc[r];
        int k = T->parent[i];
        if (k >= 0)
            for (int r = 0; r < 13; r++) c[13 * k + r] += ci[r];
        for (int d = 0; d < dofs_of(T, i); d++) motion(T, R, p, i, d, S + 6 * (T->dof[i] + d), S + 6 * (T->dof[i] + d) + 3);
    }
    for (int i = 0; i < B; i++) {
        const double *ci = c + 13 * i, *hc = ci + 1, *I = ci + 4;
        for (int k = 0; k < dofs_of(T, i); k++) {
            int row = T->dof[i] + k;
            const double *a = S + 6 * row, *v = a + 3;
            double F[6], t[3];
            /* (F, G) = I_c (a, v): angular I a + h x v, linear m v + a x h */
            cross3(hc, v, t);
            for (int r = 0; r < 3; r++) F[r] = I[3 * r] * a[0] + I[3 * r + 1] * a[1] + I[3 * r + 2] * a[2] + t[r];
            cross3(a, hc, t);
            for (int r = 0; r < 3; r++) F[3 + r] = ci[0] * v[r] + t[r];
            for (int j = i; j >= 0; j = T->parent[j]) {
                for (int l = 0; l < dofs_of(T, j); l++) {
                    int col = T->dof[j] + l;
                    const double *b = S + 6 * col;
                    M[row * n + col] = M[col * n + row] =
                        b[0] * F[0] + b[1] * F[1] + b[2] * F[2] + b[3] * F[3] + b[4] * F[4] + b[5] * F[5];
                }
            }
        }
    }
    for (int d = 0; d < n; d++) M[d * n + d] += h * T->damping[d] + h * h * T->stiffness[d];
}

/* In-place Cholesky (lower, row-major m x m); 0 if positive definite. Every entry's sum runs in
 * the textbook order (the same bits); four rows at a time only overlap their independent sums,
 * which are otherwise one long chain of dependent subtractions each (most of a step's solve). */
static int cholesky(double *A, int m) {
    for (int j = 0; j < m; j++) {
        const double *Aj = A + j * m;
        double d = Aj[j];
        for (int k = 0; k < j; k++) d -= Aj[k] * Aj[k];
        if (!(d > 0.0)) return -1;
        d = sqrt(d);
        A[j * m + j] = d;
        int i = j + 1;
        for (; i + 3 < m; i += 4) {
            double *A0 = A + i * m, *A1 = A0 + m, *A2 = A1 + m, *A3 = A2 + m;
            double s0 = A0[j], s1 = A1[j], s2 = A2[j], s3 = A3[j];
            for (int k = 0; k < j; k++) {
                const double a = Aj[k];
                s0 -= A0[k] * a;
                s1 -= A1[k] * a;
                s2 -= A2[k] * a;
                s3 -= A3[k] * a;
            }
            A0[j] = s0 / d;
            A1[j] = s1 / d;
            A2[j] = s2 / d;
            A3[j] = s3 / d;
        }
        for (; i < m; i++) {
            double s = A[i * m + j];
            for (int k = 0; k < j; k++) s -= A[i * m + k] * Aj[k];
            A[i * m + j] = s / d;
        }
    }
    return 0;
}

static void cholesky_solve(const double *L, int m, double *x) {
    for (int i = 0; i < m; i++) {
        double s = x[i];
        for (int k = 0; k < i; k++) s -= L[i * m + k] * x[k];
        x[i] = s / L[i * m + i];
    }
    for (int i = m - 1; i >= 0; i--) {
        double s = x[i];
        for (int k = i + 1; k < m; k++) s -= L[k * m + i] * x[k];
        x[i] = s / L[i * m + i];
    }
}

/* Velocities and impulses for the current sets: u_S = 0, lambda_L fixed, Mh (u - v*) = lambda.
 * d = u - v* (n), lam (n). Returns 0, or -1 if the sliding block is not positive definite. */
static int evaluate(Tree *T, const double *M, const double *vs, const double *b, double *d, double *lam) {
    int n = T->n_dofs, m = 0, ns = 0;
    double *A = T->work, *x = T->work + n * n;
    int *idx = (int *)(T->work + n * n + n), *stuck = idx + n;  /* 2n ints fit in n doubles */
    for (int i = 0; i < n; i++) {
        int s = T->state[i];
        if (s == STUCK) {
            d[i] = -vs[i];
            stuck[ns++] = i;
        } else {
            lam[i] = s == FREE ? 0.0 : -s * b[i];
            idx[m++] = i;
        }
    }
    if (m) {
        for (int r = 0; r < m; r++) {
            int i = idx[r];
            double s = lam[i];
            for (int q = 0; q < ns; q++) s += M[i * n + stuck[q]] * vs[stuck[q]];  /* the stuck DOFs, in order */
            x[r] = s;
            for (int q = 0; q < m; q++) A[r * m + q] = M[i * n + idx[q]];
        }
        if (cholesky(A, m)) return -1;
        cholesky_solve(A, m, x);
        for (int r = 0; r < m; r++) d[idx[r]] = x[r];
    }
    for (int i = 0; i < n; i++) {
        if (T->state[i] != STUCK) continue;
        double s = 0.0;
        for (int j = 0; j < n; j++) s += M[i * n + j] * d[j];
        lam[i] = s;
    }
    return 0;
}

/* Coordinate descent on 1/2 d^T Mh d + sum b_i |v*_i + d_i| (the fallback; always converges). */
static void descend(Tree *T, const double *M, const double *vs, const double *b, double *d, double *lam) {
    int n = T->n_dofs;
    for (int sweep = 0; sweep < 20000; sweep++) {
        double change = 0.0, scale = 1e-300;
        for (int i = 0; i < n; i++) {
            double g = 0.0, Mii = M[i * n + i];
            for (int j = 0; j < n; j++)
                if (j != i) g += M[i * n + j] * d[j];
            /* minimise 1/2 Mii d_i^2 + g d_i + b_i |v*_i + d_i| over u_i = v*_i + d_i */
            double z = Mii * vs[i] - g, u = 0.0;
            if (z > b[i]) u = (z - b[i]) / Mii;
            else if (z < -b[i]) u = (z + b[i]) / Mii;
            double dn = u - vs[i];
            change = fmax(change, fabs(dn - d[i]));
            scale = fmax(scale, fabs(u) + fabs(vs[i]));
            d[i] = dn;
        }
        if (change <= 1e-14 * scale) break;
    }
    for (int i = 0; i < n; i++) {
        double s = 0.0;
        for (int j = 0; j < n; j++) s += M[i * n + j] * d[j];
        lam[i] = fmax(-b[i], fmin(b[i], s));
        double u = vs[i] + d[i];
        T->state[i] = b[i] == 0.0 ? FREE : u > 0.0 ? SLIDE_POS : u < 0.0 ? SLIDE_NEG : STUCK;
    }
}

/* Friction impulses lam (n) for velocities v* (n) after an unconstrained step of h, given Mh.
 * Returns the number of pivots, or -1 when the fallback was needed. */
EXPORT int jf_solve(Tree *T, const double *M, const double *vs, double h, double *lam) {
    int n = T->n_dofs;
    double *b = T->work + n * n + 2 * n, *d = T->work + n * n + 3 * n;
    double bmax = 0.0, vmax = 0.0;
    for (int i = 0; i < n; i++) {
        b[i] = h * T->friction[i];
        if (b[i] <= 0.0) T->state[i] = FREE;
        else if (T->state[i] == FREE) T->state[i] = STUCK;
        bmax = fmax(bmax, b[i]);
        vmax = fmax(vmax, fabs(vs[i]));
    }
    double tol_u = 1e-12 * (1.0 + vmax), tol_l = 1e-12 * (bmax + 1e-300);
    int best = n + 1, tries = 3;
    for (int it = 0; it < 10 * n + 10; it++) {
        if (evaluate(T, M, vs, b, d, lam)) break;
        int bad = 0, last = -1;
        for (int i = 0; i < n; i++) {
            int s = T->state[i];
            double u = vs[i] + d[i];
            if ((s == STUCK && fabs(lam[i]) > b[i] + tol_l) || (s == SLIDE_POS && u < -tol_u) || (s == SLIDE_NEG && u > tol_u)) {
                bad++;
                last = i;
            }
        }
        if (!bad) return it;
        int all = 1;
        if (bad < best) { best = bad; tries = 3; }
        else if (tries > 0) tries--;
        else all = 0;
        for (int i = all ? 0 : last; i <= last; i++) {
            int s = T->state[i];
            double u = vs[i] + d[i];
            if (s == STUCK && lam[i] > b[i] + tol_l) T->state[i] = SLIDE_NEG;
            else if (s == STUCK && lam[i] < -b[i] - tol_l) T->state[i] = SLIDE_POS;
            else if ((s == SLIDE_POS && u < -tol_u) || (s == SLIDE_NEG && u > tol_u)) T->state[i] = STUCK;
        }
    }
    T->fallbacks++;
    for (int i = 0; i < n; i++) d[i] = 0.0;
    descend(T, M, vs, b, d, lam);
    return -1;
}

/* One step's friction as the body applies it, in one call: Mh at R, p (into M), v* = v + h a (into
 * vs), the impulses (into lam) and the generalized forces with them, out = tau + lam / h (the same
 * operations as the Python route, so the same bits). Returns what jf_solve returns. */
EXPORT int jf_step(Tree *T, const double *R, const double *p, const double *v, const double *a, const double *tau,
                   double h, double *M, double *vs, double *lam, double *out) {
    int n = T->n_dofs;
    jf_mass_matrix(T, R, p, h, M);
    for (int i = 0; i < n; i++) vs[i] = v[i] + h * a[i];
    int r = jf_solve(T, M, vs, h, lam);
    for (int i = 0; i < n; i++) out[i] = tau[i] + lam[i] / h;
    return r;
}

EXPORT int jf_fallbacks(const Tree *T) { return T->fallbacks; }
