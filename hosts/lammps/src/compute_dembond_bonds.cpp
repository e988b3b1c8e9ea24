#include "compute_dembond_bonds.h"

#include "atom.h"
#include "bond_dembond.h"
#include "error.h"
#include "fix_dembond_history.h"
#include "force.h"
#include "update.h"

#include <mpi.h>

using namespace LAMMPS_NS;

static constexpr int NVEC = 8;

ComputeDembondBonds::ComputeDembondBonds(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), bond(nullptr)
{
  if (narg != 3) error->all(FLERR, "Illegal compute dembond/bonds command");
  vector_flag = 1;
  size_vector = NVEC;
  extvector = 1;
  vector = new double[NVEC];
}

ComputeDembondBonds::~ComputeDembondBonds()
{
  delete[] vector;
}

void ComputeDembondBonds::init()
{
  bond = dynamic_cast<BondDembond *>(force->bond_match("dembond"));
  if (!bond) error->all(FLERR, "compute dembond/bonds needs bond_style dembond");
}

void ComputeDembondBonds::compute_vector()
{
  invoked_vector = update->ntimestep;
  double local[NVEC] = {0.0};
  FixDembondHistory *h = bond->history;
  if (h) {
    bond->sync();
    const tagint *tag = atom->tag;
    constexpr int S = FixDembondHistory::STATE_OFFSET;
    for (int i = 0; i < atom->nlocal; i++)
      for (int k = 0; k < h->slots(); k++) {
        const double *b = h->block(i, k);
        // each bond once: the copy held by its atom of smaller tag
        if (b[0] == 0.0 || b[0] < (double) tag[i] || b[S + DEMBOND_SLOT_TAG] == 0.0) continue;
        const int type = (int) b[1];
        const double *s = b + S;
        const double f_n = s[DEMBOND_SLOT_FORCE_NORMAL];
        const double *fs = s + DEMBOND_SLOT_FORCE_SHEAR;    // 2D: components 1 and 2 are 0
        const double fs2 = fs[0] * fs[0] + fs[1] * fs[1] + fs[2] * fs[2];
        local[0] += 1.0;
        if (s[DEMBOND_SLOT_BROKEN] != 0.0) local[1] += 1.0;
        else if (s[DEMBOND_SLOT_DAMAGE] > 0.0) local[2] += 1.0;
        local[3] += 0.5 * f_n * f_n / bond->params[type].kn + 0.5 * fs2 / bond->params[type].ks;
        local[4] += s[DEMBOND_SLOT_DISSIPATED_NORMAL] + s[DEMBOND_SLOT_DISSIPATED_SHEAR];
        local[5] += s[DEMBOND_SLOT_DISSIPATED_NORMAL];
        local[6] += s[DEMBOND_SLOT_DISSIPATED_SHEAR];
        local[7] += s[DEMBOND_SLOT_FRICTION_WORK];
      }
  }
  MPI_Allreduce(local, vector, NVEC, MPI_DOUBLE, MPI_SUM, world);
}
