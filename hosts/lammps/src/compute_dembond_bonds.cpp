#include "compute_dembond_bonds.h"

#include "atom.h"
#include "bond_dembond.h"
#include "error.h"
#include "fix_dembond_history.h"
#include "force.h"
#include "update.h"

#include <cmath>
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

// Adds one bond's state to the totals.
static void tally(double *local, const double *s, const DembondLawParams &p)
{
  const double f_n = s[DEMBOND_SLOT_FORCE_NORMAL];
  const double *fs = s + DEMBOND_SLOT_FORCE_SHEAR;    // 2D: components 1 and 2 are 0
  const double fs2 = fs[0] * fs[0] + fs[1] * fs[1] + fs[2] * fs[2];
  local[0] += 1.0;
  if (s[DEMBOND_SLOT_BROKEN] != 0.0) local[1] += 1.0;
  else if (s[DEMBOND_SLOT_DAMAGE] > 0.0) local[2] += 1.0;
  local[3] += 0.5 * f_n * f_n / p.kn + 0.5 * fs2 / p.ks;
  local[4] += s[DEMBOND_SLOT_DISSIPATED_NORMAL] + s[DEMBOND_SLOT_DISSIPATED_SHEAR];
  local[5] += s[DEMBOND_SLOT_DISSIPATED_NORMAL];
  local[6] += s[DEMBOND_SLOT_DISSIPATED_SHEAR];
  local[7] += s[DEMBOND_SLOT_FRICTION_WORK];
}

/* Each bond once (at its atom of smaller tag), both atoms in the group: a bond of the atoms' bond
   lists of type > 0, or of type 0 whose state is broken (break yes), and a broken bond that
   write_data left out (its block's type negated, read back by dembond/read_data). A bond turned
   off by delete_bonds (type < 0) or removed is not counted, though its block may remain. A
   partner beyond the ghost cutoff (a broken bond whose atoms drifted apart) has no known group:
   its bond is counted in group all only. */
void ComputeDembondBonds::compute_vector()
{
  invoked_vector = update->ntimestep;
  double local[NVEC] = {0.0};
  FixDembondHistory *h = bond->history;
  if (h) {
    bond->sync();
    const tagint *tag = atom->tag;
    const int *mask = atom->mask;
    constexpr int S = FixDembondHistory::STATE_OFFSET;
    auto in_group = [&](tagint partner) {
      const int j = (partner >= 1 && partner <= atom->map_tag_max) ? atom->map(partner) : -1;
      return j >= 0 ? (mask[j] & groupbit) != 0 : igroup == 0;
    };
    for (int i = 0; i < atom->nlocal; i++) {
      if (!(mask[i] & groupbit)) continue;
      for (int m = 0; m < atom->num_bond[i]; m++) {
        const tagint partner = atom->bond_atom[i][m];
        if (partner < tag[i] || !in_group(partner)) continue;
        const double *b = h->find(i, partner);
        const int listed = atom->bond_type[i][m];
        if (!b || b[S + DEMBOND_SLOT_TAG] == 0.0 || listed < 0) continue;
        if (listed == 0 && b[S + DEMBOND_SLOT_BROKEN] == 0.0) continue;
        tally(local, b + S, bond->params[(int) std::fabs(b[1])]);
      }
      for (int k = 0; k < h->slots(); k++) {
        const double *b = h->block(i, k);
        if (!(b[1] < 0.0) || b[0] < (double) tag[i] || b[S + DEMBOND_SLOT_TAG] == 0.0) continue;
        bool listed = false;
        for (int m = 0; m < atom->num_bond[i]; m++)
          if ((double) atom->bond_atom[i][m] == b[0]) listed = true;
        if (listed || !in_group((tagint) b[0])) continue;
        tally(local, b + S, bond->params[(int) -b[1]]);
      }
    }
  }
  MPI_Allreduce(local, vector, NVEC, MPI_DOUBLE, MPI_SUM, world);
}
