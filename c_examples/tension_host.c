/*
 * A small 2D DEM host in C that runs the uniaxial tension case through the dembond C ABI.
 *
 * It reads a model exported by `dembond paper tension --export-packing FILE` (particles, bonds with
 * their state blocks, law parameters, time step, damping; see src/driver/export.rs), then runs the
 * same explicit cycle as the bundled Rust driver: central differences with local non-viscous
 * damping, grips at prescribed velocity, bond increments from the half-step velocities, and one
 * batched bond update per step. It prints the force-displacement curve.
 *
 * Usage: tension_host MODEL STEPS EVERY
 *   prints "step displacement_m force_n" every EVERY steps (and at the last step), %.17g.
 */
#include "dembond.h"

#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    size_t n, nb;
    double *x, *y, *vx, *vy, *w, *r, *m, *inertia, *fx, *fy, *torque;
    int *driven;
    uint32_t *bi, *bj;
    double *states, *du_n, *du_s, *cfx, *cfy, *cfs;
    DembondLawParams law;
    double dt, damping, mid, velocity;
} Model;

static double from_bits(const char *hex) {
    uint64_t u = strtoull(hex, NULL, 16);
    double x;
    memcpy(&x, &u, sizeof x);
    return x;
}

static void *alloc(size_t n, size_t size) {
    void *p = calloc(n ? n : 1, size);
    if (!p) {
        fprintf(stderr, "out of memory\n");
        exit(1);
    }
    return p;
}

static int read_model(const char *path, Model *md) {
    FILE *f = fopen(path, "r");
    if (!f) {
        perror(path);
        return 1;
    }
    char tok[20][40];
    unsigned version = 0;
    if (fscanf(f, "dembond-model %u", &version) != 1 || version != 1) goto bad;
    if (fscanf(f, " params %u %u %39s %39s %39s %39s %39s %39s", &md->law.law,
               &md->law.strength_unit, tok[0], tok[1], tok[2], tok[3], tok[4], tok[5]) != 8)
        goto bad;
    md->law.kn = from_bits(tok[0]);
    md->law.ks = from_bits(tok[1]);
    md->law.tensile_strength = from_bits(tok[2]);
    md->law.shear_strength = from_bits(tok[3]);
    md->law.friction = from_bits(tok[4]);
    md->law.fracture_energy = from_bits(tok[5]);
    if (fscanf(f, " tension %39s %39s", tok[0], tok[1]) != 2) goto bad;
    md->mid = from_bits(tok[0]);
    md->velocity = from_bits(tok[1]);
    if (fscanf(f, " model %39s %39s %zu %zu", tok[0], tok[1], &md->n, &md->nb) != 4) goto bad;
    md->dt = from_bits(tok[0]);
    md->damping = from_bits(tok[1]);
    size_t n = md->n, nb = md->nb;
    double **fields[] = {&md->x, &md->y, &md->vx, &md->vy, &md->w, &md->r, &md->m, &md->inertia,
                         &md->fx, &md->fy, &md->torque};
    for (size_t k = 0; k < sizeof fields / sizeof fields[0]; ++k) *fields[k] = alloc(n, sizeof(double));
    md->driven = alloc(n, sizeof(int));
    for (size_t q = 0; q < n; ++q) {
        if (fscanf(f, " p %39s %39s %39s %39s %39s %39s %39s %39s %d", tok[0], tok[1], tok[2],
                   tok[3], tok[4], tok[5], tok[6], tok[7], &md->driven[q]) != 9)
            goto bad;
        md->x[q] = from_bits(tok[0]);
        md->y[q] = from_bits(tok[1]);
        md->vx[q] = from_bits(tok[2]);
        md->vy[q] = from_bits(tok[3]);
        md->w[q] = from_bits(tok[4]);
        md->r[q] = from_bits(tok[5]);
        md->m[q] = from_bits(tok[6]);
        md->inertia[q] = from_bits(tok[7]);
    }
    md->bi = alloc(nb, sizeof(uint32_t));
    md->bj = alloc(nb, sizeof(uint32_t));
    md->states = alloc(nb * DEMBOND_STATE_LEN, sizeof(double));
    double **bfields[] = {&md->du_n, &md->du_s, &md->cfx, &md->cfy, &md->cfs};
    for (size_t k = 0; k < 5; ++k) *bfields[k] = alloc(nb, sizeof(double));
    for (size_t b = 0; b < nb; ++b) {
        if (fscanf(f, " b %" SCNu32 " %" SCNu32, &md->bi[b], &md->bj[b]) != 2) goto bad;
        if (md->bi[b] >= n || md->bj[b] >= n) goto bad;
        for (int s = 0; s < DEMBOND_STATE_LEN; ++s) {
            if (fscanf(f, " %39s", tok[0]) != 1) goto bad;
            md->states[b * DEMBOND_STATE_LEN + s] = from_bits(tok[0]);
        }
    }
    fclose(f);
    return 0;
bad:
    fprintf(stderr, "%s: not a dembond model export\n", path);
    fclose(f);
    return 1;
}

/* Bond pass: normals, increments, one batched update, forces summed into the particles. */
static int bonds(Model *md, int advance) {
    for (size_t k = 0; k < md->nb; ++k) {
        const size_t a = md->bi[k], q = md->bj[k];
        const double dx = md->x[q] - md->x[a], dy = md->y[q] - md->y[a];
        const double inv = 1.0 / sqrt(dx * dx + dy * dy);
        const double nx = dx * inv, ny = dy * inv;
        const double spin = md->w[a] * md->r[a] + md->w[q] * md->r[q];
        const double vx = md->vx[q] - md->vx[a] + spin * ny; /* v_rel - spin t, t = (-ny, nx) */
        const double vy = md->vy[q] - md->vy[a] - spin * nx;
        md->du_n[k] = -(vx * nx + vy * ny) * md->dt; /* approach, compression positive */
        md->du_s[k] = (-vx * ny + vy * nx) * md->dt;
        md->cfx[k] = nx;
        md->cfy[k] = ny;
    }
    if (advance) {
        size_t failed = 0;
        DembondStatus s = dembond_bond_update_batch_2d(&md->law, md->nb, md->states, md->du_n,
                                                       md->du_s, NULL, &failed);
        if (s != DEMBOND_STATUS_OK) {
            char message[512];
            dembond_last_error_message(message, sizeof message);
            fprintf(stderr, "bond update failed: %s\n", message);
            return 1;
        }
    }
    for (size_t q = 0; q < md->n; ++q) md->fx[q] = md->fy[q] = md->torque[q] = 0.0;
    for (size_t k = 0; k < md->nb; ++k) {
        const double *st = md->states + k * DEMBOND_STATE_LEN;
        const double f_n = st[DEMBOND_SLOT_FORCE_NORMAL], f_s = st[DEMBOND_SLOT_FORCE_SHEAR];
        const double nx = md->cfx[k], ny = md->cfy[k];
        const double fx = f_n * nx + f_s * ny, fy = f_n * ny - f_s * nx; /* on particle j */
        const size_t a = md->bi[k], c = md->bj[k];
        md->fx[c] += fx;
        md->fy[c] += fy;
        md->fx[a] -= fx;
        md->fy[a] -= fy;
        md->torque[a] += md->r[a] * f_s;
        md->torque[c] += md->r[c] * f_s;
    }
    return 0;
}

static double damped(double f, double v, double alpha) {
    return -alpha * fabs(f) * copysign(1.0, v) * (double)(v != 0.0);
}

/* Law of motion: central differences with local non-viscous damping; grips move at their velocity. */
static void motion(Model *md) {
    const double dt = md->dt, alpha = md->damping;
    for (size_t q = 0; q < md->n; ++q) {
        if (md->driven[q]) {
            md->x[q] += md->vx[q] * dt;
            md->y[q] += md->vy[q] * dt;
            continue;
        }
        /* dt/m once per disk, as the bundled driver does (the same bits). */
        const double step_per_mass = dt / md->m[q];
        md->vx[q] = md->vx[q] + (md->fx[q] + damped(md->fx[q], md->vx[q], alpha)) * step_per_mass;
        md->x[q] += md->vx[q] * dt;
        md->vy[q] = md->vy[q] + (md->fy[q] + damped(md->fy[q], md->vy[q], alpha)) * step_per_mass;
        md->y[q] += md->vy[q] * dt;
        md->w[q] = md->w[q] + (md->torque[q] + damped(md->torque[q], md->w[q], alpha)) * (dt / md->inertia[q]);
    }
}

/* Tensile force: the mean of the two grips' external forces along x. */
static double grip_force(const Model *md) {
    double right = 0.0, left = 0.0;
    for (size_t q = 0; q < md->n; ++q) {
        if (!md->driven[q]) continue;
        if (md->x[q] > md->mid) right += md->fx[q];
        if (md->x[q] < md->mid) left += md->fx[q];
    }
    return 0.5 * (-right + left);
}

static void free_model(Model *md) {
    void *blocks[] = {md->x, md->y, md->vx, md->vy, md->w, md->r, md->m, md->inertia, md->fx, md->fy,
                      md->torque, md->driven, md->bi, md->bj, md->states, md->du_n, md->du_s,
                      md->cfx, md->cfy, md->cfs};
    for (size_t k = 0; k < sizeof blocks / sizeof blocks[0]; ++k) free(blocks[k]);
}

int main(int argc, char **argv) {
    if (argc != 4) {
        fprintf(stderr, "usage: %s MODEL STEPS EVERY\n", argv[0]);
        return 2;
    }
    if (dembond_abi_version() != DEMBOND_ABI_VERSION) {
        fprintf(stderr, "dembond ABI mismatch\n");
        return 1;
    }
    Model md;
    memset(&md, 0, sizeof md);
    if (read_model(argv[1], &md)) {
        free_model(&md);
        return 1;
    }
    const long steps = strtol(argv[2], NULL, 10), every = strtol(argv[3], NULL, 10);
    int failed = bonds(&md, 0);
    if (!failed) printf("%d %.17g %.17g\n", 0, 0.0, grip_force(&md));
    for (long step = 1; step <= steps && !failed; ++step) {
        motion(&md);
        failed = bonds(&md, 1);
        if (!failed && (step % every == 0 || step == steps))
            printf("%ld %.17g %.17g\n", step, 2.0 * md.velocity * (double)step * md.dt,
                   grip_force(&md));
    }
    free_model(&md);
    return failed;
}
