/* dembond/import FILE [tag_offset N]
 * Set the states of existing dembond bonds from the "b i j state[16]" lines of a model exported by
 * the bundled driver (`dembond ... --export-packing FILE`, crates/engine/src/export.rs): the bond between
 * atoms i+N and j+N (N = 1 by default: particle k of the export is atom k+1) gets that state block,
 * bit for bit. Needs bond_style dembond and its bond_coeff; use it after read_data. */
#ifndef DEMBOND_COMMAND_DEMBOND_IMPORT_H
#define DEMBOND_COMMAND_DEMBOND_IMPORT_H

#include "command.h"

namespace LAMMPS_NS {

class DembondImport : public Command {
 public:
  DembondImport(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;
};

}    // namespace LAMMPS_NS

#endif
