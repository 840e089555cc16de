/* Calls the generated kernel of the paper's leg: inverse dynamics of one motion, forward
 * dynamics back, in double and in single precision. Exits 1 if the round trip fails. */
#include <stdio.h>

#include "leg.h"

int main(void) {
    const leg_joint_state_f64_t state = {{0.1, 0.4, -0.8, 0.3}, {0.5, -1.0, 2.0, 0.0}};
    const double qdd[LEG_DOF] = {0.2, -0.1, 0.3, 0.0};
    /* A body at rest, level (Euler angles zero), no ground contact. */
    const leg_body_f64_t body = {{{0.0, 0.0, 0.0}}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    const leg_ground_force_f64_t force = {{0.0, 0.0, 0.0}};
    double tau[LEG_DOF], back[LEG_DOF];
    leg_inverse_dynamics_f64(&state, qdd, &body, &force, tau);
    leg_forward_dynamics_f64(&state, tau, &body, &force, back);

    leg_joint_state_f32_t state32;
    leg_body_f32_t body32 = {{{0.0f, 0.0f, 0.0f}}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}};
    const leg_ground_force_f32_t force32 = {{0.0f, 0.0f, 0.0f}};
    float tau32[LEG_DOF];
    for (int i = 0; i < LEG_DOF; i++) {
        state32.q[i] = (float)state.q[i];
        state32.qd[i] = (float)state.qd[i];
    }
    float qdd32[LEG_DOF] = {0.2f, -0.1f, 0.3f, 0.0f};
    leg_inverse_dynamics_f32(&state32, qdd32, &body32, &force32, tau32);

    printf("%s, spec %016llx, %d joints\n", LEG_GENERATOR, (unsigned long long)LEG_SPEC_HASH, LEG_DOF);
    int ok = 1;
    for (int i = 0; i < LEG_DOF; i++) {
        double err = back[i] - qdd[i];
        err = err < 0 ? -err : err;
        ok = ok && err < 1e-9;
        printf("%-10s tau %+.6f N·m (f32 %+.6f), forward dynamics gives back q̈ %+.12f\n", leg_joint_names[i],
               tau[i], (double)tau32[i], back[i]);
    }
    return ok ? 0 : 1;
}
