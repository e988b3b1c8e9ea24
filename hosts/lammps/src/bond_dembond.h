/* bond_style dembond: the dembond bond laws (contact bond, linear and exponential softening)
 * as a LAMMPS bond style, 2D disks (atom_style sphere, dimension 2). */
#ifndef DEMBOND_BOND_DEMBOND_H
#define DEMBOND_BOND_DEMBOND_H

#include "bond.h"

#include "dembond.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixDembondHistory;

class BondDembond : public Bond {
 public:
  BondDembond(class LAMMPS *);
  ~BondDembond() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double equilibrium_distance(int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void write_data(FILE *) override;
  double single(int, double, int, int, double &) override;
  void *extract(const char *, int &) override;

  /* Per-type law parameters and geometry (index = bond type). */
  std::vector<DembondLawParams> params;
  std::vector<DembondGeometry> geometry;
  FixDembondHistory *history;
  int break_flag;    // 1: a broken bond becomes type 0 (as LAMMPS BPM); 0: keep the law's contact
  int mass_check;    // 1: refuse 2D disks with a 3D sphere's mass (init_style)
  /* Set by dembond/read_data while its read_data runs (the `history` keyword of bond_coeff is
     accepted then only), and set by that keyword: the data file's bonds had states. */
  static int reading_data_states, data_states_expected;
  void ensure_history();
  /* Write the states held in the batch store back into the atoms' blocks (a no-op when clean). */
  void sync();

 protected:
  void allocate();
  double *state_of(int i, int j, int type, bool create);
  void create_state(int type, int i1, int i2, double *block);
  [[noreturn]] void fail(int status, const std::string &what);
  void check_masses();
  std::string coeff_line(int type, bool all, bool states);
  bool type_has_states(int type);
  void refuse_geometry_change(int ilo, int ihi, const DembondGeometry &g);
  double max_length;
  std::vector<double> contrib;    // per (local atom, bond slot): fx, fy, shear force

  // Where each bond of the neighbor bond list keeps its state, valid until the atoms move in
  // memory (re-neighboring, sorting, exchange) or blocks are claimed.
  struct Ref {
    int i1, i2;    // local/ghost indices of the bond list entry
    int k1, k2;    // history slot of the bond in atom i1 / i2 (-1: that atom is a ghost)
    int m1, m2;    // position of the bond in the atom's bond list (-1: ghost)
    int type;      // 0 once the bond is skipped (broken with break yes)
  };
  std::vector<Ref> refs;
  std::vector<std::vector<int>> by_type;       // bond list entries per bond type
  std::vector<std::vector<double>> store;      // their states, contiguous per type: the truth
                                               // between re-neighbourings while `dirty`
  bool dirty;
  bigint cache_lastcall, cache_generation, cache_moves;
  int cache_nbondlist, cache_nlocal;
  std::vector<double> du_n, du_s, normal;    // batch scratch
  void rebuild_refs();
};

}    // namespace LAMMPS_NS

#endif
