/*
 * Section 3.1 of the paper through the dembond C ABI: a single contact of two disks
 * (R = 5 mm, Kn = 33e9 N/m, Ks = 16.5e9 N/m, Sn = Ss = 35 kN, mu = 0.5, gf = 25 N/m, t = 1 m)
 * loaded along the direction whose resultant force lies at alpha = 0, 30, 45, 60 and 90 degrees,
 * until the force falls below 1e-4 of its peak. Prints Table 1 (fracture energies from the
 * enclosed areas of the F_n-u_n, F_s-u_s and F_alpha-u_alpha curves, N/m).
 *
 * Usage: single_contact [--law 1|2|3] [--steps N] [--dump FILE]
 *   --dump writes every step: alpha step, then du_n du_s f_n f_s damage as IEEE-754 bit patterns
 * Build: cc -std=c99 -Wall -Wextra -Werror -Iinclude c_examples/single_contact.c \
 *           target/release/libdembond.a -lm -lpthread -ldl -o single_contact
 */
#include "dembond.h"

#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double PI = 3.14159265358979323846;

/* The bit pattern of a double, so that a reader can compare results exactly. */
static uint64_t bits(double x) {
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

static int check(DembondStatus status, const char *what) {
    if (status != DEMBOND_STATUS_OK) {
        char message[512];
        dembond_last_error_message(message, sizeof message);
        fprintf(stderr, "%s failed: %s (%s)\n", what, dembond_status_message(status), message);
        return 1;
    }
    return 0;
}

int main(int argc, char **argv) {
    unsigned law = DEMBOND_LAW_KIND_EXPONENTIAL_SOFTENING;
    long steps = 2000;
    const char *dump_path = NULL;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (strcmp(argv[i], "--law") == 0) law = (unsigned)strtoul(argv[i + 1], NULL, 10);
        else if (strcmp(argv[i], "--steps") == 0) steps = strtol(argv[i + 1], NULL, 10);
        else if (strcmp(argv[i], "--dump") == 0) dump_path = argv[i + 1];
    }
    if (dembond_abi_version() != DEMBOND_ABI_VERSION || dembond_state_len() != DEMBOND_STATE_LEN) {
        fprintf(stderr, "dembond ABI mismatch: header %d, library %u\n", DEMBOND_ABI_VERSION,
                (unsigned)dembond_abi_version());
        return 1;
    }
    FILE *dump = dump_path ? fopen(dump_path, "w") : NULL;
    if (dump_path && !dump) {
        perror(dump_path);
        return 1;
    }

    DembondLawParams params = {0};
    params.law = law;
    params.strength_unit = DEMBOND_STRENGTH_UNIT_FORCE;
    params.kn = 33e9;
    params.ks = 16.5e9;
    params.tensile_strength = 35e3;
    params.shear_strength = 35e3;
    params.friction = 0.5;
    params.fracture_energy = 25.0;

    DembondGeometry geometry = {0};
    geometry.radius_1 = geometry.radius_2 = 5e-3;
    geometry.area_kind = DEMBOND_AREA_KIND_DISK2D;
    geometry.thickness = 1.0;
    const double area = 2.0 * 5e-3 * 1.0; /* 2 Rbar t */

    printf("Table 1 (dembond, law %u, %ld steps)\n", law, steps);
    printf("alpha  g_n(N/m)  g_s(N/m)  g_n+g_s  g_alpha  g_f   newton_max\n");
    const double angles[] = {0.0, 30.0, 45.0, 60.0, 90.0};
    for (int a = 0; a < 5; ++a) {
        const double c = cos(angles[a] * PI / 180.0), s = sin(angles[a] * PI / 180.0);
        const double k_alpha = 1.0 / (c * c / params.kn + s * s / params.ks);          /* Eq. (6) */
        const double sn = params.tensile_strength, ss = params.shear_strength;
        const double s_alpha = sn * ss / sqrt(sn * sn * s * s + ss * ss * c * c);     /* Eq. (8) */
        const double u_e = s_alpha / k_alpha;
        const double u_f = s_alpha / (2.0 * k_alpha) + area * params.fracture_energy / s_alpha;
        const double u_end = u_e + (u_f - u_e) * log(1e4);
        const double d_lambda = u_end * 1.02 * k_alpha / (double)steps;
        const double du_n = -d_lambda * c / params.kn, du_s = d_lambda * s / params.ks;

        double state[DEMBOND_STATE_LEN];
        if (check(dembond_bond_create(&params, &geometry, state), "dembond_bond_create")) return 1;
        double f_n = 0, f_s = 0, f_alpha = 0, u_alpha = 0, peak = 0;
        double work_n = 0, work_s = 0, work_alpha = 0;
        unsigned newton_max = 0;
        DembondResponse r;
        for (long step = 1; step <= 20 * steps; ++step) {
            if (check(dembond_bond_update_2d(&params, state, du_n, du_s, &r), "update")) return 1;
            const double fa = hypot(r.force_normal, r.force_shear[0]);
            const double ua = u_alpha + (-du_n * c + du_s * s); /* Eq. (5) */
            work_n += 0.5 * (f_n + r.force_normal) * du_n;
            work_s += 0.5 * (f_s + r.force_shear[0]) * du_s;
            work_alpha += 0.5 * (f_alpha + fa) * (ua - u_alpha);
            if (r.newton_iterations > newton_max) newton_max = r.newton_iterations;
            if (dump)
                fprintf(dump, "%g %ld %016" PRIx64 " %016" PRIx64 " %016" PRIx64 " %016" PRIx64
                        " %016" PRIx64 "\n", angles[a], step, bits(du_n), bits(du_s),
                        bits(r.force_normal), bits(r.force_shear[0]), bits(r.damage));
            const double previous = f_alpha;
            f_n = r.force_normal;
            f_s = r.force_shear[0];
            f_alpha = fa;
            u_alpha = ua;
            if (fa > peak) peak = fa;
            if (r.broken || (fa < 1e-4 * peak && fa < previous)) break;
        }
        const double stored_n = 0.5 * f_n * f_n / params.kn, stored_s = 0.5 * f_s * f_s / params.ks;
        const double g_n = (work_n - stored_n) / area, g_s = (work_s - stored_s) / area;
        const double g_alpha = (work_alpha - stored_n - stored_s) / area;
        printf("%5.0f  %8.2f  %8.2f  %7.2f  %7.2f  %4.1f  %u\n", angles[a], g_n, g_s, g_n + g_s,
               g_alpha, params.fracture_energy, newton_max);
    }
    if (dump) fclose(dump);
    return 0;
}
