/* fix ID group dembond/cd [damping ALPHA] [driven yes|no] [inertia disk|sphere]
 *
 * The bundled driver's law of motion (crates/engine/src/model/) for 2D disks (and, per degree of
 * freedom, 3D spheres: inertia sphere, the 3D default): central differences
 * (leapfrog: v(t+dt/2) = v(t-dt/2) + (F + F_d)/m dt, x += v dt) with PFC's local non-viscous
 * damping F_d = -ALPHA |F| sign(v) per degree of freedom (rotation included). LAMMPS has no such
 * damping built in. `driven yes`: translation at the atom's velocity, rotation fixed (grips).
 * Global scalar: the energy the damping forces removed since the fix was defined (J, positive
 * when they dissipate), summed over the group and the runs, kept in restart files. */
#ifndef DEMBOND_FIX_DEMBOND_CD_H
#define DEMBOND_FIX_DEMBOND_CD_H

#include "fix.h"

namespace LAMMPS_NS {

class FixDembondCD : public Fix {
 public:
  FixDembondCD(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void initial_integrate(int) override;
  void end_of_step() override;
  void post_run() override;
  double compute_scalar() override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 private:
  double alpha, inertia_factor;
  double damping_work;     // this rank's part since the last reduction
  double damping_total;    // the sum over ranks of the parts reduced so far (same on every rank)
  void reduce();
  int driven;
};

}    // namespace LAMMPS_NS

#endif
