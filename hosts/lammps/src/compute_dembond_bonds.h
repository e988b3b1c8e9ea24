/* compute ID all dembond/bonds
 * Global vector over all dembond bonds (each counted once, broken ones included):
 *   [1] bonds, [2] broken, [3] softened (0 < D_f, intact), [4] elastic energy U (J),
 *   [5] dissipated fracture energy G_micro (J), [6] its normal part, [7] its shear part,
 *   [8] friction work (J). */
#ifndef DEMBOND_COMPUTE_DEMBOND_BONDS_H
#define DEMBOND_COMPUTE_DEMBOND_BONDS_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeDembondBonds : public Compute {
 public:
  ComputeDembondBonds(class LAMMPS *, int, char **);
  ~ComputeDembondBonds() override;
  void init() override;
  void compute_vector() override;

 private:
  class BondDembond *bond;
};

}    // namespace LAMMPS_NS

#endif
