/* The library's cost per bond and step as the LIGGGHTS plugin calls it: dembond_bond_update_3d
 * alone, and dembond_bond_project_shear followed by it, over 12,000 exponential bonds (the
 * throughput block's count) held in the elastic range, 200 steps.
 *   cc -O2 hosts/liggghts/bench/abi_cost.c -Iinclude -Ltarget/release -ldembond \
 *      -Wl,-rpath,$PWD/target/release -o target/abi_cost && target/abi_cost
 */
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "dembond.h"

enum { NB = 12000, STEPS = 200 };
static double states[NB][DEMBOND_STATE_LEN];

int main(void)
{
  DembondLawParams p;
  memset(&p, 0, sizeof p);
  if (dembond_law_kind_from_key("exponential_softening", &p.law)) return 1;
  p.kn = 33e9;
  p.ks = 16.5e9;
  p.tensile_strength = 35e3;
  p.shear_strength = 35e3;
  p.friction = 0.5;
  p.fracture_energy = 2500;
  DembondGeometry g;
  memset(&g, 0, sizeof g);
  g.radius_1 = g.radius_2 = 5e-3;
  g.area_kind = DEMBOND_AREA_KIND_SPHERE;
  for (int b = 0; b < NB; b++)
    if (dembond_bond_create(&p, &g, states[b])) return 1;
  const double n[3] = {2.0 / 7, 3.0 / 7, 6.0 / 7}, du_s[3] = {1e-12, -2e-12, 0.5e-12};
  for (int mode = 0; mode < 2; mode++) {
    struct timespec a, b;
    clock_gettime(CLOCK_MONOTONIC, &a);
    for (int k = 0; k < STEPS; k++)
      for (int i = 0; i < NB; i++) {
        if (mode && dembond_bond_project_shear(&p, states[i], n)) return 1;
        /* opening and closing by 1 pm in turns of 50 steps: elastic, as most bonds of a block */
        if (dembond_bond_update_3d(&p, states[i], (k / 50) % 2 ? 1e-12 : -1e-12, du_s, NULL)) return 1;
      }
    clock_gettime(CLOCK_MONOTONIC, &b);
    const double ns = ((b.tv_sec - a.tv_sec) * 1e9 + (b.tv_nsec - a.tv_nsec)) / ((double) NB * STEPS);
    printf("%-28s %6.1f ns per bond and step\n", mode ? "project_shear + update_3d:" : "update_3d alone:", ns);
  }
  return 0;
}
