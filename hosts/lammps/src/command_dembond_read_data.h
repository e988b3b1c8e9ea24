/* dembond/read_data FILE [keyword value ...]
 * read_data for a data file written by write_data with dembond bonds: the file's DembondHistory
 * section (fix DEMBOND/HISTORY's, the bond states) cannot be handed to read_data's `fix` keyword,
 * since a fix cannot be defined before the box exists (and read_data's lines are limited to 255
 * characters). This command runs `read_data` on the file without that section (keywords passed
 * on), defines the fix, then hands it the section's lines itself. */
#ifndef DEMBOND_COMMAND_DEMBOND_READ_DATA_H
#define DEMBOND_COMMAND_DEMBOND_READ_DATA_H

#include "command.h"

namespace LAMMPS_NS {

class DembondReadData : public Command {
 public:
  DembondReadData(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;
};

}    // namespace LAMMPS_NS

#endif
