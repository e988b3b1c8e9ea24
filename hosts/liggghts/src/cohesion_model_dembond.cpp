// The dembond cohesion model: bond creation, kinematics and forces (see the header).
#include "cohesion_model_dembond.h"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "global_properties.h"
#include "input.h"
#include "neighbor.h"
#include "update.h"
#include "variable.h"

namespace LIGGGHTS {
namespace ContactModels {

namespace {

const int HISTORY_LEN = DEMBOND_STATE_LEN + 1;   // the state, then the bond flag
const int FLAG = DEMBOND_STATE_LEN;

// The per-type-pair fix property/global entries (peratomtypepair), indexed by connect<K>.
const char *const kProps[] = {"dembondKn", "dembondKs", "dembondTensileStrength", "dembondShearStrength",
                              "dembondFriction", "dembondFractureEnergy", "dembondThickness", "dembondArea"};

template <int K>
MatrixProperty *create_property(PropertyRegistry &registry, const char *caller, bool sanity)
{
  return MODEL_PARAMS::createPerTypePairProperty(registry, kProps[K], caller, sanity, 0.0, 1e300);
}

template <int K>
void connect(PropertyRegistry &registry, double **&target)
{
  registry.registerProperty(kProps[K], &create_property<K>);
  registry.connect(kProps[K], target, "cohesion_model dembond");
}

inline double dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

inline void cross(const double *a, const double *b, double *c)
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

}  // namespace

CohesionModel<COHESION_DEMBOND>::CohesionModel(LAMMPS *lmp, IContactHistorySetup *hsetup,
                                                class ContactModelBase *cmb)
    : CohesionModelBase(lmp, hsetup, cmb), history_offset_(0), gap_(0.0), gap_length_(0.0), reach_(0.05), newton_tol_(0.0),
      newton_iters_(0.0), form_(true), forming_(true), ntypes_(0), kn_(NULL), ks_(NULL), tensile_(NULL), shear_(NULL), friction_(NULL), gf_(NULL),
      thickness_(NULL), area_(NULL)
{
  if (dembond_abi_version() != DEMBOND_ABI_VERSION || dembond_state_len() != DEMBOND_STATE_LEN)
    error->all(FLERR, "cohesion dembond: libdembond.so does not match the plugin's dembond.h (rebuild)");
  // Slots 2-4 are the shear force vector on the pair's first atom: seen from the other atom it
  // changes sign (newton flag 1). Every other slot is a scalar of the bond.
  char name[32];
  for (int k = 0; k < HISTORY_LEN; k++) {
    snprintf(name, sizeof name, "dembond_%d", k);
    const bool vector = k >= DEMBOND_SLOT_FORCE_SHEAR && k < DEMBOND_SLOT_FORCE_SHEAR + 3;
    const int offset = hsetup->add_history_value(name, vector ? "1" : "0");
    if (k == 0) history_offset_ = offset;
    else if (offset != history_offset_ + k)
      error->all(FLERR, "cohesion dembond: contact history slots are not contiguous");
  }
}

void CohesionModel<COHESION_DEMBOND>::registerSettings(Settings &settings)
{
  settings.registerDoubleSetting("bond_gap", gap_, 0.0);
  settings.registerDoubleSetting("bond_gap_length", gap_length_, 0.0);
  settings.registerDoubleSetting("bond_reach", reach_, 0.05);
  settings.registerYesNo("bond_form", form_, true);
  settings.registerDoubleSetting("newton_relative_tolerance", newton_tol_, 0.0);
  settings.registerDoubleSetting("newton_max_iterations", newton_iters_, 0.0);
}

void CohesionModel<COHESION_DEMBOND>::postSettings(IContactHistorySetup *, ContactModelBase *)
{
  if (gap_ < 0.0 || gap_length_ < 0.0 || reach_ <= 0.0)
    error->all(FLERR, "cohesion dembond: bond_gap and bond_gap_length must be >= 0 and bond_reach > 0");
  if (gap_ > 0.0 && gap_length_ > 0.0)
    error->all(FLERR, "cohesion dembond: give bond_gap or bond_gap_length, not both");
  if (newton_iters_ < 0.0 || newton_iters_ != std::floor(newton_iters_) || newton_iters_ > 4294967295.0)
    error->all(FLERR, "cohesion dembond: newton_max_iterations must be a whole number >= 0");
  // a bond formed at gap g must start inside the half reach at which an intact bond stops the run
  if (reach_ < 2.0 * gap_) reach_ = 2.0 * gap_;
  // Pairs up to (1 + reach)(r_i + r_j) apart reach surfacesClose, so a bond keeps carrying
  // tension after its surfaces separate.
  neighbor->register_contact_dist_factor(1.0 + reach_);
  forming_ = form_;
}

void CohesionModel<COHESION_DEMBOND>::connectToProperties(PropertyRegistry &registry)
{
  connect<0>(registry, kn_);
  connect<1>(registry, ks_);
  connect<2>(registry, tensile_);
  connect<3>(registry, shear_);
  connect<4>(registry, friction_);
  connect<5>(registry, gf_);
  read_keys(atom->ntypes);
  for (int i = 1; i <= ntypes_; i++)
    for (int j = 1; j <= ntypes_; j++) {
      const uint32_t kind = area_kind_[i * (ntypes_ + 1) + j];
      if (kind == DEMBOND_AREA_KIND_DISK2D && !thickness_) connect<6>(registry, thickness_);
      if (kind == DEMBOND_AREA_KIND_GIVEN && !area_) connect<7>(registry, area_);
    }
}

// The string parameters, from string or index variables: dembond_law (law key), dembond_inversion
// (inversion key), dembond_strength (force|stress) and dembond_area_kind (sphere|disk2d|given),
// each overridden for the type pair I J (I <= J, for both orders) by the variable NAME_I_J.
void CohesionModel<COHESION_DEMBOND>::read_keys(int ntypes)
{
  ntypes_ = ntypes;
  const int n = (ntypes + 1) * (ntypes + 1);
  params_.assign(n, DembondLawParams());
  area_kind_.assign(n, DEMBOND_AREA_KIND_SPHERE);
  char name[64];
  for (int i = 1; i <= ntypes; i++)
    for (int j = 1; j <= ntypes; j++) {
      auto key = [&](const char *base, const char *fallback) -> std::string {
        snprintf(name, sizeof name, "%s_%d_%d", base, i < j ? i : j, i < j ? j : i);
        const char *v = input->variable->retrieve(name);
        if (!v) {
          snprintf(name, sizeof name, "%s", base);
          v = input->variable->retrieve(name);
        }
        return v ? std::string(v) : std::string(fallback);
      };
      DembondLawParams &p = params_[i * (ntypes + 1) + j];
      char msg[512];
      std::string law = key("dembond_law", "");
      if (dembond_law_kind_from_key(law.c_str(), &p.law) != DEMBOND_STATUS_OK) {
        dembond_last_error_message(msg, sizeof msg);
        error->all(FLERR, (std::string("cohesion dembond: variable dembond_law: ") + msg).c_str());
      }
      std::string inv = key("dembond_inversion", "paper_newton");
      if (dembond_inversion_method_from_key(inv.c_str(), &p.inversion) != DEMBOND_STATUS_OK) {
        dembond_last_error_message(msg, sizeof msg);
        error->all(FLERR, (std::string("cohesion dembond: variable dembond_inversion: ") + msg).c_str());
      }
      std::string unit = key("dembond_strength", "force");
      if (unit == "force") p.strength_unit = DEMBOND_STRENGTH_UNIT_FORCE;
      else if (unit == "stress") p.strength_unit = DEMBOND_STRENGTH_UNIT_STRESS;
      else error->all(FLERR, "cohesion dembond: dembond_strength must be force or stress");
      std::string area = key("dembond_area_kind", "sphere");
      uint32_t &kind = area_kind_[i * (ntypes + 1) + j];
      if (area == "sphere") kind = DEMBOND_AREA_KIND_SPHERE;
      else if (area == "disk2d") kind = DEMBOND_AREA_KIND_DISK2D;
      else if (area == "given") kind = DEMBOND_AREA_KIND_GIVEN;
      else error->all(FLERR, "cohesion dembond: dembond_area_kind must be sphere, disk2d or given");
      p.kn = kn_[i][j];
      p.ks = ks_[i][j];
      p.tensile_strength = tensile_[i][j];
      p.shear_strength = shear_[i][j];
      p.friction = friction_[i][j];
      p.fracture_energy = gf_[i][j];
      p.newton_relative_tolerance = newton_tol_;
      p.newton_max_iterations = static_cast<uint32_t>(newton_iters_);
    }
}

void CohesionModel<COHESION_DEMBOND>::fail(int status, const char *what, const SurfacesCloseData &data)
{
  char msg[512];
  dembond_last_error_message(msg, sizeof msg);
  char line[900];
  snprintf(line, sizeof line, "cohesion dembond: %s of the bond of atoms %d and %d: %s (%s)", what,
           atom->tag[data.i], atom->tag[data.j], dembond_status_message(status), msg);
  stop(line);
}

void CohesionModel<COHESION_DEMBOND>::stop(const char *line)
{
  // Error::one aborts without flushing and writes the screen only: say it in the log first.
  if (logfile) fprintf(logfile, "ERROR on proc %d: %s\n", comm->me, line);
  if (screen) fprintf(screen, "ERROR on proc %d: %s\n", comm->me, line);
  if (logfile) fflush(logfile);
  if (screen) fflush(screen);
  error->one(FLERR, line);
}

bool CohesionModel<COHESION_DEMBOND>::bond_pair(SurfacesCloseData &data, ForceData &i_forces,
                                                 ForceData &j_forces)
{
  if (data.is_wall || !data.contact_history) return false;
  double *const h = &data.contact_history[history_offset_];
  double *const state = h;
  const DembondLawParams &p = params_[data.itype * (ntypes_ + 1) + data.jtype];
  const double r = std::sqrt(data.rsq);
  // The bond's normal runs from atom i to atom j (LIGGGHTS' delta is x_i - x_j).
  const double n[3] = {-data.delta[0] / r, -data.delta[1] / r, -data.delta[2] / r};
  if (h[FLAG] == 0.0) {
    if (!forming_) return false;
    // A relative gap (r < (1 + g)(r_i + r_j)) or an absolute one (r - r_i - r_j <= h, a bond
    // list made by a gap criterion in metres, as hosts/specimen3d's files).
    if (gap_length_ > 0.0 ? r - data.radsum > gap_length_ : r >= (1.0 + gap_) * data.radsum) return false;
    DembondGeometry g;
    std::memset(&g, 0, sizeof g);
    g.radius_1 = data.radi;
    g.radius_2 = data.radj;
    const uint32_t kind = area_kind_[data.itype * (ntypes_ + 1) + data.jtype];
    g.area_kind = kind;
    g.thickness = kind == DEMBOND_AREA_KIND_DISK2D ? thickness_[data.itype][data.jtype] : 0.0;
    g.area = kind == DEMBOND_AREA_KIND_GIVEN ? area_[data.itype][data.jtype] : 0.0;
    g.overlap = data.radsum - r;
    const int st = dembond_bond_create(&p, &g, state);
    if (st != DEMBOND_STATUS_OK) fail(st, "creation", data);
    h[FLAG] = 1.0;
  } else if (data.shearupdate && state[DEMBOND_SLOT_BROKEN] == 0.0) {
    // Advance by this step's increments, from the velocities and spins the host holds when it
    // computes forces; the stored shear force is first turned into the new tangent plane, in
    // the same call as the update.
    const double *wi = atom->omega[data.i], *wj = atom->omega[data.j];
    const double spin[3] = {data.radi * wi[0] + data.radj * wj[0], data.radi * wi[1] + data.radj * wj[1],
                            data.radi * wi[2] + data.radj * wj[2]};
    double sxn[3];
    cross(spin, n, sxn);   // v_rel = v_j - v_i - (r_i w_i + r_j w_j) x n at the contact point
    double vrel[3];
    for (int k = 0; k < 3; k++) vrel[k] = data.v_j[k] - data.v_i[k] - sxn[k];
    const double vn = dot(vrel, n), dt = update->dt;
    const double du_n = -vn * dt;   // approach, compression positive (Eq. (7))
    const double du_s[3] = {(vrel[0] - vn * n[0]) * dt, (vrel[1] - vn * n[1]) * dt, (vrel[2] - vn * n[2]) * dt};
    const int st = dembond_bond_project_update_3d(&p, state, n, du_n, du_s, NULL);
    if (st != DEMBOND_STATUS_OK) fail(st, "shear projection and update", data);
    // Past (1 + bond_reach)(r_i + r_j) LIGGGHTS no longer visits the pair and the bond would be
    // dropped unseen: stop while it is still in sight, at half that reach.
    if (state[DEMBOND_SLOT_BROKEN] == 0.0 && r > (1.0 + 0.5 * reach_) * data.radsum) {
      char line[600];
      snprintf(line, sizeof line,
               "cohesion dembond: the intact bond of atoms %d and %d is open by %g of its radius sum, "
               "past half of bond_reach %g; beyond bond_reach it would be lost: raise bond_reach",
               atom->tag[data.i], atom->tag[data.j], r / data.radsum - 1.0, reach_);
      stop(line);
    }
  }
  if (state[DEMBOND_SLOT_BROKEN] != 0.0) {
    // Broken: the host's models take the pair over; the contact history is kept only while
    // they keep it, and a pair that comes back into contact later is not bonded again.
    if (data.contact_flags) *data.contact_flags &= ~CONTACT_COHESION_MODEL;
    return false;
  }
  if (data.contact_flags) *data.contact_flags |= CONTACT_COHESION_MODEL;
  // Force on atom i: -F_n n + F_s (F_s is the shear force on the first atom); on j the opposite.
  // Torques r_i n x F_s on i and r_j n x F_s on j.
  const double fn = state[DEMBOND_SLOT_FORCE_NORMAL];
  const double *fs = &state[DEMBOND_SLOT_FORCE_SHEAR];
  double nxf[3];
  cross(n, fs, nxf);
  for (int k = 0; k < 3; k++) {
    i_forces.delta_F[k] = -fn * n[k] + fs[k];
    j_forces.delta_F[k] = -i_forces.delta_F[k];
    i_forces.delta_torque[k] = data.radi * nxf[k];
    j_forces.delta_torque[k] = data.radj * nxf[k];
  }
  return true;
}

void CohesionModel<COHESION_DEMBOND>::endSurfacesIntersect(SurfacesIntersectData &sidata,
                                                            ForceData &i_forces, ForceData &j_forces)
{
  bond_pair(sidata, i_forces, j_forces);
}

void CohesionModel<COHESION_DEMBOND>::surfacesClose(SurfacesCloseData &scdata, ForceData &i_forces,
                                                     ForceData &j_forces)
{
  if (bond_pair(scdata, i_forces, j_forces)) scdata.has_force_update = true;
}

void CohesionModel<COHESION_DEMBOND>::endPass(SurfacesIntersectData &, ForceData &, ForceData &)
{
  forming_ = false;
}

}  // namespace ContactModels
}  // namespace LIGGGHTS
