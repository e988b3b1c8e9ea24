/* bond_style dembond: the dembond bond laws (contact bond, linear and exponential softening)
 * as a LAMMPS bond style, for 2D disks and 3D spheres (atom_style sphere or bpm/sphere). */
#ifndef DEMBOND_BOND_DEMBOND_H
#define DEMBOND_BOND_DEMBOND_H

#include "bond.h"

#include "dembond.h"
#include "dembond_kinematics.h"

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
  void start_vector(int i1, int i2, double *block);
  [[noreturn]] void fail(int status, const std::string &what);
  void check_masses();
  std::string coeff_line(int type, bool all, bool states);
  bool type_has_states(int type);
  void refuse_geometry_change(int ilo, int ihi, const DembondGeometry &g);
  double max_length;
  // per (local atom, bond slot): 3D the force (3) and n x F_s (3), the torque per unit radius;
  // 2D the force (2) and F_s. Zeroed when the bonds are listed again (rebuild_refs); a step
  // rewrites the slots of every listed bond, and zeroes those of the bonds it dropped.
  std::vector<double> contrib;
  static constexpr int CW3 = 6, CW2 = 3;

  // Where each bond of the neighbor bond list keeps its state, valid until the atoms move in
  // memory (re-neighboring, sorting, exchange) or blocks are claimed.
  struct Ref {
    int i1, i2;    // local/ghost indices of the bond list entry
    int k1, k2;    // history slot of the bond in atom i1 / i2 (-1: that atom is a ghost)
    int m1, m2;    // position of the bond in the atom's bond list (-1: ghost)
    int type;      // 0 once the bond is skipped (broken with break yes)
    int ia, ib;    // i1, i2 ordered by tag: the bond runs from a (the lower tag) to b
    int ma, mb;    // m1, m2 in that order
  };
  std::vector<Ref> refs;
  std::vector<std::vector<int>> by_type;       // bond list entries per bond type
  // What the step's loop reads of each bond, contiguous per type and in the order of by_type:
  // atoms a and b (local or ghost), the bond's slot in contrib for a and b (-1: a ghost).
  struct Pair {
    int a, b, ca, cb;
  };
  std::vector<std::vector<Pair>> pairs;
  std::vector<std::vector<double>> store;      // their states, contiguous per type: the truth
                                               // between re-neighbourings while `dirty`
  std::vector<std::vector<double>> vectors;    // their bond vectors at the last update (3 each)
  // and those vectors' lengths and directions (1 and 3 each), as the kinematics computed them
  std::vector<std::vector<double>> lengths, directions;
  bool dirty;
  bigint cache_lastcall, cache_generation, cache_moves;
  int cache_nbondlist, cache_nlocal;
  int dim;                                     // domain->dimension, set by init_style
  // The bonds of a type go through kinematics, update and forces in chunks of CHUNK, so that a
  // chunk's increments and states stay in cache between the three passes. Chunk scratch:
  // normals and new bond vectors (3 per bond), du_n, du_s (1 or 3 per bond), the twist of the
  // pair about the normal in the step (3D, rad), whether the bond is advanced.
  static constexpr size_t CHUNK = 512;
  std::vector<double> du_n, du_s, normal, bond_vec, bond_len, inv_len, twist;
  // per atom (local and ghost) in this step: its radius and turn (dembond_kinematics.h)
  std::vector<dembond_kinematics::Arm> arms;
  std::vector<dembond_kinematics::Arm2> arms_2d;
  void set_arms(bool setup);
  void set_directions(int type, size_t q);
  std::vector<char> advanced;
  std::vector<size_t> cleared;                 // contrib slots of bonds dropped in this step
  void rebuild_refs();
  size_t max_type_count() const;
  void save_block(const Ref &r, const double *state, const double *vec);
  void kinematics(int type, bool setup, size_t q0, size_t q1);
  [[noreturn]] void jump_error(int a, int b, double moved2, const double *d0);
  void turn_shear(int type, bool setup, size_t q0, size_t q1);
  void advance(int type, bool setup, size_t q0, size_t q1);
  bool forces(int type, int eflag, size_t q0, size_t q1);
  void drop_broken();
  void sum_forces();
};

}    // namespace LAMMPS_NS

#endif
