/* fix ID group dembond/cd [damping ALPHA] [driven yes|no] [inertia disk|sphere]
 *
 * The bundled driver's law of motion (crates/engine/src/model/) for 2D disks (and, per degree of
 * freedom, 3D spheres: inertia sphere, the 3D default): central differences
 * (leapfrog: v(t+dt/2) = v(t-dt/2) + (F + F_d)/m dt, x += v dt) with PFC's local non-viscous
 * damping F_d = -ALPHA |F| sign(v) per degree of freedom (rotation included). LAMMPS has no such
 * damping built in. `driven yes`: translation at the atom's velocity, rotation fixed (grips).
 * Global scalar: the work done by the damping forces so far (J), summed over the group. */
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
  double compute_scalar() override;

 private:
  double alpha, inertia_factor, damping_work;
  int driven;
};

}    // namespace LAMMPS_NS

#endif
