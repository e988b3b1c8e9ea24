/* The README's ten lines: one exponential softening bond through the dembond C ABI. */
#include "dembond.h"

#include <stdio.h>

int main(void) {
    DembondLawParams law = {.law = DEMBOND_LAW_KIND_EXPONENTIAL_SOFTENING,
        .strength_unit = DEMBOND_STRENGTH_UNIT_FORCE, .kn = 33e9, .ks = 16.5e9,
        .tensile_strength = 35e3, .shear_strength = 35e3, .friction = 0.5, .fracture_energy = 25.0};
    DembondGeometry geo = {.radius_1 = 5e-3, .radius_2 = 5e-3,
        .area_kind = DEMBOND_AREA_KIND_DISK2D, .thickness = 1.0};
    double state[DEMBOND_STATE_LEN]; /* caller-owned, e.g. in a bond-history array */
    if (dembond_bond_create(&law, &geo, state) != DEMBOND_STATUS_OK) {
        char message[256];
        dembond_last_error_message(message, sizeof message);
        fprintf(stderr, "%s\n", message);
        return 1;
    }
    DembondResponse r;
    for (int i = 0; i < 3000; ++i) /* open by 3000 x 1 nm along the normal */
        dembond_bond_update_2d(&law, state, -1e-9 /* opening, m */, 0.0, &r);
    printf("F_n = %.6g N, F_s = %.6g N, D_f = %.6g\n", r.force_normal, r.force_shear[0], r.damage);
    return 0;
}
