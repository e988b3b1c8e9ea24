/* bond_style dembond, one step of the bonds: kinematics from positions, the batched update,
   forces and their per-atom sums. See hosts/lammps/README.md ("How it works"). */
#include "bond_dembond.h"

#include "atom.h"
#include "dembond_kinematics.h"
#include "error.h"
#include "force.h"
#include "neighbor.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

/* The length and direction of a bond's stored vector, computed as kinematics() computes them
   for the new vector (the next step starts from them). */
void BondDembond::set_directions(int type, size_t q)
{
  const double *d = &vectors[type][3 * q];
  double *n = &directions[type][3 * q];
  const double len = dim == 3 ? std::sqrt(dembond_kinematics::dot(d, d)) : std::sqrt(d[0] * d[0] + d[1] * d[1]);
  const double inv = 1.0 / len;
  for (int k = 0; k < 3; k++) n[k] = d[k] * inv;
  lengths[type][q] = len;
}

/* Each atom's part of the step (local and ghost atoms: a bond may reach a ghost). At setup no
   time passes: no turn. */
void BondDembond::set_arms(bool setup)
{
  const double *omega = atom->omega[0], *radius = atom->radius;
  const int nall = atom->nlocal + atom->nghost;
  const double dt = setup ? 0.0 : update->dt;
  if (dim == 2) {
    arms_2d.resize(nall);
    for (int i = 0; i < nall; i++) arms_2d[i] = dembond_kinematics::arm_2d(radius[i], omega[3 * i + 2] * dt);
    return;
  }
  arms.resize(nall);
  for (int i = 0; i < nall; i++) {
    const double *w = omega + 3 * i;
    const double phi[3] = {w[0] * dt, w[1] * dt, w[2] * dt};
    arms[i] = dembond_kinematics::arm(radius[i], phi);
  }
}

size_t BondDembond::max_type_count() const
{
  size_t most = 0;
  for (const std::vector<int> &list : by_type) most = std::max(most, list.size());
  return most;
}

/* The increments of the bonds q0 <= q < q1 of one type from the atoms' positions and spins
   (dembond_kinematics.h), into the chunk scratch at q - q0: normal, du_n, du_s (2D: along
   t = z x n; 3D: the tangent vector), the new bond vectors and (3D) the twist of the pair about
   the normal. LAMMPS keeps x and omega as contiguous rows of 3. */
void BondDembond::kinematics(int type, bool setup, size_t q0, size_t q1)
{
  const double *x = atom->x[0];
  const Pair *pr = pairs[type].data();
  const double *old = vectors[type].data(), *old_len = lengths[type].data();
  const double *old_n = directions[type].data();
  const size_t count = q1 - q0;
  // the new bond vectors, and the jumps no incremental kinematics can follow
  double *len = bond_len.data(), *inv = inv_len.data();
  for (size_t j = 0; j < count; j++) {
    const size_t q = q0 + j;
    const int a = pr[q].a, b = pr[q].b;
    const double *xa = x + 3 * a, *xb = x + 3 * b, *d0 = old + 3 * q;
    double *d = &bond_vec[3 * j];
    d[0] = xb[0] - xa[0];
    d[1] = xb[1] - xa[1];
    d[2] = dim == 3 ? xb[2] - xa[2] : 0.0;
    len[j] = d[0] * d[0] + d[1] * d[1] + (dim == 3 ? d[2] * d[2] : 0.0);
    const double m0 = d[0] - d0[0], m1 = d[1] - d0[1], m2 = d[2] - d0[2];
    const double moved2 = m0 * m0 + m1 * m1 + m2 * m2;
    if (moved2 > 0.25 * old_len[q] * old_len[q]) jump_error(a, b, moved2, d0);
    advanced[j] = !setup || m0 != 0.0 || m1 != 0.0 || m2 != 0.0;
  }
  // the lengths and their inverses, a loop the compiler vectorises
#pragma omp simd
  for (size_t j = 0; j < count; j++) {
    len[j] = std::sqrt(len[j]);
    inv[j] = 1.0 / len[j];
  }
  for (size_t j = 0; j < count; j++) {
    const size_t q = q0 + j;
    const int a = pr[q].a, b = pr[q].b;
    const double *d = &bond_vec[3 * j], *d0 = old + 3 * q, *n0 = old_n + 3 * q;
    double *n = &normal[3 * j];
    if (dim == 2) {
      n[2] = 0.0;
      dembond_kinematics::step_2d(d, d0, old_len[q], n0, arms_2d[a], arms_2d[b], len[j], inv[j],
                                  n, du_n[j], du_s[j]);
      continue;
    }
    const dembond_kinematics::Arm &wa = arms[a], &wb = arms[b];
    double ds[3];
    dembond_kinematics::step(d, d0, old_len[q], n0, wa, wb, len[j], inv[j], n, du_n[j], ds);
    const double dn = dembond_kinematics::dot(ds, n);
    for (int k = 0; k < 3; k++) du_s[3 * j + k] = ds[k] - dn * n[k];
    twist[j] = 0.5 * (dembond_kinematics::dot(wa.phi, n) + dembond_kinematics::dot(wb.phi, n));
  }
}

[[noreturn]] void BondDembond::jump_error(int a, int b, double moved2, const double *d0)
{
  error->one(FLERR, "bond dembond: the atoms {} and {} of a bond moved by {:.6g} m against each "
                    "other since its last update, more than half the bond's length {:.6g} m: "
                    "the bond kinematics are incremental and cannot follow such a jump (a "
                    "displace_atoms, change_box or set between runs, or a periodic image that "
                    "changed)", atom->tag[a], atom->tag[b], std::sqrt(moved2),
             std::sqrt(dembond_kinematics::dot(d0, d0)));
  throw;    // not reached
}

/* 3D: turn the stored shear forces of one type with their bonds before the update: into the
   tangent plane of the new normal (dembond_bond_project_shear_batch), then about the normal by the
   pair's mean spin in the step. The ABI's only turning entry is a projection that keeps |F_s|:
   projecting F_s onto the plane normal to m = n x g (g the wanted direction, F_s.g > 0) gives
   |F_s| g/|g| exactly, so a twist by beta (|beta| < pi/2 per step) is that projection too. */
void BondDembond::turn_shear(int type, bool setup, size_t q0, size_t q1)
{
  const std::vector<int> &list = by_type[type];
  double *states = store[type].data();
  auto where = [&](const Ref &r) {
    return fmt::format("turning the shear force of the bond of atoms {} and {} (type {})",
                       atom->tag[r.ia], atom->tag[r.ib], type);
  };
  if (!setup) {
    // every bond of the chunk advances: one batched projection into the new tangent planes
    size_t failed = 0;
    const int st = dembond_bond_project_shear_batch(&params[type], q1 - q0,
                                                    states + q0 * DEMBOND_STATE_LEN,
                                                    normal.data(), &failed);
    if (st != DEMBOND_STATUS_OK) fail(st, where(refs[list[q0 + failed]]));
  }
  for (size_t q = q0; q < q1; q++) {
    const size_t j = q - q0;
    if (!advanced[j]) continue;
    double *s = &states[q * DEMBOND_STATE_LEN];
    const double *n = &normal[3 * j];
    const Ref &r = refs[list[q]];
    int st = DEMBOND_STATUS_OK;
    if (setup) {
      st = dembond_bond_project_shear(&params[type], s, n);
      if (st != DEMBOND_STATUS_OK) fail(st, where(r));
    }
    const double beta = twist[j];
    const double *f = s + DEMBOND_SLOT_FORCE_SHEAR;
    if (beta == 0.0 || dembond_kinematics::dot(f, f) == 0.0) continue;
    if (!(std::fabs(beta) < 0.5 * M_PI))
      error->one(FLERR, "bond dembond: the bond of atoms {} and {} turned by {} rad about its "
                        "axis in one step (at most pi/2)", atom->tag[r.ia], atom->tag[r.ib], beta);
    double nf[3], g[3], m[3];
    dembond_kinematics::cross(n, f, nf);
    for (int k = 0; k < 3; k++) g[k] = std::cos(beta) * f[k] + std::sin(beta) * nf[k];
    dembond_kinematics::cross(n, g, m);
    // a shear force of rounding noise can lie along n (the projection of a vector along the
    // normal is noise): no direction to turn then
    if (!(dembond_kinematics::dot(m, m) > 0.25 * dembond_kinematics::dot(g, g))) continue;
    st = dembond_bond_project_shear(&params[type], s, m);
    if (st != DEMBOND_STATUS_OK) fail(st, where(r));
  }
}

/* Advance the bonds q0 <= q < q1 of one type: one batched call per chunk; at setup, the bonds
   that moved one by one (displace_atoms, change_box remap and the like between runs). */
void BondDembond::advance(int type, bool setup, size_t q0, size_t q1)
{
  const size_t count = q1 - q0;
  double *states = store[type].data() + q0 * DEMBOND_STATE_LEN;
  double *vec = vectors[type].data() + 3 * q0;
  if (dim == 3) turn_shear(type, setup, q0, q1);
  size_t failed = count;
  int st = DEMBOND_STATUS_OK;
  if (!setup) {
    st = dim == 3 ? dembond_bond_update_batch_3d(&params[type], count, states, du_n.data(),
                                                 du_s.data(), nullptr, &failed)
                  : dembond_bond_update_batch_2d(&params[type], count, states, du_n.data(),
                                                 du_s.data(), nullptr, &failed);
    // every bond advanced: the new vectors, lengths and directions are the truth
    std::memcpy(vec, bond_vec.data(), sizeof(double) * 3 * count);
    std::memcpy(&lengths[type][q0], bond_len.data(), sizeof(double) * count);
    std::memcpy(&directions[type][3 * q0], normal.data(), sizeof(double) * 3 * count);
    dirty = true;
  } else {
    for (size_t j = 0; j < count && st == DEMBOND_STATUS_OK; j++) {
      if (!advanced[j]) continue;
      double *s = &states[j * DEMBOND_STATE_LEN];
      st = dim == 3 ? dembond_bond_update_3d(&params[type], s, du_n[j], &du_s[3 * j], nullptr)
                    : dembond_bond_update_2d(&params[type], s, du_n[j], du_s[j], nullptr);
      if (st != DEMBOND_STATUS_OK) failed = j;
      std::memcpy(vec + 3 * j, &bond_vec[3 * j], sizeof(double) * 3);
      set_directions(type, q0 + j);
      dirty = true;
    }
  }
  if (st != DEMBOND_STATUS_OK) {
    const Ref &r = refs[by_type[type][q0 + (failed < count ? failed : 0)]];
    fail(st, fmt::format("update of the bond of atoms {} and {} (type {})", atom->tag[r.ia],
                         atom->tag[r.ib], type));
  }
}

/* Forces of the bonds q0 <= q < q1 of one type into their contrib slots: F_n n - F_s on b, the
   opposite on a, torque r n x F_s on both (F_s: the shear force on a; 2D: F_s t with t = z x n).
   Energy and virial tallies; a bond that broke leaves the bond list (break yes). Returns whether
   one broke. */
bool BondDembond::forces(int type, int eflag, size_t q0, size_t q1)
{
  const double *x = atom->x[0];
  const int nlocal = atom->nlocal;
  const Pair *pr = pairs[type].data();
  const double *states = store[type].data();
  double *out = contrib.data();
  bool any_broke = false;
  for (size_t q = q0; q < q1; q++) {
    const size_t j = q - q0;
    const Pair &p = pr[q];
    const double *s = &states[q * DEMBOND_STATE_LEN];
    const double *nv = &normal[3 * j];
    const double f_n = s[DEMBOND_SLOT_FORCE_NORMAL];
    const double *fs = s + DEMBOND_SLOT_FORCE_SHEAR;
    double fb[3];    // force on b
    if (dim == 3) {
      double c[3];    // n x F_s
      for (int k = 0; k < 3; k++) fb[k] = f_n * nv[k] - fs[k];
      dembond_kinematics::cross(nv, fs, c);
      if (p.ca >= 0) {
        double *o = out + (size_t) p.ca * CW3;
        for (int k = 0; k < 3; k++) o[k] = -fb[k], o[3 + k] = c[k];
      }
      if (p.cb >= 0) {
        double *o = out + (size_t) p.cb * CW3;
        for (int k = 0; k < 3; k++) o[k] = fb[k], o[3 + k] = c[k];
      }
    } else {
      fb[0] = f_n * nv[0] + fs[0] * nv[1];
      fb[1] = f_n * nv[1] - fs[0] * nv[0];
      fb[2] = 0.0;
      if (p.ca >= 0) {
        double *o = out + (size_t) p.ca * CW2;
        o[0] = -fb[0], o[1] = -fb[1], o[2] = fs[0];
      }
      if (p.cb >= 0) {
        double *o = out + (size_t) p.cb * CW2;
        o[0] = fb[0], o[1] = fb[1], o[2] = fs[0];
      }
    }
    if (evflag) {
      const double fs2 = fs[0] * fs[0] + fs[1] * fs[1] + fs[2] * fs[2];
      const double ebond = eflag ? 0.5 * f_n * f_n / params[type].kn + 0.5 * fs2 / params[type].ks : 0.0;
      double d[3];
      for (int k = 0; k < 3; k++) d[k] = x[3 * p.b + k] - x[3 * p.a + k];
      if (dim == 2) d[2] = 0.0;
      ev_tally_xyz(p.a, p.b, nlocal, force->newton_bond, ebond, -fb[0], -fb[1], -fb[2], -d[0],
                   -d[1], -d[2]);
    }
    if (break_flag && advanced[j] && s[DEMBOND_SLOT_BROKEN] != 0.0) {
      // As LAMMPS BPM: the broken bond becomes type 0 (its history keeps the energies).
      Ref &r = refs[by_type[type][q]];
      neighbor->bondlist[by_type[type][q]][2] = 0;
      if (r.m1 >= 0) atom->bond_type[r.i1][r.m1] = 0;
      if (r.m2 >= 0) atom->bond_type[r.i2][r.m2] = 0;
      r.type = 0;
      any_broke = true;
    }
  }
  return any_broke;
}

/* Broken bonds leave the batch: save their final state in the blocks, close the gaps. */
void BondDembond::drop_broken()
{
  constexpr int L = DEMBOND_STATE_LEN;
  for (size_t type = 1; type < by_type.size(); type++) {
    std::vector<int> &list = by_type[type];
    double *st = store[type].data(), *vec = vectors[type].data();
    Pair *pr = pairs[type].data();
    size_t w = 0;
    for (size_t q = 0; q < list.size(); q++) {
      const Ref &r = refs[list[q]];
      if (!r.type) {
        save_block(r, st + q * L, vec + 3 * q);
        for (int c : {pr[q].ca, pr[q].cb})
          if (c >= 0) cleared.push_back(c);    // zeroed once this step's forces are summed
        continue;
      }
      if (w != q) {
        std::memmove(st + w * L, st + q * L, sizeof(double) * L);
        std::memmove(vec + 3 * w, vec + 3 * q, sizeof(double) * 3);
        std::memmove(&directions[type][3 * w], &directions[type][3 * q], sizeof(double) * 3);
        lengths[type][w] = lengths[type][q];
        pr[w] = pr[q];
      }
      list[w++] = list[q];
    }
    list.resize(w);
    pairs[type].resize(w);
    lengths[type].resize(w);
    directions[type].resize(3 * w);
    store[type].resize(w * L);
    vectors[type].resize(w * 3);
  }
}

/* Sum each atom's bonds in the order of its bond list (the data file's order, kept through
   migration): the same sums whatever the domain decomposition, and the same as the driver's. */
void BondDembond::sum_forces()
{
  double **f = atom->f, **torque = atom->torque;
  const double *radius = atom->radius;
  const int *num_bond = atom->num_bond;
  const int nlocal = atom->nlocal, nslot = atom->bond_per_atom;
  for (int i = 0; i < nlocal; i++) {
    if (dim == 2) {
      double sx = 0.0, sy = 0.0, t = 0.0;
      const double *c = &contrib[(size_t) i * nslot * CW2];
      for (int m = 0; m < num_bond[i]; m++) {
        sx += c[CW2 * m];
        sy += c[CW2 * m + 1];
        t += radius[i] * c[CW2 * m + 2];
      }
      f[i][0] += sx;
      f[i][1] += sy;
      torque[i][2] += t;
      continue;
    }
    double sf[3] = {0.0, 0.0, 0.0}, st[3] = {0.0, 0.0, 0.0};
    const double *c = &contrib[(size_t) i * nslot * CW3];
    for (int m = 0; m < num_bond[i]; m++)
      for (int k = 0; k < 3; k++) {
        sf[k] += c[CW3 * m + k];
        st[k] += radius[i] * c[CW3 * m + 3 + k];
      }
    for (int k = 0; k < 3; k++) {
      f[i][k] += sf[k];
      torque[i][k] += st[k];
    }
  }
}
