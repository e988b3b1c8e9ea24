/* The C ABI's cost per call, as a host that calls it once per bond and step pays it: each entry
 * below over NB exponential-softening bonds for STEPS steps, in every library given (dlopen'ed,
 * so that two builds run side by side in one process, in interleaved rounds; the best round of
 * each is printed). Modes: elastic (bonds held in the elastic range, opening and closing by 1 pm
 * in turns of 50 steps, as abi_cost.c of the LIGGGHTS plugin) and softening (bonds pulled past
 * u_e first, then opened by 1 pm a step). Under valgrind --tool=callgrind each mode's loop is
 * dumped on its own (CALLGRIND_DUMP_STATS_AT), so Ir of a dump / calls is the instructions per
 * call (the loop's own few included; the "loop only" mode shows them). scripts/abi_calls.sh
 * builds it and runs both. Only the first two libraries get the ratio column.
 *   cc -O2 benches/abi_calls.c -Iinclude -ldl -o target/abi_calls/abi_calls
 *   target/abi_calls/abi_calls [-n BONDS] [-s STEPS] [-r ROUNDS] [-m MODE] LIB.so [LIB.so ...]
 */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#else
#define CALLGRIND_ZERO_STATS
#define CALLGRIND_DUMP_STATS_AT(s) ((void) (s))
#endif

#include "dembond.h"

typedef DembondStatus (*create_fn)(const DembondLawParams *, const DembondGeometry *, double *);
typedef DembondStatus (*upd2_fn)(const DembondLawParams *, double *, double, double, DembondResponse *);
typedef DembondStatus (*upd3_fn)(const DembondLawParams *, double *, double, const double *, DembondResponse *);
typedef DembondStatus (*batch_fn)(const DembondLawParams *, size_t, double *, const double *, const double *,
                                  DembondResponse *, size_t *);
typedef DembondStatus (*proj_fn)(const DembondLawParams *, double *, const double *);
typedef DembondStatus (*proj_batch_fn)(const DembondLawParams *, size_t, double *, const double *, size_t *);
typedef DembondStatus (*fused3_fn)(const DembondLawParams *, double *, const double *, double, const double *,
                                  DembondResponse *);

struct lib {
  const char *path;
  create_fn create;
  upd2_fn update_2d;
  upd3_fn update_3d;
  batch_fn batch_2d, batch_3d;
  proj_fn project;
  proj_batch_fn project_batch; /* optional: absent from older builds */
  fused3_fn project_update_3d;     /* optional */
  double best[32];
};

static int nb = 12000, steps = 200;
static double (*states)[DEMBOND_STATE_LEN];
static double *dn, *ds, *normals;
static DembondResponse *resp;
static DembondLawParams law2d, law3d;

static void *need(void *h, const char *lib, const char *name)
{
  void *f = dlsym(h, name);
  if (!f) {
    fprintf(stderr, "abi_calls: %s lacks %s\n", lib, name);
    exit(1);
  }
  return f;
}

static void open_lib(struct lib *l)
{
  void *h = dlopen(l->path, RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    fprintf(stderr, "abi_calls: %s\n", dlerror());
    exit(1);
  }
  l->create = (create_fn) need(h, l->path, "dembond_bond_create");
  l->update_2d = (upd2_fn) need(h, l->path, "dembond_bond_update_2d");
  l->update_3d = (upd3_fn) need(h, l->path, "dembond_bond_update_3d");
  l->batch_2d = (batch_fn) need(h, l->path, "dembond_bond_update_batch_2d");
  l->batch_3d = (batch_fn) need(h, l->path, "dembond_bond_update_batch_3d");
  l->project = (proj_fn) need(h, l->path, "dembond_bond_project_shear");
  l->project_batch = (proj_batch_fn) dlsym(h, "dembond_bond_project_shear_batch");
  l->project_update_3d = (fused3_fn) dlsym(h, "dembond_bond_project_update_3d");
  for (int m = 0; m < 32; m++) l->best[m] = 1e300;
}

static void check(DembondStatus st, const char *what)
{
  if (st != DEMBOND_STATUS_OK) {
    fprintf(stderr, "abi_calls: %s failed with status %d\n", what, (int) st);
    exit(1);
  }
}

/* Fresh bonds: 2D disks or 3D spheres, the softening ones pulled 1.5 u_e open. */
static void setup(const struct lib *l, int dim, int softening)
{
  const DembondLawParams *p = dim == 2 ? &law2d : &law3d;
  DembondGeometry g;
  memset(&g, 0, sizeof g);
  g.radius_1 = g.radius_2 = 5e-3;
  g.area_kind = dim == 2 ? DEMBOND_AREA_KIND_DISK2D : DEMBOND_AREA_KIND_SPHERE;
  g.thickness = dim == 2 ? 1.0 : 0.0;
  const double s0[3] = {0, 0, 0};
  const double u_e = p->tensile_strength / p->kn; /* strengths given as forces */
  for (int b = 0; b < nb; b++) {
    check(l->create(p, &g, states[b]), "create");
    if (softening) {
      if (dim == 2) check(l->update_2d(p, states[b], -1.5 * u_e, 0.0, NULL), "pull");
      else check(l->update_3d(p, states[b], -1.5 * u_e, s0, NULL), "pull");
    }
  }
}

static double du_n_at(int k, int softening) { return softening ? -1e-12 : (k / 50) % 2 ? 1e-12 : -1e-12; }

enum { LOOP, U3E, U3R, U3S, PROJ, PROJ_U3, FUSED_U3, PROJ_BATCH, B3E, B3S, U2E, U2S, B2E, B2S, NMODES };
static const char *names[NMODES] = {
    "loop only",          "update_3d elastic",   "update_3d elastic, response", "update_3d softening",
    "project_shear",      "project + update_3d", "project_update_3d",              "project_shear_batch /bond",
    "batch_3d elastic /bond", "batch_3d softening /bond", "update_2d elastic", "update_2d softening",
    "batch_2d elastic /bond", "batch_2d softening /bond"};
static const int dims[NMODES] = {3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 2, 2, 2, 2};
static const int soft[NMODES] = {0, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 1, 0, 1};

static volatile int sink;
static __attribute__((noinline)) DembondStatus nothing(const DembondLawParams *p, double *s, double d,
                                                       const double *v, DembondResponse *o)
{
  (void) p, (void) d, (void) v, (void) o;
  sink = (int) s[0];
  return DEMBOND_STATUS_OK;
}

/* One mode's loop; false when the library lacks the entry. */
static int run_mode(const struct lib *l, int m)
{
  const DembondLawParams *p = dims[m] == 2 ? &law2d : &law3d;
  const double du_s[3] = {1e-12, -2e-12, 0.5e-12};
  const double n[3] = {2.0 / 7, 3.0 / 7, 6.0 / 7};
  if ((m == FUSED_U3 && !l->project_update_3d) || (m == PROJ_BATCH && !l->project_batch)) return 0;
  for (int k = 0; k < steps; k++) {
    const double u = du_n_at(k, soft[m]);
    switch (m) {
    case LOOP:
      for (int i = 0; i < nb; i++) check(nothing(p, states[i], u, du_s, NULL), "nothing");
      break;
    case U3E:
    case U3S:
      for (int i = 0; i < nb; i++) check(l->update_3d(p, states[i], u, du_s, NULL), "update_3d");
      break;
    case U3R:
      for (int i = 0; i < nb; i++) check(l->update_3d(p, states[i], u, du_s, &resp[0]), "update_3d");
      break;
    case PROJ:
      for (int i = 0; i < nb; i++) check(l->project(p, states[i], n), "project_shear");
      break;
    case PROJ_U3:
      for (int i = 0; i < nb; i++) {
        check(l->project(p, states[i], n), "project_shear");
        check(l->update_3d(p, states[i], u, du_s, NULL), "update_3d");
      }
      break;
    case FUSED_U3:
      for (int i = 0; i < nb; i++) check(l->project_update_3d(p, states[i], n, u, du_s, NULL), "project_update_3d");
      break;
    case PROJ_BATCH:
      check(l->project_batch(p, (size_t) nb, &states[0][0], normals, NULL), "project_shear_batch");
      break;
    case B3E:
    case B3S:
    case B2E:
    case B2S:
      for (int i = 0; i < nb; i++) dn[i] = u;
      check((dims[m] == 2 ? l->batch_2d : l->batch_3d)(p, (size_t) nb, &states[0][0], dn, ds, NULL, NULL),
            "batch");
      break;
    case U2E:
    case U2S:
      for (int i = 0; i < nb; i++) check(l->update_2d(p, states[i], u, du_s[0], NULL), "update_2d");
      break;
    }
  }
  return 1;
}

int main(int argc, char **argv)
{
  int rounds = 3, only = -1, nlibs = 0;
  struct lib libs[8];
  for (int a = 1; a < argc; a++) {
    if (!strcmp(argv[a], "-n") && a + 1 < argc) nb = atoi(argv[++a]);
    else if (!strcmp(argv[a], "-s") && a + 1 < argc) steps = atoi(argv[++a]);
    else if (!strcmp(argv[a], "-r") && a + 1 < argc) rounds = atoi(argv[++a]);
    else if (!strcmp(argv[a], "-m") && a + 1 < argc) {
      const char *want = argv[++a];
      for (int m = 0; m < NMODES; m++)
        if (!strcmp(names[m], want)) only = m;
      if (only < 0) {
        fprintf(stderr, "abi_calls: unknown mode '%s'\n", want);
        return 2;
      }
    } else if (nlibs < 8) libs[nlibs++].path = argv[a];
  }
  if (!nlibs) {
    fprintf(stderr, "usage: abi_calls [-n BONDS] [-s STEPS] [-r ROUNDS] [-m MODE] LIB.so [LIB.so ...]\n");
    return 2;
  }
  states = calloc((size_t) nb, sizeof *states);
  dn = calloc((size_t) nb, sizeof *dn);
  ds = calloc((size_t) nb * 3, sizeof *ds);
  normals = calloc((size_t) nb * 3, sizeof *normals);
  resp = calloc(1, sizeof *resp);
  for (int i = 0; i < nb; i++) {
    ds[3 * i] = 1e-12, ds[3 * i + 1] = -2e-12, ds[3 * i + 2] = 0.5e-12;
    normals[3 * i] = 2.0 / 7, normals[3 * i + 1] = 3.0 / 7, normals[3 * i + 2] = 6.0 / 7;
  }
  /* The batch_2d modes read du_s as one value a bond: the first nb of ds, 1e-12, -2e-12, ... */
  memset(&law3d, 0, sizeof law3d);
  law3d.law = DEMBOND_LAW_KIND_EXPONENTIAL_SOFTENING;
  law3d.strength_unit = DEMBOND_STRENGTH_UNIT_FORCE;
  law3d.kn = 33e9, law3d.ks = 16.5e9, law3d.tensile_strength = 35e3, law3d.shear_strength = 35e3;
  law3d.friction = 0.5, law3d.fracture_energy = 2500;
  law2d = law3d;
  law2d.fracture_energy = 25.0;
  for (int i = 0; i < nlibs; i++) open_lib(&libs[i]);
  printf("# abi_calls: %d bonds x %d steps, best of %d rounds, ns per call (per bond in a batch)\n", nb, steps,
         rounds);
  for (int r = 0; r < rounds; r++)
    for (int m = 0; m < NMODES; m++) {
      if (only >= 0 && m != only) continue;
      for (int i = 0; i < nlibs; i++) {
        setup(&libs[i], dims[m], soft[m]);
        struct timespec a, b;
        CALLGRIND_ZERO_STATS;
        clock_gettime(CLOCK_MONOTONIC, &a);
        const int ran = run_mode(&libs[i], m);
        clock_gettime(CLOCK_MONOTONIC, &b);
        char dump[96];
        snprintf(dump, sizeof dump, "lib%d %s", i, names[m]);
        CALLGRIND_DUMP_STATS_AT(dump);
        const double ns = ((b.tv_sec - a.tv_sec) * 1e9 + (b.tv_nsec - a.tv_nsec)) / ((double) nb * steps);
        if (ran && ns < libs[i].best[m]) libs[i].best[m] = ns;
      }
    }
  printf("%-28s", "mode");
  for (int i = 0; i < nlibs; i++) printf(" %10s%d", "lib", i);
  printf(nlibs > 1 ? " %10s\n" : "\n", "lib1/lib0");
  for (int m = 0; m < NMODES; m++) {
    if (only >= 0 && m != only) continue;
    printf("%-28s", names[m]);
    for (int i = 0; i < nlibs; i++)
      if (libs[i].best[m] < 1e300) printf(" %11.2f", libs[i].best[m]);
      else printf(" %11s", "n/a");
    if (nlibs > 1 && libs[0].best[m] < 1e300 && libs[1].best[m] < 1e300)
      printf(" %10.3f", libs[1].best[m] / libs[0].best[m]);
    else if (nlibs > 1)
      printf(" %10s", "n/a");
    printf("\n");
  }
  for (int i = 0; i < nlibs; i++) printf("# lib%d: %s\n", i, libs[i].path);
  return 0;
}
