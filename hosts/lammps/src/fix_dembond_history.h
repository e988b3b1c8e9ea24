/* Per-bond history of the dembond bond style, stored with the atoms.
 *
 * Every atom carries one block per bond slot (atom->bond_per_atom of them), a flat list of
 * BLOCK_LEN doubles:
 *   [0] partner atom tag (0: free slot), [1] bond type,
 *   [STATE_OFFSET, +DEMBOND_STATE_LEN) the dembond state,
 *   [BOND_VECTOR_OFFSET, +3) the bond vector x(higher tag) - x(lower tag) (m) at the bond's last
 *   update: the positions-based kinematics take the increments from its change.
 * With `newton_bond off` both atoms of a bond hold a copy; the bond style updates the copies of
 * its local atoms identically. The blocks travel with their atom between MPI ranks
 * (pack_exchange), go into restart files (pack_restart) and data files (the DembondHistory
 * section of write_data, read back by dembond/read_data), so the state of a bond needs no
 * side table: it lives in the same place as LAMMPS' own per-atom bond arrays.
 *
 * The wheel of LAMMPS that this host targets does not ship the headers of FixBondHistory or
 * BondBPM, so this is our own fix with the same role (it is not derived from LAMMPS code). */
#ifndef DEMBOND_FIX_DEMBOND_HISTORY_H
#define DEMBOND_FIX_DEMBOND_HISTORY_H

#include "fix.h"

#include "dembond.h"

#include <functional>

namespace LAMMPS_NS {

class FixDembondHistory : public Fix {
 public:
  static constexpr int STATE_OFFSET = 2;
  static constexpr int BOND_VECTOR_OFFSET = STATE_OFFSET + DEMBOND_STATE_LEN;
  static constexpr int BOND_VECTOR_LEN = 3;
  /* The width of one block (doubles): everything a bond keeps in an atom. */
  static constexpr int BLOCK_LEN = BOND_VECTOR_OFFSET + BOND_VECTOR_LEN;
  static int block_len() { return BLOCK_LEN; }

  FixDembondHistory(class LAMMPS *, int, char **);
  ~FixDembondHistory() override;
  int setmask() override;
  void setup_pre_exchange() override;
  void pre_exchange() override;
  void post_run() override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  double memory_usage() override;

  /* The data-file section (write_data / dembond/read_data): one line per atom,
     "tag count block_1 ... block_count", each block block_len() values; a block whose bond was
     broken with break yes (type 0, which write_data leaves out) has its type negated. */
  static constexpr const char *SECTION = "DembondHistory";
  void write_data_section_size(int, int &, int &) override;
  void write_data_section_pack(int, double **) override;
  void write_data_section_keyword(int, FILE *) override;
  void write_data_section(int, FILE *, int, double **, int) override;
  bigint read_data_skip_lines(char *) override;
  void read_data_section(char *, int, char *, tagint) override;
  /* Atoms whose blocks a data-file section set on this rank (0 if none was read). */
  bigint data_atoms_read;

  /* The block of local atom i for its bond with `partner`, or nullptr. */
  double *find(int i, tagint partner) const;
  /* The block of local atom i for its bond with `partner`, claimed (zeroed) if absent. */
  double *claim(int i, tagint partner, int type);
  /* Number of slots per atom. */
  int slots() const { return nslot; }
  /* Block k of local atom i. */
  double *block(int i, int k) const { return hist[i] + k * block_len(); }
  /* Slot index of `partner` in atom i's blocks, or -1. */
  int index_of(int i, tagint partner) const;
  /* Bumped whenever atoms or their blocks move or blocks are claimed (invalidates caches). */
  bigint generation;
  /* Bumped whenever atoms change place in memory (copy, exchange, restart): block (i, k) may now
     belong to another atom. */
  bigint moves;
  /* Set by the bond style: writes the states it holds between re-neighbourings back into the
     blocks. Called before atoms move (pre_exchange), after a run and before a restart is written. */
  std::function<void()> sync;

 private:
  int nslot;
  double **hist;
  int used(int i) const;
};

}    // namespace LAMMPS_NS

#endif
