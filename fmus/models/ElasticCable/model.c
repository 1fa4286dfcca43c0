/*
 * ElasticCable -- inelastic kiteline wound on a spindle in series with an
 * elastic shockcord (spring k parallel to damper c).  No state.
 *
 *   delta     = L_path - (L_rest - r_s theta_s)   stretch (free length shrinks as the line winds in)
 *   delta_dot = v_path + r_s omega_s
 *   T         = max(0, k delta + c delta_dot)  if delta > 0, else exactly 0
 *   tau_s     = T r_s                           load torque on the spindle
 */
#include "fmi_layer.h"

int model_check_parameters(ModelInstance *comp) {
    const ModelData *m = &comp->m;
    int bad = 0;
    bad += layer_check_parameter(comp, "r_s", m->r_s, m->r_s > 0, "r_s > 0");
    bad += layer_check_parameter(comp, "L_rest", m->L_rest, m->L_rest > 0, "L_rest > 0");
    bad += layer_check_parameter(comp, "k", m->k, m->k > 0, "k > 0");
    bad += layer_check_parameter(comp, "c", m->c, m->c >= 0, "c >= 0");
    return bad;
}

void model_initialize(ModelData *m) { (void)m; }

void model_calculate_outputs(ModelData *m) {
    const double free_length = m->L_rest - m->r_s * m->theta_s;
    const double delta = m->L_path - free_length;
    const double delta_dot = m->v_path + m->r_s * m->omega_s;
    double T = 0.0; /* a cable pulls, never pushes */
    if (delta > 0.0) {
        const double f = m->k * delta + m->c * delta_dot;
        if (f > 0.0) T = f;
    }
    m->delta = delta;
    m->T = T;
    m->tau_s = T * m->r_s;
}

void model_do_step(ModelData *m, double h) { (void)m, (void)h; }
