/*
 * DCMotor -- permanent-magnet DC motor.
 *
 *   L di/dt     = V - R i - k_e omega
 *   J domega/dt = k_t i - b omega - tau_load
 *   dtheta/dt   = omega
 *
 * The inputs V and tau_load are held constant over a communication step of
 * length h, which is split into n = ceil(h / h_int) equal classical RK4 steps
 * (L/R ~ 0.15 ms is far below the 3 ms communication step).
 */
#include <math.h>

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
    bad += layer_check_parameter(comp, "h_int", m->h_int, m->h_int > 0, "h_int > 0");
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

void model_do_step(ModelData *m, double h) {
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
