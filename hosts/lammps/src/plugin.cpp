/* Registration of the dembond styles with LAMMPS (`plugin load libdembond_lammps.so`). */
#include "lammps.h"
#include "lammpsplugin_types.h"

#include "bond_dembond.h"
#include "command_dembond_import.h"
#include "command_dembond_read_data.h"
#include "compute_dembond_bonds.h"
#include "fix_dembond_cd.h"
#include "fix_dembond_history.h"

using namespace LAMMPS_NS;

static void *bond_creator(void *lmp)
{
  return new BondDembond((LAMMPS *) lmp);
}
static void *import_creator(void *lmp)
{
  return new DembondImport((LAMMPS *) lmp);
}
static void *read_data_creator(void *lmp)
{
  return new DembondReadData((LAMMPS *) lmp);
}
static void *history_creator(void *lmp, int narg, char **arg)
{
  return new FixDembondHistory((LAMMPS *) lmp, narg, arg);
}
static void *cd_creator(void *lmp, int narg, char **arg)
{
  return new FixDembondCD((LAMMPS *) lmp, narg, arg);
}
static void *bonds_creator(void *lmp, int narg, char **arg)
{
  return new ComputeDembondBonds((LAMMPS *) lmp, narg, arg);
}

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto reg = (dembond_lmp_regfunc) regfunc;
  dembond_lmp_plugin_t p{};
  p.version = ((LAMMPS *) lmp)->version;    // built against this wheel's headers
  p.author = "dembond";
  p.handle = handle;

  p.style = "bond";
  p.name = "dembond";
  p.info = "dembond bond laws (contact bond, linear/exponential softening), 2D disks and 3D spheres";
  p.creator.v1 = &bond_creator;
  reg(&p, lmp);

  p.style = "command";
  p.name = "dembond/import";
  p.info = "set dembond bond states from a model exported by the dembond driver";
  p.creator.v1 = &import_creator;
  reg(&p, lmp);

  p.style = "command";
  p.name = "dembond/read_data";
  p.info = "read_data of a data file with the dembond bond states (fix DEMBOND/HISTORY's section)";
  p.creator.v1 = &read_data_creator;
  reg(&p, lmp);

  p.style = "fix";
  p.name = "DEMBOND/HISTORY";
  p.info = "dembond per-bond state stored with the atoms (internal)";
  p.creator.v2 = &history_creator;
  reg(&p, lmp);

  p.style = "fix";
  p.name = "dembond/cd";
  p.info = "central differences with local non-viscous damping (the dembond driver's integrator)";
  p.creator.v2 = &cd_creator;
  reg(&p, lmp);

  p.style = "compute";
  p.name = "dembond/bonds";
  p.info = "totals over dembond bonds: counts, elastic energy, G_micro, friction work";
  p.creator.v2 = &bonds_creator;
  reg(&p, lmp);
}
