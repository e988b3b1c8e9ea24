#include "command_dembond_import.h"

#include "atom.h"
#include "bond_dembond.h"
#include "comm.h"
#include "error.h"
#include "fix_dembond_history.h"
#include "force.h"

#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <mpi.h>
#include <sstream>
#include <string>
#include <vector>

using namespace LAMMPS_NS;

static double from_hex(const std::string &h)
{
  const uint64_t u = std::strtoull(h.c_str(), nullptr, 16);
  double x;
  std::memcpy(&x, &u, sizeof x);
  return x;
}

void DembondImport::command(int narg, char **arg)
{
  if (narg != 1 && narg != 3) error->all(FLERR, "Illegal dembond/import command: FILE [tag_offset N]");
  tagint offset = 1;
  if (narg == 3) {
    if (strcmp(arg[1], "tag_offset") != 0) error->all(FLERR, "dembond/import: unknown keyword {}", arg[1]);
    offset = utils::tnumeric(FLERR, arg[2], false, lmp);
  }
  auto bond = dynamic_cast<BondDembond *>(force->bond_match("dembond"));
  if (!bond) error->all(FLERR, "dembond/import needs bond_style dembond");
  bond->ensure_history();
  FixDembondHistory *h = bond->history;
  bond->sync();    // the blocks must hold the current states before some are replaced

  FILE *fp = fopen(arg[0], "r");
  if (!fp) error->one(FLERR, "dembond/import: cannot open {}", arg[0]);
  bigint seen = 0, set_local = 0;
  std::vector<int> copies;              // per bond line: the atom copies set on this rank
  std::vector<long long> names;         // its two particle indices
  char line[4096];
  while (fgets(line, sizeof line, fp)) {
    if (line[0] != 'b' || line[1] != ' ') continue;
    std::istringstream in(line + 2);
    long long a, c;
    in >> a >> c;
    double state[DEMBOND_STATE_LEN];
    for (int k = 0; k < DEMBOND_STATE_LEN; k++) {
      std::string hex;
      if (!(in >> hex))
        error->one(FLERR, "dembond/import: bond line {}-{} of {} holds {} state values, the ABI {} "
                          "state has {}", a, c, arg[0], k, DEMBOND_ABI_VERSION, DEMBOND_STATE_LEN);
      state[k] = from_hex(hex);
    }
    std::string extra;
    if (in >> extra)
      error->one(FLERR, "dembond/import: bond line {}-{} of {} holds more than the {} state values "
                        "of ABI {} (exported by another ABI?)", a, c, arg[0], DEMBOND_STATE_LEN,
                 DEMBOND_ABI_VERSION);
    seen++;
    copies.push_back(0);
    names.push_back(a);
    names.push_back(c);
    const tagint ta = (tagint) a + offset, tc = (tagint) c + offset;
    const tagint pair[2][2] = {{ta, tc}, {tc, ta}};
    for (auto &p : pair) {
      // map() is defined for tags up to map_tag_max only
      const int i = (p[0] >= 1 && p[0] <= atom->map_tag_max) ? atom->map(p[0]) : -1;
      if (i < 0 || i >= atom->nlocal) continue;
      int type = 0;
      for (int m = 0; m < atom->num_bond[i]; m++)
        if (atom->bond_atom[i][m] == p[1]) type = atom->bond_type[i][m];
      if (type <= 0) error->one(FLERR, "dembond/import: atoms {} and {} have no bond", p[0], p[1]);
      if (!bond->allocated || !bond->setflag[type])
        error->one(FLERR, "dembond/import: bond type {} has no bond_coeff yet", type);
      // the state must be one of this type's law and parameters (its fingerprint), checked here
      // rather than at the first update
      DembondResponse r;
      const int st = dembond_bond_query(&bond->params[type], state, &r);
      if (st != DEMBOND_STATUS_OK) {
        char msg[512];
        dembond_last_error_message(msg, sizeof msg);
        error->one(FLERR, "dembond/import: the state of the bond of atoms {} and {} does not fit "
                          "bond_coeff {}: {} ({})", p[0], p[1], type, msg, dembond_status_message(st));
      }
      double *b = h->claim(i, p[1], type);
      std::memcpy(b + FixDembondHistory::STATE_OFFSET, state, sizeof state);
      set_local++;
      copies.back()++;
    }
  }
  fclose(fp);
  h->generation++;    // the bond style re-reads the blocks at its next force computation
  bigint total = 0;
  MPI_Allreduce(&set_local, &total, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  // Every line names two atoms of this system: one that does not (a wrong tag_offset, a data file
  // of another model) is an error, counted over all ranks.
  std::vector<int> sum(copies.size(), 0);
  if (!copies.empty())
    MPI_Allreduce(copies.data(), sum.data(), (int) copies.size(), MPI_INT, MPI_SUM, world);
  bigint missing = 0, first = -1;
  for (size_t k = 0; k < sum.size(); k++)
    if (sum[k] != 2) {
      missing++;
      if (first < 0) first = (bigint) k;
    }
  if (missing)
    error->all(FLERR, "dembond/import: {} of the {} bond lines of {} name atoms that do not exist "
                      "here (first: particles {} and {}, atoms {} and {} with tag_offset {}): "
                      "{} atom copies set, {} expected", missing, seen, arg[0], names[2 * first],
               names[2 * first + 1], names[2 * first] + offset, names[2 * first + 1] + offset,
               offset, total, 2 * seen);
  if (comm->me == 0)
    utils::logmesg(lmp, "dembond/import: {} bond states from {} ({} atom copies)\n", seen, arg[0], total);
}
