/*
 * Gearbox -- ratio N, direction-dependent efficiency eta, no state.
 *
 *   omega_s = omega_m / N
 *   theta_s = theta_m / N
 *   P       = tau_s omega_s                      (power delivered to the load)
 *   s       = (1 + tanh(P / P_eps)) / 2          (1: motor drives, 0: back-driven)
 *   tau_m   = (tau_s / N) (s / eta + (1 - s) eta)
 *
 * Driving, the motor must supply tau_s / (N eta); back-driven, only
 * tau_s eta / N reaches the motor, so a loaded cable is held with little current.
 */
#include <math.h>

#include "fmi_layer.h"

int model_check_parameters(ModelInstance *comp) {
    const ModelData *m = &comp->m;
    int bad = 0;
    bad += layer_check_parameter(comp, "N", m->N, m->N > 0, "N > 0");
    bad += layer_check_parameter(comp, "eta", m->eta, m->eta > 0 && m->eta <= 1, "0 < eta <= 1");
    bad += layer_check_parameter(comp, "P_eps", m->P_eps, m->P_eps > 0, "P_eps > 0");
    return bad;
}

void model_initialize(ModelData *m) { (void)m; }

void model_calculate_outputs(ModelData *m) {
    m->omega_s = m->omega_m / m->N;
    m->theta_s = m->theta_m / m->N;
    const double P = m->tau_s * m->omega_s;
    const double s = 0.5 * (1.0 + tanh(P / m->P_eps));
    m->tau_m = (m->tau_s / m->N) * (s / m->eta + (1.0 - s) * m->eta);
}

void model_do_step(ModelData *m, double h) { (void)m, (void)h; }
