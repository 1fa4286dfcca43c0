/*
 * DCMotor -- permanent-magnet DC motor.
 *
 *   L di/dt     = V - R i - k_e omega
 *   J domega/dt = k_t i - b omega - tau_load
 *   dtheta/dt   = omega
 *
 * The inputs V and tau_load are held constant over a communication step of
 * length h. The model is linear, x' = A x + B u with x = (i, omega, theta) and
 * u = (V, tau_load), so by default (h_int = 0) a step is exact:
 *
 *   x(h) = Phi x(0) + Gam u,   Phi = exp(A h),   Gam = int_0^h exp(A s) ds B,
 *
 * both read off exp([A B; 0 0] h), computed once per step size and parameter
 * set (scaling and squaring of a Taylor series) and kept in the instance. With
 * h_int > 0, h is split into n = ceil(h / h_int) equal classical RK4 steps
 * instead (L/R ~ 0.15 ms: h_int must be well below it for RK4 to be accurate).
 */
#include <math.h>
#include <string.h>

#include "fmi_layer.h"

int model_check_parameters(ModelInstance *comp) {
    const ModelData *m = &comp->m;
    int bad = 0;
    bad += layer_check_parameter(comp, "R", m->R, m->R > 0, "R > 0");
    bad += layer_check_parameter(comp, "L", m->L, m->L > 0, "L > 0");
    bad += layer_check_parameter(comp, "k_t", m->k_t, m->k_t > 0, "k_t > 0");
    bad += layer_check_parameter(comp, "k_e", m->k_e, m->k_e >= 0, "k_e >= 0");
    bad += layer_check_parameter(comp, "J", m->J, m->J > 0, "J > 0");
    bad += layer_check_parameter(comp, "b", m->b, m->b >= 0, "b >= 0");
    bad += layer_check_parameter(comp, "h_int", m->h_int, m->h_int >= 0, "h_int >= 0 (0: exact)");
    bad += layer_check_parameter(comp, "i_start", m->i_start, true, "any value");
    bad += layer_check_parameter(comp, "omega_start", m->omega_start, true, "any value");
    bad += layer_check_parameter(comp, "theta_start", m->theta_start, true, "any value");
    return bad;
}

void model_initialize(ModelData *m) {
    m->i = m->i_start;
    m->omega = m->omega_start;
    m->theta = m->theta_start;
}

void model_calculate_outputs(ModelData *m) {
    m->tau_em = m->k_t * m->i;
    m->P_elec = m->V * m->i;
}

/* right-hand side: x = (i, omega, theta) -> dx/dt */
static void derivatives(const ModelData *m, const double x[3], double dx[3]) {
    const double i = x[0], omega = x[1];
    dx[0] = (m->V - m->R * i - m->k_e * omega) / m->L;
    dx[1] = (m->k_t * i - m->b * omega - m->tau_load) / m->J;
    dx[2] = omega;
}

/* E = exp(X) for the 5x5 X (row-major): Taylor to degree 18 of X / 2^s with |X / 2^s| <= 1/2, squared s times. */
static void expm5(const double X[25], double E[25]) {
    double norm = 0.0;
    for (int r = 0; r < 5; r++) {
        double row = 0.0;
        for (int c = 0; c < 5; c++) row += fabs(X[5 * r + c]);
        if (row > norm) norm = row;
    }
    int s = 0;
    while (norm > 0.5 && s < 60) { norm *= 0.5; s++; }
    const double scale = ldexp(1.0, -s);
    double term[25], next[25];
    for (int k = 0; k < 25; k++) {
        E[k] = (k % 6 == 0) ? 1.0 : 0.0;
        term[k] = E[k];
    }
    for (int n = 1; n <= 18; n++) {  /* term = (X scale)^n / n! */
        for (int r = 0; r < 5; r++)
            for (int c = 0; c < 5; c++) {
                double a = 0.0;
                for (int k = 0; k < 5; k++) a += term[5 * r + k] * X[5 * k + c];
                next[5 * r + c] = a * scale / n;
            }
        for (int k = 0; k < 25; k++) E[k] += (term[k] = next[k]);
    }
    for (; s > 0; s--) {
        for (int r = 0; r < 5; r++)
            for (int c = 0; c < 5; c++) {
                double a = 0.0;
                for (int k = 0; k < 5; k++) a += E[5 * r + k] * E[5 * k + c];
                next[5 * r + c] = a;
            }
        for (int k = 0; k < 25; k++) E[k] = next[k];
    }
}

static void exact_step(ModelData *m, double h) {
    const double key[7] = {h, m->R, m->L, m->k_t, m->k_e, m->J, m->b};
    if (memcmp(key, m->key, sizeof key) != 0) {
        const double X[25] = {  /* [A B; 0 0] h */
            -m->R / m->L * h, -m->k_e / m->L * h, 0.0, h / m->L, 0.0,
            m->k_t / m->J * h, -m->b / m->J * h, 0.0, 0.0, -h / m->J,
            0.0, h, 0.0, 0.0, 0.0,
            0.0, 0.0, 0.0, 0.0, 0.0,
            0.0, 0.0, 0.0, 0.0, 0.0};
        double E[25];
        expm5(X, E);
        for (int r = 0; r < 3; r++) {
            for (int c = 0; c < 3; c++) m->Phi[3 * r + c] = E[5 * r + c];
            m->Gam[2 * r] = E[5 * r + 3];
            m->Gam[2 * r + 1] = E[5 * r + 4];
        }
        memcpy(m->key, key, sizeof key);
    }
    const double x[3] = {m->i, m->omega, m->theta}, *P = m->Phi, *G = m->Gam;
    m->i = P[0] * x[0] + P[1] * x[1] + P[2] * x[2] + G[0] * m->V + G[1] * m->tau_load;
    m->omega = P[3] * x[0] + P[4] * x[1] + P[5] * x[2] + G[2] * m->V + G[3] * m->tau_load;
    m->theta = P[6] * x[0] + P[7] * x[1] + P[8] * x[2] + G[4] * m->V + G[5] * m->tau_load;
}

void model_do_step(ModelData *m, double h) {
    if (m->h_int == 0.0) {
        exact_step(m, h);
        return;
    }
    /* number of sub-steps; the small tolerance keeps h = n h_int from giving n + 1 */
    double ratio = h / m->h_int;
    double n_steps = ceil(ratio * (1.0 - 1e-12));
    if (n_steps < 1.0) n_steps = 1.0;
    if (n_steps > 1e9) n_steps = 1e9; /* guard: never loop forever */
    const long n = (long)n_steps;
    const double dt = h / (double)n;

    double x[3] = {m->i, m->omega, m->theta};
    double k1[3], k2[3], k3[3], k4[3], xt[3];
    for (long s = 0; s < n; s++) {
        derivatives(m, x, k1);
        for (int j = 0; j < 3; j++) xt[j] = x[j] + 0.5 * dt * k1[j];
        derivatives(m, xt, k2);
        for (int j = 0; j < 3; j++) xt[j] = x[j] + 0.5 * dt * k2[j];
        derivatives(m, xt, k3);
        for (int j = 0; j < 3; j++) xt[j] = x[j] + dt * k3[j];
        derivatives(m, xt, k4);
        for (int j = 0; j < 3; j++) x[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
    m->i = x[0];
    m->omega = x[1];
    m->theta = x[2];
}
