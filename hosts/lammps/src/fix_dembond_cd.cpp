#include "fix_dembond_cd.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "output.h"
#include "update.h"

#include <cmath>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;
using namespace FixConst;

FixDembondCD::FixDembondCD(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), alpha(0.0), inertia_factor(domain->dimension == 3 ? 0.4 : 0.5),
    damping_work(0.0), damping_total(0.0), driven(0)
{
  int iarg = 3;
  while (iarg < narg) {
    if (iarg + 1 >= narg) error->all(FLERR, "fix dembond/cd: keyword {} needs a value", arg[iarg]);
    if (strcmp(arg[iarg], "damping") == 0) {
      alpha = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (alpha < 0.0 || alpha >= 1.0) error->all(FLERR, "fix dembond/cd: damping must be in [0, 1)");
    } else if (strcmp(arg[iarg], "driven") == 0) {
      driven = utils::logical(FLERR, arg[iarg + 1], false, lmp);
    } else if (strcmp(arg[iarg], "inertia") == 0) {
      if (strcmp(arg[iarg + 1], "disk") == 0) {
        if (domain->dimension == 3)
          error->all(FLERR, "fix dembond/cd: inertia disk is for 2D (dimension 2); 3D atoms are "
                            "spheres (inertia sphere, the default there)");
        inertia_factor = 0.5;
      }
      else if (strcmp(arg[iarg + 1], "sphere") == 0) inertia_factor = 0.4;
      else error->all(FLERR, "fix dembond/cd: inertia must be disk or sphere");
    } else
      error->all(FLERR, "fix dembond/cd: unknown keyword {}", arg[iarg]);
    iarg += 2;
  }
  time_integrate = 1;
  scalar_flag = 1;
  global_freq = 1;
  extscalar = 1;
  restart_global = 1;
  nevery = 1;
}

int FixDembondCD::setmask()
{
  return INITIAL_INTEGRATE | END_OF_STEP | POST_RUN;
}

void FixDembondCD::init()
{
  if (!atom->rmass_flag || !atom->radius_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "fix dembond/cd needs per-atom mass, radius, omega and torque (atom_style sphere)");
}

/* Exactly the arithmetic of Model::motion in crates/engine/src/model/, so that a LAMMPS run on a
   packing exported by the driver follows the same trajectory; in 3D the same per degree of
   freedom (three translations, three rotations about the axes, I = 2/5 m r^2). */
void FixDembondCD::initial_integrate(int /*vflag*/)
{
  double **x = atom->x, **v = atom->v, **f = atom->f, **omega = atom->omega, **torque = atom->torque;
  const double *rmass = atom->rmass, *radius = atom->radius;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;
  const int dim = domain->dimension;
  double work = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (driven) {
      for (int d = 0; d < dim; d++) x[i][d] += v[i][d] * dt;
      continue;
    }
    const double m = rmass[i];
    const double step_per_mass = dt / m;   // as the bundled driver: the same arithmetic
    for (int d = 0; d < dim; d++) {
      const double fd_ = f[i][d], vel = v[i][d];
      const double fd = -alpha * std::fabs(fd_) * std::copysign(1.0, vel) * (double) (vel != 0.0);
      const double v_new = vel + (fd_ + fd) * step_per_mass;
      work -= fd * 0.5 * (vel + v_new) * dt;
      v[i][d] = v_new;
      x[i][d] += v_new * dt;
    }
    const double inertia = inertia_factor * m * radius[i] * radius[i];
    for (int d = dim == 3 ? 0 : 2; d < 3; d++) {
      const double t = torque[i][d], om = omega[i][d];
      const double td = -alpha * std::fabs(t) * std::copysign(1.0, om) * (double) (om != 0.0);
      const double w_new = om + (t + td) * (dt / inertia);
      work -= td * 0.5 * (om + w_new) * dt;
      omega[i][d] = w_new;
    }
  }
  damping_work += work;    // this rank's part; summed over ranks in compute_scalar()
}

/* The ranks' parts into the total, on every rank: before a restart file is written (by rank 0
   alone, at the end of a step) and at the end of each run. */
void FixDembondCD::reduce()
{
  double sum = 0.0;
  MPI_Allreduce(&damping_work, &sum, 1, MPI_DOUBLE, MPI_SUM, world);
  damping_total += sum;
  damping_work = 0.0;
}

void FixDembondCD::end_of_step()
{
  if (output && output->next_restart == update->ntimestep) reduce();
}

void FixDembondCD::post_run()
{
  reduce();
}

double FixDembondCD::compute_scalar()
{
  double sum = 0.0;
  MPI_Allreduce(&damping_work, &sum, 1, MPI_DOUBLE, MPI_SUM, world);
  return damping_total + sum;
}

/* Global restart state: [1, the damping energy so far]; restored to a fix of the same ID. */
void FixDembondCD::write_restart(FILE *fp)
{
  const double list[2] = {1.0, damping_total};
  const int size = sizeof(list);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), 2, fp);
}

void FixDembondCD::restart(char *buf)
{
  const double *list = (const double *) buf;
  damping_total = list[1];
  damping_work = 0.0;
}
