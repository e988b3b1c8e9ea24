#include "fix_dembond_history.h"

#include "atom.h"
#include "error.h"
#include "memory.h"

#include "dembond.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

/* fix ID all DEMBOND/HISTORY  (created by bond_style dembond; not meant for input scripts) */
FixDembondHistory::FixDembondHistory(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), generation(0), moves(0), nslot(0), hist(nullptr)
{
  if (narg != 3) error->all(FLERR, "Illegal fix DEMBOND/HISTORY command");
  if (!atom->molecular) error->all(FLERR, "fix DEMBOND/HISTORY needs an atom style with bonds");
  nslot = atom->bond_per_atom > 0 ? atom->bond_per_atom : 1;
  restart_peratom = 1;
  create_attribute = 1;
  maxexchange = 1 + nslot * block_len();

  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
}

int FixDembondHistory::setmask()
{
  return PRE_EXCHANGE | POST_RUN;
}

void FixDembondHistory::setup_pre_exchange()
{
  if (sync) sync();
}

void FixDembondHistory::pre_exchange()
{
  if (sync) sync();
}

void FixDembondHistory::post_run()
{
  if (sync) sync();
}

FixDembondHistory::~FixDembondHistory()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(hist);
}

void FixDembondHistory::grow_arrays(int nmax)
{
  memory->grow(hist, nmax, nslot * block_len(), "dembond:history");
  generation++;
}

void FixDembondHistory::copy_arrays(int i, int j, int /*delflag*/)
{
  if (sync) sync();    // before the first atom moves (exchange, sorting, deletion)
  if (i != j) std::memcpy(hist[j], hist[i], sizeof(double) * nslot * block_len());
  generation++;
  moves++;
}

void FixDembondHistory::set_arrays(int i)
{
  std::memset(hist[i], 0, sizeof(double) * nslot * block_len());
  generation++;
}

int FixDembondHistory::used(int i) const
{
  int n = 0;
  for (int k = 0; k < nslot; k++)
    if (block(i, k)[0] != 0.0) n++;
  return n;
}

/* exchange: [count, count blocks] */
int FixDembondHistory::pack_exchange(int i, double *buf)
{
  if (sync) sync();    // already done in pre_exchange; a no-op then
  const int len = block_len();
  int m = 1, count = 0;
  for (int k = 0; k < nslot; k++) {
    const double *b = block(i, k);
    if (b[0] == 0.0) continue;
    std::memcpy(buf + m, b, sizeof(double) * len);
    m += len;
    count++;
  }
  buf[0] = count;
  return m;
}

int FixDembondHistory::unpack_exchange(int nlocal, double *buf)
{
  const int len = block_len();
  const int count = static_cast<int>(buf[0]);
  if (count > nslot) error->one(FLERR, "dembond: bond history larger than bond_per_atom");
  set_arrays(nlocal);
  std::memcpy(hist[nlocal], buf + 1, sizeof(double) * count * len);
  generation++;
  moves++;
  return 1 + count * len;
}

/* restart: [total length, count, count blocks] */
int FixDembondHistory::pack_restart(int i, double *buf)
{
  if (sync) sync();    // a no-op after the first atom
  const int m = pack_exchange(i, buf + 1);
  buf[0] = m + 1;
  return m + 1;
}

void FixDembondHistory::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  unpack_exchange(nlocal, &extra[nlocal][m]);
}

int FixDembondHistory::size_restart(int i)
{
  if (sync) sync();
  return 2 + used(i) * block_len();
}

int FixDembondHistory::maxsize_restart()
{
  return 2 + nslot * block_len();
}

double FixDembondHistory::memory_usage()
{
  return (double) atom->nmax * nslot * block_len() * sizeof(double);
}

int FixDembondHistory::index_of(int i, tagint partner) const
{
  const double p = (double) partner;
  for (int k = 0; k < nslot; k++)
    if (block(i, k)[0] == p) return k;
  return -1;
}

double *FixDembondHistory::find(int i, tagint partner) const
{
  const double p = (double) partner;
  for (int k = 0; k < nslot; k++) {
    double *b = block(i, k);
    if (b[0] == p) return b;
  }
  return nullptr;
}

double *FixDembondHistory::claim(int i, tagint partner, int type)
{
  double *b = find(i, partner);
  if (b) return b;
  // a free slot, else one whose partner is no longer bonded to i (a deleted bond)
  double *free_block = nullptr;
  for (int k = 0; k < nslot && !free_block; k++)
    if (block(i, k)[0] == 0.0) free_block = block(i, k);
  for (int k = 0; k < nslot && !free_block; k++) {
    double *c = block(i, k);
    bool bonded = false;
    for (int m = 0; m < atom->num_bond[i]; m++)
      if ((double) atom->bond_atom[i][m] == c[0]) bonded = true;
    if (!bonded) free_block = c;
  }
  if (!free_block) error->one(FLERR, "dembond: no free bond history slot for atom {}", atom->tag[i]);
  std::memset(free_block, 0, sizeof(double) * block_len());
  generation++;
  free_block[0] = (double) partner;
  free_block[1] = type;
  return free_block;
}
