// The dembond bond laws as a LIGGGHTS 3.8 cohesion model (`cohesion dembond` of pair_style gran).
//
// A pair that is in contact (or within `bond_gap` of it) at the first force computation after the
// pair style is defined becomes a bond. Its DEMBOND_STATE_LEN doubles live in the pair's contact
// history (LIGGGHTS' fix contacthistory, which migrates them with the atoms), followed by one
// flag (1 = this pair carries a bond). While the bond is intact it carries the whole contact
// force and torque: the forces of the host's normal and tangential models for that pair are
// replaced by the bond's (endSurfacesIntersect when the surfaces overlap, surfacesClose after
// they separate). Once the library reports it broken, the pair is left to the host's models.
#ifndef DEMBOND_LIGGGHTS_COHESION_MODEL_DEMBOND_H
#define DEMBOND_LIGGGHTS_COHESION_MODEL_DEMBOND_H

#include <string>
#include <vector>

#include "contact_models.h"
#include "cohesion_model_base.h"
#include "dembond.h"

namespace LIGGGHTS {
namespace ContactModels {

// Our own identifier in the cohesion-model table (LIGGGHTS' own use 1, 2, 7 and 8; six bits).
static const int COHESION_DEMBOND = 41;

template <>
class CohesionModel<COHESION_DEMBOND> : public CohesionModelBase {
 public:
  CohesionModel(LAMMPS *lmp, IContactHistorySetup *hsetup, class ContactModelBase *cmb);
  void registerSettings(Settings &settings);
  void postSettings(IContactHistorySetup *hsetup, ContactModelBase *cmb);
  void connectToProperties(PropertyRegistry &registry);
  void surfacesIntersect(SurfacesIntersectData &, ForceData &, ForceData &) {}
  void endSurfacesIntersect(SurfacesIntersectData &sidata, ForceData &i_forces, ForceData &j_forces);
  void surfacesClose(SurfacesCloseData &scdata, ForceData &i_forces, ForceData &j_forces);
  void beginPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
  void endPass(SurfacesIntersectData &, ForceData &, ForceData &);

 private:
  // Creates, advances and applies the bond of one pair; false when the pair carries no intact
  // bond (the host's forces then stand).
  bool bond_pair(SurfacesCloseData &data, ForceData &i_forces, ForceData &j_forces);
  void read_keys(int ntypes);
  void fail(int status, const char *what, const SurfacesCloseData &data);
  void stop(const char *line);

  int history_offset_;
  double gap_;     // bonds form where r < (1 + gap) (r_i + r_j) at formation
  double gap_length_;   // or, when > 0, where r - (r_i + r_j) <= gap_length (m)
  double reach_;   // surfacesClose is called up to r < (1 + reach) (r_i + r_j)
  double newton_tol_, newton_iters_;   // Eq. (15)'s settings (0: the library's defaults)
  bool form_;      // bond_form yes: bonds form at the first force pass (no: never, after read_restart)
  bool forming_;   // true until the end of the first force pass
  int ntypes_;
  std::vector<DembondLawParams> params_;   // per type pair, (ntypes+1)^2, 1-based
  std::vector<uint32_t> area_kind_;
  double **kn_, **ks_, **tensile_, **shear_, **friction_, **gf_, **thickness_, **area_;
};

}  // namespace ContactModels
}  // namespace LIGGGHTS

#endif
