#include "fix_dembond_history.h"

#include "atom.h"
#include "error.h"
#include "memory.h"
#include "utils.h"

#include "dembond.h"

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;

/* fix ID all DEMBOND/HISTORY  (created by bond_style dembond; not meant for input scripts) */
FixDembondHistory::FixDembondHistory(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), data_atoms_read(0), generation(0), moves(0), nslot(0), hist(nullptr)
{
  if (narg != 3) error->all(FLERR, "Illegal fix DEMBOND/HISTORY command");
  if (!atom->molecular) error->all(FLERR, "fix DEMBOND/HISTORY needs an atom style with bonds");
  nslot = atom->bond_per_atom > 0 ? atom->bond_per_atom : 1;
  restart_peratom = 1;
  wd_section = 1;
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

/* write_data: one row per local atom, [tag, count, count blocks], padded to the widest row. The
   block is packed as a whole by its width (block_len()), whatever it holds. */
void FixDembondHistory::write_data_section_size(int /*mth*/, int &nx, int &ny)
{
  if (sync) sync();
  nx = atom->nlocal;
  ny = 2 + nslot * block_len();
}

/* write_data leaves out the bonds of type 0 (broken with break yes): their blocks are written
   with the type negated, so that they are known for broken bonds, not deleted ones, when read. */
void FixDembondHistory::write_data_section_pack(int /*mth*/, double **buf)
{
  const int len = block_len();
  for (int i = 0; i < atom->nlocal; i++) {
    buf[i][0] = (double) atom->tag[i];
    buf[i][1] = 0.0;
    pack_exchange(i, &buf[i][1]);    // [count, blocks]
    const int count = static_cast<int>(buf[i][1]);
    for (int k = 0; k < count; k++) {
      double *b = &buf[i][2 + k * len];
      for (int m = 0; m < atom->num_bond[i]; m++)
        if ((double) atom->bond_atom[i][m] == b[0] && atom->bond_type[i][m] == 0 && b[1] > 0.0)
          b[1] = -b[1];
    }
  }
}

void FixDembondHistory::write_data_section_keyword(int /*mth*/, FILE *fp)
{
  fmt::print(fp, "\n{}\n\n", SECTION);
}

/* Every value in its shortest form that strtod reads back as the same double. */
void FixDembondHistory::write_data_section(int /*mth*/, FILE *fp, int n, double **buf, int /*index*/)
{
  const int len = block_len();
  for (int r = 0; r < n; r++) {
    const int count = static_cast<int>(buf[r][1]);
    fmt::print(fp, "{} {}", static_cast<tagint>(buf[r][0]), count);
    for (int k = 0; k < count * len; k++) fmt::print(fp, " {}", buf[r][2 + k]);
    fmt::print(fp, "\n");
  }
}

bigint FixDembondHistory::read_data_skip_lines(char * /*keyword*/)
{
  return atom->natoms;    // one line per atom
}

/* The lines of the section (from dembond/read_data; read_data's own reader cuts lines at 255
   characters, shorter than an atom with bonds); each rank keeps those of its atoms. A line of another
   block width (another plugin build) or with more blocks than bond_per_atom stops the read. */
void FixDembondHistory::read_data_section(char * /*keyword*/, int n, char *buf, tagint id_offset)
{
  const int len = block_len();
  char *line = buf;
  for (int r = 0; r < n && line && *line; r++) {
    char *end = strchr(line, '\n');
    if (end) *end = '\0';
    std::vector<double> v;
    char *p = line, *q = nullptr;
    for (double x = std::strtod(p, &q); q != p; x = std::strtod(p, &q)) {
      v.push_back(x);
      p = q;
    }
    const int count = v.size() >= 2 ? static_cast<int>(v[1]) : -1;
    if (count < 0 || (int) v.size() != 2 + count * len)
      error->one(FLERR, "fix DEMBOND/HISTORY: data line '{:.60}' is not 'tag count' and count "
                        "blocks of {} values (written by a plugin with another block width?)",
                 line, len);
    const tagint tag = static_cast<tagint>(v[0]) + id_offset;
    const int i = (tag >= 1 && tag <= atom->map_tag_max) ? atom->map(tag) : -1;
    if (i >= 0 && i < atom->nlocal) {
      if (count > nslot)
        error->one(FLERR, "fix DEMBOND/HISTORY: atom {} has {} bond states, bond_per_atom is {}",
                   tag, count, nslot);
      std::memset(hist[i], 0, sizeof(double) * nslot * len);
      for (int k = 0; k < count; k++) {
        double *b = block(i, k);
        std::memcpy(b, &v[2 + k * len], sizeof(double) * len);
        if (b[0] != 0.0) b[0] += (double) id_offset;
      }
      data_atoms_read++;
    }
    line = end ? end + 1 : nullptr;
  }
  generation++;
  moves++;
}
