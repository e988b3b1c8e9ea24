/* bond_style dembond: the dembond C ABI inside LAMMPS. See hosts/lammps/README.md. */
#include "bond_dembond.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "dembond_kinematics.h"
#include "fix_dembond_history.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;

static const char *const HISTORY_ID = "DEMBOND_HISTORY";
static constexpr int NEXTRA = 8;

// Marks the plugin's restart settings and records the ABI, state length and per-atom block width
// they were written with: the coefficients and blocks of a restart file are only read back by
// that layout. RESTART_TAG_V1: the blocks before the bond vector was kept (velocity kinematics).
static constexpr int RESTART_TAG_V1 = 0x44454d42;    // "DEMB"
static constexpr int RESTART_TAG = 0x44454d32;       // "DEM2"

// Lightest 2D disk accepted by the mass check, as a density m / (pi R^2 t) (kg/m^3): a 3D sphere's
// mass (4/3) pi R^3 rho on a disk of thickness t reads as (4/3)(R/t) rho, below this for any solid
// denser than 75 kg/m^3 of radius R < t (e.g. 4.8 kg/m^3 for R = 1.5 mm, t = 1 m, rho = 2400).
static constexpr double MIN_DISK_DENSITY = 100.0;

int BondDembond::reading_data_states = 0;
int BondDembond::data_states_expected = 0;

// The library's message of the last failed call.
static std::string last_error()
{
  char msg[512];
  dembond_last_error_message(msg, sizeof msg);
  return msg;
}

// The key of a law id, from the library's table (the one of the CLI and the scene files).
static std::string law_key(uint32_t law)
{
  const char *key = dembond_law_kind_key(law);
  return key ? key : fmt::format("unknown_law_{}", law);
}

BondDembond::BondDembond(LAMMPS *lmp) :
    Bond(lmp), history(nullptr), break_flag(0), mass_check(1), max_length(0.0), dirty(false),
    cache_lastcall(-1), cache_generation(-1), cache_moves(-1), cache_nbondlist(-1), cache_nlocal(-1),
    dim(2)
{
  if (dembond_abi_version() != DEMBOND_ABI_VERSION)
    error->all(FLERR, "bond dembond: libdembond ABI {} but the plugin was built for ABI {}",
               dembond_abi_version(), DEMBOND_ABI_VERSION);
  partial_flag = 1;
  writedata = 1;
  single_extra = NEXTRA;
  svector = new double[NEXTRA];
}

BondDembond::~BondDembond()
{
  // the history fix outlives us (LAMMPS deletes force before modify): drop its hook to us
  if (history && modify && modify->get_fix_by_id(HISTORY_ID) == history) history->sync = nullptr;
  delete[] svector;
  if (allocated) memory->destroy(setflag);
}

void BondDembond::allocate()
{
  allocated = 1;
  const int n = atom->nbondtypes;
  params.assign(n + 1, DembondLawParams{});
  geometry.assign(n + 1, DembondGeometry{});
  memory->create(setflag, n + 1, "bond:setflag");
  for (int i = 1; i <= n; i++) setflag[i] = 0;
}

/* bond_style dembond [break yes|no] [mass_check yes|no] */
void BondDembond::settings(int narg, char **arg)
{
  int iarg = 0;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "break") == 0 && iarg + 1 < narg) {
      break_flag = utils::logical(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else if (strcmp(arg[iarg], "mass_check") == 0 && iarg + 1 < narg) {
      mass_check = utils::logical(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else
      error->all(FLERR, "bond_style dembond: unknown or incomplete keyword {}", arg[iarg]);
  }
}

/* bond_coeff N law kn K ks K tensile S shear S [friction MU] [gf G] [strength force|stress]
                [thickness T] [area A] [area_kind disk2d|sphere] [newton_relative_tolerance X]
                [newton_max_iterations N] [inversion METHOD]
   The law and METHOD are the library's keys (dembond_law_kind_from_key,
   dembond_inversion_method_from_key), so every law and method of the ABI is accepted. */
void BondDembond::coeff(int narg, char **arg)
{
  if (narg < 2) error->all(FLERR, "bond_coeff dembond: expected: N law kn .. ks .. tensile .. shear ..");
  if (!allocated) allocate();
  int ilo, ihi;
  utils::bounds(FLERR, arg[0], 1, atom->nbondtypes, ilo, ihi, error);

  DembondLawParams p{};
  DembondGeometry g{};
  // 2D disks: A = 2 R t; 3D spheres: A = pi R^2 (the library's area kinds)
  g.area_kind = domain->dimension == 3 ? DEMBOND_AREA_KIND_SPHERE : DEMBOND_AREA_KIND_DISK2D;
  g.thickness = 1.0;
  p.strength_unit = DEMBOND_STRENGTH_UNIT_FORCE;
  if (dembond_law_kind_from_key(arg[1], &p.law) != DEMBOND_STATUS_OK)
    error->all(FLERR, "bond_coeff dembond: {}", last_error());

  bool have_kn = false, have_ks = false, have_st = false, have_ss = false, have_gf = false;
  for (int iarg = 2; iarg < narg; iarg += 2) {
    const std::string key = arg[iarg];
    if (iarg + 1 >= narg) error->all(FLERR, "bond_coeff dembond: keyword {} needs a value", key);
    const char *val = arg[iarg + 1];
    auto num = [&]() { return utils::numeric(FLERR, val, false, lmp); };
    if (key == "kn") { p.kn = num(); have_kn = true; }
    else if (key == "ks") { p.ks = num(); have_ks = true; }
    else if (key == "tensile") { p.tensile_strength = num(); have_st = true; }
    else if (key == "shear") { p.shear_strength = num(); have_ss = true; }
    else if (key == "friction") p.friction = num();
    else if (key == "gf" || key == "fracture_energy") { p.fracture_energy = num(); have_gf = true; }
    else if (key == "strength") {
      if (strcmp(val, "force") == 0) p.strength_unit = DEMBOND_STRENGTH_UNIT_FORCE;
      else if (strcmp(val, "stress") == 0) p.strength_unit = DEMBOND_STRENGTH_UNIT_STRESS;
      else error->all(FLERR, "bond_coeff dembond: strength must be force or stress, got {}", val);
    } else if (key == "thickness") g.thickness = num();
    else if (key == "area") {
      g.area = num();
      g.area_kind = DEMBOND_AREA_KIND_GIVEN;
      if (!(g.area > 0.0)) error->all(FLERR, "bond_coeff dembond: area must be > 0 (m^2), got {}", val);
    } else if (key == "area_kind") {
      if (strcmp(val, "disk2d") == 0) g.area_kind = DEMBOND_AREA_KIND_DISK2D;
      else if (strcmp(val, "given") == 0) g.area_kind = DEMBOND_AREA_KIND_GIVEN;
      else if (strcmp(val, "sphere") == 0) g.area_kind = DEMBOND_AREA_KIND_SPHERE;
      else error->all(FLERR, "bond_coeff dembond: area_kind must be disk2d or sphere, got {}", val);
    } else if (key == "newton_relative_tolerance") p.newton_relative_tolerance = num();
    else if (key == "newton_tolerance")
      error->all(FLERR, "bond_coeff dembond: newton_tolerance (an absolute length, m) was replaced "
                        "in ABI 3 by newton_relative_tolerance, relative to the elastic limit u_e "
                        "(dimensionless; 0 selects {:g}, at most {:g})",
                 DEMBOND_NEWTON_DEFAULT_RELATIVE_TOLERANCE, DEMBOND_NEWTON_LOOSEST_RELATIVE_TOLERANCE);
    else if (key == "inversion") {
      if (dembond_inversion_method_from_key(val, &p.inversion) != DEMBOND_STATUS_OK)
        error->all(FLERR, "bond_coeff dembond: {}", last_error());
    } else if (key == "newton_max_iterations") {
      const int n = utils::inumeric(FLERR, val, false, lmp);
      if (n < 0) error->all(FLERR, "bond_coeff dembond: newton_max_iterations must be >= 0, got {}", n);
      p.newton_max_iterations = (uint32_t) n;
    } else if (key == "history") {
      // written by write_data: the bonds of this data file have states in its section
      if (val != std::string(FixDembondHistory::SECTION))
        error->all(FLERR, "bond_coeff dembond: history must be {}, got {}", FixDembondHistory::SECTION, val);
      if (!reading_data_states)
        error->all(FLERR, "bond_coeff dembond: this data file holds the bond states in its {} "
                          "section, which read_data cannot hand to fix DEMBOND/HISTORY (no fix "
                          "exists before the box): read it with `dembond/read_data FILE ...` "
                          "(the keywords of read_data) instead of `read_data FILE ...`",
                   FixDembondHistory::SECTION);
      data_states_expected = 1;
    } else
      error->all(FLERR, "bond_coeff dembond: unknown keyword {}", key);
  }
  if (!(have_kn && have_ks && have_st && have_ss))
    error->all(FLERR, "bond_coeff dembond: kn, ks, tensile and shear are required");
  if (p.law != DEMBOND_LAW_KIND_CONTACT_BOND && !have_gf)
    error->all(FLERR, "bond_coeff dembond: law {} needs gf (fracture energy, J/m^2)", law_key(p.law));
  if (p.law == DEMBOND_LAW_KIND_CONTACT_BOND && !have_gf) p.fracture_energy = 1.0;  // ignored
  if (g.area_kind == DEMBOND_AREA_KIND_GIVEN && !(g.area > 0.0))
    error->all(FLERR, "bond_coeff dembond: area_kind given needs area A > 0 (m^2)");

  // Check the parameters with a nominal geometry (the radius is checked per bond at creation).
  DembondGeometry probe = g;
  probe.radius_1 = probe.radius_2 = 1.0;
  if (probe.area_kind == DEMBOND_AREA_KIND_GIVEN && !(probe.area > 0)) probe.area = 1.0;
  const int st = dembond_bond_validate(&p, &probe);
  if (st != DEMBOND_STATUS_OK && st != DEMBOND_STATUS_SNAP_BACK)
    error->all(FLERR, "bond_coeff dembond: {}", last_error());

  refuse_geometry_change(ilo, ihi, g);
  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    params[i] = p;
    geometry[i] = g;
    setflag[i] = 1;
    count++;
  }
  if (count == 0) error->all(FLERR, "Incorrect args for bond coefficients");
}

/* A and the strengths in newtons are fixed in each state at creation: a new geometry would reach
   only bonds created afterwards, so it is refused for a type whose bonds have states. */
void BondDembond::refuse_geometry_change(int ilo, int ihi, const DembondGeometry &g)
{
  for (int i = ilo; i <= ihi; i++) {
    if (!setflag[i]) continue;
    const DembondGeometry &o = geometry[i];
    const bool same = o.area_kind == g.area_kind && o.thickness == g.thickness &&
        (g.area_kind != DEMBOND_AREA_KIND_GIVEN || o.area == g.area);
    if (!same && type_has_states(i))
      error->all(FLERR, "bond_coeff dembond: type {} has bonds with states, whose area and "
                        "strengths were fixed at their creation: thickness, area and area_kind "
                        "cannot change (was thickness {:g} area {:g} area_kind {})", i,
                 o.thickness, o.area, o.area_kind == DEMBOND_AREA_KIND_GIVEN ? "given"
                 : o.area_kind == DEMBOND_AREA_KIND_SPHERE ? "sphere" : "disk2d");
  }
}

/* Whether any atom holds a created state of a bond of this type (all ranks). */
bool BondDembond::type_has_states(int type)
{
  int local = 0;
  FixDembondHistory *h = history;
  if (!h) h = dynamic_cast<FixDembondHistory *>(modify->get_fix_by_id(HISTORY_ID));
  if (h) {
    sync();
    for (int i = 0; i < atom->nlocal && !local; i++)
      for (int k = 0; k < h->slots(); k++) {
        const double *b = h->block(i, k);
        if (b[0] != 0.0 && (int) std::fabs(b[1]) == type && b[FixDembondHistory::STATE_OFFSET + DEMBOND_SLOT_TAG] != 0.0)
          local = 1;
      }
  }
  int any = 0;
  MPI_Allreduce(&local, &any, 1, MPI_INT, MPI_MAX, world);
  return any != 0;
}

void BondDembond::ensure_history()
{
  if (history) return;
  Fix *fix = modify->get_fix_by_id(HISTORY_ID);
  if (!fix) fix = modify->add_fix(fmt::format("{} all DEMBOND/HISTORY", HISTORY_ID));
  history = dynamic_cast<FixDembondHistory *>(fix);
  if (!history) error->all(FLERR, "bond dembond: fix {} is not a DEMBOND/HISTORY fix", HISTORY_ID);
  history->sync = [this]() { sync(); };
}

void BondDembond::sync()
{
  if (!dirty || !history) return;
  if (cache_moves != history->moves)
    error->one(FLERR, "bond dembond: internal error: atoms moved before the bond states were saved");
  constexpr int L = DEMBOND_STATE_LEN;
  for (size_t type = 1; type < by_type.size(); type++) {
    const std::vector<int> &list = by_type[type];
    for (size_t q = 0; q < list.size(); q++)
      save_block(refs[list[q]], &store[type][q * L], &vectors[type][3 * q]);
  }
  dirty = false;
}

/* A bond's state and bond vector into the blocks of its local atoms. */
void BondDembond::save_block(const Ref &r, const double *state, const double *vec)
{
  constexpr int S = FixDembondHistory::STATE_OFFSET, V = FixDembondHistory::BOND_VECTOR_OFFSET;
  constexpr int L = DEMBOND_STATE_LEN;
  for (int side = 0; side < 2; side++) {
    const int k = side ? r.k2 : r.k1, i = side ? r.i2 : r.i1;
    if (k < 0) continue;
    double *b = history->block(i, k);
    std::memcpy(b + S, state, sizeof(double) * L);
    std::memcpy(b + V, vec, sizeof(double) * 3);
  }
}

void BondDembond::init_style()
{
  dim = domain->dimension;
  if (!atom->radius_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "bond dembond needs atom radius, omega and torque (atom_style sphere + bond)");
  if (force->newton_bond)
    error->all(FLERR, "bond dembond needs newton_bond off (newton on off): both atoms keep the state");
  if (!comm->ghost_velocity) error->all(FLERR, "bond dembond needs comm_modify vel yes");
  for (int i = 1; i <= atom->nbondtypes; i++)
    if (!setflag[i]) error->all(FLERR, "bond dembond: bond_coeff missing for type {}", i);
  // Every force evaluation advances the bonds from the positions: a minimizer's line search
  // would load and unload the path-dependent laws along its trial positions.
  if (update->whichflag == 2)
    error->all(FLERR, "bond dembond: minimize is not supported: every force evaluation advances "
                      "the bond states (damage, friction) from the positions, and the line "
                      "search's trial positions would load and unload them; relax with a damped "
                      "run instead (fix dembond/cd damping 0.7)");
  if (mass_check && domain->dimension == 2) check_masses();
  ensure_history();
}

/* 2D: the mass of a disk is the driver's rho pi R^2 t (t the bond type's thickness; per metre of
   thickness with t = 1). read_data's density column gives a 3D sphere's mass (4/3) pi R^3 rho,
   which is refused here, with the command that sets the disk's mass. */
void BondDembond::check_masses()
{
  if (!atom->rmass_flag) return;
  const double *rmass = atom->rmass, *radius = atom->radius;
  double worst = -1.0;
  tagint worst_tag = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    int type = 0;
    for (int m = 0; m < atom->num_bond[i] && type <= 0; m++) type = atom->bond_type[i][m];
    if (type <= 0 || !(radius[i] > 0.0)) continue;
    const double t = geometry[type].area_kind == DEMBOND_AREA_KIND_DISK2D ? geometry[type].thickness : 1.0;
    const double rho = rmass[i] / (M_PI * radius[i] * radius[i] * t);
    if (rho < MIN_DISK_DENSITY && (worst < 0.0 || rho < worst)) worst = rho, worst_tag = atom->tag[i];
  }
  struct { double v; int tag; } in{worst < 0.0 ? 1e300 : worst, (int) worst_tag}, out{};
  MPI_Allreduce(&in, &out, 1, MPI_DOUBLE_INT, MPI_MINLOC, world);
  if (out.v >= 1e300) return;
  error->all(FLERR, "bond dembond: atom {} weighs as a disk of density {:.4g} kg/m^3 "
                    "(m / (pi R^2 t), t the bond type's thickness): a 3D sphere's mass, as "
                    "read_data gives from its density column (4/3 pi R^3 rho). Set the 2D mass "
                    "per thickness with `set group all density/disc RHO` (m = RHO pi R^2, RHO = "
                    "rho t), or `set ... mass`; `bond_style dembond mass_check no` skips this "
                    "check (disks lighter than {:g} kg/m^3)", out.tag, out.v, MIN_DISK_DENSITY);
}

[[noreturn]] void BondDembond::fail(int status, const std::string &what)
{
  const std::string msg = last_error();
  if (status == DEMBOND_STATUS_PARAMETER_MISMATCH)
    error->one(FLERR, "bond dembond: {} failed: {} ({}); a bond_coeff given after the bond was "
                      "made changed its law parameters: only inversion and newton_* may change "
                      "between runs", what, msg, dembond_status_message(status));
  error->one(FLERR, "bond dembond: {} failed: {} ({})", what, msg, dembond_status_message(status));
  throw;    // not reached
}

void BondDembond::create_state(int type, int i1, int i2, double *block)
{
  const double *radius = atom->radius;
  DembondGeometry g = geometry[type];
  g.radius_1 = radius[i1];
  g.radius_2 = radius[i2];
  double *d = block + FixDembondHistory::BOND_VECTOR_OFFSET;
  d[0] = d[1] = d[2] = 0.0;
  start_vector(i1, i2, block);
  const double len = dim == 3 ? std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) : std::hypot(d[0], d[1]);
  g.overlap = radius[i1] + radius[i2] - len;
  const int st = dembond_bond_create(&params[type], &g, block + FixDembondHistory::STATE_OFFSET);
  if (st != DEMBOND_STATUS_OK)
    fail(st, fmt::format("creation of the bond of atoms {} and {}", atom->tag[i1], atom->tag[i2]));
}

/* A block with a state but no bond vector (a new bond, a state from dembond/import or a data
   file) starts its kinematics from the current geometry: the bond vector from the lower tag to
   the higher. A real bond vector is never zero (the atoms would coincide). */
void BondDembond::start_vector(int i1, int i2, double *block)
{
  double **x = atom->x;
  double *d = block + FixDembondHistory::BOND_VECTOR_OFFSET;
  if (d[0] != 0.0 || d[1] != 0.0 || d[2] != 0.0) return;
  const int a = atom->tag[i1] < atom->tag[i2] ? i1 : i2, b = a == i1 ? i2 : i1;
  for (int k = 0; k < 3; k++) d[k] = dim == 3 || k < 2 ? x[b][k] - x[a][k] : 0.0;
}

void BondDembond::rebuild_refs()
{
  // the states held since the last build must be back in the blocks (pre_exchange, post_run)
  if (dirty) {
    if (cache_moves == history->moves) sync();
    else error->one(FLERR, "bond dembond: internal error: bond states not saved before atoms moved");
  }
  const tagint *tag = atom->tag;
  tagint **bond_atom = atom->bond_atom;
  const int *num_bond = atom->num_bond;
  const int nlocal = atom->nlocal;
  int **bondlist = neighbor->bondlist;
  const int nbondlist = neighbor->nbondlist;
  const int len = FixDembondHistory::block_len();
  constexpr int S = FixDembondHistory::STATE_OFFSET;
  auto slot_of = [&](int i, tagint partner) {
    for (int m = 0; m < num_bond[i]; m++)
      if (bond_atom[i][m] == partner) return m;
    return -1;
  };
  refs.assign(nbondlist, Ref{});
  by_type.assign(atom->nbondtypes + 1, {});
  for (int n = 0; n < nbondlist; n++) {
    Ref &r = refs[n];
    r.i1 = bondlist[n][0];
    r.i2 = bondlist[n][1];
    r.type = bondlist[n][2];
    r.k1 = r.k2 = r.m1 = r.m2 = -1;
    if (r.type <= 0) {
      r.type = 0;
      continue;
    }
    double *b1 = nullptr, *b2 = nullptr;
    if (r.i1 < nlocal) {
      b1 = history->claim(r.i1, tag[r.i2], r.type);
      r.m1 = slot_of(r.i1, tag[r.i2]);
    }
    if (r.i2 < nlocal) {
      b2 = history->claim(r.i2, tag[r.i1], r.type);
      r.m2 = slot_of(r.i2, tag[r.i1]);
    }
    double *b = b1 ? b1 : b2;
    if (b[S + DEMBOND_SLOT_TAG] == 0.0) create_state(r.type, r.i1, r.i2, b);
    for (double *c : {b1, b2})
      if (c && c[S + DEMBOND_SLOT_TAG] != 0.0) start_vector(r.i1, r.i2, c);
    if (b1 && b2 && b2[S + DEMBOND_SLOT_TAG] == 0.0)
      std::memcpy(b2 + S, b1 + S, sizeof(double) * (len - S));
    const bool flip = tag[r.i1] > tag[r.i2];
    r.ia = flip ? r.i2 : r.i1;
    r.ib = flip ? r.i1 : r.i2;
    r.ma = flip ? r.m2 : r.m1;
    r.mb = flip ? r.m1 : r.m2;
    by_type[r.type].push_back(n);
  }
  // slot indices after all claims (a claim may reuse a slot but never moves another)
  for (int n = 0; n < nbondlist; n++) {
    Ref &r = refs[n];
    if (!r.type) continue;
    if (r.i1 < nlocal) r.k1 = history->index_of(r.i1, tag[r.i2]);
    if (r.i2 < nlocal) r.k2 = history->index_of(r.i2, tag[r.i1]);
  }
  constexpr int V = FixDembondHistory::BOND_VECTOR_OFFSET;
  store.assign(by_type.size(), {});
  vectors.assign(by_type.size(), {});
  pairs.assign(by_type.size(), {});
  lengths.assign(by_type.size(), {});
  directions.assign(by_type.size(), {});
  const int nslot = atom->bond_per_atom;
  auto slot = [&](int i, int m) { return m < 0 ? -1 : i * nslot + m; };
  for (size_t type = 1; type < by_type.size(); type++) {
    const std::vector<int> &list = by_type[type];
    store[type].resize(list.size() * DEMBOND_STATE_LEN);
    vectors[type].resize(list.size() * 3);
    pairs[type].resize(list.size());
    for (size_t q = 0; q < list.size(); q++) {
      const Ref &r = refs[list[q]];
      pairs[type][q] = Pair{r.ia, r.ib, slot(r.ia, r.ma), slot(r.ib, r.mb)};
      const double *b = r.k1 >= 0 ? history->block(r.i1, r.k1) : history->block(r.i2, r.k2);
      std::memcpy(&store[type][q * DEMBOND_STATE_LEN], b + S, sizeof(double) * DEMBOND_STATE_LEN);
      std::memcpy(&vectors[type][q * 3], b + V, sizeof(double) * 3);
    }
    lengths[type].resize(list.size());
    directions[type].resize(list.size() * 3);
    for (size_t q = 0; q < list.size(); q++) set_directions(type, q);
  }
  contrib.assign((size_t) nlocal * nslot * (dim == 3 ? CW3 : CW2), 0.0);
  cache_moves = history->moves;
  cache_lastcall = neighbor->lastcall;
  cache_generation = history->generation;
  cache_nbondlist = nbondlist;
  cache_nlocal = nlocal;
}

void BondDembond::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  ensure_history();
  if (cache_lastcall != neighbor->lastcall || cache_generation != history->generation ||
      cache_moves != history->moves || cache_nbondlist != neighbor->nbondlist ||
      cache_nlocal != atom->nlocal)
    rebuild_refs();

  // At setup (run's first force call) no time passes: only what moved the atoms since the
  // bonds' last update (displace_atoms, change_box remap, set) advances them.
  const bool setup = update->setupflag;
  const size_t scratch = std::min(CHUNK, max_type_count());
  normal.resize(3 * scratch);
  bond_vec.resize(3 * scratch);
  bond_len.resize(scratch);
  inv_len.resize(scratch);
  set_arms(setup);
  du_n.resize(scratch);
  du_s.resize((dim == 3 ? 3 : 1) * scratch);
  advanced.resize(scratch);
  if (dim == 3) twist.resize(scratch);
  bool any_broke = false;
  for (int type = 1; type < (int) by_type.size(); type++) {
    const size_t count = by_type[type].size();
    for (size_t q0 = 0; q0 < count; q0 += CHUNK) {
      const size_t q1 = std::min(count, q0 + CHUNK);
      kinematics(type, setup, q0, q1);
      advance(type, setup, q0, q1);
      any_broke |= forces(type, eflag, q0, q1);
    }
  }
  if (any_broke) drop_broken();
  sum_forces();
  for (size_t c : cleared) std::fill_n(&contrib[c * (dim == 3 ? CW3 : CW2)], dim == 3 ? CW3 : CW2, 0.0);
  cleared.clear();
}

double BondDembond::equilibrium_distance(int /*i*/)
{
  if (max_length == 0.0) {
    double local = 0.0;
    double **x = atom->x;
    for (int i = 0; i < atom->nlocal; i++)
      for (int m = 0; m < atom->num_bond[i]; m++) {
        const int j = atom->map(atom->bond_atom[i][m]);
        if (j < 0) continue;
        double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
        domain->minimum_image(FLERR, dx, dy, dz);
        local = std::max(local, sqrt(dx * dx + dy * dy + dz * dz));
      }
    MPI_Allreduce(&local, &max_length, 1, MPI_DOUBLE, MPI_MAX, world);
  }
  return max_length / 1.5;    // Comm multiplies the estimate by 1.5
}

void BondDembond::write_restart(FILE *fp)
{
  const int n = atom->nbondtypes;
  fwrite(&params[1], sizeof(DembondLawParams), n, fp);
  fwrite(&geometry[1], sizeof(DembondGeometry), n, fp);
}

void BondDembond::read_restart(FILE *fp)
{
  allocate();
  const int n = atom->nbondtypes;
  if (comm->me == 0) {
    utils::sfread(FLERR, &params[1], sizeof(DembondLawParams), n, fp, nullptr, error);
    utils::sfread(FLERR, &geometry[1], sizeof(DembondGeometry), n, fp, nullptr, error);
  }
  MPI_Bcast(&params[1], (int) (n * sizeof(DembondLawParams)), MPI_BYTE, 0, world);
  MPI_Bcast(&geometry[1], (int) (n * sizeof(DembondGeometry)), MPI_BYTE, 0, world);
  for (int i = 1; i <= n; i++) setflag[i] = 1;
}

/* [RESTART_TAG, ABI version, DEMBOND_STATE_LEN, break_flag + 2 (mass_check no), block width].
   A restart of the plugin before ABI 3 starts with break_flag alone (0 or 1); one of ABI 3 before
   the bond vector was kept has RESTART_TAG_V1 and no block width. */
void BondDembond::write_restart_settings(FILE *fp)
{
  const int head[5] = {RESTART_TAG, (int) DEMBOND_ABI_VERSION, DEMBOND_STATE_LEN,
                       break_flag | (mass_check ? 0 : 2), FixDembondHistory::BLOCK_LEN};
  fwrite(head, sizeof(int), 5, fp);
}

void BondDembond::read_restart_settings(FILE *fp)
{
  int head[5] = {0, 0, 0, 0, 0};
  if (comm->me == 0) {
    utils::sfread(FLERR, &head[0], sizeof(int), 1, fp, nullptr, error);
    if (head[0] == RESTART_TAG) utils::sfread(FLERR, &head[1], sizeof(int), 4, fp, nullptr, error);
  }
  MPI_Bcast(head, 5, MPI_INT, 0, world);
  if (head[0] == RESTART_TAG_V1)
    error->all(FLERR, "bond dembond: this restart file was written by the plugin before it kept "
                      "each bond's bond vector (positions-based kinematics): its per-atom blocks "
                      "are {} doubles, this plugin's {}; start again from a data file",
               FixDembondHistory::BOND_VECTOR_OFFSET, FixDembondHistory::BLOCK_LEN);
  if (head[0] != RESTART_TAG)
    error->all(FLERR, "bond dembond: this restart file was written by the plugin before ABI 3 "
                      "(states of another length, an absolute Newton tolerance); this plugin "
                      "reads ABI {} restarts only: start again from a data file",
               DEMBOND_ABI_VERSION);
  if (head[1] != (int) DEMBOND_ABI_VERSION || head[2] != DEMBOND_STATE_LEN)
    error->all(FLERR, "bond dembond: this restart file was written for ABI {} ({} doubles per "
                      "state); this plugin is ABI {} ({} doubles)", head[1], head[2],
               DEMBOND_ABI_VERSION, DEMBOND_STATE_LEN);
  if (head[4] != FixDembondHistory::BLOCK_LEN)
    error->all(FLERR, "bond dembond: this restart file has per-atom blocks of {} doubles, this "
                      "plugin's are {}", head[4], FixDembondHistory::BLOCK_LEN);
  break_flag = head[3] & 1;
  mass_check = (head[3] & 2) ? 0 : 1;
}

/* The bond_coeff arguments of type i. Numbers in their shortest form that reads back as the same
   double. `all`: every keyword; else those that differ from their defaults. */
std::string BondDembond::coeff_line(int i, bool all, bool states)
{
  const DembondLawParams &p = params[i];
  const DembondGeometry &g = geometry[i];
  std::string s = fmt::format("{} {} kn {} ks {} tensile {} shear {}", i, law_key(p.law), p.kn,
                              p.ks, p.tensile_strength, p.shear_strength);
  if (all || p.friction != 0.0) s += fmt::format(" friction {}", p.friction);
  if (all || p.law != DEMBOND_LAW_KIND_CONTACT_BOND) s += fmt::format(" gf {}", p.fracture_energy);
  if (all || p.strength_unit == DEMBOND_STRENGTH_UNIT_STRESS)
    s += fmt::format(" strength {}", p.strength_unit == DEMBOND_STRENGTH_UNIT_STRESS ? "stress" : "force");
  if (all || g.thickness != 1.0) s += fmt::format(" thickness {}", g.thickness);
  if (g.area_kind == DEMBOND_AREA_KIND_GIVEN) s += fmt::format(" area {}", g.area);
  else if (all || g.area_kind != (domain->dimension == 3 ? DEMBOND_AREA_KIND_SPHERE
                                                       : DEMBOND_AREA_KIND_DISK2D))
    s += fmt::format(" area_kind {}", g.area_kind == DEMBOND_AREA_KIND_SPHERE ? "sphere" : "disk2d");
  const char *inversion = dembond_inversion_method_key(p.inversion);
  if (!inversion)
    error->all(FLERR, "bond dembond: write_data: type {} has inversion method {}, which the "
                      "library has no key for", i, p.inversion);
  if (all || p.inversion != DEMBOND_INVERSION_METHOD_PAPER) s += fmt::format(" inversion {}", inversion);
  if (all || p.newton_relative_tolerance != 0.0)
    s += fmt::format(" newton_relative_tolerance {}", p.newton_relative_tolerance);
  if (all || p.newton_max_iterations != 0)
    s += fmt::format(" newton_max_iterations {}", p.newton_max_iterations);
  if (states) s += fmt::format(" history {}", FixDembondHistory::SECTION);
  return s;
}

/* Every keyword, so that read_data gives back the same DembondLawParams and DembondGeometry;
   `history` marks a data file whose bonds have states in fix DEMBOND/HISTORY's section. read_data
   reads lines of at most 255 characters: a longer line leaves out the keywords at their defaults
   (the same parameters read back). */
void BondDembond::write_data(FILE *fp)
{
  const bool states = modify->get_fix_by_id(HISTORY_ID) != nullptr;
  for (int i = 1; i <= atom->nbondtypes; i++) {
    std::string line = coeff_line(i, true, states);
    if (line.size() > 255) line = coeff_line(i, false, states);
    if (line.size() > 255)
      error->all(FLERR, "bond dembond: write_data: the Bond Coeffs line of type {} is {} "
                        "characters, read_data reads 255: {}", i, line.size(), line);
    fmt::print(fp, "{}\n", line);
  }
}

/* compute bond/local: `force` is F_n (compression positive, LAMMPS' repulsive-positive sign);
   b1 F_n, b2 F_s (2D: the signed component along t = z x n; 3D: |F_s|), b3 damage, b4 broken, b5 dissipated fracture energy (normal + shear),
   b6 normal part, b7 shear part, b8 friction work; engpot is the elastic energy. */
double BondDembond::single(int type, double rsq, int i, int j, double &fforce)
{
  for (int k = 0; k < NEXTRA; k++) svector[k] = 0.0;
  fforce = 0.0;
  if (type <= 0 || !history) return 0.0;
  sync();
  const double *b = history->find(i, atom->tag[j]);
  if (!b && j < atom->nlocal) b = history->find(j, atom->tag[i]);
  if (!b || b[FixDembondHistory::STATE_OFFSET + DEMBOND_SLOT_TAG] == 0.0) return 0.0;
  const double *s = b + FixDembondHistory::STATE_OFFSET;
  const double f_n = s[DEMBOND_SLOT_FORCE_NORMAL];
  const double *fs = s + DEMBOND_SLOT_FORCE_SHEAR;
  const double f_s = dim == 3 ? std::sqrt(fs[0] * fs[0] + fs[1] * fs[1] + fs[2] * fs[2]) : fs[0];
  const double r = sqrt(rsq);
  fforce = r > 0.0 ? f_n / r : 0.0;
  svector[0] = f_n;
  svector[1] = f_s;
  svector[2] = s[DEMBOND_SLOT_DAMAGE];
  svector[3] = s[DEMBOND_SLOT_BROKEN];
  svector[4] = s[DEMBOND_SLOT_DISSIPATED_NORMAL] + s[DEMBOND_SLOT_DISSIPATED_SHEAR];
  svector[5] = s[DEMBOND_SLOT_DISSIPATED_NORMAL];
  svector[6] = s[DEMBOND_SLOT_DISSIPATED_SHEAR];
  svector[7] = s[DEMBOND_SLOT_FRICTION_WORK];
  return 0.5 * f_n * f_n / params[type].kn + 0.5 * f_s * f_s / params[type].ks;
}

void *BondDembond::extract(const char *str, int &dim)
{
  dim = 0;
  if (strcmp(str, "break") == 0) return (void *) &break_flag;
  return nullptr;
}
