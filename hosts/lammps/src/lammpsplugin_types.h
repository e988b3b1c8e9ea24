/* The plugin registration record that LAMMPS' PLUGIN package reads (the C interface of its
 * lammpsplugin.h, which the PyPI wheel does not ship). Declared here from the documented
 * interface: a plugin exports `lammpsplugin_init(lmp, handle, regfunc)` and calls
 * `regfunc(&record, lmp)` once per style it adds. */
#ifndef DEMBOND_LAMMPSPLUGIN_TYPES_H
#define DEMBOND_LAMMPSPLUGIN_TYPES_H

extern "C" {
typedef void *(dembond_lmp_factory1)(void *);                 /* pair, bond, ... : f(lmp) */
typedef void *(dembond_lmp_factory2)(void *, int, char **);   /* fix, compute: f(lmp, narg, arg) */

typedef struct {
  const char *version; /* LAMMPS version string the plugin was built for */
  const char *style;   /* "bond", "fix", "compute", ... */
  const char *name;    /* the style name used in input scripts */
  const char *info;
  const char *author;
  union {
    dembond_lmp_factory1 *v1;
    dembond_lmp_factory2 *v2;
  } creator;
  void *handle; /* the dlopen handle LAMMPS passed to lammpsplugin_init */
} dembond_lmp_plugin_t;

typedef void (*dembond_lmp_regfunc)(dembond_lmp_plugin_t *, void *);

void lammpsplugin_init(void *lmp, void *handle, void *regfunc);
}

#endif
